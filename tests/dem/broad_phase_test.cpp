// The broad phase against brute force: every pair within reach and no other, sorted, also when a
// few disks have strayed far from the rest (a disk shot out of a specimen).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem/engine/broad_phase.hpp"
#include "dem/lab/genesis.hpp"

using namespace gbmlab::dem;

namespace {

std::vector<std::uint64_t> brute_force(const std::vector<double>& x, const std::vector<double>& y,
                                       const std::vector<double>& r, double skin) {
  std::vector<std::uint64_t> pairs;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      const double dx = x[j] - x[i], dy = y[j] - y[i], reach = r[i] + r[j] + skin;
      if (dx * dx + dy * dy < reach * reach) pairs.push_back(pair_key(i, j));
    }
  return pairs;
}

struct Disks {
  std::vector<double> x, y, r;
  void add(double xp, double yp, double rp) { x.push_back(xp), y.push_back(yp), r.push_back(rp); }
};

Disks random_disks(int n, std::uint64_t seed) {
  Disks d;
  for (int k = 0; k < n; ++k) d.add(0.02 * uniform01(seed), 0.05 * uniform01(seed), 1e-4 + 1e-4 * uniform01(seed));
  return d;
}

}  // namespace

TEST_CASE("broad phase: the pairs within reach of a random packing, as brute force finds them") {
  const auto d = random_disks(6000, 11);
  const double skin = 2e-5;
  const auto pairs = candidate_pairs(d.x, d.y, d.r, skin);
  CHECK(pairs.size() > 3000);  // dense enough to have many pairs
  CHECK(pairs == brute_force(d.x, d.y, d.r, skin));
}

TEST_CASE("broad phase: disks far from the rest, and far from each other or touching") {
  auto d = random_disks(2000, 5);
  d.add(1e3, 0.01, 1e-4);                      // a metre-scale stray
  d.add(5e2, 5e2, 1e-4), d.add(5e2 + 1.5e-4, 5e2, 1e-4);  // two strays touching each other
  d.add(1e13, 0.0, 1e-4), d.add(1e13, 1.9e-4, 1e-4);      // past 2^40 cells, touching
  d.add(3e13, 1.0, 1e-4);                      // past 2^40 cells too, in the same far column, alone
  const double skin = 1e-5;
  const auto pairs = candidate_pairs(d.x, d.y, d.r, skin);
  const auto expected = brute_force(d.x, d.y, d.r, skin);
  CHECK(pairs == expected);
  const auto n = static_cast<std::uint32_t>(d.x.size());
  CHECK(std::count(expected.begin(), expected.end(), pair_key(n - 5, n - 4)) == 1);
  CHECK(std::count(expected.begin(), expected.end(), pair_key(n - 3, n - 2)) == 1);
}
