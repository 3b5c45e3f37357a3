// gbmlab dem scene
#include <atomic>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "app/command.hpp"
#include "app/options.hpp"
#include "common/error.hpp"
#include "common/json_text.hpp"
#include "dem/engine/scene.hpp"
#include "dem/engine/step.hpp"

namespace gbmlab::app {
namespace {

struct SceneOptions {
  std::string scene, out;
  std::optional<int> threads;
  bool force = false, as_json = false;
};

void run_scene_command(const SceneOptions& o) {
  apply_threads(o.threads);
  auto scene = dem::load_scene(o.scene);
  const auto& w = scene.world;
  fmt::print(stderr, "gbmlab dem: {} particles, {} contacts, {} walls; dt = {:.4g} s ({} critical {:.4g} s); {} steps, {} threads\n",
             w.particles.size(), w.contacts.size(), w.walls.size(), w.dt, w.def.dt ? "given," : "auto,", w.dt_critical,
             scene.steps, omp_get_max_threads());
  if (const double bytes = dem::history_bytes_estimate(scene); bytes > 1e8)
    fmt::print(stderr, "gbmlab dem: warning: history.csv will take up to about {:.0f} MB ({} steps, a row every {}); "
                       "raise output_every in {} to write less\n", bytes * 1e-6, scene.steps, scene.output_every, o.scene);
  InterruptScope interrupt;
  dem::SceneResult result;
  try {
    result = dem::run_scene(scene, o.out, o.force, [](const dem::SceneProgress& p) {
      const double eta = p.step > 0 ? p.wall_seconds * static_cast<double>(p.steps - p.step) / static_cast<double>(p.step) : 0;
      fmt::print(stderr, "gbmlab dem: step {}/{} ({:.1f} %), t = {:.4g} s, kinetic {:.3g} J, {:.0f} s left\n", p.step,
                 p.steps, 100.0 * static_cast<double>(p.step) / static_cast<double>(std::max<std::int64_t>(p.steps, 1)),
                 p.time, p.kinetic, eta);
    }, interrupt.flag());
  } catch (const dem::SimulationError& e) {
    throw NumericalFailure(fmt::format("{}: {} (history.csv and events.csv in {} hold what was computed)", o.scene,
                                       e.what(), o.out));
  }
  const double rate = result.wall_seconds > 0
                          ? static_cast<double>(w.particles.size()) * static_cast<double>(result.steps_done) / result.wall_seconds
                          : 0;
  fmt::print(stderr, "gbmlab dem: {} {} steps in {:.2f} s ({:.3g} particle-steps/s), {} breaks; outputs in {}/\n",
             result.interrupted ? "interrupted after" : "ran", result.steps_done, result.wall_seconds, rate,
             w.events.size(), o.out);
  if (o.as_json)
    print(gbmlab::json_text(nlohmann::json{{"scene", o.scene},
                         {"out", o.out},
                         {"particles", w.particles.size()},
                         {"contacts", w.contacts.size()},
                         {"walls", w.walls.size()},
                         {"dt_s", w.dt},
                         {"steps", result.steps_done},
                         {"breaks", w.events.size()},
                         {"wall_time_s", result.wall_seconds},
                         {"particle_steps_per_s", rate},
                         {"interrupted", result.interrupted}}));
  if (result.interrupted) throw Interrupted("interrupted; the outputs hold the state at the interruption");
}

}  // namespace

void add_dem_commands(CLI::App& app) {
  auto* dem = app.add_subcommand("dem", "The 2D bonded-particle DEM");
  dem->require_subcommand(1);
  auto opts = std::make_shared<SceneOptions>();
  auto* s = dem->add_subcommand("scene", "Run an explicit JSON scene (schema: dem/README.md)");
  s->add_option("SCENE.json", opts->scene, "the scene")->required()->check(CLI::ExistingFile);
  s->add_option("--out", opts->out, "output folder: particles.csv, contacts.csv, events.csv, history.csv")->required();
  add_threads_option(s, opts->threads);
  s->add_flag("--force", opts->force, "overwrite existing outputs");
  s->add_flag("--json", opts->as_json, "print the run's summary as JSON");
  s->footer("Example: gbmlab dem scene dem/examples/two_disk_bond.json --out /tmp/bond --threads 2");
  s->callback([opts] { run_scene_command(*opts); });
  add_dem_lab_commands(*dem);
  add_dem_compare_command(*dem);
  add_calibrate_command(*dem);
}

}  // namespace gbmlab::app
