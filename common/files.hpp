#pragma once
// Whole-file reads for the readers of every input format (CSV, TOML, JSON).
#include <filesystem>
#include <string>

namespace gbmlab {

// The file's bytes; InputError "cannot open file" naming the path when it cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace gbmlab
