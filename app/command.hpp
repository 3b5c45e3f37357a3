#pragma once
// What the CLI's commands share: registration functions and the two ways a command fails.
// Bad input throws gbmlab::InputError (exit 1); a numerical result that cannot be used
// (a fit that did not converge, a blown-up simulation) throws NumericalFailure (exit 3); Ctrl-C
// during a run throws Interrupted (exit 130). main() catches them, once.
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "common/error.hpp"

namespace gbmlab::app {

using gbmlab::NumericalFailure;
// Ctrl-C during a run: outputs are consistent, exit 130.
using gbmlab::Interrupted;

void add_hb_commands(CLI::App& app);        // hb params, hb fit, gsi back
void add_rockmass_commands(CLI::App& app);  // rockmass analyze, report
void add_dem_commands(CLI::App& app);       // dem scene (and, through it, the lab below)
void add_dem_lab_commands(CLI::App& dem);   // dem specimen, dem test, dem suite
void add_dem_compare_command(CLI::App& dem);  // dem compare
void add_calibrate_command(CLI::App& dem);    // dem calibrate
void add_diagnose_commands(CLI::App& app);  // diagnose, diagnose-trials

// Prints JSON or text to stdout.
void print(const std::string& text);

}  // namespace gbmlab::app
