#include "dem/engine/broad_phase.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gbmlab::dem {

std::vector<std::uint64_t> candidate_pairs(std::span<const double> x, std::span<const double> y,
                                           std::span<const double> radius, double skin) {
  const std::size_t n = x.size();
  if (n < 2) return {};
  double xmin = x[0], ymin = y[0], rmax = 0;
  for (std::size_t p = 0; p < n; ++p)
    xmin = std::min(xmin, x[p]), ymin = std::min(ymin, y[p]), rmax = std::max(rmax, radius[p]);
  // Any pair within reach sits in the same or an adjacent cell. The cells are hashed into ~2N
  // buckets, so that a disk shot far from the rest costs one bucket: a grid that spanned it
  // would be huge, or so coarse that the broad phase turned O(N^2). A bucket may hold several
  // cells; the distance test below keeps only true pairs, so the result is the grid's.
  const double h = 2 * rmax + skin;
  auto cell = [&](double v, double v0) {  // past 2^40 cells (or NaN): one far cell for all
    const double c = (v - v0) / h;
    return c < 0x1p40 ? static_cast<std::int64_t>(c) : std::int64_t{1} << 40;
  };
  int bits = 1;
  while ((std::size_t{1} << bits) < 2 * n) ++bits;
  auto bucket = [&](std::int64_t cx, std::int64_t cy) {
    const auto k = static_cast<std::uint64_t>(cx) * 0x9e3779b97f4a7c15ull ^ static_cast<std::uint64_t>(cy) * 0xc2b2ae3d27d4eb4full;
    return static_cast<std::uint32_t>(k >> (64 - bits));
  };
  const std::size_t buckets = std::size_t{1} << bits;
  std::vector<std::int64_t> cx_of(n), cy_of(n);
  std::vector<std::uint32_t> bucket_of(n), start(buckets + 1, 0), members(n);
  for (std::size_t p = 0; p < n; ++p) {
    cx_of[p] = cell(x[p], xmin), cy_of[p] = cell(y[p], ymin);
    bucket_of[p] = bucket(cx_of[p], cy_of[p]);
    ++start[bucket_of[p] + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t p = 0; p < n; ++p) members[fill[bucket_of[p]]++] = static_cast<std::uint32_t>(p);
  }

  // Contiguous static chunks per thread, concatenated in thread order: sorted by i whatever the
  // thread count; within one i, j is sorted below.
  std::vector<std::vector<std::uint64_t>> per_thread;
#pragma omp parallel
  {
#ifdef _OPENMP
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#else
    const int nt = 1, t = 0;
#endif
#pragma omp single
    per_thread.resize(static_cast<std::size_t>(nt));
    auto& out = per_thread[static_cast<std::size_t>(t)];
    std::vector<std::uint32_t> near;
#pragma omp for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      near.clear();
      std::array<std::uint32_t, 9> around;
      for (int k = 0; k < 9; ++k) around[static_cast<std::size_t>(k)] = bucket(cx_of[p] + k % 3 - 1, cy_of[p] + k / 3 - 1);
      std::sort(around.begin(), around.end());
      const auto last = std::unique(around.begin(), around.end());
      for (auto b = around.begin(); b != last; ++b)
        for (std::uint32_t k = start[*b]; k < start[*b + 1]; ++k) {
          const std::uint32_t q = members[k];
          if (q <= p) continue;
          const double dx = x[q] - x[p], dy = y[q] - y[p], reach = radius[p] + radius[q] + skin;
          if (dx * dx + dy * dy < reach * reach) near.push_back(q);
        }
      std::sort(near.begin(), near.end());
      for (std::uint32_t q : near) out.push_back(pair_key(static_cast<std::uint32_t>(p), q));
    }
  }
  std::vector<std::uint64_t> pairs;
  for (const auto& part : per_thread) pairs.insert(pairs.end(), part.begin(), part.end());
  return pairs;
}

std::vector<std::uint32_t> spatial_order(std::span<const double> x, std::span<const double> y, double cell) {
  const std::size_t n = x.size();
  std::vector<std::uint32_t> order(n);
  if (n == 0) return order;
  const double xmin = *std::min_element(x.begin(), x.end()), ymin = *std::min_element(y.begin(), y.end());
  auto spread = [](std::uint32_t v) {  // interleave the bits of a 16-bit coordinate
    std::uint64_t b = v & 0xffffu;
    b = (b | (b << 8)) & 0x00ff00ffu;
    b = (b | (b << 4)) & 0x0f0f0f0fu;
    b = (b | (b << 2)) & 0x33333333u;
    b = (b | (b << 1)) & 0x55555555u;
    return b;
  };
  std::vector<std::uint64_t> key(n);
  for (std::size_t p = 0; p < n; ++p) {
    const auto cx = static_cast<std::uint32_t>(std::min(65535.0, (x[p] - xmin) / cell));
    const auto cy = static_cast<std::uint32_t>(std::min(65535.0, (y[p] - ymin) / cell));
    key[p] = (spread(cx) | (spread(cy) << 1)) << 20 | p;  // p breaks ties: a stable, total order
  }
  for (std::size_t p = 0; p < n; ++p) order[p] = static_cast<std::uint32_t>(p);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return key[a] < key[b]; });
  return order;
}

}  // namespace gbmlab::dem
