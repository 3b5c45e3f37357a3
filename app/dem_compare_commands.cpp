// gbmlab dem compare: the virtual lab's suites beside the paper's Table 3 and the lab envelopes.
#include <cstdlib>
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/command.hpp"
#include "common/error.hpp"
#include "common/files.hpp"
#include "common/json_text.hpp"
#include "dem/lab/lab_output.hpp"
#include "reports/dem_table3.hpp"
#include "reports/gnuplot.hpp"

namespace gbmlab::app {
namespace {

namespace fs = std::filesystem;

struct CompareOptions {
  std::string intact, granulated, out;
  std::string intact_envelope, granulated_envelope;  // default: the suite folder's triaxial.csv
  std::string paper = GBMLAB_DATA_DIR "/dem/paper_table3.csv";
  std::string intact_lab = GBMLAB_DATA_DIR "/lab/wombeyan_intact.csv";
  std::string granulated_lab = GBMLAB_DATA_DIR "/lab/wombeyan_granulated.csv";
  double intact_aim = 0.2, granulated_aim = 0.3;
  bool force = false, no_plot = false, as_json = false;
};

double field(const nlohmann::json& j, const fs::path& file, const char* name) {
  if (!j.contains(name) || !j[name].is_number()) throw_input_error(file.string(), 0, name, "missing or not a number");
  return j[name].get<double>();
}

// Per-seed UCS, E and sigma_t from a suite folder (seed1, seed2, ... until one is missing).
reports::SimulatedMaterial gather(const std::string& material, const fs::path& suite, const std::string& envelope,
                                  const std::string& lab, double aim) {
  reports::SimulatedMaterial m{material};
  m.aim = aim;
  m.envelope = rockmass::read_lab_csv(envelope.empty() ? suite / "triaxial.csv" : fs::path(envelope));
  m.lab = rockmass::read_lab_csv(lab);
  for (int seed = 1; fs::exists(suite / fmt::format("seed{}", seed)); ++seed) {
    const auto dir = suite / fmt::format("seed{}", seed);
    // Per-seed ratios (sigma_t/UCS) pair the two tests of one specimen, so a seed has both or neither.
    if (fs::exists(dir / "ucs" / "summary.json") != fs::exists(dir / "tension" / "summary.json"))
      throw_input_error(dir.string(), 0, "", "has one of the ucs and tension tests but not the other; rerun the suite");
    if (fs::exists(dir / "ucs" / "summary.json")) {
      const auto f = dir / "ucs" / "summary.json";
      const auto j = dem::load_lab_summary(f);
      m.ucs_MPa.push_back(field(j, f, "sigma1_MPa"));
      m.E_GPa.push_back(field(j, f, "E_GPa"));
    }
    if (fs::exists(dir / "tension" / "summary.json")) {
      const auto f = dir / "tension" / "summary.json";
      m.sigma_t_MPa.push_back(-field(dem::load_lab_summary(f), f, "sigma3_MPa"));
    }
  }
  return m;
}

// Crack pictures of the first seed's unconfined and most confined tests, renamed by material.
std::vector<std::pair<std::string, fs::path>> crack_pictures(const std::string& material, const fs::path& suite) {
  std::vector<std::pair<std::string, fs::path>> out;
  const auto seed1 = suite / "seed1";
  if (fs::exists(seed1 / "ucs" / "cracks.png")) out.emplace_back(fmt::format("cracks_{}_ucs.png", material), seed1 / "ucs" / "cracks.png");
  double most = 0;
  fs::path confined;
  if (fs::exists(seed1))
    for (const auto& e : fs::directory_iterator(seed1)) {
      const auto name = e.path().filename().string();
      if (name.rfind("biaxial_", 0) != 0 || !fs::exists(e.path() / "cracks.png")) continue;
      const double s3 = std::strtod(name.c_str() + 8, nullptr);  // biaxial_35MPa -> 35; 0 if not a number
      if (s3 > most) most = s3, confined = e.path();
    }
  if (!confined.empty())
    out.emplace_back(fmt::format("cracks_{}_{}.png", material, confined.filename().string()), confined / "cracks.png");
  return out;
}

void run_compare(const CompareOptions& o) {
  const bool with_plot = !o.no_plot;
  if (with_plot && !reports::gnuplot_available()) throw_input_error("", 0, "gnuplot", "not found; install it or pass --no-plot");
  OutputSet out(o.out, o.force);
  for (const auto& f : reports::dem_comparison_files(with_plot)) out.reserve(f);
  std::vector<reports::SimulatedMaterial> sims;
  std::vector<std::pair<std::string, fs::path>> pictures;
  for (const auto& [name, dir, envelope, lab, aim] :
       {std::tuple{"intact", o.intact, o.intact_envelope, o.intact_lab, o.intact_aim},
        std::tuple{"granulated", o.granulated, o.granulated_envelope, o.granulated_lab, o.granulated_aim}}) {
    if (dir.empty()) continue;
    sims.push_back(gather(name, dir, envelope, lab, aim));
    const fs::path envelope_dir = envelope.empty() ? fs::path(dir) : fs::path(envelope).parent_path();
    for (const auto& p : crack_pictures(name, envelope_dir)) pictures.push_back(p);
  }
  if (sims.empty()) throw_input_error("", 0, "--intact/--granulated", "give at least one suite folder");
  for (const auto& [name, src] : pictures) out.reserve(name);
  out.check_writable();
  const auto rows = reports::table3_rows(reports::read_published_table3(o.paper), sims);
  reports::add_dem_comparison(out, rows, sims, with_plot);
  for (const auto& [name, src] : pictures) out.add(name, read_file(src));
  out.commit();
  if (with_plot) reports::render_dem_comparison_plot(out);
  print(o.as_json ? gbmlab::json_text(reports::table3_json(rows)) : reports::table3_markdown(rows));
  fmt::print(stderr, "gbmlab dem: comparison written to {}/\n", o.out);
}

}  // namespace

void add_dem_compare_command(CLI::App& dem) {
  auto o = std::make_shared<CompareOptions>();
  auto* c = dem.add_subcommand("compare", "Set suites of the virtual lab beside the paper's Table 3 and the lab envelopes");
  c->add_option("--intact", o->intact, "suite folder of the intact material (from 'dem suite --tension')");
  c->add_option("--granulated", o->granulated, "suite folder of the granulated material");
  c->add_option("--paper", o->paper, "published Table 3 (material,property,lab,paper_gbm)")->capture_default_str();
  c->add_option("--intact-envelope", o->intact_envelope, "simulated envelope (default: the intact folder's triaxial.csv)");
  c->add_option("--granulated-envelope", o->granulated_envelope,
                "simulated envelope (default: the granulated folder's triaxial.csv), e.g. a one-seed confined suite");
  c->add_option("--intact-lab", o->intact_lab, "lab data beside the intact envelope")->capture_default_str();
  c->add_option("--granulated-lab", o->granulated_lab, "lab data beside the granulated envelope")->capture_default_str();
  c->add_option("--intact-aim", o->intact_aim, "relative gap to the paper's GBM aimed at, intact")->capture_default_str();
  c->add_option("--granulated-aim", o->granulated_aim, "relative gap aimed at, granulated")->capture_default_str();
  c->add_option("--out", o->out, "output folder")->required();
  c->add_flag("--force", o->force, "overwrite existing outputs");
  c->add_flag("--no-plot", o->no_plot, "no gnuplot picture");
  c->add_flag("--json", o->as_json, "print Table 3 as JSON (default: Markdown)");
  c->footer("Example: gbmlab dem compare --intact runs/intact --granulated runs/granulated --out reports/dem_marble");
  c->callback([o] { run_compare(*o); });
}

}  // namespace gbmlab::app
