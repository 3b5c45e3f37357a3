#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/output_files.hpp"

namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const char* name) {
  const auto dir = fs::temp_directory_path() / "gbmlab_tests" / name;
  fs::remove_all(dir);
  return dir;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("output set: writes all files, leaves no .tmp behind") {
  const auto dir = fresh_dir("writes");
  gbmlab::OutputSet out(dir, false);
  out.add("a.csv", "x\n1\n");
  out.add("b.md", "# b\n");
  out.commit();
  CHECK(slurp(dir / "a.csv") == "x\n1\n");
  CHECK(slurp(dir / "b.md") == "# b\n");
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().extension() != ".tmp");
}

TEST_CASE("output set: refuses to overwrite unless forced, and then writes nothing at all") {
  const auto dir = fresh_dir("refuses");
  fs::create_directories(dir);
  std::ofstream(dir / "b.md") << "old";
  gbmlab::OutputSet out(dir, false);
  out.add("a.csv", "new");
  out.add("b.md", "new");
  CHECK_THROWS_AS(out.commit(), gbmlab::InputError);
  CHECK_FALSE(fs::exists(dir / "a.csv"));
  CHECK(slurp(dir / "b.md") == "old");

  gbmlab::OutputSet forced(dir, true);
  forced.add("b.md", "new");
  forced.commit();
  CHECK(slurp(dir / "b.md") == "new");
}

TEST_CASE("output set: a reserved name (a picture drawn later) also blocks overwriting") {
  const auto dir = fresh_dir("reserved");
  fs::create_directories(dir);
  std::ofstream(dir / "plot.png") << "old";
  gbmlab::OutputSet out(dir, false);
  out.reserve("plot.png");
  CHECK_THROWS_AS(out.check_writable(), gbmlab::InputError);
}

TEST_CASE("output set: a folder that cannot be made or written is refused before any output, leaving no trace") {
  const auto dir = fresh_dir("unwritable");
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  gbmlab::OutputSet under_file(dir / "file" / "out", false);
  under_file.add("a.csv", "x");
  CHECK_THROWS_WITH_AS(under_file.check_writable(), doctest::Contains("not a folder"), gbmlab::InputError);
  gbmlab::OutputSet onto_file(dir / "file", true);
  CHECK_THROWS_WITH_AS(onto_file.check_writable(), doctest::Contains("exists and is not a folder"), gbmlab::InputError);
  CHECK_THROWS_AS(gbmlab::check_folder_writable("/proc/gbmlab_no_such_folder"), gbmlab::InputError);
  // A writable folder passes, and the check leaves neither the folders it made nor its probe file.
  gbmlab::check_folder_writable(dir / "new" / "deeper");
  CHECK_FALSE(fs::exists(dir / "new"));
  gbmlab::check_folder_writable(dir);
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1);
}

TEST_CASE("files: the free disk of a folder not made yet is that of its nearest existing ancestor") {
  const auto dir = fresh_dir("not_made_yet");
  const auto here = gbmlab::available_disk_bytes(fs::temp_directory_path());
  const auto below = gbmlab::available_disk_bytes(dir / "a" / "b");
  REQUIRE(here.has_value());
  REQUIRE(below.has_value());
  CHECK(*here > 0);
  // Other processes write meanwhile: the same filesystem within 1 %.
  CHECK(static_cast<double>(*below) == approx(static_cast<double>(*here)).epsilon(0.01));
  CHECK_FALSE(fs::exists(dir));  // asking makes nothing
}

TEST_CASE("output set: sibling folders under a new root, checked and written by two threads at once, all succeed") {
  // A suite's specimens are written side by side; one thread's check removes the empty root it
  // made while the other is making its folder in it.
  const auto root = fresh_dir("siblings");
  int failures = 0;
  std::mutex m;
  for (int rep = 0; rep < 200; ++rep) {
    fs::remove_all(root);
    auto work = [&](int k) {
      try {
        gbmlab::OutputSet out(root / ("seed" + std::to_string(k)) / "specimen", false);
        out.add("a.csv", "x\n");
        out.check_writable();
        out.commit();
      } catch (const gbmlab::InputError& e) {
        std::lock_guard lock(m);
        MESSAGE(std::string(e.what()));
        ++failures;
      }
    };
    std::thread a(work, 1), b(work, 2);
    a.join(), b.join();
  }
  CHECK(failures == 0);
}
