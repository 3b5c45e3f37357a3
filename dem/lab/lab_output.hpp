#pragma once
// What a specimen or a virtual test writes: CSV and JSON bodies (MPa at this boundary, as every
// gbmlab table), legacy VTK files ParaView opens, and gnuplot scripts for the pictures (grains
// and particles like Bahrani et al.'s Figures 6-7; cracks coloured as their Figure 11). Text
// only: the caller writes the files and runs gnuplot (load_lab_summary reads a summary back).
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "dem/lab/lab.hpp"
#include "dem/lab/specimen.hpp"

namespace gbmlab::dem {

std::string stress_strain_csv(const LabResult& r);
std::string cracks_csv(const LabResult& r);
// The test's summary, naming its specimen (size, seed, counts) and material.
nlohmann::json lab_summary(const LabResult& r, const Specimen& s, const std::string& material);
// Reads a summary.json a test wrote; InputError naming the file when it is missing or not JSON.
nlohmann::json load_lab_summary(const std::filesystem::path& file);
// The post-peak stop rule's strain share a summary's test ended by; summaries from before the
// strain condition carry none: 0.
double summary_stop_strain_share(const nlohmann::json& summary);
// "walls" or "membrane" (a summary from before the membrane, or of a UCS or tension test: "walls").
std::string summary_confinement(const nlohmann::json& summary);
// The timestep safety factor of a test's summary; one written before it was settable had the default.
double summary_dt_safety(const nlohmann::json& summary);
// The cracking cap of an adaptive test's summary (x its platen velocity); one written before the
// cap loaded at up to its fast_factor throughout.
double summary_cracking_factor(const nlohmann::json& summary);
nlohmann::json specimen_summary(const Specimen& s);

// Particles (radius, grain) as a point cloud, and the cracks as points with their normal.
std::string particles_vtk(const World& w, const std::vector<std::uint32_t>& grain);
std::string cracks_vtk(const LabResult& r);

// Data and script for the pictures; the scripts read the named files from their own folder and
// write '<picture>'.suffix (see reports/gnuplot.hpp).
std::string grains_gnuplot_data(const Specimen& s);  // polygons, blank-line separated, with size class
std::string particles_gnuplot_data(const World& w);  // x y r
std::string specimen_picture_script(const Specimen& s);  // specimen.png from grains.dat, particles.dat
std::string cracks_gnuplot_data(const LabResult& r, const Specimen& s);  // segments a mean particle diameter long

// A crack picture: grains in grey, cracks coloured by kind, from the named data files.
struct CrackPicture {
  std::string title;                 // e.g. "biaxial at sigma3 = 10 MPa: 412 cracks"
  double width_mm = 0, height_mm = 0;  // the specimen
  std::string png = "cracks.png", grains = "grains.dat", cracks = "cracks.dat";
  std::string written_by = "gbmlab dem test";
};
std::string crack_picture_script(const CrackPicture& p);
// The test's own: cracks.png from grains.dat and cracks.dat, titled by the test and its count.
std::string crack_picture_script(const LabResult& r, const Specimen& s);

}  // namespace gbmlab::dem
