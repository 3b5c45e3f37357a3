// The TOML material reader with --set overrides: lines "@set TABLE.KEY=VALUE" before the TOML.
#include <sstream>
#include <vector>

#include "dem/lab/material.hpp"
#include "fuzz/harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gbmlab::fuzz::guarded(data, size, [](const std::string& text) {
    std::vector<std::string> overrides;
    std::istringstream in(text);
    std::string line, toml;
    while (std::getline(in, line)) {
      if (line.rfind("@set ", 0) == 0) overrides.push_back(line.substr(5));
      else toml += line + "\n";
    }
    (void)gbmlab::dem::parse_material(toml, "fuzz.toml", overrides);
  });
}
