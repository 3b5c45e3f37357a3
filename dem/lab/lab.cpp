#include "dem/lab/lab.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/error.hpp"
#include "dem/lab/gauge.hpp"
#include "dem/lab/membrane.hpp"
#include "dem/lab/servo.hpp"
#include "common/files.hpp"
#include "common/output_files.hpp"
#include "dem/engine/checkpoint.hpp"
#include "dem/engine/step.hpp"

namespace gbmlab::dem {

const char* confinement_name(Confinement c) { return c == Confinement::membrane ? "membrane" : "walls"; }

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

// PFC's mechanical ratio: mean |net force| over free particles / mean |force| over loaded contacts.
double unbalanced_ratio(const World& w) {
  const auto& p = w.particles;
  double net = 0, contact = 0;
  std::size_t n_free = 0, n_loaded = 0;
  for (std::size_t q = 0; q < p.size(); ++q)
    if (p.kind[q] == ParticleKind::free) net += std::hypot(p.fx[q] + p.applied_fx[q], p.fy[q] + p.applied_fy[q]), ++n_free;
  for (const auto& o : w.contacts.out) {
    const double f = std::hypot(o.fx, o.fy);
    if (f > 0) contact += f, ++n_loaded;
  }
  if (n_free == 0 || n_loaded == 0 || contact == 0) return 0;
  return (net / static_cast<double>(n_free)) / (contact / static_cast<double>(n_loaded));
}

// |a + b| / (|a| + |b|) of two loads that balance in equilibrium.
double imbalance(double a, double b) {
  const double s = std::abs(a) + std::abs(b);
  return s > 0 ? std::abs(a + b) / s : 0;
}

// Width of the specimen in its middle third (free sides: the lateral strain gauge).
double mid_width(const World& w, double y_mid, double half_band) {
  const auto& p = w.particles;
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (std::size_t q = 0; q < p.size(); ++q)
    if (std::abs(p.y[q] - y_mid) < half_band) lo = std::min(lo, p.x[q] - p.radius[q]), hi = std::max(hi, p.x[q] + p.radius[q]);
  return hi - lo;
}

// What a test's peak is the peak of: sigma_t (tension), the UCS, the deviator (biaxial) [Pa].
double strength_of(const LabDef& def, const LabRecord& x) {
  return def.test == LabTest::tension ? -x.axial_stress : x.axial_stress - x.lateral_stress;
}

bool membrane(const LabDef& def) { return def.test == LabTest::biaxial && def.confinement == Confinement::membrane; }

// The membrane's strip height: membrane_strip x the mean diameter of the free particles [m].
double membrane_strip_height(const World& w, const LabDef& def) {
  const auto& p = w.particles;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t q = 0; q < p.size(); ++q)
    if (p.kind[q] == ParticleKind::free) sum += 2 * p.radius[q], ++n;
  return def.membrane_strip * sum / static_cast<double>(std::max<std::size_t>(n, 1));
}

}  // namespace

// ---------------------------------------------------------------- stages

