#include "common/output_files.hpp"

#include <fstream>
#include <functional>
#include <thread>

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
  make_output_folder(dir_);
  for (const auto& f : files_)
    if (!f.reserved_only) write_file_atomic(path(f.name), f.content);
}

void make_output_folder(const std::filesystem::path& dir) {
  // A folder can vanish under create_directories: another thread or rank checking a sibling
  // removes the empty parent it made for its check. Making it again is the remedy.
  std::error_code ec;
  for (int attempt = 0; attempt < 64; ++attempt) {
    std::filesystem::create_directories(dir, ec);
    if (ec != std::errc::no_such_file_or_directory) break;
  }
  if (ec) throw_input_error(dir.string(), 0, "", "cannot create output directory: {}", ec.message());
}

void check_folder_writable(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(dir, ec);
  // Other threads or processes (a suite's jobs, MPI ranks) may check sibling or the same folders
  // at once: an ancestor that vanished under the walk is walked again, the probe is this
  // thread's own, and only empty folders are removed.
  fs::path existing, created;  // created: the highest folder this check makes
  fs::file_status found;
  for (int attempt = 0; attempt < 64; ++attempt) {
    existing = target, created.clear();
    while (!existing.empty() && !fs::exists(existing, ec) && existing != existing.parent_path()) {
      created = existing;
      existing = existing.parent_path();
    }
    found = fs::status(existing, ec);
    if (fs::exists(found)) break;  // a folder, or a file in the way; else it vanished
  }
  if (!fs::is_directory(found)) {
    if (created.empty()) throw_input_error(dir.string(), 0, "", "exists and is not a folder");
    throw_input_error(existing.string(), 0, "", "not a folder, so {} cannot be made under it", dir.string());
  }
  const auto probe = target / fmt::format(".gbmlab_write_check.{}.{}", getpid(), std::hash<std::thread::id>{}(std::this_thread::get_id()));
  bool writable = false;
  for (int attempt = 0; attempt < 3 && !writable; ++attempt) {
    make_output_folder(target);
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
