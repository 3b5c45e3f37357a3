// The gbmlab binary end to end: exit codes, messages and JSON, as the README uses it.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cstdlib>
#include <chrono>
#include <iterator>
#include <sstream>
#include <thread>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gbmlab_process.hpp"

namespace {

using gbmlab_cli::gbmlab;
using gbmlab_cli::scratch;

const std::string kData = GBMLAB_SOURCE_DIR "/data/lab/";

}  // namespace

TEST_CASE("cli: hb params prints the paper's GSI-75 numbers as JSON") {
  const auto r = gbmlab("hb params --sigma-ci-MPa 74 --mi 6.6 --gsi 75 --json");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["s"].get<double>() == approx(0.0622).epsilon(0.001));
  CHECK(j["sigma_c_MPa"].get<double>() / 74 == approx(0.25).epsilon(0.01));
  for (const char* key : {"m_b", "a", "sigma_t_MPa", "sigma_cm_MPa", "c_MPa", "phi_deg", "E_rm_GPa"})
    CHECK(j.contains(key));
  CHECK(j["sigma3_max_MPa"].get<double>() == approx(74 / 4.0));
  const auto with_ei = nlohmann::json::parse(gbmlab("hb params --sigma-ci-MPa 74 --mi 6.6 --gsi 75 --ei-GPa 67 --json").out);
  // The spelling without the unit still works for one release (hidden), and gives the same numbers.
  CHECK(nlohmann::json::parse(gbmlab("hb params --sigma-ci 74 --mi 6.6 --gsi 75 --json").out) == j);
  CHECK(gbmlab("hb params --help").out.find("--sigma-ci ") == std::string::npos);
  CHECK(with_ei["E_rm_basis"].get<std::string>().find("generalized") != std::string::npos);
}

TEST_CASE("cli: gsi back and hb fit") {
  const auto back = gbmlab("gsi back --sigma-ci-MPa 74 --mi 6.6 --ucs-MPa 18.5 --json");
  REQUIRE(back.code == 0);
  CHECK(nlohmann::json::parse(back.out)["gsi"].get<double>() == approx(75.1).epsilon(0.002));

  const auto fit = gbmlab("hb fit " + kData + "zigong_sandstone.csv --loss huber --loss-scale-MPa 5 --json");
  REQUIRE(fit.code == 0);
  const auto j = nlohmann::json::parse(fit.out);
  CHECK(j["converged"] == true);
  CHECK(j["n"] == 22);
  CHECK(j["sigma_ci_MPa"]["std_err"].get<double>() > 0);
  CHECK(j["r2"].get<double>() > 0.98);

  const auto rm = gbmlab("hb fit " + kData + "wombeyan_granulated.csv --mode rockmass --sigma-ci-MPa 74 --mi 6.6 --json");
  REQUIRE(rm.code == 0);
  const auto k = nlohmann::json::parse(rm.out);
  for (const char* key : {"gsi", "m_b", "s", "a"}) CHECK(k[key].contains("std_err"));
}

TEST_CASE("cli: bad input gives file, line and field and exit 1") {
  const auto dir = scratch("cli_bad");
  std::ofstream(dir / "bad.csv") << "test,sigma3_MPa,sigma1_MPa\nucs,0,70\ntriaxial,10,oops\n";
  const auto r = gbmlab("hb fit " + (dir / "bad.csv").string());
  CHECK(r.code == 1);
  CHECK(r.out.find("bad.csv:3: sigma1_MPa: not a finite number: 'oops'") != std::string::npos);
  CHECK(gbmlab("hb params --sigma-ci-MPa -74 --mi 6.6 --gsi 75").code == 1);
  CHECK(gbmlab("hb params --sigma-ci-MPa 74 --mi 6.6 --gsi 120").out.find("--gsi: must lie in [0, 100]") != std::string::npos);
  // Usage errors (exit 2): a choice not offered, a missing option, a directory for a file.
  const auto loss = gbmlab("hb fit " + kData + "wombeyan_intact.csv --loss l1");
  CHECK(loss.code == 2);
  CHECK(loss.out.find("--loss: l1 not in {squared,huber,cauchy}") != std::string::npos);
  const auto missing = gbmlab("hb params --sigma-ci-MPa 74");
  CHECK(missing.code == 2);
  CHECK(missing.out.find("--mi is required") != std::string::npos);
  CHECK(gbmlab("hb params --mi 6.6 --gsi 75").out.find("--sigma-ci-MPa is required") != std::string::npos);
  const auto dir_as_file = gbmlab("hb fit " + kData);
  CHECK(dir_as_file.code == 2);
  CHECK(dir_as_file.out.find("is actually a directory") != std::string::npos);
  CHECK(gbmlab("gsi back --sigma-ci-MPa 74 --mi 6.6 --ucs-MPa 90").code == 3);  // stronger than intact: no GSI
}

