#pragma once
// Running the built gbmlab binary as a user would: its exit code and what it printed. (Not in
// namespace gbmlab: the function is named after the program.)
#include <doctest/doctest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>

namespace gbmlab_cli {

struct Run {
  int code = -1;
  std::string out;  // stdout and stderr together
};

// stdout and stderr together, or stdout alone (for JSON beside progress lines).
inline Run gbmlab(const std::string& args, bool with_stderr = true) {
  const std::string cmd = std::string(GBMLAB_BINARY_DIR "/gbmlab ") + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  Run run;
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buf{};
  while (const auto n = std::fread(buf.data(), 1, buf.size(), pipe)) run.out.append(buf.data(), n);
  const int status = pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

// An empty folder of this name under the system's temporary folder.
inline std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "gbmlab_tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace gbmlab_cli
