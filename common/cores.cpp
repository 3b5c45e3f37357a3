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

namespace {
thread_local const CoreShare* t_share = nullptr;
}

void set_core_share(const CoreShare* share) { t_share = share; }

std::optional<int> share_threads() {
  if (!t_share) return std::nullopt;
  return t_share->threads();
}

}  // namespace gbmlab