TEST_CASE("cli: rockmass analyze writes a report once and refuses to overwrite it") {
  const auto dir = scratch("cli_report");
  const std::string args = "rockmass analyze --intact " + kData + "wombeyan_intact.csv --measured " + kData +
                           "wombeyan_granulated.csv --no-plot --json --out " + (dir / "marble").string();
  const auto first = gbmlab(args);
  REQUIRE(first.code == 0);
  CHECK(std::filesystem::exists(dir / "marble" / "figure12_points.csv"));
  CHECK(std::filesystem::exists(dir / "marble" / "summary.json"));
  const auto second = gbmlab(args);
  CHECK(second.code == 1);
  CHECK(second.out.find("refusing to overwrite") != std::string::npos);
  CHECK(gbmlab(args + " --force").code == 0);
  // --damaged, the name before --measured, still works.
  std::string old = args;
  old.replace(old.find("--measured"), 10, "--damaged");
  CHECK(gbmlab(old + " --force").code == 0);
}

TEST_CASE("cli: dem scene runs a scene and names the field of a bad one") {
  const auto dir = scratch("cli_scene");
  const auto ok = gbmlab("dem scene " GBMLAB_SOURCE_DIR "/dem/examples/two_disk_bond.json --threads 1 --out " +
                         (dir / "run").string());
  REQUIRE(ok.code == 0);
  CHECK(std::filesystem::exists(dir / "run" / "events.csv"));
  CHECK(ok.out.find("1 breaks") != std::string::npos);
  std::ofstream(dir / "bad.json") << R"({"steps": 5, "particles": [{"x": 0, "y": 0, "r": 1e-3, "colour": 1}]})";
  const auto bad = gbmlab("dem scene " + (dir / "bad.json").string() + " --out " + (dir / "bad").string());
  CHECK(bad.code == 1);
  CHECK(bad.out.find("bad.json: particles[0].colour: unknown key") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "bad"));  // nothing written for a refused scene
  CHECK(gbmlab("dem scene " GBMLAB_SOURCE_DIR "/dem/examples/two_disk_bond.json --threads 0 --out " + (dir / "t").string()).code == 1);
}

TEST_CASE("cli: diagnose names the effects as JSON, and refuses unknown models and effects") {
  const std::string data = "--intact " + kData + "wombeyan_intact.csv --measured " + kData + "wombeyan_granulated.csv";
  const auto r = gbmlab("diagnose --model hb-gsi " + data + " --json");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"effect", "parameters", "gap_before", "gap_after", "ranking"}) CHECK(j.contains(key));
  const auto added = j["effects_added"].get<std::vector<std::string>>();
  CHECK(std::find(added.begin(), added.end(), "interlock") != added.end());
  CHECK(j["confined"]["shrink_fraction"].get<double>() > 0.7);
  CHECK(j["gap_after"].get<double>() < j["gap_before"].get<double>());
  const auto model = gbmlab("diagnose --model mohr " + data);
  CHECK(model.code == 2);
  CHECK(model.out.find("--model: mohr not in {hb-gsi") != std::string::npos);
  const auto effect = gbmlab("diagnose " + data + " --effects interlock,wobble");
  CHECK(effect.code == 1);
  CHECK(effect.out.find("unknown effect 'wobble'") != std::string::npos);
  const auto only = nlohmann::json::parse(gbmlab("diagnose " + data + " --effects tension_cutoff --json").out);
  CHECK(only["effect"] == "tension_cutoff");
  CHECK(only["ranking"].size() == 1);
}

