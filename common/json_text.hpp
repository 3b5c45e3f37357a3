#pragma once
// JSON as text for files and stdout. Bytes that are not UTF-8 (a file name from a path that is
// not) are replaced, not thrown at: a report never fails on how a user named a folder.
#include <string>

#include <nlohmann/json.hpp>

namespace gbmlab {

inline std::string json_text(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace gbmlab
