#pragma once
// Plots are drawn by gnuplot (a Debian package the set-up script installs). The script and its
// data are kept beside the picture so a user can restyle and re-run it.
#include <filesystem>
#include <string>
#include <vector>

#include "common/gnuplot_preamble.hpp"  // every script starts with gbmlab::gnuplot_preamble

namespace gbmlab::reports {

bool gnuplot_available();

// Runs `gnuplot -e "suffix='.tmp'" script` inside dir: a script writes each picture to
// '<name>'.suffix, and the listed pictures are renamed into place only when gnuplot succeeds.
// Throws InputError otherwise.
void run_gnuplot(const std::filesystem::path& dir, const std::string& script_name,
                 const std::vector<std::string>& pictures);

}  // namespace gbmlab::reports