TEST_CASE("cli: diagnose-trials --hidden none counts false alarms over the files it diagnosed, not those it refused") {
  // The mix variant's replicate rows are sometimes too far apart for the workflow to accept.
  const auto r = gbmlab("diagnose-trials --variants mix --hidden none --seeds 12 --json");
  REQUIRE(r.code == 0);
  const auto v = nlohmann::json::parse(r.out)["variants"].at(0);
  int refused = 0, alarms = 0;
  for (const auto& t : v["trials"]) {
    CHECK(t["truth"] == "none");
    refused += t["named"] == "refused";
    alarms += t["named"] != "refused" && t["named"] != "none";
  }
  CHECK(refused > 0);  // else this test does not test the count
  CHECK(v["refused_without_effect"].get<int>() == refused);
  CHECK(v["trials_without_effect"].get<int>() == 12 - refused);
  CHECK(v["false_alarms"].get<int>() == alarms);
  const auto fraction = gbmlab("diagnose-trials --hidden-fraction 0.9");
  CHECK(fraction.code == 1);
  CHECK(fraction.out.find("--hidden-fraction: is for dem-gbm") != std::string::npos);
  const auto replicates = gbmlab("diagnose-trials --replicates 3");
  CHECK(replicates.code == 1);
  CHECK(replicates.out.find("--replicates: is for dem-gbm") != std::string::npos);
  const auto sets = gbmlab("diagnose-trials --model-seed-sets 2");
  CHECK(sets.code == 1);
  CHECK(sets.out.find("--model-seed-sets: is for dem-gbm") != std::string::npos);
}

