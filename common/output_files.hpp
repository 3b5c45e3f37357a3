#pragma once
// All-or-nothing outputs. A command first computes everything, adds each output file's content
// here, and commits once: nothing is written if any target exists (unless force), and each file
// is written to "<name>.tmp" then renamed, so an interrupted or failed run never leaves a
// half-written file under the final name.
#include <filesystem>
#include <string>
#include <vector>

namespace gbmlab {

class OutputSet {
public:
  OutputSet(std::filesystem::path dir, bool force) : dir_(std::move(dir)), force_(force) {}

  void add(std::string name, std::string content);
  // A file produced later by another program (a plot): only checked for overwrites.
  void reserve(std::string name);

  std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  const std::filesystem::path& dir() const { return dir_; }

  // Throws InputError naming the first existing file when force is off, or the folder when it
  // cannot be made or written (checked before a run, not after it).
  void check_writable() const;
  // check_writable(), create dir, write every added file atomically.
  void commit() const;

private:
  struct File {
    std::string name, content;
    bool reserved_only = false;
  };
  std::filesystem::path dir_;
  bool force_;
  std::vector<File> files_;
};

// Throws InputError unless files can be written in dir; leaves no trace (folders it had to make
// for the check are removed again).
void check_folder_writable(const std::filesystem::path& dir);

// create_directories(dir), made again if a parent vanishes meanwhile (a concurrent check of a
// sibling folder removes the empty parents it made); throws InputError naming dir on failure.
void make_output_folder(const std::filesystem::path& dir);

// Writes content to path via path + ".tmp" and a rename.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

}  // namespace gbmlab
