#pragma once
// Explicit scenes: a JSON file that lists particles, contacts and walls and says how long to run
// (schema in dem/README.md). Loading validates everything and names the offending field
// ("particles[3].r: must be positive"), so a bad scene fails before any output exists.
//
// A run streams history.csv and events.csv as it goes (flushed at every output step, so an
// interrupted run keeps what it wrote) and writes particles.csv and contacts.csv at the end or
// at the interruption.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "dem/engine/world.hpp"

namespace gbmlab::dem {

struct Scene {
  World world;
  std::int64_t steps = 0;
  std::int64_t output_every = 0;
  std::string file;
};

Scene load_scene(const std::filesystem::path& path);
Scene parse_scene(const std::string& text, const std::string& label);

struct SceneProgress {
  std::int64_t step = 0, steps = 0;
  double time = 0;        // [s]
  double kinetic = 0;     // [J]
  double wall_seconds = 0;
};

struct SceneResult {
  bool interrupted = false;
  std::int64_t steps_done = 0;
  double wall_seconds = 0;
};

// Bytes history.csv will take: a row per output_every steps, a number at up to 24 characters.
double history_bytes_estimate(const Scene& scene);

// Output files a scene run writes into its folder.
std::vector<std::string> scene_output_files();

// Runs the scene into dir (refusing to overwrite unless force, or a history larger than the disk's
// free space before the first step). progress is called about every
// two seconds of wall time; stop, when set, ends the run at the next step, keeping the outputs.
SceneResult run_scene(Scene& scene, const std::filesystem::path& dir, bool force,
                      const std::function<void(const SceneProgress&)>& progress = {},
                      const std::atomic<bool>* stop = nullptr);

// CSV bodies of the end-of-run files (also used by tests).
std::string particles_csv(const World& w);
std::string contacts_csv(const World& w);

}  // namespace gbmlab::dem
