#include "dem/engine/broad_phase.hpp"

#include <algorithm>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gbmlab::dem {

std::vector<std::uint64_t> candidate_pairs(std::span<const double> x, std::span<const double> y,
                                           std::span<const double> radius, double skin) {
  const std::size_t n = x.size();
  if (n < 2) return {};
  double xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0], rmax = 0;
  for (std::size_t p = 0; p < n; ++p) {
    xmin = std::min(xmin, x[p]), xmax = std::max(xmax, x[p]);
    ymin = std::min(ymin, y[p]), ymax = std::max(ymax, y[p]);
    rmax = std::max(rmax, radius[p]);
  }
  // Any pair within reach sits in the same or an adjacent cell.
  double h = 2 * rmax + skin;
  auto cells_along = [&](double extent) { return std::floor(extent / h) + 1; };  // in double: any extent
  // A few far-flung particles must not make the grid huge: coarsen until it has O(N) cells.
  while (cells_along(xmax - xmin) * cells_along(ymax - ymin) > static_cast<double>(4 * n + 16)) h *= 2;
  const auto nx = static_cast<std::size_t>(cells_along(xmax - xmin)), ny = static_cast<std::size_t>(cells_along(ymax - ymin));

  std::vector<std::uint32_t> cell_of(n), start(nx * ny + 1, 0), members(n);
  for (std::size_t p = 0; p < n; ++p) {
    const auto cx = static_cast<std::size_t>((x[p] - xmin) / h), cy = static_cast<std::size_t>((y[p] - ymin) / h);
    cell_of[p] = static_cast<std::uint32_t>(std::min(cy, ny - 1) * nx + std::min(cx, nx - 1));
    ++start[cell_of[p] + 1];
  }
  for (std::size_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t p = 0; p < n; ++p) members[fill[cell_of[p]]++] = static_cast<std::uint32_t>(p);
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
      const std::size_t cx = cell_of[p] % nx, cy = cell_of[p] / nx;
      for (std::size_t gy = cy == 0 ? 0 : cy - 1; gy <= std::min(cy + 1, ny - 1); ++gy)
        for (std::size_t gx = cx == 0 ? 0 : cx - 1; gx <= std::min(cx + 1, nx - 1); ++gx) {
          const std::size_t c = gy * nx + gx;
          for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
            const std::uint32_t q = members[k];
            if (q <= p) continue;
            const double dx = x[q] - x[p], dy = y[q] - y[p], reach = radius[p] + radius[q] + skin;
            if (dx * dx + dy * dy < reach * reach) near.push_back(q);
          }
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
