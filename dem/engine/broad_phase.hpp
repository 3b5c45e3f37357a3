#pragma once
// Broad phase: every particle pair whose gap is below a skin distance, found with a uniform cell
// list, hashed, in O(N) however far a few particles stray. Pairs come out as (i << 32 | j) keys
// with i < j, sorted, so the result does not depend on the thread count.
#include <cstdint>
#include <span>
#include <vector>

namespace gbmlab::dem {

inline std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) { return (std::uint64_t{i} << 32) | j; }
inline std::uint32_t key_i(std::uint64_t key) { return static_cast<std::uint32_t>(key >> 32); }
inline std::uint32_t key_j(std::uint64_t key) { return static_cast<std::uint32_t>(key & 0xffffffffu); }

std::vector<std::uint64_t> candidate_pairs(std::span<const double> x, std::span<const double> y,
                                           std::span<const double> radius, double skin);

// An order of the particles along a Z (Morton) curve over cells of the given size: building a
// world in this order keeps neighbours close in memory, so the contact loop stays in cache
// whatever N (an order, not a renumbering: callers map their ids). order[k] = old index.
std::vector<std::uint32_t> spatial_order(std::span<const double> x, std::span<const double> y, double cell);

}  // namespace gbmlab::dem
