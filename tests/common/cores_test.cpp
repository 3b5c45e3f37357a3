#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <initializer_list>

#include "common/cores.hpp"

TEST_CASE("idle cores: the cores less the load, never below one nor above the cores") {
  double load = 0;
  REQUIRE(getloadavg(&load, 1) == 1);
  for (const int cores : {1, 2, 8, 1000}) {
    const int idle = gbmlab::idle_cores(cores);
    CHECK(idle >= 1);
    CHECK(idle <= cores);
    if (cores == 1000) CHECK(std::abs(idle - (1000 - load)) <= 1.0);  // a load that is read, not ignored
  }
  CHECK(gbmlab::idle_cores(0) == 1);
}
