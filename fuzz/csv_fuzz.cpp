// The line-tracking CSV reader.
#include "common/csv.hpp"
#include "fuzz/harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gbmlab::fuzz::guarded(data, size, [](const std::string& text) {
    const auto t = gbmlab::CsvTable::parse(text, "fuzz.csv");
    for (const auto& row : t.rows())
      for (std::size_t c = 0; c < t.header().size(); ++c) (void)t.optional_number(row, c);
  });
}