TEST_CASE("cli: diagnose-trials writes no NaN into trials.csv: a parameter not fitted is an empty field") {
  const auto dir = scratch("cli_trials_csv");
  // Seed 16 of interlock at 10 % noise is a trial whose effect is not named (no standard error).
  REQUIRE(gbmlab("diagnose-trials --variants proportional-10% --seeds 16 --out " + (dir / "t").string()).code == 0);
  std::ifstream in(dir / "t" / "trials.csv");
  const std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(csv.find("nan") == std::string::npos);
  CHECK(csv.find("proportional-10%,interlock,16,none,0,0,") != std::string::npos);
  CHECK(csv.find(",,,,,0,0\n") != std::string::npos);  // std_err, size_z, size_lrt, test_power empty
  // The rates come with their exact 95 % intervals (fitting::rate_text): 16 files bound a rate, they do not measure it.
  std::ifstream md_in(dir / "t" / "confusion.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
  int alarms = 0;
  std::istringstream rows(csv);
  for (std::string line; std::getline(rows, line);)
    if (line.rfind("proportional-10%,none,", 0) == 0) alarms += line.find(",none,", line.find(',', 22)) != line.find(',', 22);
  CHECK(md.find("False alarms " + std::to_string(alarms) + "/16 = ") != std::string::npos);
  CHECK(md.find("% (exact 95 % interval ") != std::string::npos);
  CHECK(md.find("| interlock |") != std::string::npos);
  CHECK(md.find("/16 (") != md.rfind("/16 ("));  // every row's rate has one
}

TEST_CASE("cli: diagnose --model dem-gbm refuses what it cannot run before any DEM run, naming the reason") {
  const auto dir = scratch("cli_dem_gbm_refusals");
  const std::string base = "diagnose --model dem-gbm --material " GBMLAB_SOURCE_DIR "/data/dem/marble_granulated.toml --out " +
                           dir.string() + " --measured ";
  const std::string lab = kData + "wombeyan_granulated.csv";
  std::ofstream(dir / "polyaxial.csv") << "test,sigma3_MPa,sigma2_MPa,sigma1_MPa\ntriaxial,5,10,80\ntriaxial,5,20,90\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {lab + " --effects boundary_friction,wobble", "'wobble' is not in the dem-gbm catalogue"},
      {(dir / "polyaxial.csv").string(), "polyaxial.csv: test: no row the 2D DEM can simulate"},
      {lab + " --budget 10", "--budget: 10 DEM points cannot hold the designs"},
      {lab + " --seeds 1", "--seeds: at least 2"},
      {lab + " --set smooth_joint.phi_b_deg=88 --effects boundary_friction", "boundary_friction cannot apply to this material"},
      {lab + " --free smooth_joint.c_b_Pa=1e6:5e7", "outside the free bounds"},
      {lab + " --intact " + lab, "dem-gbm takes --material (the base), not --intact"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = gbmlab(base + args);
    INFO(args);
    CHECK(r.code == 1);
    CHECK(r.out.find(message) != std::string::npos);
  }
  // The trials' own refusals, before any run too.
  const std::string trials = "diagnose-trials --model dem-gbm --material " GBMLAB_SOURCE_DIR "/data/dem/marble_granulated.toml --out " +
                             dir.string() + " --effects boundary_friction,boundary_damage ";
  const std::vector<std::pair<std::string, std::string>> trial_cases{
      {"--hidden boundary_roughness", "--hidden: 'boundary_roughness' is neither none nor a candidate of this diagnosis"},
      {"--hidden-fraction 0.9,0.4", "--hidden-fraction: wants 0 < first <= second <= 1"},
      {"--hidden-fraction 0,0.5", "--hidden-fraction: wants 0 < first"},
  };
  for (const auto& [args, message] : trial_cases) {
    const auto r = gbmlab(trials + args);
    INFO(args);
    CHECK(r.code == 1);
    CHECK(r.out.find(message) != std::string::npos);
  }
  CHECK(!std::filesystem::exists(dir / "runs"));  // no run started
}

TEST_CASE("cli: a small dem suite writes triaxial.csv that hb fit and diagnose read unchanged") {
  const auto dir = scratch("cli_suite");
  const std::string suite = "dem suite --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --size-mm 4x10 "
                            "--sigma3-MPa 0,4,8 --tension --seeds 1 --no-plot --out " + (dir / "suite").string();
  const auto r = gbmlab(suite);
  REQUIRE(r.code == 0);
  const auto csv = (dir / "suite" / "triaxial.csv").string();
  const auto fit = gbmlab("hb fit " + csv + " --tension exclude --json");
  REQUIRE(fit.code == 0);
  const auto j = nlohmann::json::parse(fit.out);
  CHECK(j["n"] == 3);
  CHECK(j["sigma_ci_MPa"]["value"].get<double>() > 10);
  CHECK(j["converged"] == true);
  // The suite sets itself beside the paper's Table 3 and the lab envelope.
  const auto cmp = gbmlab("dem compare --intact " + (dir / "suite").string() + " --no-plot --out " + (dir / "cmp").string());
  REQUIRE(cmp.code == 0);
  std::ifstream table3(dir / "cmp" / "table3.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(table3, line);) lines.push_back(line);
  REQUIRE(lines.size() == 5);  // header + intact UCS, E, sigma_t, sigma_t/UCS
  CHECK(lines[0].rfind("material,property,lab,paper_gbm,gbmlab_mean,gbmlab_sd,n_seeds", 0) == 0);
  CHECK(lines[1].rfind("intact,UCS_MPa,73.5,68.4,", 0) == 0);
  CHECK(lines[1].find(",1,") != std::string::npos);  // one seed
  CHECK(gbmlab("dem compare --intact " + (dir / "suite").string() + " --no-plot --out " + (dir / "cmp").string()).code == 1);
  // Its tension test peaked in too few wave transits at the reference speed and was run again slower.
  std::ifstream tension_file(dir / "suite" / "seed1" / "tension" / "summary.json");
  const auto tension = nlohmann::json::parse(tension_file);
  CHECK(tension["quasi_static_runs"] == 2);
  CHECK(tension["quasi_static_transits"] == 60);
  CHECK(tension["peak_transits"].get<double>() >= 0.8 * 60);
  CHECK(tension["quasi_static_velocity_m_s"].get<double>() < 0.0125);
  CHECK(tension["platen_velocity_m_s"] == 0.0125);  // what the suite asked
  // A rerun keeps the finished tests instead of running them again.
  const auto again = gbmlab(suite + " --force");
  CHECK(again.code == 0);
  CHECK(again.out.find("kept from an earlier run") != std::string::npos);
  // ... but never a kept run made otherwise, which would mix into the table unseen; nor a cap
  // above the fastest speed.
  auto resized_suite = suite;
  resized_suite.replace(resized_suite.find("4x10"), 4, "4x12");
  const std::pair<std::string, std::string> refused[] = {
      {suite + " --force --platen-velocity 0.025", "platen_velocity_m_s"},  // another rate
      // another specimen size (issue 14's probe, item 6: the header claimed the new size)
      {resized_suite + " --force", "kept run used 4 x 10 mm, this suite 4 x 12 mm"},
      {suite + " --force --stop-strain-share 0", "kept run used 0.2, this suite 0"},  // another post-peak rule
      {suite + " --force --confinement membrane", "kept run used walls, this suite membrane"},  // another lateral boundary
      {suite + " --force --cracking-factor 4", "cracking_factor"},  // a cracking cap (the kept ones had none)
      {suite + " --force --cracking-factor 9", "--cracking-factor"},
      {suite + " --force --dt-safety 1.2", "kept run used 0.8, this suite 1.2"},  // another timestep
      {suite + " --force --dt-safety 1.5", "--dt-safety: must lie in (0, 1.414]"},
      {suite + " --force --quasi-static-transits 30", "kept run used 60, this suite 30"},  // another quasi-static rule
      {suite + " --force --quasi-static-transits -1", "--quasi-static-transits"},
  };
  for (const auto& [args, message] : refused) {
    const auto rerun = gbmlab(args);
    INFO(args);
    CHECK(rerun.code == 1);
    CHECK(rerun.out.find(message) != std::string::npos);
  }
  // Under the membrane a biaxial test says so in its summary; the UCS has no lateral boundary to name.
  const auto membrane = gbmlab("dem suite --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --size-mm 4x10 "
                               "--sigma3-MPa 0,4 --seeds 1 --no-plot --confinement membrane --out " + (dir / "membrane").string());
  REQUIRE(membrane.code == 0);
  const auto summary_of = [&](const char* test) {
    std::ifstream f(dir / "membrane" / "seed1" / test / "summary.json");
    return nlohmann::json::parse(f);
  };
  CHECK(summary_of("biaxial_4MPa")["confinement"] == "membrane");
  CHECK(summary_of("biaxial_4MPa")["sigma3_measured_MPa"].get<double>() == approx(4).epsilon(1e-5));
  CHECK(summary_of("ucs")["confinement"].is_null());
  CHECK(gbmlab("dem test --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --test shear --out " +
               (dir / "bad").string()).code == 2);
  // Every dem command prints JSON on request: here the suite's rows.
  const auto as_json = nlohmann::json::parse(gbmlab(suite + " --force --json", false).out);
  CHECK(as_json["rows"].size() == 4);
  CHECK(as_json["rows"][0]["test"] == "tension");
}

TEST_CASE("cli: a suite row whose tests reached the strain limit with no peak says so in triaxial.csv and its JSON") {
  const auto dir = scratch("cli_suite_unpeaked");
  const auto r = gbmlab("dem suite --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --size-mm 4x10 "
                        "--sigma3-MPa 8 --seeds 1 --strain-limit 0.0005 --no-plot --json --out " + (dir / "suite").string(), false);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["rows"].size() == 1);
  CHECK(j["rows"][0]["seeds_without_peak"] == 1);  // intact marble peaks near 0.15 % strain at 8 MPa
  std::ifstream csv(dir / "suite" / "triaxial.csv");
  const std::string text{std::istreambuf_iterator<char>(csv), {}};
  CHECK(text.find("# triaxial at sigma3 = 8 MPa: 1 of 1 seed(s) reached the 0.05 % strain limit with no peak") != std::string::npos);
}

TEST_CASE("cli: a suite under mpirun -np 2 writes the serial suite's triaxial.csv, a failed member is reported, the rest finish") {
  const auto dir = scratch("cli_ensemble");
  const std::string suite = "dem suite --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --size-mm 4x10 "
                            "--sigma3-MPa 0,4 --tension --seeds 2 --no-plot --out ";
  auto table = [](const std::filesystem::path& f) {  // the rows, without the comment lines
    std::ifstream in(f);
    std::string rows;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("#", 0) != 0) rows += line + "\n";
    return rows;
  };
  for (const char* jobs : {"1", "2"}) {
    const auto r = gbmlab(suite + (dir / (jobs[0] == '1' ? "serial" : "two")).string() + " --jobs " + jobs);
    INFO(r.out);
    REQUIRE(r.code == 0);
  }
  CHECK(table(dir / "two" / "triaxial.csv") == table(dir / "serial" / "triaxial.csv"));
  // Open MPI refuses root unless told; CI runs as root.
  const std::string mpirun = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 " GBMLAB_BINARY_DIR "/gbmlab ";
  const std::string cmd = mpirun + suite + (dir / "mpi").string() + " > " + (dir / "mpi.log").string() + " 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(table(dir / "mpi" / "triaxial.csv") == table(dir / "serial" / "triaxial.csv"));
  std::ifstream log(dir / "mpi.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  CHECK(text.find("on rank 1") != std::string::npos);  // both ranks worked
  // A confinement no specimen survives blows up; the other test still finishes, the table is not written.
  const auto failed = gbmlab("dem suite --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --size-mm 4x10 "
                             "--sigma3-MPa 0,200000 --seeds 1 --no-plot --out " + (dir / "failing").string());
  CHECK(failed.code == 3);
  CHECK(failed.out.find("1 of the suite's runs failed") != std::string::npos);
  CHECK(failed.out.find("seed1/biaxial_200000MPa: biaxial test") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "failing" / "seed1" / "ucs" / "summary.json"));
  CHECK_FALSE(std::filesystem::exists(dir / "failing" / "triaxial.csv"));
}

