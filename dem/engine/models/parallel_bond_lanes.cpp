// ParallelBond::force_lanes: force_row (parallel_bond.hpp) over eight rows at once, AVX-512.
// Every line mirrors one of pair_motion, in_contact_frame, linear_contact, parallel_bond and
// contact_output, operation for operation and in the same order, so each lane has force_row's
// bits; a branch there is a blend here. A change to those kernels must be made here too:
// tests/dem/bond_lanes_test.cpp compares the two bit for bit. Compiled for AVX-512 by the function
// attribute alone, called only where the CPU has it.
#include <cstdint>

#include "dem/engine/lanes_avx512.hpp"
#include "dem/engine/models/parallel_bond.hpp"

namespace gbmlab::dem {

static_assert(sizeof(Kinematics) == 6 * sizeof(double), "the gathers index Kinematics as 6 doubles");
static_assert(sizeof(ContactOutput) == 4 * sizeof(double), "the scatters index ContactOutput as 4 doubles");
static_assert(kLanes == 8, "one __m512d per quantity");

using namespace lanes;

[[gnu::target("avx512f,avx512dq")]] void ParallelBond::force_lanes(ForcePass& f, Table& t, std::size_t r) {
  auto& c = f.c;
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5);
  const __m512d dt = _mm512_set1_pd(f.dt), thickness = _mm512_set1_pd(f.thickness);

