#pragma once
// Space-filling designs for expensive experiments: points of the unit cube from GSL's Sobol
// sequence (gsl_qrng_sobol), mapped onto a box of bounds (log-scaled where a bound pair spans
// more than a decade, so each decade gets its share of points).
#include <cstddef>
#include <vector>

namespace gbmlab::fitting {

struct DesignBound {
  double lower = 0, upper = 1;
  bool log_scale = false;  // sample log(value) uniformly
};

// The first n points of the d-dimensional Sobol sequence (d <= 40), after skipping `skip` points.
std::vector<std::vector<double>> sobol_unit(std::size_t n, std::size_t d, std::size_t skip = 0);

// At most m of the indices 0..n-1 spread over them: the first, the last and evenly between
// (m = 1: the last), sorted, each once (e.g. which confinement levels of a lab file to test).
std::vector<std::size_t> spread_indices(std::size_t n, std::size_t m);

// Unit-cube coordinates to values and back.
double to_value(const DesignBound& b, double unit);
double to_unit(const DesignBound& b, double value);

}  // namespace gbmlab::fitting
