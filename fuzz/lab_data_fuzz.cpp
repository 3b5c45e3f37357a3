// Lab-data validation (test kinds, stress order, sigma2, sd) and an intact fit on what passes.
#include "fuzz/harnesses.hpp"
#include "rockmass/envelope_fits.hpp"
#include "rockmass/lab_data.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gbmlab::fuzz::guarded(data, size, [](const std::string& text) {
    const auto d = gbmlab::rockmass::parse_lab_csv(text, "fuzz.csv");
    if (d.points.size() >= 3 && d.points.size() < 64) (void)gbmlab::rockmass::fit_intact(d.points, {}, "fuzz.csv");
  });
}
