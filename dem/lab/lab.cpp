#include "dem/lab/lab.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <omp.h>

#include "common/error.hpp"
#include "dem/lab/servo.hpp"
#include "dem/engine/step.hpp"

namespace gbmlab::dem {

const char* lab_test_name(LabTest t) {
  switch (t) {
    case LabTest::tension: return "tension";
    case LabTest::ucs: return "ucs";
    case LabTest::biaxial: return "biaxial";
  }
  return "?";
}

CrackCounts classify(std::span<const BreakEvent> events) {
  CrackCounts c;
  for (const auto& e : events) {
    const bool inter = e.kind == ContactKind::joint, tensile = e.mode == BreakMode::tension;
    (inter ? (tensile ? c.inter_tensile : c.inter_shear) : (tensile ? c.intra_tensile : c.intra_shear))++;
  }
  return c;
}

namespace {

struct Box {
  double x0, y0, x1, y1;
};

Box extent(const World& w) {
  const auto& p = w.particles;
  Box b{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
        -std::numeric_limits<double>::max()};
  for (std::size_t q = 0; q < p.size(); ++q) {
    b.x0 = std::min(b.x0, p.x[q] - p.radius[q]), b.x1 = std::max(b.x1, p.x[q] + p.radius[q]);
    b.y0 = std::min(b.y0, p.y[q] - p.radius[q]), b.y1 = std::max(b.y1, p.y[q] + p.radius[q]);
  }
  return b;
}

// Width of the specimen in its middle third (free sides: the lateral strain gauge).
double mid_width(const World& w, double y_mid, double half_band) {
  const auto& p = w.particles;
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (std::size_t q = 0; q < p.size(); ++q)
    if (std::abs(p.y[q] - y_mid) < half_band) lo = std::min(lo, p.x[q] - p.radius[q]), hi = std::max(hi, p.x[q] + p.radius[q]);
  return hi - lo;
}

}  // namespace

LabResult run_lab_test(World& w, const LabDef& def, const std::function<void(const LabProgress&)>& progress,
                       const std::atomic<bool>* stop) {
  if (def.threads > 0) omp_set_num_threads(def.threads);
  require_positive(def.platen_velocity, "platen_velocity");
  require_range(def.strain_limit, 1e-6, 0.5, "strain_limit");
  if (def.test == LabTest::biaxial) require_positive(def.sigma3, "sigma3_MPa");
  const double stop_fraction =
      def.stop_fraction.value_or(def.test == LabTest::tension ? 0.5 : def.test == LabTest::ucs ? 0.8 : 0.9);
  require_range(stop_fraction, 0, 1, "stop_fraction");

  LabResult r;
  r.def = def;
  w.def.damping = def.damping;
  w.def.density_scaling = false;
  w.def.dt.reset();
  const Box b0 = extent(w);
  const double W0 = b0.x1 - b0.x0, H0 = b0.y1 - b0.y0, t = w.def.thickness;
  const double kw = linear_kn_wall(w.def.new_contacts.E_c > 0 ? w.def.new_contacts.E_c : 1e10, t);
  const double band = H0 / 6, y_mid = 0.5 * (b0.y0 + b0.y1);

  // Boundary conditions.
  std::uint32_t bottom = 0, top = 0;
  std::vector<std::uint32_t> grip_low, grip_high;
  std::vector<ServoWall> lateral;
  if (def.test == LabTest::tension) {
    const double g = def.grip_fraction * H0;
    for (std::uint32_t q = 0; q < w.particles.size(); ++q) {
      if (w.particles.y[q] < b0.y0 + g) grip_low.push_back(q), prescribe_velocity(w, q, 0, 0);
      else if (w.particles.y[q] > b0.y1 - g) grip_high.push_back(q), prescribe_velocity(w, q, 0, 0);
    }
  } else {
    const double m = W0;  // platens overhang the specimen
    bottom = add_wall(w, b0.x0 - m, b0.y0, b0.x1 + m, b0.y0, 0, 0, kw, 0, 0);
    top = add_wall(w, b0.x1 + m, b0.y1, b0.x0 - m, b0.y1, 0, 0, kw, 0, 0);
  }
  if (def.test == LabTest::biaxial) {
    const double m = 0.5 * H0;  // lateral walls cover the specimen as it shortens and bulges
    const auto right = add_wall(w, b0.x1, b0.y0 - m, b0.x1, b0.y1 + m, 0, 0, kw, 0, 0);
    const auto left = add_wall(w, b0.x0, b0.y1 + m, b0.x0, b0.y0 - m, 0, 0, kw, 0, 0);
    lateral = {{right, -1, 0, def.sigma3, H0, def.servo_alpha}, {left, 1, 0, def.sigma3, H0, def.servo_alpha}};
  }
  prepare(w);
  const double dt = w.dt;
  for (auto& s : lateral) {
    s.max_step = 20 * def.platen_velocity * dt;  // bulging post-peak outruns the platens
    s.beta = 0.01;
  }

  auto platen_gap = [&] { return w.walls.y0[top] - w.walls.y0[bottom]; };
  auto lateral_gap = [&] { return w.walls.x0[lateral[0].wall] - w.walls.x0[lateral[1].wall]; };
  auto update_lengths = [&] {
    for (auto& s : lateral) s.length = platen_gap();
  };

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last = start;
  const std::int64_t step0 = w.step;
  std::size_t events0 = w.events.size();

  // Biaxial, stage 1: the four walls bring the specimen to sigma3.
  if (def.test == LabTest::biaxial) {
    std::vector<ServoWall> all = lateral;
    all.push_back({bottom, 0, 1, def.sigma3, W0, def.servo_alpha, 5 * def.platen_velocity * dt});
    all.push_back({top, 0, -1, def.sigma3, W0, def.servo_alpha, 5 * def.platen_velocity * dt});
    int within = 0;
    for (int k = 0; k < 400000 && within < 500; ++k) {
      for (auto& s : all) s.length = (s.wall == bottom || s.wall == top) ? lateral_gap() : platen_gap();
      apply_servo(w, all);
      step(w);
      within = servo_error(w, all) < 0.01 ? within + 1 : 0;
      if (stop && stop->load()) {
        r.interrupted = true;
        break;
      }
      if (progress && clock::now() - last > std::chrono::seconds(2)) {
        last = clock::now();
        progress({w.step - step0, 0, 0, 0, std::chrono::duration<double>(last - start).count(), 0, "isotropic"});
      }
    }
    if (within < 500 && !r.interrupted)
      throw SimulationError(w.step, "the confining servo did not settle at sigma3 within 400000 steps");
    set_wall_velocity(w, bottom, 0, 0);
    set_wall_velocity(w, top, 0, 0);
    events0 = w.events.size();
  }

  // Loading.
  const std::int64_t load0 = w.step;
  const double t_load0 = w.time;
  const double H_ref = def.test == LabTest::tension ? H0 : platen_gap();
  const double W_ref = def.test == LabTest::biaxial ? lateral_gap() : mid_width(w, y_mid, band);
  const double L_grip = H0 * (1 - 2 * def.grip_fraction);
  double pulled = 0;  // grip separation added [m]
  double peak = 0, sigma3_sum = 0;
  std::size_t sigma3_n = 0;
  bool past_peak = false;

  auto record = [&] {
    LabRecord rec;
    rec.step = w.step - load0;
    rec.time = w.time - t_load0;
    double width;
    if (def.test == LabTest::tension) {
      double f_high = 0, f_low = 0;
      for (auto q : grip_high) f_high += w.particles.fy[q];
      for (auto q : grip_low) f_low += w.particles.fy[q];
      rec.axial_stress = 0.5 * (f_high - f_low) / (W0 * t);  // grips pulled apart: negative (tension)
      rec.axial_strain = -pulled / L_grip;
      width = mid_width(w, y_mid, band);
    } else {
      width = def.test == LabTest::biaxial ? lateral_gap() : mid_width(w, y_mid, band);
      rec.axial_stress = 0.5 * (w.walls.fy[top] - w.walls.fy[bottom]) / ((def.test == LabTest::biaxial ? width : W0) * t);
      rec.axial_strain = (H_ref - platen_gap()) / H_ref;
      if (def.test == LabTest::biaxial)
        rec.lateral_stress = 0.5 * (wall_normal_force(w, lateral[0]) + wall_normal_force(w, lateral[1])) / (platen_gap() * t);
    }
    rec.lateral_strain = -(width - W_ref) / W_ref;
    rec.volumetric_strain = rec.axial_strain + rec.lateral_strain;
    rec.cracks = classify(std::span<const BreakEvent>(w.events).subspan(events0));
    return rec;
  };

  r.records.push_back(record());
  while (true) {
    const auto k = w.step - load0;
    const double v = def.platen_velocity * std::min(1.0, static_cast<double>(k + 1) / std::max(1, def.ramp_steps));
    if (def.test == LabTest::tension) {
      for (auto q : grip_high) prescribe_velocity(w, q, 0, v);
      for (auto q : grip_low) prescribe_velocity(w, q, 0, -v);
      pulled += 2 * v * w.dt;
    } else {
      set_wall_velocity(w, bottom, 0, v);
      set_wall_velocity(w, top, 0, -v);
    }
    if (!lateral.empty()) {
      update_lengths();
      apply_servo(w, lateral);
    }
    step(w);
    if ((k + 1) % def.record_every != 0) continue;

    auto rec = record();
    r.records.push_back(rec);
    const double strength = def.test == LabTest::tension ? -rec.axial_stress : rec.axial_stress - rec.lateral_stress;
    if (def.test == LabTest::biaxial) {
      sigma3_sum += rec.lateral_stress, ++sigma3_n;
      r.sigma3_worst_error = std::max(r.sigma3_worst_error, std::abs(rec.lateral_stress - def.sigma3) / def.sigma3);
    }
    if (strength > peak) {
      peak = strength;
      r.peak_strain = rec.axial_strain;
      r.cracks_at_peak = rec.cracks;
      past_peak = false;
    } else if (peak > 0 && strength < 0.98 * peak) {
      past_peak = true;
    }
    if (progress && clock::now() - last > std::chrono::seconds(2)) {
      last = clock::now();
      const double secs = std::chrono::duration<double>(last - start).count();
      const double rate = std::abs(rec.axial_strain) / std::max(secs, 1e-9);
      progress({rec.step, rec.axial_strain, rec.axial_stress, peak, secs,
                rate > 0 ? (def.strain_limit - std::abs(rec.axial_strain)) / rate : 0, "loading"});
    }
    if (past_peak && strength < stop_fraction * peak) {
      r.stop_reason = fmt::format("post-peak: strength fell below {} of the peak", stop_fraction);
      break;
    }
    if (std::abs(rec.axial_strain) >= def.strain_limit) {
      r.stop_reason = "strain limit";
      break;
    }
    if (stop && stop->load()) {
      r.interrupted = true;
      r.stop_reason = "interrupted";
      break;
    }
  }

  r.events.assign(w.events.begin() + static_cast<std::ptrdiff_t>(events0), w.events.end());
  for (auto& e : r.events) e.step -= load0;
  r.cracks = classify(r.events);
  r.peak_stress = peak;
  if (sigma3_n) r.sigma3_mean = sigma3_sum / static_cast<double>(sigma3_n);
  // Secant modulus and Poisson's ratio at half the peak, on the way up (spec 5.5).
  for (std::size_t k = 1; k < r.records.size(); ++k) {
    const auto& a = r.records[k - 1];
    const auto& c = r.records[k];
    auto strength_of = [&](const LabRecord& x) {
      return def.test == LabTest::tension ? -x.axial_stress : x.axial_stress - (def.test == LabTest::biaxial ? x.lateral_stress : 0);
    };
    const double sa = strength_of(a), sc = strength_of(c), half = 0.5 * peak;
    if (sa < half && sc >= half) {
      const double f = (half - sa) / (sc - sa);
      const double ea = a.axial_strain + f * (c.axial_strain - a.axial_strain);
      const double el = a.lateral_strain + f * (c.lateral_strain - a.lateral_strain);
      r.E = std::abs(half / ea);
      r.nu = -el / ea;
      break;
    }
  }
  const std::size_t threshold = std::max<std::size_t>(1, r.cracks_at_peak.total() / 100);
  for (const auto& rec : r.records)
    if (rec.cracks.total() >= threshold) {
      r.crack_initiation_stress = std::abs(rec.axial_stress);
      break;
    }
  r.steps = w.step - step0;
  r.dt = w.dt;
  r.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
  return r;
}

}  // namespace gbmlab::dem
