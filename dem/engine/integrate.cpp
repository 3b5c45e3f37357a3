#include "dem/engine/integrate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "dem/engine/lanes.hpp"
#include "dem/engine/lanes_avx512.hpp"

namespace gbmlab::dem {
namespace {

// 1, -1 or 0 (NaN too), without a branch: a vibrating particle's velocity changes sign at random,
// and the mispredicted branches made the integration a fifth of a step.
double sign(double v) { return static_cast<double>(static_cast<int>(v > 0) - static_cast<int>(v < 0)); }

[[gnu::target("avx512f,avx512dq"), gnu::always_inline]] inline __m512d damped(__m512d f, __m512d v, __m512d alpha) {  // f - alpha |f| sign(v)
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d s = _mm512_sub_pd(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(v, _mm512_setzero_pd(), _CMP_GT_OQ), one),
                                  _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(v, _mm512_setzero_pd(), _CMP_LT_OQ), one));
  return _mm512_sub_pd(f, _mm512_mul_pd(_mm512_mul_pd(alpha, lanes::abs(f)), s));
}

}  // namespace

void integrate_particle(ParticleStore& p, std::size_t q, double dt, double alpha) {
  switch (p.kind[q]) {
    case ParticleKind::fixed: return;
    case ParticleKind::velocity:
      p.vx[q] = p.prescribed_vx[q], p.vy[q] = p.prescribed_vy[q], p.w[q] = p.prescribed_w[q];
      break;
    case ParticleKind::free: {
      double fx = p.fx[q] + p.applied_fx[q], fy = p.fy[q] + p.applied_fy[q], m = p.m[q];
      // Local non-viscous damping (spec 1.5): opposes the motion with a fraction of the
      // unbalanced force, so it does not depend on the timestep.
      fx -= alpha * std::abs(fx) * sign(p.vx[q]);
      fy -= alpha * std::abs(fy) * sign(p.vy[q]);
      m -= alpha * std::abs(m) * sign(p.w[q]);
      p.vx[q] += fx * p.inv_mass[q] * dt;
      p.vy[q] += fy * p.inv_mass[q] * dt;
      p.w[q] += m * p.inv_inertia[q] * dt;
      break;
    }
  }
  p.x[q] += p.vx[q] * dt;
  p.y[q] += p.vy[q] * dt;
}

[[gnu::target("avx512f,avx512dq")]] void integrate_free_lanes(ParticleStore& p, std::size_t q, double dt, double alpha) {
  const __m512d vdt = _mm512_set1_pd(dt), valpha = _mm512_set1_pd(alpha);
  const __m512d vx0 = lanes::load(p.vx, q), vy0 = lanes::load(p.vy, q), w0 = lanes::load(p.w, q);
  const __m512d fx = damped(_mm512_add_pd(lanes::load(p.fx, q), lanes::load(p.applied_fx, q)), vx0, valpha);
  const __m512d fy = damped(_mm512_add_pd(lanes::load(p.fy, q), lanes::load(p.applied_fy, q)), vy0, valpha);
  const __m512d m = damped(lanes::load(p.m, q), w0, valpha);
  const __m512d inv_mass = lanes::load(p.inv_mass, q);
  const __m512d vx = _mm512_add_pd(vx0, _mm512_mul_pd(_mm512_mul_pd(fx, inv_mass), vdt));
  const __m512d vy = _mm512_add_pd(vy0, _mm512_mul_pd(_mm512_mul_pd(fy, inv_mass), vdt));
  const __m512d w = _mm512_add_pd(w0, _mm512_mul_pd(_mm512_mul_pd(m, lanes::load(p.inv_inertia, q)), vdt));
  _mm512_storeu_pd(p.vx.data() + q, vx);
  _mm512_storeu_pd(p.vy.data() + q, vy);
  _mm512_storeu_pd(p.w.data() + q, w);
  _mm512_storeu_pd(p.x.data() + q, _mm512_add_pd(lanes::load(p.x, q), _mm512_mul_pd(vx, vdt)));
  _mm512_storeu_pd(p.y.data() + q, _mm512_add_pd(lanes::load(p.y, q), _mm512_mul_pd(vy, vdt)));
}

// Most blocks are free particles: the platens' and fixed particles are few.
void integrate_particles(ParticleStore& p, double dt, double alpha) {
  const std::size_t n = p.size(), blocks = (n + kLanes - 1) / kLanes;
  const bool lanes = lanes_available();
  static_assert(sizeof(ParticleKind) == 1 && kLanes == 8 && static_cast<int>(ParticleKind::free) == 0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t q = b * kLanes;
    std::uint64_t kinds = 1;  // eight kind bytes, all zero when all eight are free
    if (lanes && q + kLanes <= n) std::memcpy(&kinds, p.kind.data() + q, sizeof kinds);
    if (kinds == 0) {
      integrate_free_lanes(p, q, dt, alpha);
    } else {
      for (std::size_t r = q; r < std::min(n, q + kLanes); ++r) integrate_particle(p, r, dt, alpha);
    }
  }
}

}  // namespace gbmlab::dem
