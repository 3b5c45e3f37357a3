#pragma once
// doctest::Approx(x).epsilon(e) passes within e * (1 + max(|a|, |x|)): for |x| well below 1 that is
// an absolute tolerance of e, so a check of a strain, a gap in metres or a 5 % scatter against
// Approx passed whatever it was. approx(x) is relative, as the tests mean it: within e * max(|a|, |x|)
// (default e: doctest's, 1.2e-5; the smallest scale doctest allows, so that 0 == approx(0)). A value
// expected at zero says its absolute tolerance by .scale(t).
#include <doctest/doctest.h>

#include <limits>

// (Global: the CLI tests' gbmlab() would shadow a gbmlab:: namespace.)
inline doctest::Approx approx(double expected) { return doctest::Approx(expected).scale(std::numeric_limits<double>::min()); }
