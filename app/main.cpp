// gbmlab: the command-line front end. It parses, calls the libraries, prints, and turns every
// failure into one message and a non-zero exit code: 1 bad input, 2 usage, 3 numerical failure,
// 130 interrupted.
#include <cstdio>
#include <iostream>
#include <memory>

#include <fmt/core.h>

#include "app/command.hpp"
#include "app/options.hpp"
#include "common/error.hpp"
#include "common/assert.hpp"
#include "dem/engine/step.hpp"
#include "ensemble/runner.hpp"

namespace gbmlab::app {
void print(const std::string& text) {
  if (!ensemble::is_root()) return;  // under mpirun only rank 0 speaks for the run
  std::fwrite(text.data(), 1, text.size(), stdout);
  if (!text.empty() && text.back() != '\n') std::fputc('\n', stdout);
}
}  // namespace gbmlab::app

int main(int argc, char** argv) {
  gbmlab::ensemble::EnsembleSession mpi(argc, argv);
  CLI::App app{"gbmlab: a grain-based DEM virtual rock lab and Hoek-Brown/GSI rock-mass analysis.\n"
               "Stresses in MPa (compression positive), angles in degrees.",
               "gbmlab"};
  app.formatter(std::make_shared<gbmlab::app::HelpFormatter>());
  app.require_subcommand(1);
  app.footer("Example: gbmlab report   (the Figure-12 analysis of the shipped Wombeyan marble data)");
  gbmlab::app::add_hb_commands(app);
  gbmlab::app::add_rockmass_commands(app);
  gbmlab::app::add_dem_commands(app);
  gbmlab::app::add_diagnose_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const gbmlab::InputError& e) {
    fmt::print(stderr, "gbmlab: error: {}\n", e.what());
    return 1;
  } catch (const gbmlab::app::NumericalFailure& e) {
    fmt::print(stderr, "gbmlab: error: {}\n", e.what());
    return 3;
  } catch (const gbmlab::dem::SimulationError& e) {
    fmt::print(stderr, "gbmlab: error: simulation failed: {}\n", e.what());
    return 3;
  } catch (const gbmlab::app::Interrupted& e) {
    fmt::print(stderr, "gbmlab: {}\n", e.what());
    return 130;
  } catch (const gbmlab::InternalError& e) {
    fmt::print(stderr, "gbmlab: internal error (a bug, please report it): {}\n", e.what());
    return 4;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gbmlab: internal error: {}\n", e.what());
    return 4;
  }
  return 0;
}
