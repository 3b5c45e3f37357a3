// The JSON scene format: strict validation naming fields, and the output files of a run.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/files.hpp"
#include "dem/engine/scene.hpp"

using namespace gbmlab;
using namespace gbmlab::dem;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kTwo = R"("particles": [{"x": 0, "y": 0, "r": 1e-3, "fixed": true}, {"x": 2e-3, "y": 0, "r": 1e-3}])";

}  // namespace

TEST_CASE("scene: bad scenes are refused with the field's path") {
  CHECK(error_of(R"({"steps": 10, )" + kTwo + R"(, "dampign": 0.5})") == "s.json: dampign: unknown key");
  CHECK(error_of(R"({"steps": 10, "particles": [{"x": 0, "y": 0, "r": -1}]})") ==
        "s.json: particles[0].r: must be positive, got -1");
  CHECK(error_of(R"({"steps": 10, "particles": [{"x": 0, "y": "a", "r": 1}]})") ==
        "s.json: particles[0].y: must be a number");
  CHECK(error_of(R"({"steps": 10, )" + kTwo + R"(, "contacts": [{"i": 0, "j": 5, "model": "linear", "E_c": 1e9}]})")
            .find("s.json: contacts[0].j: no particle 5") == 0);
  CHECK(error_of(R"({"steps": 10, )" + kTwo + R"(, "contacts": [{"i": 0, "j": 1, "model": "glue"}]})")
            .find("s.json: contacts[0].model: must be") == 0);
  CHECK(error_of(R"({"steps": 10, )" + kTwo + R"(, "contacts": [{"i": 0, "j": 1, "model": "parallel_bond", "E_c": 1e9, "E_bar": 1e9, "sigma_c": 1e6}]})") ==
        "s.json: contacts[0].c: missing (required)");
  CHECK(error_of(R"({"steps": 10, )" + kTwo + R"(, "contacts": [{"i": 0, "j": 1, "model": "smooth_joint", "normal": [0, 0], "kn": 1e12, "ks": 1e12}]})") ==
        "s.json: contacts[0].normal: the joint normal must not be zero");
  CHECK(error_of(R"({"steps": 10, )" + kTwo + R"(, "contacts": [{"i": 0, "j": 1, "model": "smooth_joint", "normal": [0, 1], "kn": 1e12, "ks": 1e12, "aperture": 1e-6}]})") ==
        "s.json: contacts[0].aperture: a bonded joint is closed; only an unbonded one has an aperture");
  CHECK(error_of(R"({"steps": 10, "new_contacts": {"E_c": 60e9}, "dt_s": 1.0, )" + kTwo + "}")
            .find("s.json: dt_s: 1 s exceeds the critical timestep") == 0);
  CHECK(error_of("{\"steps\": 10,\n \"particles\": [\n}").find("s.json:3: invalid JSON") == 0);
  CHECK(error_of(R"({"particles": []})") == "s.json: steps: missing (required)");
  CHECK(error_of(R"({"steps": 1.5, )" + kTwo + "}") == "s.json: steps: must be an integer");
  CHECK(error_of(R"({"steps": 10, "stiffness_convention": "pfc6", )" + kTwo + "}").find("stiffness_convention") != std::string::npos);
}

TEST_CASE("scene: inherited smooth-joint stiffness follows k_bar = factor (k_n/A + k_pb)") {
  const auto s = parse_scene(R"({"steps": 1, )" + kTwo + R"(, "contacts": [{"i": 0, "j": 1, "model": "smooth_joint",
      "normal": [1, 0], "inherit": {"factor": 0.6, "E_c": 60e9, "kratio": 2.5, "E_bar": 60e9, "kratio_bar": 2.5},
      "sigma_b": 5e6, "c_b": 50e6, "phi_b_deg": 35}]})",
                             "s.json");
  // Two 1 mm disks, t = 1 m: A = 2 mm^2 per m, k_n = t E_c = 60 GN/m, k_pb = 60 GPa / 2 mm = 30 PPa/m,
  // so k_bar = 0.6 (30 + 30) PPa/m = 36 PPa/m and K_n = 72 GN/m; shear: 0.6 (12 + 12) x 2 mm = 28.8 GN/m.
  const auto& joints = s.world.contacts.of<SmoothJoint>();
  CHECK(joints.Kn[0] == approx(7.2e10).epsilon(1e-12));
  CHECK(joints.Ks[0] == approx(2.88e10).epsilon(1e-12));
  CHECK(joints.props[joints.prop[0]].mu == approx(0.70020753820970977));  // mu defaults to tan(35 deg)
}

