#pragma once
// The report of a DEM-level diagnosis (dem_diagnosis/dem_gbm.hpp), in the envelope diagnosis'
// shape: where the simulation misses the lab data (per test, per confinement range, the trend),
// the candidate mechanisms ranked with their fitted parameters, the gap before and after (RMS and
// per point), the mechanism in words, a picture of lab data, base and final simulation, and how
// the base and the final model break (crack counts and pictures at one confinement).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/output_files.hpp"
#include "dem_diagnosis/dem_gbm.hpp"

namespace gbmlab::reports {

// {"model", "effect", "effects_added", "gap_before", "gap_after", "confined", "points", "rounds",
//  "ranking", "parameters", "final_overrides", "noise", "dem_points", "wall_time_s", "verdict"}
nlohmann::json to_json(const dem_diagnosis::DemDiagnosis& d);
std::string dem_diagnosis_markdown(const dem_diagnosis::DemDiagnosis& d);

std::vector<std::string> dem_diagnosis_report_files(bool with_plot);
// diagnosis.md, diagnosis.json, disagreement.csv, diagnosis.gp and (with_plot) diagnosis.png; with
// crack runs also cracks.gp and its data (cracks_<label>.dat, cracks_<label>_grains.dat).
void add_dem_diagnosis_report(OutputSet& out, const dem_diagnosis::DemDiagnosis& d, bool with_plot);
// The pictures cracks.gp draws: cracks_base.png, cracks_final.png (none without crack runs).
std::vector<std::string> crack_pictures(const dem_diagnosis::DemDiagnosis& d);

}  // namespace gbmlab::reports
