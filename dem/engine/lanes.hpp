#pragma once
// Kernels that run eight rows at once with AVX-512 (models/parallel_bond_lanes.cpp,
// integrate.cpp) beside their scalar twins. Each repeats its twin's IEEE operations in
// their order, lane by lane, so which path ran a row does not change its bits. Only those
// functions are compiled for AVX-512 (a function attribute), and they are called only where the
// CPU has it, so the binary runs on any x86-64.
#include <cstddef>

namespace gbmlab::dem {

inline constexpr std::size_t kLanes = 8;

// AVX-512 F and DQ on this CPU (asked once).
bool lanes_available();

}  // namespace gbmlab::dem
