#include "dem/engine/lanes.hpp"

namespace gbmlab::dem {

bool lanes_available() {
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return yes;
}

}  // namespace gbmlab::dem
