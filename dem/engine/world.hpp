#pragma once
// The DEM world: particles, contacts and walls as flat arrays (structure of arrays), plus the
// settings that drive a run. Units are SI throughout: m, kg, s, Pa, N, rad. Disks have an
// out-of-plane thickness t (WorldDef::thickness), so forces are N and 2D stresses Pa.
//
// Layout: per-particle state the step reads and writes every cycle (position, velocity, spin,
// force) is kept apart from the properties it only reads (radius, inverse mass) and from set-up
// data (kind, prescribed velocity). Contacts are one store for all models, sorted by (i, j), with
// one table per model beside it (contact_models.hpp); a contact's index is its id until the next
// neighbour rebuild, when the store is merged with the broad phase's candidate pairs (persistent
// bonds keep their state; new touches start fresh) and every table is put back in contact order.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/engine/contact_models.hpp"
#include "dem/engine/particles.hpp"

namespace gbmlab::dem {

struct WallStore {
  std::vector<double> x0, y0, x1, y1;  // segment end points [m]
  std::vector<double> vx, vy;          // [m/s]
  std::vector<double> kn, ks, mu;      // [N/m], [N/m], [-]
  std::vector<double> fx, fy;          // force the particles exert on the wall [N]

  std::size_t size() const { return x0.size(); }
};

// Ball-wall contacts, sorted by (particle, wall).
struct WallContactStore {
  std::vector<std::uint32_t> particle, wall;
  std::vector<double> Fn, Fs;
  std::vector<double> out_fx, out_fy, out_m;  // on the particle

  std::size_t size() const { return particle.size(); }
};

// The largest timestep safety factor a run accepts: sqrt 2. For the translations sqrt 2 times the
// per-particle estimate sqrt(m / k_tran) is a lower bound of the stable central-difference step
// 2 / omega_max (Gershgorin: omega_max^2 <= max 2 k_tran / m).
inline constexpr double kMaxSafetyFactor = 1.4142135623730951;
// Refuses a safety factor outside (0, kMaxSafetyFactor] (NaN too), naming the field it came from.
void require_safety_factor(double value, const std::string& field);

struct WorldDef {
  double thickness = 1.0;        // disk thickness t [m]
  double damping = 0.7;          // Cundall local damping alpha [-], 0 .. <1
  std::optional<double> dt;      // timestep [s]; automatic (safety_factor x critical) when empty
  double safety_factor = 0.8;    // [-] of the critical timestep estimate, at most kMaxSafetyFactor
  double skin = 0;               // Verlet skin [m]; 0: 0.25 x the smallest radius
  StiffnessConvention stiffness_convention = StiffnessConvention::pfc4;
  LinearDef new_contacts;        // for contacts that form during the run
  int watchdog_every = 100;      // steps between NaN / blow-up checks
  double max_travel = 0.1;       // blow-up: a particle moving more than this x its radius in one step [-]
  // Density scaling for quasi-static phases only (genesis, relaxation; spec 1.7): each free
  // particle's inertial mass and inertia become k (dt/safety_factor)^2 from its stiffness sums,
  // so every particle is stable at the given dt. Needs dt. Never for virtual tests: their
  // failure depends on real inertia.
  bool density_scaling = false;
};

struct NeighbourData {  // rebuilt with the contact store
  std::vector<std::uint32_t> offset;  // CSR over particles: contacts of particle p are entries [offset[p], offset[p+1])
  std::vector<std::uint32_t> contact;
  std::vector<std::uint8_t> is_B;     // 1 when the particle is B (j) of that contact
  std::vector<std::uint32_t> wall_offset;  // CSR over particles into the wall-contact store
  std::vector<double> x_ref, y_ref;   // positions at the last rebuild
  std::vector<double> wall_ref;       // wall displacement at the last rebuild
  double skin = 0;
  bool valid = false;
};

struct World {
  WorldDef def;
  ParticleStore particles;
  ContactStore contacts;
  WallStore walls;
  WallContactStore wall_contacts;
  NeighbourData neighbours;
  std::vector<BreakEvent> events;
  std::vector<Kinematics> kinematics;  // scratch: the particles' hot state, packed for the contact loop
  std::int64_t step = 0;
  double time = 0;          // [s]
  double dt = 0;            // [s] current timestep
  double dt_critical = 0;   // [s] last critical-timestep estimate
  std::uint32_t dt_critical_particle = 0;
  bool ready = false;       // forces settled for the current positions
};

// ---- building a world (validated: throws InputError naming the field)
std::uint32_t add_particle(World& w, double x, double y, double radius, double density);
void set_velocity(World& w, std::uint32_t p, double vx, double vy, double omega);
void fix_particle(World& w, std::uint32_t p);
void prescribe_velocity(World& w, std::uint32_t p, double vx, double vy, double omega = 0);
void apply_force(World& w, std::uint32_t p, double fx, double fy);
// Changes a particle's radius (and mass, inertia) at its density; contacts are rebuilt.
void set_radius(World& w, std::uint32_t p, double radius);

// A contact of model M between particles i and j (any order), validated: InputError naming the
// field. Returns its index until the next rebuild.
template <typename M>
std::size_t add_contact(World& w, std::uint32_t i, std::uint32_t j, const typename M::Def& def);
std::uint32_t add_wall(World& w, double x0, double y0, double x1, double y1, double vx, double vy, double kn,
                       double ks, double mu);

// ---- implementation of add_contact
namespace detail {
// Appends the shared row of a new contact (pair checked, i < j); swapped: j was the caller's i.
std::size_t new_pair(World& w, std::uint32_t i, std::uint32_t j, bool& swapped);
}  // namespace detail

template <typename M>
std::size_t add_contact(World& w, std::uint32_t i, std::uint32_t j, const typename M::Def& def) {
  M::validate(def);
  bool swapped = false;
  const std::size_t k = detail::new_pair(w, i, j, swapped);
  auto& c = w.contacts;
  auto& t = c.template of<M>();
  const std::size_t r = detail::append_row(t, M::Table::columns);
  t.contact[r] = static_cast<std::uint32_t>(k);
  c.model[k] = model_id<M>;
  c.row[k] = static_cast<std::uint32_t>(r);
  c.bond[k] = M::initial_state(def);
  M::init(t, r, def, {w.particles.radius[c.i[k]], w.particles.radius[c.j[k]], w.def.thickness,
                      w.def.stiffness_convention, swapped});
  return k;
}

}  // namespace gbmlab::dem