TEST_CASE("cli: a test killed (SIGKILL) at a random moment and resumed gives the uninterrupted run's bits, 5 times") {
  const auto dir = scratch("cli_kill");
  const std::string bin = GBMLAB_BINARY_DIR "/gbmlab";
  REQUIRE(gbmlab("dem specimen --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --size-mm 4x10 --seed 7 "
                 "--no-plot --out " + (dir / "spec").string()).code == 0);
  const std::string test = "dem test --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --specimen " +
                           (dir / "spec").string() + " --test biaxial --sigma3-MPa 5 --no-plot --checkpoint-every-steps 2000 "
                           "--loading fixed --platen-velocity-m-s 0.0125 --out ";
  REQUIRE(gbmlab(test + (dir / "whole").string()).code == 0);
  auto text = [](const std::filesystem::path& f, bool drop_wall_time) {
    std::ifstream in(f);
    std::string out;
    for (std::string line; std::getline(in, line);)
      if (!drop_wall_time || line.find("wall_time_s") == std::string::npos) out += line + "\n";
    return out;
  };
  int killed_with_checkpoint = 0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto run = dir / ("run" + std::to_string(rep));
    const auto pid_file = dir / "pid";
    const std::string start = "OMP_NUM_THREADS=1 " + bin + " " + test + run.string() + " > /dev/null 2>&1 & echo $! > " + pid_file.string();
    REQUIRE(std::system(start.c_str()) == 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(250 + 230 * rep));  // a different moment each time
    std::ifstream pid_in(pid_file);
    std::string pid;
    pid_in >> pid;
    REQUIRE(std::system(("kill -9 " + pid + " 2>/dev/null; sleep 0.2").c_str()) == 0);
    killed_with_checkpoint += std::filesystem::exists(run / "checkpoint.bin");
    CHECK_FALSE(std::filesystem::exists(run / "summary.json"));  // killed before it finished
    const auto resumed = gbmlab(test + run.string() + " --resume");
    REQUIRE(resumed.code == 0);
    CHECK(text(run / "stress_strain.csv", false) == text(dir / "whole" / "stress_strain.csv", false));
    CHECK(text(run / "cracks.csv", false) == text(dir / "whole" / "cracks.csv", false));
    CHECK(text(run / "summary.json", true) == text(dir / "whole" / "summary.json", true));
    CHECK_FALSE(std::filesystem::exists(run / "checkpoint.bin"));  // removed once finished
  }
  CHECK(killed_with_checkpoint >= 3);  // most kills hit a run that had written a checkpoint
}

