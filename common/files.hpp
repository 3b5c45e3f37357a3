#pragma once
// Whole-file reads for the readers of every input format (CSV, TOML, JSON), and what the machine
// has room for.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace gbmlab {

// Memory the system can give without swapping (MemAvailable), when it can be read.
std::optional<std::size_t> available_memory_bytes();

// Disk space free for files under dir, a folder that may not exist yet (its nearest existing
// ancestor's filesystem), when it can be read.
std::optional<std::uintmax_t> available_disk_bytes(const std::filesystem::path& dir);

// The file's bytes; InputError naming the path when it cannot be read or is a directory.
std::string read_file(const std::filesystem::path& path);

}  // namespace gbmlab