namespace {

using Clock = std::chrono::steady_clock;

// The rig of a test: the boundaries the set-up stage made and the reference geometry.
struct Rig {
  Box box;                           // the specimen at the start [m]
  double W0 = 0, H0 = 0, t = 1;      // [m]
  double band = 0, y_mid = 0;        // middle third, where the lateral gauge reads [m]
  std::uint32_t bottom = 0, top = 0; // platens (UCS, biaxial)
  std::vector<std::uint32_t> grip_low, grip_high;  // tension
  std::vector<ServoWall> lateral;    // biaxial
  double platen_gap(const World& w) const { return w.walls.y0[top] - w.walls.y0[bottom]; }
  double lateral_gap(const World& w) const { return w.walls.x0[lateral[0].wall] - w.walls.x0[lateral[1].wall]; }
  // The width the axial stress and the lateral strain are read on: between the walls, or the
  // middle third's outline (UCS and the membrane).
  double width(const World& w) const { return lateral.empty() ? mid_width(w, y_mid, band) : lateral_gap(w); }
  // The membrane's forces for the next step [N], on the height between the platens.
  MembraneLoad load_membrane(World& w, const LabDef& def, double strip) const {
    return apply_membrane(w, def.sigma3, w.walls.y0[bottom], w.walls.y0[top], strip, t);
  }
};

// Progress and interruption, shared by the stages.
struct Monitor {
  const std::function<void(const LabProgress&)>& progress;
  const std::atomic<bool>* stop;
  double every_seconds;
  const char* loading_stage;  // what progress calls the loading stage
  Clock::time_point start = Clock::now(), last = start;
  bool stopped() const { return stop && stop->load(); }
  bool due() {
    if (!progress || Clock::now() - last <= std::chrono::duration<double>(every_seconds)) return false;
    last = Clock::now();
    return true;
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
};

void validate(const LabDef& def) {
  require_positive(def.platen_velocity, "platen_velocity");
  require_range(def.strain_limit, 1e-6, 0.5, "strain_limit");
  if (def.test == LabTest::biaxial) require_positive(def.sigma3, "sigma3_MPa");
  if (def.stop_fraction) require_range(*def.stop_fraction, 0, 1, "stop_fraction");
  require_range(def.membrane_strip, 0.5, 10, "membrane_strip");
  if (def.record_every < 1) throw_input_error("", 0, "record_every", "must be at least 1, got {}", def.record_every);
  if (def.ramp_steps < 1) throw_input_error("", 0, "ramp_steps", "must be at least 1, got {}", def.ramp_steps);
  if (def.stop_records < 1) throw_input_error("", 0, "stop_records", "must be at least 1, got {}", def.stop_records);
  require_range(def.stop_strain_share, 0, 10, "stop_strain_share");
  require_range(def.stop_strain_floor, 0, 0.01, "stop_strain_floor");
  require_range(def.fast_factor, 1, 100, "fast_factor");
  require_safety_factor(def.dt_safety, "dt_safety");
  if (def.cracking_factor) require_range(*def.cracking_factor, 1, def.fast_factor, "cracking_factor");
  if (def.quasi_static_transits) require_range(*def.quasi_static_transits, 0, 1e4, "quasi_static_transits");
  require_range(def.quasi_static_share, 0.1, 1, "quasi_static_share");
  require_range(def.quasi_static_slowest, 1e-6, 1, "quasi_static_slowest");
}

// Stage 1: platens or grips, lateral servo walls, real inertia and the automatic timestep.
Rig set_up_boundaries(World& w, const LabDef& def) {
  Rig g;
  w.def.damping = def.damping;
  w.def.density_scaling = false;
  w.def.dt.reset();
  w.def.safety_factor = def.dt_safety;
  g.box = extent(w);
  const Box& b0 = g.box;
  g.W0 = b0.x1 - b0.x0, g.H0 = b0.y1 - b0.y0, g.t = w.def.thickness;
  const double kw = linear_kn_wall(w.def.new_contacts.E_c > 0 ? w.def.new_contacts.E_c : def.wall_E_fallback, g.t);
  g.band = g.H0 / 6, g.y_mid = 0.5 * (b0.y0 + b0.y1);
  if (def.test == LabTest::tension) {
    const double grip = def.grip_fraction * g.H0;
    for (std::uint32_t q = 0; q < w.particles.size(); ++q) {
      if (w.particles.y[q] < b0.y0 + grip) g.grip_low.push_back(q), prescribe_velocity(w, q, 0, 0);
      else if (w.particles.y[q] > b0.y1 - grip) g.grip_high.push_back(q), prescribe_velocity(w, q, 0, 0);
    }
  } else {
    const double m = def.platen_overhang * g.W0;
    g.bottom = add_wall(w, b0.x0 - m, b0.y0, b0.x1 + m, b0.y0, 0, 0, kw, 0, 0);
    g.top = add_wall(w, b0.x1 + m, b0.y1, b0.x0 - m, b0.y1, 0, 0, kw, 0, 0);
  }
  if (def.test == LabTest::biaxial && def.confinement == Confinement::walls) {
    const double m = def.lateral_overhang * g.H0;  // cover the specimen as it shortens and bulges
    const auto right = add_wall(w, b0.x1, b0.y0 - m, b0.x1, b0.y1 + m, 0, 0, kw, 0, 0);
    const auto left = add_wall(w, b0.x0, b0.y1 + m, b0.x0, b0.y0 - m, 0, 0, kw, 0, 0);
    g.lateral = {{right, -1, 0, def.sigma3, g.H0, def.servo_alpha}, {left, 1, 0, def.sigma3, g.H0, def.servo_alpha}};
  }
  prepare(w);
  const double fastest = def.loading == Loading::adaptive ? def.fast_factor * def.platen_velocity : def.platen_velocity;
  for (auto& s : g.lateral) {
    s.max_step = def.lateral_speed_factor * fastest * w.dt;  // bulging post-peak outruns the platens
    s.beta = def.servo_beta;
  }
  return g;
}

// The platen speed through the loading stage: a ramp, then fixed or adaptive (LabDef). Adaptive
// decisions are taken at records, from what the records show; between records the speed moves
// linearly to the next decision, so the specimen sees no jump. Plain data: a checkpoint keeps it.
struct PlatenSpeed {
  double first = 0, from = 0, to = 0;  // [m/s]
  std::int64_t decided = 0;
  std::vector<double> ratios;          // the last unbalanced-force ratios

