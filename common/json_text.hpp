#pragma once
// JSON as text for files and stdout, and back. Bytes that are not UTF-8 (a file name from a path
// that is not) are replaced, not thrown at: a report never fails on how a user named a folder.
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/files.hpp"

namespace gbmlab {

inline std::string json_text(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

// A JSON file a run wrote (a kept summary, a specimen's metadata): InputError naming the file and
// what it should have been when it does not parse.
inline nlohmann::json read_json_file(const std::filesystem::path& file, std::string_view what) {
  try {
    return nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::exception& e) {
    throw_input_error(file.string(), 0, "", "not a {}: {}", what, e.what());
  }
}

}  // namespace gbmlab
