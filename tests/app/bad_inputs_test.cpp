// The bad-input catalogue (tests/bad_inputs/cases.toml) through the gbmlab binary: each case's
// exit code, the file/line/field its message must name, and no output folder for a refusal.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "gbmlab_process.hpp"

namespace fs = std::filesystem;
using gbmlab_cli::gbmlab;

namespace {

const fs::path kCases = GBMLAB_SOURCE_DIR "/tests/bad_inputs";

std::string replaced(std::string text, const std::string& key, const std::string& value) {
  for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
    text.replace(at, key.size(), value);
  return text;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// specimen_3x6/ copied to dir and spoiled as the case says.
void spoil_specimen(const toml::table& c, const fs::path& dir) {
  fs::copy(kCases / "specimen_3x6", dir);
  if (const auto* edit = c["edit"].as_table()) {
    const auto file = dir / (*edit)["file"].value<std::string>().value();
    const auto from = (*edit)["from"].value<std::string>().value(), to = (*edit)["to"].value<std::string>().value();
    auto text = slurp(file);
    const auto at = text.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, "edit: '" << from << "' not in " << file);
    std::ofstream(file, std::ios::binary) << text.replace(at, from.size(), to);
  }
  if (const auto name = c["remove"].value<std::string>()) REQUIRE(fs::remove(dir / *name));
  if (const auto name = c["header_only"].value<std::string>()) {
    const auto text = slurp(dir / *name);
    std::ofstream(dir / *name, std::ios::binary) << text.substr(0, text.find('\n') + 1);
  }
}

}  // namespace

TEST_CASE("bad inputs: every case of the catalogue gets its exit code and a message naming the file, line and field") {
  const auto cases = toml::parse_file((kCases / "cases.toml").string());
  const auto* list = cases["case"].as_array();
  REQUIRE(list != nullptr);
  CHECK(list->size() >= 45);
  std::size_t k = 0;
  for (const auto& node : *list) {
    const auto& c = *node.as_table();
    const auto what = c["what"].value<std::string>().value();
    const auto dir = gbmlab_cli::scratch("bad_inputs/" + std::to_string(k++));
    auto args = c["args"].value<std::string>().value();
    if (args.find("{specimen}") != std::string::npos) spoil_specimen(c, dir / "specimen");
    args = replaced(args, "{in}", kCases.string());
    args = replaced(args, "{data}", GBMLAB_SOURCE_DIR "/data");
    args = replaced(args, "{examples}", GBMLAB_SOURCE_DIR "/dem/examples");
    args = replaced(args, "{specimen}", (dir / "specimen").string());
    args = replaced(args, "{out}", (dir / "out").string());
    const auto r = gbmlab(args);
    INFO(what, "\n  gbmlab ", args, "\n  said: ", r.out);
    CHECK(r.code == c["exit"].value<int>().value());
    CHECK(r.out.find(c["message"].value<std::string>().value()) != std::string::npos);
    CHECK(r.out.find("internal error") == std::string::npos);
    if (r.code != 0) CHECK_FALSE(fs::exists(dir / "out"));
  }
}

TEST_CASE("bad inputs: a path that is not valid UTF-8 is read and its JSON written, not an internal error (issue 14 item 2)") {
  const auto dir = gbmlab_cli::scratch("bad_inputs/not_utf8");
  const auto file = dir / "granulated\xff.csv";
  fs::copy_file(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_granulated.csv", file);
  const auto r = gbmlab("hb fit '" + file.string() + "' --json", false);
  CHECK(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);  // valid JSON: the byte is replaced, not copied
  CHECK(j["converged"] == true);
  CHECK(j["file"].get<std::string>().find("granulated") != std::string::npos);
}