TEST_CASE("scene: an unbonded joint's aperture is its opening at the start, large_strain its deletion when open") {
  const auto s = parse_scene(R"({"steps": 1, )" + kTwo + R"(, "contacts": [{"i": 0, "j": 1, "model": "smooth_joint",
      "normal": [1, 0], "kn": 1e12, "ks": 1e12, "bonded": false, "aperture": 3e-6}]})",
                             "s.json");
  CHECK(s.world.contacts.of<SmoothJoint>().gap[0] == 3e-6);
  const auto l = parse_scene(R"({"steps": 1, )" + kTwo + R"(, "contacts": [{"i": 0, "j": 1, "model": "smooth_joint",
      "normal": [1, 0], "kn": 1e12, "ks": 1e12, "bonded": false, "large_strain": true}]})",
                             "s.json");
  const auto& joints = l.world.contacts.of<SmoothJoint>();
  REQUIRE(joints.size() == 1);  // closed: kept
  CHECK(joints.props[joints.prop[0]].large_strain);
}

TEST_CASE("scene: a run writes the four outputs with their columns, and refuses to overwrite them") {
  auto s = load_scene(GBMLAB_SOURCE_DIR "/dem/examples/two_disk_bond.json");
  const auto dir = std::filesystem::temp_directory_path() / "gbmlab_tests" / "scene_run";
  std::filesystem::remove_all(dir);
  const auto result = run_scene(s, dir, false);
  CHECK_FALSE(result.interrupted);
  CHECK(result.steps_done == 20000);
  const auto events = CsvTable::read(dir / "events.csv");
  REQUIRE(events.rows().size() == 1);
  CHECK(events.text(events.rows()[0], events.column("mode")) == "tension");
  CHECK(events.text(events.rows()[0], events.column("model")) == "parallel_bond");
  CHECK(-events.number(events.rows()[0], events.column("Fn_N")) == approx(150e6 * 2 * 0.2e-3).epsilon(1e-3));
  const auto particles = CsvTable::read(dir / "particles.csv");
  for (const char* col : {"id", "x_m", "y_m", "vx_m_s", "vy_m_s", "omega_rad_s", "fx_N", "fy_N", "moment_Nm"})
    CHECK(particles.find_column(col).has_value());
  const auto contacts = CsvTable::read(dir / "contacts.csv");
  for (const char* col : {"i", "j", "model", "state", "Fn_N", "Fs_N", "M_Nm"}) CHECK(contacts.find_column(col).has_value());
  const auto history = CsvTable::read(dir / "history.csv");
  CHECK(history.rows().size() == 101);  // step 0 and every 200 steps
  CHECK(history.find_column("kinetic_J").has_value());
  CHECK(history.find_column("strain_J").has_value());
  // The estimate behind the large-history warning and the free-space refusal is an upper bound, not a wild one.
  const double written = static_cast<double>(std::filesystem::file_size(dir / "history.csv"));
  CHECK(history_bytes_estimate(s) >= written);
  CHECK(history_bytes_estimate(s) <= 3 * written);

  auto again = load_scene(GBMLAB_SOURCE_DIR "/dem/examples/two_disk_bond.json");
  CHECK_THROWS_WITH_AS(run_scene(again, dir, false), doctest::Contains("refusing to overwrite"), InputError);
}

TEST_CASE("scene: a stop request ends the run early with consistent outputs") {
  auto s = load_scene(GBMLAB_SOURCE_DIR "/dem/examples/two_disk_bond.json");
  const auto dir = std::filesystem::temp_directory_path() / "gbmlab_tests" / "scene_stop";
  std::filesystem::remove_all(dir);
  std::atomic<bool> stop{true};
  const auto result = run_scene(s, dir, false, {}, &stop);
  CHECK(result.interrupted);
  CHECK(result.steps_done == 0);
  CHECK(CsvTable::read(dir / "particles.csv").rows().size() == 2);
}

TEST_CASE("scene: interrupted part-way with a history row every step (issue 14, item 13), no row is written twice") {
  auto text = read_file(GBMLAB_SOURCE_DIR "/dem/examples/two_disk_bond.json");
  text.replace(text.find("\"steps\": 20000"), 14, "\"steps\": 10000000");
  text.replace(text.find("\"output_every\": 200"), 19, "\"output_every\": 1");
  auto s = parse_scene(text, "two_disk_every_step.json");
  const auto dir = std::filesystem::temp_directory_path() / "gbmlab_tests" / "scene_stop_rows";
  std::filesystem::remove_all(dir);
  std::atomic<bool> stop{false};
  std::thread ctrl_c([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  const auto result = run_scene(s, dir, false, {}, &stop);
  ctrl_c.join();
  REQUIRE(result.interrupted);
  const auto history = CsvTable::read(dir / "history.csv");
  const auto step = history.column("step");
  REQUIRE(history.rows().size() >= 2);
  for (std::size_t k = 1; k < history.rows().size(); ++k)
    CHECK(history.number(history.rows()[k], step) > history.number(history.rows()[k - 1], step));
  CHECK(history.number(history.rows().back(), step) == static_cast<double>(result.steps_done));
}
