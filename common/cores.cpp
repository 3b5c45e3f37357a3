#include "common/cores.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace gbmlab {

int idle_cores(int cores) {
  double load = 0;
  if (getloadavg(&load, 1) != 1 || !std::isfinite(load)) return std::max(1, cores);
  return std::clamp(cores - static_cast<int>(std::lround(load)), 1, std::max(1, cores));
}

}  // namespace gbmlab
