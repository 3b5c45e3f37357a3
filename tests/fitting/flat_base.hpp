// A toy whose base is flat where it may start: y = 1 + 2 x + max(a, 0) + c x^2, flat in a below 0,
// with the bend c x^2 as its one effect (bounds +-c_bound, starts +-c_bound / 10). Without other
// starts the null keeps a where it is given.
#pragma once

#include <algorithm>

#include "fitting/discrepancy.hpp"

namespace gbmlab::testing {

class FlatBase : public fitting::DiscrepancyModel {
public:
  FlatBase(double a, bool other_starts, double c_bound = 5) : a_(a), other_starts_(other_starts), c_bound_(c_bound) {}
  std::string name() const override { return "flat base"; }
  std::vector<fitting::Parameter> base_parameters() const override { return {{"a", a_, -2.0, 2.0}}; }
  std::vector<std::vector<double>> base_starts() const override {
    return other_starts_ ? DiscrepancyModel::base_starts() : std::vector<std::vector<double>>{};
  }
  std::vector<fitting::Effect> effects() const override {
    return {{"bend", "curvature", {{"c", 0.0, -c_bound_, c_bound_, {c_bound_ / 10, -c_bound_ / 10}}}}};
  }
  bool predict(std::span<const fitting::Observation> obs, std::span<const double> p, std::span<double> out) const override {
    for (std::size_t k = 0; k < obs.size(); ++k) out[k] = 1 + 2 * obs[k].x + std::max(p[0], 0.0) + p[1] * obs[k].x * obs[k].x;
    return true;
  }

private:
  double a_;
  bool other_starts_;
  double c_bound_;
};

}  // namespace gbmlab::testing