  // Both modes ramp to platen_velocity; adaptive then speeds up as the records allow (a weak
  // specimen that fails within the ramp, as granulated marble in tension, is tested at the reference).
  static PlatenSpeed start(const LabDef& def) {
    const double v = def.platen_velocity;
    return {v, v, v, 0, {}};
  }

  // Speed in step k of the loading (k from 0) [m/s].
  double at(const LabDef& def, std::int64_t k) const {
    if (k + 1 < def.ramp_steps || def.loading == Loading::fixed)
      return first * std::min(1.0, static_cast<double>(k + 1) / def.ramp_steps);
    const double f = std::min(1.0, static_cast<double>(k - decided) / def.record_every);
    return from + f * (to - from);
  }

  // A record at step k with its unbalanced-force ratio; cracked: the loading has broken a bond.
  void observe(const LabDef& def, std::int64_t k, double unbalanced_ratio, bool cracked) {
    if (def.loading == Loading::fixed || k + 1 < def.ramp_steps) return;
    ratios.push_back(unbalanced_ratio);
    if (ratios.size() > static_cast<std::size_t>(def.unbalanced_records)) ratios.erase(ratios.begin());
    auto sorted = ratios;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double R = sorted[sorted.size() / 2];
    from = at(def, k);
    const double scale = R > 0 ? std::sqrt(def.unbalanced_target / R) : 1 + def.speed_change;
    to = from * std::clamp(scale, 1 - 2 * def.speed_change, 1 + def.speed_change);
    // Down to the cracking cap no faster than the ratio's own slowest change: no jump.
    const double fastest = (cracked ? def.cracking_factor.value_or(def.fast_factor) : def.fast_factor) * def.platen_velocity;
    to = std::clamp(std::min(to, std::max(fastest, from * (1 - 2 * def.speed_change))), def.platen_velocity,
                    def.fast_factor * def.platen_velocity);
    decided = k;
  }
};

// Everything a test is, between two steps: the rig, where the stages are, what the loading has
// measured so far. With the world it is the whole test: a checkpoint writes both, and a test
// continued from one gives the bits of the uninterrupted run.
struct LabState {
  enum Stage : std::int32_t { isotropic = 1, loading = 2, done = 3 } stage = isotropic;
  Rig rig;
  std::int64_t step0 = 0;            // the test's first step
  double wall_seconds_before = 0;    // spent before the last resume [s]
  // isotropic stage
  std::vector<ServoWall> servo_all;
  std::int64_t iso_k = 0;
  int within = 0;
  // loading stage
  bool loading_started = false;
  std::int64_t load0 = 0;
  double t_load0 = 0, H_ref = 0, W_ref = 0, L_grip = 0;
  StrainGauge gauge;
  double pulled = 0, v = 0, peak = 0, sigma3_sum = 0;
  std::uint64_t sigma3_n = 0, events0 = 0;
  bool past_peak = false;
  int below = 0;                     // records in a row below the stop fraction
  PlatenSpeed speed;
  LabResult r;
};

template <typename Archive, typename S>
void state_fields(Archive& a, S& st) {
  a(st.stage), a(st.step0), a(st.wall_seconds_before);
  auto& g = st.rig;
  a(g.box), a(g.W0), a(g.H0), a(g.t), a(g.band), a(g.y_mid), a(g.bottom), a(g.top), a(g.grip_low), a(g.grip_high), a(g.lateral);
  a(st.servo_all), a(st.iso_k), a(st.within);
  a(st.loading_started), a(st.load0), a(st.t_load0), a(st.H_ref), a(st.W_ref), a(st.L_grip);
  a(st.gauge.particle), a(st.gauge.x0), a(st.gauge.y0);
  a(st.pulled), a(st.v), a(st.peak), a(st.sigma3_sum), a(st.sigma3_n), a(st.events0), a(st.past_peak), a(st.below);
  a(st.speed.first), a(st.speed.from), a(st.speed.to), a(st.speed.decided), a(st.speed.ratios);
  auto& r = st.r;
  a(r.records), a(r.peak_strain), a(r.cracks_at_peak), a(r.sigma3_worst_error), a(r.interrupted);
}

constexpr std::uint64_t kCheckpointMagic = 0x6c61622d73746132ull;  // "lab-sta2" (with the gauges)
constexpr std::uint64_t kOlderCheckpointMagic = 0x6c61622d73746174ull;  // "lab-stat": before the gauges

void write_checkpoint(const LabCheckpoint& cp, const World& w, const LabState& st) {
  BinaryWriter out;
  out.put(kCheckpointMagic);
  out.put(cp.fingerprint);
  write_world(out, w);
  state_fields(out, st);
  write_file_atomic(cp.path, out.bytes());
}

// The checkpoint file at cp.path read past its fingerprint; nullopt when there is none or it is
// of the older format (which has no fingerprint there). A file that is no test checkpoint is refused.
struct CheckpointFile {
  BinaryReader in;
  std::string fingerprint;
};
std::optional<CheckpointFile> open_checkpoint(const LabCheckpoint& cp) {
  if (cp.path.empty() || !std::filesystem::exists(cp.path)) return std::nullopt;
  BinaryReader in(read_file(cp.path), cp.path.string());
  std::uint64_t magic = 0;
  in.get(magic);
  if (magic == kOlderCheckpointMagic) return std::nullopt;
  if (magic != kCheckpointMagic) throw_input_error(cp.path.string(), 0, "", "not a test checkpoint");
  std::string fingerprint;
  in.get(fingerprint);
  return CheckpointFile{std::move(in), std::move(fingerprint)};
}

// The test in the checkpoint, when there is one of this very test; nullopt when there is none or
// it is of an older format or marks a finished loading (the test then starts over and the next
// checkpoint replaces it).
std::optional<LabState> read_checkpoint(const LabCheckpoint& cp, World& w) {
  auto file = open_checkpoint(cp);
  if (!file) return std::nullopt;
  auto& [in, fingerprint] = *file;
  if (fingerprint != cp.fingerprint && cp.replace_foreign) return std::nullopt;
  if (fingerprint != cp.fingerprint)
    throw_input_error(cp.path.string(), 0, "", "a checkpoint of another test ({}); remove it or use another folder", fingerprint);
  World saved = w;  // w stays the fresh specimen unless the checkpoint is taken
  read_world(in, saved);
  LabState st;
  state_fields(in, st);
  if (!in.at_end()) throw_input_error(cp.path.string(), 0, "", "trailing bytes: not a whole checkpoint");
  if (st.stage == LabState::done) return std::nullopt;  // written on an interruption before 2026-12-16: not resumable
  w = std::move(saved);
  return st;
}

// Between steps: writes a checkpoint when one is due (every_steps or every_seconds since the last).
struct Checkpointer {
  const LabCheckpoint& cp;
  std::int64_t last_step;
  Clock::time_point last = Clock::now();
  void maybe(const World& w, const LabState& st, double seconds) {
    if (cp.path.empty()) return;
    const bool by_steps = cp.every_steps > 0 && w.step - last_step >= cp.every_steps;
    const bool by_time = cp.every_seconds > 0 && std::chrono::duration<double>(Clock::now() - last).count() >= cp.every_seconds;
    if (!by_steps && !by_time) return;
    LabState copy = st;
    copy.wall_seconds_before = seconds;
    write_checkpoint(cp, w, copy);
    last_step = w.step, last = Clock::now();
  }
};

// Stage 2 (biaxial): all four walls servo-controlled (or the platens and the membrane) until the
// specimen holds sigma3.
void isotropic_stage(World& w, LabState& st, const LabDef& def, Monitor& mon, Checkpointer& cp) {
  const auto& g = st.rig;
  if (st.servo_all.empty()) {
    const double dt = w.dt;
    st.servo_all = g.lateral;
    st.servo_all.push_back({g.bottom, 0, 1, def.sigma3, g.W0, def.servo_alpha, def.isotropic_speed_factor * def.platen_velocity * dt});
    st.servo_all.push_back({g.top, 0, -1, def.sigma3, g.W0, def.servo_alpha, def.isotropic_speed_factor * def.platen_velocity * dt});
  }
  auto& all = st.servo_all;
  const double strip = membrane(def) ? membrane_strip_height(w, def) : 0;
  for (; st.iso_k < def.isotropic_max_steps && st.within < def.isotropic_settle_steps; ++st.iso_k) {
    for (auto& s : all) s.length = (s.wall == g.bottom || s.wall == g.top) ? g.width(w) : g.platen_gap(w);
    apply_servo(w, all);
    if (strip > 0) g.load_membrane(w, def, strip);
    step(w);
    st.within = servo_error(w, all) < def.isotropic_tolerance ? st.within + 1 : 0;
    if (mon.stopped()) {
      st.r.interrupted = true;
      return;
    }
    if (mon.due()) mon.progress({st.iso_k + 1, 0, 0, 0, mon.seconds(), 0, "isotropic"});
    if (((st.iso_k + 1) % def.record_every) == 0) {
      ++st.iso_k;  // this step is done: a resumed test starts at the next one
      cp.maybe(w, st, st.wall_seconds_before + mon.seconds());
      --st.iso_k;
    }
  }
  if (st.within < def.isotropic_settle_steps)
    throw SimulationError(w.step, fmt::format("the confining servo did not settle at sigma3 within {} steps",
                                              def.isotropic_max_steps));
  set_wall_velocity(w, g.bottom, 0, 0);
  set_wall_velocity(w, g.top, 0, 0);
  st.stage = LabState::loading;
}

// Stage 3: platens (or grips) at the platen speed after a ramp, lateral servo, a record every
// record_every steps, until the post-peak stop, the strain limit or an interruption.
void load_to_stop(World& w, LabState& st, const LabDef& def, Monitor& mon, Checkpointer& cp) {
  auto& g = st.rig;
  auto& r = st.r;
  const double stop_fraction =
      def.stop_fraction.value_or(def.test == LabTest::tension ? 0.5 : def.test == LabTest::ucs ? 0.8 : 0.9);
  // The axial strain a post-peak stop must reach: the share past the peak's, at least the floor
  // (compression); (1 + share) x peak where the share decides, as before the floor.
  const double floor = def.post_peak_floor();
  const auto stop_strain = [&](double peak) {
    return def.stop_strain_share * peak >= floor ? (1 + def.stop_strain_share) * peak : peak + floor;
  };
  if (!st.loading_started) {
    st.loading_started = true;
    st.events0 = w.events.size();
    st.load0 = w.step;
    st.t_load0 = w.time;
    st.H_ref = def.test == LabTest::tension ? g.H0 : g.platen_gap(w);
    st.W_ref = g.width(w);
    st.L_grip = g.H0 * (1 - 2 * def.grip_fraction);
    st.gauge = place_gauge(w.particles, g.box.x0, g.box.y0, g.box.x1, g.box.y1);
    st.speed = PlatenSpeed::start(def);
  }

  const double strip = membrane(def) ? membrane_strip_height(w, def) : 0;
  // The load the last step carried; the first record (no loading step yet) reads the one the
  // next step will carry, set again, to the same bits, before that step.
  MembraneLoad membrane_load = strip > 0 ? g.load_membrane(w, def, strip) : MembraneLoad{};

  auto record = [&] {
    LabRecord rec;
    rec.step = w.step - st.load0;
    rec.time = w.time - st.t_load0;
    double width;
    if (def.test == LabTest::tension) {
      double f_high = 0, f_low = 0;
      for (auto q : g.grip_high) f_high += w.particles.fy[q];
      for (auto q : g.grip_low) f_low += w.particles.fy[q];
      rec.axial_stress = 0.5 * (f_high - f_low) / (g.W0 * g.t);  // grips pulled apart: negative (tension)
      rec.platen_imbalance = imbalance(f_high, f_low);
      rec.axial_strain = -st.pulled / st.L_grip;
      width = mid_width(w, g.y_mid, g.band);
    } else {
      width = g.width(w);
      rec.axial_stress =
          0.5 * (w.walls.fy[g.top] - w.walls.fy[g.bottom]) / ((def.test == LabTest::biaxial ? width : g.W0) * g.t);
      rec.axial_strain = (st.H_ref - g.platen_gap(w)) / st.H_ref;
      rec.platen_imbalance = imbalance(w.walls.fy[g.top], w.walls.fy[g.bottom]);
      if (def.test == LabTest::biaxial) {
        const double F = strip > 0 ? membrane_load.left + membrane_load.right
                                   : wall_normal_force(w, g.lateral[0]) + wall_normal_force(w, g.lateral[1]);
        rec.lateral_stress = 0.5 * F / (g.platen_gap(w) * g.t);
      }
    }
    rec.lateral_strain = -(width - st.W_ref) / st.W_ref;
    rec.volumetric_strain = rec.axial_strain + rec.lateral_strain;
    const auto gauge = read_gauge(st.gauge, w.particles);
    rec.gauge_axial_strain = gauge.axial, rec.gauge_lateral_strain = gauge.lateral;
    rec.cracks = classify(std::span<const BreakEvent>(w.events).subspan(st.events0));
    rec.unbalanced_ratio = unbalanced_ratio(w);
    rec.platen_velocity = st.v;
    return rec;
  };

  if (r.records.empty()) r.records.push_back(record());
  while (true) {
    const auto k = w.step - st.load0;
    st.v = st.speed.at(def, k);
    if (def.test == LabTest::tension) {
      for (auto q : g.grip_high) prescribe_velocity(w, q, 0, st.v);
      for (auto q : g.grip_low) prescribe_velocity(w, q, 0, -st.v);
      st.pulled += 2 * st.v * w.dt;
    } else {
      set_wall_velocity(w, g.bottom, 0, st.v);
      set_wall_velocity(w, g.top, 0, -st.v);
    }
    if (!g.lateral.empty()) {
      for (auto& s : g.lateral) s.length = g.platen_gap(w);
      apply_servo(w, g.lateral);
    }
    if (strip > 0) membrane_load = g.load_membrane(w, def, strip);
    step(w);
    if ((k + 1) % def.record_every != 0) continue;

    auto rec = record();
    r.records.push_back(rec);
    const double strength = strength_of(def, rec);
    if (def.test == LabTest::biaxial) {
      st.sigma3_sum += rec.lateral_stress, ++st.sigma3_n;
      r.sigma3_worst_error = std::max(r.sigma3_worst_error, std::abs(rec.lateral_stress - def.sigma3) / def.sigma3);
    }
    if (strength > st.peak) {
      st.peak = strength;
      r.peak_strain = rec.axial_strain;
      r.cracks_at_peak = rec.cracks;
      st.past_peak = false;
    } else if (st.peak > 0 && strength < def.post_peak_drop * st.peak && rec.cracks.total() > 0) {
      // A real peak: the drop came with cracks. A start-up fluctuation drops with none; a weak
      // specimen can peak and break between two records (the peak's record without a crack).
      st.past_peak = true;
    }
    st.speed.observe(def, k, rec.unbalanced_ratio, rec.cracks.total() > 0);
    if (mon.due()) {
      const double secs = mon.seconds();
      const double rate = std::abs(rec.axial_strain) / std::max(secs, 1e-9);
      mon.progress({rec.step, rec.axial_strain, rec.axial_stress, st.peak, st.wall_seconds_before + secs,
                    rate > 0 ? (def.strain_limit - std::abs(rec.axial_strain)) / rate : 0, mon.loading_stage});
    }
    st.below = st.past_peak && strength < stop_fraction * st.peak ? st.below + 1 : 0;
    if (st.below >= def.stop_records && std::abs(rec.axial_strain) >= stop_strain(std::abs(r.peak_strain))) {
      r.stop_reason = fmt::format("post-peak: strength below {} of the peak for {} records and {} of the peak strain",
                                  stop_fraction, def.stop_records, def.stop_strain_share) +
                      (def.test == LabTest::tension ? "" : fmt::format(" (at least {})", floor));
      break;
    }
    if (std::abs(rec.axial_strain) >= def.strain_limit) {
      r.stop_reason = "strain limit";
      break;
    }
    if (mon.stopped()) {
      r.interrupted = true;
      r.stop_reason = "interrupted";
      break;
    }
    cp.maybe(w, st, st.wall_seconds_before + mon.seconds());
  }
  r.peak_stress = st.peak;
  r.peak_confirmed = st.past_peak;
  if (st.sigma3_n) r.sigma3_mean = st.sigma3_sum / static_cast<double>(st.sigma3_n);
  r.events.assign(w.events.begin() + static_cast<std::ptrdiff_t>(st.events0), w.events.end());
  for (auto& e : r.events) e.step -= st.load0;
  if (!r.interrupted) st.stage = LabState::done;  // interrupted: the checkpoint continues the loading
}

// Stage 4: secant E and nu at half the peak on the way up (spec 5.5), from the platens and outline
// and from the central gauges; crack initiation.
void post_process(const LabDef& def, LabResult& r) {
  r.cracks = classify(r.events);
  const double peak = r.peak_stress;
  for (std::size_t k = 1; k < r.records.size(); ++k) {
    const auto& a = r.records[k - 1];
    const auto& c = r.records[k];
    const double sa = strength_of(def, a), sc = strength_of(def, c), half = 0.5 * peak;
    if (sa < half && sc >= half) {
      const double f = (half - sa) / (sc - sa);
      const double ea = a.axial_strain + f * (c.axial_strain - a.axial_strain);
      const double el = a.lateral_strain + f * (c.lateral_strain - a.lateral_strain);
      r.E = std::abs(half / ea);
      r.nu = -el / ea;
      const double ga = a.gauge_axial_strain + f * (c.gauge_axial_strain - a.gauge_axial_strain);
      const double gl = a.gauge_lateral_strain + f * (c.gauge_lateral_strain - a.gauge_lateral_strain);
      r.E_gauge = std::abs(half / ga);
      r.nu_gauge = -gl / ga;
      break;
    }
  }
  const auto threshold = std::max<std::size_t>(
      1, static_cast<std::size_t>(static_cast<double>(r.cracks_at_peak.total()) * def.crack_initiation_share));
  for (const auto& rec : r.records)
    if (rec.cracks.total() >= threshold) {
      r.crack_initiation_stress = std::abs(rec.axial_stress);
      break;
    }
}

// The record the peak was read at: the first with the greatest strength.
const LabRecord* peak_record(const LabDef& def, const LabResult& r) {
  const LabRecord* peak = nullptr;
  for (const auto& x : r.records)
    if (!peak || strength_of(def, x) > strength_of(def, *peak)) peak = &x;
  return peak;
}

// The loading's wave transits to the peak (LabDef::quasi_static_transits): sqrt(sigma_p |eps_p| / rho)
// / (2 v_p), the peak strain's time at the peak record's speed over the P-wave's crossing at the
// peak secant; 0 for a test with no loaded peak.
double peak_transits(const LabDef& def, const LabResult& r, double rho) {
  const auto* peak = peak_record(def, r);
  if (!peak || r.peak_stress <= 0 || peak->platen_velocity <= 0) return 0;
  return std::sqrt(r.peak_stress * std::abs(peak->axial_strain) / rho) / (2 * peak->platen_velocity);
}

// One run of the test from w as given.
LabResult run_once(World& w, const LabDef& def, const std::function<void(const LabProgress&)>& progress,
                   const std::atomic<bool>* stop, const LabCheckpoint& checkpoint, const char* loading_stage = "loading") {
  Monitor mon{progress, stop, def.progress_seconds, loading_stage};
  LabState st;
  if (auto resumed = read_checkpoint(checkpoint, w)) {
    st = std::move(*resumed);
    st.r.interrupted = false;  // a checkpoint written when interrupted: that interruption is over
  } else {
    st.step0 = w.step;
    st.rig = set_up_boundaries(w, def);
    st.stage = def.test == LabTest::biaxial ? LabState::isotropic : LabState::loading;
  }
  st.r.def = def;
  Checkpointer cp{checkpoint, w.step};
  if (st.stage == LabState::isotropic) isotropic_stage(w, st, def, mon, cp);
  if (st.stage == LabState::loading && !st.r.interrupted) load_to_stop(w, st, def, mon, cp);
  auto& r = st.r;
  post_process(def, r);
  double mass = 0;
  for (const double m : w.particles.mass) mass += m;
  r.peak_transits = peak_transits(def, r, mass / (st.rig.W0 * st.rig.H0 * st.rig.t));
  r.steps = w.step - st.step0;
  r.dt = w.dt;
  r.wall_seconds = st.wall_seconds_before + mon.seconds();
  if (!checkpoint.path.empty()) {
    if (r.interrupted) write_checkpoint(checkpoint, w, [&] { auto c = st; c.wall_seconds_before = r.wall_seconds; return c; }());
    else std::filesystem::remove(checkpoint.path);
  }
  return r;
}

}  // namespace

LabResult run_lab_test(World& w, const LabDef& def, const std::function<void(const LabProgress&)>& progress,
                       const std::atomic<bool>* stop, const LabCheckpoint& checkpoint) {
  validate(def);
  const double required = def.transits_required();
  if (def.loading == Loading::fixed || required == 0) return run_once(w, def, progress, stop, checkpoint);
  // Both runs checkpoint to the same file, each under its own fingerprint. The second run's
  // checkpoint means the probe ended: it runs again (the same bits, so the same speed) without one.
  const std::string slow_run = checkpoint.fingerprint + "; quasi-static run at ";
  const auto stored = open_checkpoint(checkpoint);
  auto probe_checkpoint = checkpoint;
  if (stored && stored->fingerprint.starts_with(slow_run)) probe_checkpoint.path.clear();
  const World start = w;
  const auto probe = run_once(w, def, progress, stop, probe_checkpoint);
  if (probe.interrupted || probe.peak_transits == 0 || probe.peak_transits >= def.quasi_static_share * required) return probe;
  LabDef slow = def;
  slow.loading = Loading::fixed;
  slow.platen_velocity = std::max(peak_record(def, probe)->platen_velocity * probe.peak_transits / required,  // transits go as 1 / speed
                                  def.quasi_static_slowest * def.platen_velocity);
  // It ends where the probe did, or at 4 x the probe's peak strain (a slower peak comes at up to
  // twice the strain), if later. A loose specimen can hang above its stop fraction: a tiny one
  // with 74 % of its boundaries broken ran for minutes at 1e-4 m/s towards the 0.02 limit.
  slow.strain_limit = std::min(def.strain_limit, std::max(std::abs(probe.records.back().axial_strain), 4 * std::abs(probe.peak_strain)));
  auto slow_checkpoint = checkpoint;
  slow_checkpoint.fingerprint = fmt::format("{}{:.17g} m/s", slow_run, slow.platen_velocity);
  w = start;
  auto r = run_once(w, slow, progress, stop, slow_checkpoint, "quasi-static run");
  r.def = def;
  r.runs = 2;
  r.quasi_static_velocity = slow.platen_velocity;
  r.steps += probe.steps, r.wall_seconds += probe.wall_seconds;
  return r;
}

}  // namespace gbmlab::dem
