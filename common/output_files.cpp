#include "common/output_files.hpp"

#include <fstream>

#include <fmt/format.h>
#include <unistd.h>

#include "common/error.hpp"

namespace gbmlab {

void OutputSet::add(std::string name, std::string content) {
  files_.push_back({std::move(name), std::move(content), false});
}

void OutputSet::reserve(std::string name) { files_.push_back({std::move(name), {}, true}); }

void OutputSet::check_writable() const {
  if (!force_)
    for (const auto& f : files_)
      if (std::filesystem::exists(path(f.name)))
        throw_input_error(path(f.name).string(), 0, "",
                          "output exists; refusing to overwrite it (pass --force, or choose another --out)");
  check_folder_writable(dir_);
}

void OutputSet::commit() const {
  check_writable();
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw_input_error(dir_.string(), 0, "", "cannot create output directory: {}", ec.message());
  for (const auto& f : files_)
    if (!f.reserved_only) write_file_atomic(path(f.name), f.content);
}

void check_folder_writable(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(dir, ec);
  fs::path existing = target, created;  // created: the highest folder this check makes
  while (!existing.empty() && !fs::exists(existing, ec) && existing != existing.parent_path()) {
    created = existing;
    existing = existing.parent_path();
  }
  if (!fs::is_directory(existing, ec)) {
    if (created.empty()) throw_input_error(dir.string(), 0, "", "exists and is not a folder");
    throw_input_error(existing.string(), 0, "", "not a folder, so {} cannot be made under it", dir.string());
  }
  // Other processes (MPI ranks of the same command) may check the same folder at once: a probe of
  // this process's own, a retry if the folder vanished under it, and only empty folders removed.
  const auto probe = target / fmt::format(".gbmlab_write_check.{}", getpid());
  bool writable = false;
  for (int attempt = 0; attempt < 3 && !writable; ++attempt) {
    fs::create_directories(target, ec);
    if (ec) throw_input_error(dir.string(), 0, "", "cannot create output directory: {}", ec.message());
    writable = static_cast<bool>(std::ofstream(probe));
  }
  fs::remove(probe, ec);
  if (!created.empty())
    for (auto p = target;; p = p.parent_path()) {
      fs::remove(p, ec);  // fails, harmlessly, on a folder that is not empty
      if (p == created || p == p.parent_path()) break;
    }
  if (!writable) throw_input_error(dir.string(), 0, "", "cannot write files in this folder");
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  auto tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw_input_error(tmp.string(), 0, "", "cannot open for writing");
    out << content;
    out.close();
    if (!out) throw_input_error(tmp.string(), 0, "", "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw_input_error(path.string(), 0, "", "cannot rename {} into place: {}", tmp.string(), ec.message());
}

}  // namespace gbmlab
