#pragma once
// The virtual lab beside the paper: its Table 3 (UCS, E, sigma_t and sigma_t/UCS of intact and
// granulated marble, the paper's lab and GBM columns) with gbmlab's mean +- spread over seeds, and
// the simulated failure envelopes beside the lab data (CSV, Markdown and a gnuplot picture).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/output_files.hpp"
#include "rockmass/lab_data.hpp"

namespace gbmlab::reports {

// One property of one material as the paper prints it (property: UCS_MPa, E_GPa, sigma_t_MPa,
// sigma_t_over_UCS).
struct PublishedValue {
  std::string material, property;
  double lab = 0, paper_gbm = 0;
};
// Reads data/dem/paper_table3.csv (material,property,lab,paper_gbm); InputError names file, line, column.
std::vector<PublishedValue> read_published_table3(const std::filesystem::path& path);

// One simulated material: per-seed results of its suite and the data to compare envelopes with.
struct SimulatedMaterial {
  std::string material;                             // as in the published table: intact | granulated
  std::vector<double> ucs_MPa, E_GPa, sigma_t_MPa;  // one entry per seed, same seed order
  rockmass::LabData envelope;                       // the suite's triaxial.csv
  rockmass::LabData lab;                            // measured data
  double aim = 0.2;                                 // relative gap to the paper's GBM aimed at
};

// Mean and sample standard deviation over seeds (0 with one seed), by GSL.
struct SeedStats {
  double mean = 0, sd = 0;
  std::size_t n = 0;
};
SeedStats seed_stats(const std::vector<double>& values);

struct Table3Row {
  std::string material, property;
  double lab = 0, paper_gbm = 0;
  double mean = 0, sd = 0;  // gbmlab over seeds (sample standard deviation; 0 with one seed)
  std::size_t n = 0;
  double ratio = 0;       // mean / paper_gbm
  double aim = 0;         // 0: no aim for this property (sigma_t/UCS is a qualitative check)
  bool within_aim = true;
};

// Rows for every published (material, property) that has simulated values; InputError when a
// material has no seeds or a property it needs is missing.
std::vector<Table3Row> table3_rows(const std::vector<PublishedValue>& paper, const std::vector<SimulatedMaterial>& sims);

std::string table3_csv(const std::vector<Table3Row>& rows);
std::string table3_markdown(const std::vector<Table3Row>& rows);
nlohmann::json table3_json(const std::vector<Table3Row>& rows);
// material,source(gbmlab|lab),test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa: every envelope point.
std::string envelopes_csv(const std::vector<SimulatedMaterial>& sims);

std::vector<std::string> dem_comparison_files(bool with_plot);
// table3.csv, table3.md, envelopes.csv, envelopes.dat, envelopes.gp (+ envelopes.png with_plot).
void add_dem_comparison(OutputSet& out, const std::vector<Table3Row>& rows, const std::vector<SimulatedMaterial>& sims,
                        bool with_plot);
// After out.commit(): draws envelopes.png.
void render_dem_comparison_plot(const OutputSet& out);

}  // namespace gbmlab::reports
