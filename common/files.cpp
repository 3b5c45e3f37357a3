#include "common/files.hpp"

#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace gbmlab {

std::optional<std::size_t> available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::size_t kb = 0;
  std::string unit;
  while (meminfo >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return std::nullopt;
}

std::optional<std::uintmax_t> available_disk_bytes(const std::filesystem::path& dir) {
  std::error_code ec;
  auto existing = std::filesystem::absolute(dir, ec);
  while (!ec && !std::filesystem::exists(existing, ec) && existing != existing.parent_path()) existing = existing.parent_path();
  const auto space = std::filesystem::space(existing, ec);
  if (ec) return std::nullopt;
  return space.available;
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw_input_error(path.string(), 0, "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(path.string(), 0, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace gbmlab