TEST_CASE("cli: Ctrl-C during genesis exits 130 with a message and writes nothing") {
  // Issue 14's probe, item 11: the process died by the signal, silently.
  const auto dir = scratch("cli_genesis_interrupt");
  const std::string run = std::string(GBMLAB_BINARY_DIR "/gbmlab") + " dem specimen --material " GBMLAB_SOURCE_DIR
                          "/data/dem/marble_intact.toml --no-plot --out " + (dir / "spec").string();
  const std::string script = "bash -c '" + run + " > " + (dir / "said").string() +
                             " 2>&1 & pid=$!; sleep 2; kill -INT $pid; wait $pid; echo $? > " + (dir / "code").string() + "'";
  REQUIRE(std::system(script.c_str()) == 0);
  std::ifstream code_in(dir / "code"), said_in(dir / "said");
  int code = -1;
  code_in >> code;
  const std::string said((std::istreambuf_iterator<char>(said_in)), std::istreambuf_iterator<char>());
  CHECK(code == 130);  // a full-size genesis takes tens of seconds: still running at 2 s
  CHECK(said.find("interrupted during genesis; nothing was written") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "spec"));
}

TEST_CASE("cli: a suite interrupted by Ctrl-C and rerun gives the uninterrupted suite's table, never the interrupted row") {
  // Issue 14's probe, item 1: the rerun kept the interrupted UCS test (16.9 MPa of 89.35) as finished.
  const auto dir = scratch("cli_suite_interrupt");
  const std::string suite = "dem suite --material " GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml --size-mm 6x15 "
                            "--sigma3-MPa 0,4 --seeds 1 --jobs 1 --no-plot --out ";
  REQUIRE(gbmlab(suite + (dir / "whole").string()).code == 0);
  // Ctrl-C a second into the UCS test (about 3 s long here), whatever the genesis took: a fixed
  // sleep from the start let a faster engine finish the whole suite first.
  const auto log = (dir / "said").string();
  const std::string script = "bash -c '" + std::string(GBMLAB_BINARY_DIR "/gbmlab ") + suite + (dir / "cut").string() +
                             " > " + log + " 2>&1 & pid=$!; for i in $(seq 600); do grep -q \"ucs: started\" " + log +
                             " && break; sleep 0.1; done; sleep 1; kill -INT $pid; wait $pid; echo $? > " +
                             (dir / "code").string() + "'";
  REQUIRE(std::system(script.c_str()) == 0);
  std::ifstream code_in(dir / "code");
  int code = -1;
  code_in >> code;
  CHECK(code == 130);
  CHECK_FALSE(std::filesystem::exists(dir / "cut" / "triaxial.csv"));  // no table from an unfinished suite
  REQUIRE(gbmlab(suite + (dir / "cut").string()).code == 0);            // the same command again
  auto rows = [](const std::filesystem::path& f) {
    std::ifstream in(f);
    std::string out;
    for (std::string line; std::getline(in, line);)
      if (line.rfind('#', 0) != 0) out += line + "\n";
    return out;
  };
  CHECK(rows(dir / "cut" / "triaxial.csv") == rows(dir / "whole" / "triaxial.csv"));
}
