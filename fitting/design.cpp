#include "fitting/design.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <gsl/gsl_qrng.h>

#include "common/error.hpp"

namespace gbmlab::fitting {

std::vector<std::vector<double>> sobol_unit(std::size_t n, std::size_t d, std::size_t skip) {
  if (d < 1 || d > 40) throw_input_error("", 0, "free", "a Sobol design takes 1 to 40 dimensions, got {}", d);
  std::unique_ptr<gsl_qrng, decltype(&gsl_qrng_free)> q(gsl_qrng_alloc(gsl_qrng_sobol, static_cast<unsigned>(d)), &gsl_qrng_free);
  std::vector<double> x(d);
  for (std::size_t k = 0; k < skip; ++k) gsl_qrng_get(q.get(), x.data());
  std::vector<std::vector<double>> out;
  for (std::size_t k = 0; k < n; ++k) {
    gsl_qrng_get(q.get(), x.data());
    out.push_back(x);
  }
  return out;
}

double to_value(const DesignBound& b, double u) {
  return b.log_scale ? std::exp(std::log(b.lower) + u * (std::log(b.upper) - std::log(b.lower))) : b.lower + u * (b.upper - b.lower);
}

double to_unit(const DesignBound& b, double v) {
  return b.log_scale ? (std::log(v) - std::log(b.lower)) / (std::log(b.upper) - std::log(b.lower)) : (v - b.lower) / (b.upper - b.lower);
}

std::vector<std::size_t> spread_indices(std::size_t n, std::size_t m) {
  m = std::min(m, n);
  std::vector<std::size_t> picks;
  for (std::size_t k = 0; k < m; ++k) picks.push_back(m == 1 ? n - 1 : k * (n - 1) / (m - 1));
  picks.erase(std::unique(picks.begin(), picks.end()), picks.end());  // ascending already
  return picks;
}

}  // namespace gbmlab::fitting