  // ---- gather: the pair's kinematics, the contact's force and bond state, the property sets
  const __m256i k = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t.contact.data() + r));
  const __m256i six = _mm256_set1_epi32(6);
  const __m256i a6 = _mm256_mullo_epi32(_mm256_i32gather_epi32(reinterpret_cast<const int*>(c.i.data()), k, 4), six);
  const __m256i b6 = _mm256_mullo_epi32(_mm256_i32gather_epi32(reinterpret_cast<const int*>(c.j.data()), k, 4), six);
  const double* kin = &f.particles[0].x;
  const __m512d Ax = gather(kin, a6), Ay = gather(kin + 1, a6), Avx = gather(kin + 2, a6), Avy = gather(kin + 3, a6),
                Aw = gather(kin + 4, a6), Ar = gather(kin + 5, a6);
  const __m512d Bx = gather(kin, b6), By = gather(kin + 1, b6), Bvx = gather(kin + 2, b6), Bvy = gather(kin + 3, b6),
                Bw = gather(kin + 4, b6), Br = gather(kin + 5, b6);
  const __m512d Fn0 = gather(c.Fn.data(), k), Fs0 = gather(c.Fs.data(), k);

  alignas(32) std::uint32_t kk[kLanes];
  _mm256_store_si256(reinterpret_cast<__m256i*>(kk), k);
  alignas(64) double mu[kLanes], sigma_c[kLanes], cohesion[kLanes], tan_phi[kLanes], beta[kLanes];
  __mmask8 intact = 0, incremental = 0;
  for (std::size_t l = 0; l < kLanes; ++l) {
    const auto& q = t.props[t.prop[r + l]];
    mu[l] = q.linear.mu, sigma_c[l] = q.sigma_c, cohesion[l] = q.cohesion, tan_phi[l] = q.tan_phi, beta[l] = q.beta;
    incremental |= static_cast<__mmask8>(q.linear.incremental ? 1u << l : 0u);
    intact |= static_cast<__mmask8>(c.bond[kk[l]] == BondState::intact ? 1u << l : 0u);
  }

  // ---- pair_motion and in_contact_frame
  const __m512d dx = _mm512_sub_pd(Bx, Ax), dy = _mm512_sub_pd(By, Ay);
  const __m512d d = _mm512_maskz_sqrt_pd(0xFF, _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)));  // maskz: GCC 12 warns on the plain form
  const __mmask8 apart = _mm512_cmp_pd_mask(d, zero, _CMP_GT_OQ);
  const __m512d nx = _mm512_mask_blend_pd(apart, one, _mm512_div_pd(dx, d));
  const __m512d ny = _mm512_mask_blend_pd(apart, zero, _mm512_div_pd(dy, d));
  const __m512d gap = _mm512_sub_pd(_mm512_sub_pd(d, Ar), Br);
  const __m512d LA = _mm512_add_pd(Ar, _mm512_mul_pd(half, gap)), LB = _mm512_add_pd(Br, _mm512_mul_pd(half, gap));
  const __m512d dUx = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(Bvx, _mm512_mul_pd(_mm512_mul_pd(Bw, LB), ny)),
                                                  _mm512_sub_pd(Avx, _mm512_mul_pd(_mm512_mul_pd(Aw, LA), ny))),
                                    dt);
  const __m512d dUy = _mm512_mul_pd(_mm512_sub_pd(_mm512_sub_pd(Bvy, _mm512_mul_pd(_mm512_mul_pd(Bw, LB), nx)),
                                                  _mm512_add_pd(Avy, _mm512_mul_pd(_mm512_mul_pd(Aw, LA), nx))),
                                    dt);
  const __m512d rotation = _mm512_mul_pd(_mm512_sub_pd(Bw, Aw), dt);
  const __m512d closing = neg(_mm512_add_pd(_mm512_mul_pd(dUx, nx), _mm512_mul_pd(dUy, ny)));
  const __m512d shear = _mm512_add_pd(_mm512_mul_pd(neg(dUx), ny), _mm512_mul_pd(dUy, nx));

  // ---- linear_contact
  const __m512d kn = load(t.kn, r), ks = load(t.ks, r);
  const __m512d Fn_inc = _mm512_add_pd(Fn0, _mm512_mul_pd(kn, closing));
  const __m512d Fn_inc_max = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(zero, Fn_inc, _CMP_LT_OQ), zero, Fn_inc);  // std::max(0.0, x)
  __m512d Fn = _mm512_mask_blend_pd(incremental, _mm512_mul_pd(kn, neg(gap)), Fn_inc_max);
  __m512d Fs = _mm512_sub_pd(Fs0, _mm512_mul_pd(ks, shear));
  const __m512d limit = _mm512_mul_pd(_mm512_load_pd(mu), Fn);
  Fs = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(abs(Fs), limit, _CMP_GT_OQ), Fs, copysign(limit, Fs));
  const __mmask8 open = _mm512_cmp_pd_mask(gap, zero, _CMP_GT_OQ);
  Fn = _mm512_mask_blend_pd(open, Fn, zero);
  Fs = _mm512_mask_blend_pd(open, Fs, zero);

  // ---- parallel_bond (BondParams' area and inertia, the strengths times the row's factor)
  const __m512d R = load(t.R_bar, r), g = load(t.strength, r);
  const __m512d A = _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(2.0), R), thickness);
  const __m512d I = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(2.0 / 3.0), R), R), R), thickness);
  const __m512d kn_bar = load(t.kn_bar, r), ks_bar = load(t.ks_bar, r);
  const __m512d bFn = _mm512_add_pd(load(t.Fn_bar, r), _mm512_mul_pd(_mm512_mul_pd(kn_bar, A), closing));
  const __m512d bFs = _mm512_sub_pd(load(t.Fs_bar, r), _mm512_mul_pd(_mm512_mul_pd(ks_bar, A), shear));
  const __m512d bM = _mm512_sub_pd(load(t.M_bar, r), _mm512_mul_pd(_mm512_mul_pd(kn_bar, I), rotation));
  const __m512d sigma = _mm512_add_pd(_mm512_div_pd(neg(bFn), A),
                                      _mm512_div_pd(_mm512_mul_pd(_mm512_mul_pd(_mm512_load_pd(beta), abs(bM)), R), I));
  const __mmask8 tension = _mm512_cmp_pd_mask(sigma, _mm512_mul_pd(_mm512_load_pd(sigma_c), g), _CMP_GE_OQ);
  const __m512d tau_limit = _mm512_add_pd(_mm512_mul_pd(_mm512_load_pd(cohesion), g),
                                          _mm512_mul_pd(_mm512_div_pd(bFn, A), _mm512_load_pd(tan_phi)));
  const __mmask8 sheared = _mm512_cmp_pd_mask(_mm512_div_pd(abs(bFs), A), tau_limit, _CMP_GE_OQ);
  const __mmask8 broke = intact & (tension | sheared);
  const __mmask8 carries = intact & static_cast<__mmask8>(~(tension | sheared));

  // ---- contact_output of the sum (a broken or absent bond leaves the linear part, M = 0)
  const __m512d Fn_sum = _mm512_mask_add_pd(Fn, carries, Fn, bFn), Fs_sum = _mm512_mask_add_pd(Fs, carries, Fs, bFs);
  const __m512d M = _mm512_maskz_mov_pd(carries, bM);
  double* out = &c.out[0].fx;
  const __m256i k4 = _mm256_slli_epi32(k, 2);
  _mm512_i32scatter_pd(out, k4, _mm512_sub_pd(_mm512_mul_pd(Fn_sum, nx), _mm512_mul_pd(Fs_sum, ny)), 8);
  _mm512_i32scatter_pd(out + 1, k4, _mm512_add_pd(_mm512_mul_pd(Fn_sum, ny), _mm512_mul_pd(Fs_sum, nx)), 8);
  _mm512_i32scatter_pd(out + 2, k4, _mm512_sub_pd(_mm512_mul_pd(neg(LA), Fs_sum), M), 8);
  _mm512_i32scatter_pd(out + 3, k4, _mm512_add_pd(_mm512_mul_pd(neg(LB), Fs_sum), M), 8);

  // ---- write back: the linear part, the intact bonds' loads (zero once broken), the breaks
  _mm512_i32scatter_pd(c.Fn.data(), k, Fn, 8);
  _mm512_i32scatter_pd(c.Fs.data(), k, Fs, 8);
  _mm512_mask_storeu_pd(t.Fn_bar.data() + r, intact, _mm512_maskz_mov_pd(carries, bFn));
  _mm512_mask_storeu_pd(t.Fs_bar.data() + r, intact, _mm512_maskz_mov_pd(carries, bFs));
  _mm512_mask_storeu_pd(t.M_bar.data() + r, intact, _mm512_maskz_mov_pd(carries, bM));
  for (std::size_t l = 0; l < kLanes; ++l) c.out_break[kk[l]] = BreakMode::none;
  if (broke == 0) return;
  alignas(64) double at_Fn[kLanes], at_Fs[kLanes], at_M[kLanes];
  _mm512_store_pd(at_Fn, bFn);
  _mm512_store_pd(at_Fs, bFs);
  _mm512_store_pd(at_M, bM);
  for (std::size_t l = 0; l < kLanes; ++l) {
    if (!(broke >> l & 1u)) continue;
    c.out_break[kk[l]] = tension >> l & 1u ? BreakMode::tension : BreakMode::shear;
    t.break_Fn[r + l] = at_Fn[l], t.break_Fs[r + l] = at_Fs[l], t.break_M[r + l] = at_M[l];
  }
}

}  // namespace gbmlab::dem
