#include "dem/engine/checkpoint.hpp"

#include "common/error.hpp"

namespace gbmlab::dem {
namespace {

constexpr std::uint64_t kMagic = 0x67626d6c61622d31ull;  // "gbmlab-1"
constexpr std::uint32_t kVersion = 2;  // 2: joints' property sets carry large_strain

// Walks every column of a world (the same order for writing and reading).
template <typename Archive, typename W>
void columns(Archive& a, W& w) {
  auto& p = w.particles;
  for (auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.w, &p.fx, &p.fy, &p.m, &p.radius, &p.inv_mass, &p.inv_inertia,
                  &p.applied_fx, &p.applied_fy, &p.mass, &p.inertia, &p.prescribed_vx, &p.prescribed_vy, &p.prescribed_w})
    a(*v);
  a(p.kind);
  auto& c = w.contacts;
  std::apply([&](auto... column) { (a(c.*column), ...); }, ContactColumns::columns);
  for_each_model([&]<typename M>() {
    auto& t = c.template of<M>();
    std::apply([&](auto... column) { (a(t.*column), ...); }, M::Table::columns);
    a(t.props);
  });
  auto& s = w.walls;
  for (auto* v : {&s.x0, &s.y0, &s.x1, &s.y1, &s.vx, &s.vy, &s.kn, &s.ks, &s.mu, &s.fx, &s.fy}) a(*v);
  auto& wc = w.wall_contacts;
  a(wc.particle), a(wc.wall);
  for (auto* v : {&wc.Fn, &wc.Fs, &wc.out_fx, &wc.out_fy, &wc.out_m}) a(*v);
  auto& nb = w.neighbours;
  a(nb.offset), a(nb.contact), a(nb.is_B), a(nb.wall_offset), a(nb.x_ref), a(nb.y_ref), a(nb.wall_ref);
  a(nb.skin), a(nb.valid);
  a(w.events);
  a(w.def), a(w.step), a(w.time), a(w.dt), a(w.dt_critical), a(w.dt_critical_particle), a(w.ready);
}

}  // namespace

void BinaryReader::need(std::uint64_t n) const {
  if (n > bytes_.size() - pos_) throw_input_error(source_, 0, "", "truncated: not a whole checkpoint");
}

void write_world(BinaryWriter& out, const World& w) {
  out.put(kMagic), out.put(kVersion);
  out.put<std::uint32_t>(ContactModels::size), out.put<std::uint32_t>(sizeof(World)), out.put<std::uint32_t>(sizeof(WorldDef));
  columns(out, w);
}

void read_world(BinaryReader& in, World& w) {
  std::uint64_t magic = 0;
  std::uint32_t version = 0, models = 0, world_size = 0, def_size = 0;
  in.get(magic), in.get(version), in.get(models), in.get(world_size), in.get(def_size);
  if (magic != kMagic || version != kVersion || models != ContactModels::size || world_size != sizeof(World) ||
      def_size != sizeof(WorldDef))
    throw_input_error(in.source(), 0, "", "not a checkpoint of this gbmlab build (remove it to start over)");
  w = World{};
  columns(in, w);
}

}  // namespace gbmlab::dem
