#pragma once
// The IEEE helpers the eight-lane kernels share (models/parallel_bond_lanes.cpp, integrate.cpp),
// each one operation of its scalar twin. Only for functions compiled for AVX-512
// ([[gnu::target("avx512f,avx512dq")]]) and called where lanes_available().
#include <immintrin.h>

#include <cstddef>
#include <vector>

namespace gbmlab::dem::lanes {

#define GBMLAB_LANES [[gnu::target("avx512f,avx512dq"), gnu::always_inline]] inline

GBMLAB_LANES __m512d neg(__m512d x) { return _mm512_xor_pd(x, _mm512_set1_pd(-0.0)); }
GBMLAB_LANES __m512d abs(__m512d x) { return _mm512_andnot_pd(_mm512_set1_pd(-0.0), x); }
GBMLAB_LANES __m512d copysign(__m512d magnitude, __m512d sign) {
  const __m512d s = _mm512_set1_pd(-0.0);
  return _mm512_or_pd(_mm512_andnot_pd(s, magnitude), _mm512_and_pd(s, sign));
}
GBMLAB_LANES __m512d gather(const double* base, __m256i index) {  // the masked form: GCC 12 warns on the other's undefined source
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, index, base, 8);
}
GBMLAB_LANES __m512d load(const std::vector<double>& column, std::size_t r) { return _mm512_loadu_pd(column.data() + r); }

#undef GBMLAB_LANES

}  // namespace gbmlab::dem::lanes
