#pragma once
// What every command's options share: one grammar. Flags carry their unit as the CSV columns do
// (--sigma-ci-MPa, --platen-velocity-m-s); the spellings before units joined the names stay for
// one release as hidden aliases. Choices are checked by CLI11 validators (a usage error, exit 2),
// values by the libraries (bad input, exit 1). Threads are capped at the cores there are, and a
// Ctrl-C during a run is caught by one scope guard.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dem/lab/lab.hpp"
#include "fitting/least_squares.hpp"
#include "rockmass/gsi.hpp"

namespace gbmlab::app {

// `name` with its unit; `old` kept as a hidden alias of the same value.
template <typename T>
CLI::Option* add_renamed_option(CLI::App* c, const std::string& name, const std::string& old, T& value,
                                const std::string& help) {
  auto* o = c->add_option(name, value, help);
  o->excludes(c->add_option(old, value, "old spelling of " + name)->group(""));
  return o;
}
// Help that leaves out the hidden old spellings (CLI11 lists every option an option excludes).
class HelpFormatter : public CLI::Formatter {
public:
  std::string make_option_opts(const CLI::Option* opt) const override;
};

// Each of these options must be given under one of its spellings (checked when parsing ends).
void require_options(CLI::App* c, std::vector<CLI::Option*> options);

// "WIDTHxHEIGHT" in mm to metres; InputError naming the flag.
std::pair<double, double> parse_size_mm(const std::string& text, const std::string& flag);

// sigma_ci, m_i, GSI, D, C_m, C_s, as `hb params`, `gsi back` and the rock-mass fits take them.
struct GsiOptions {
  double sigma_ci_MPa = 0, m_i = 0, gsi = 0, D = 0;
  std::optional<double> C_m, C_s;
};
// Adds --sigma-ci-MPa and --mi (required when `required`), --gsi (when with_gsi), --D, --Cm, --Cs.
std::vector<CLI::Option*> add_gsi_options(CLI::App* c, GsiOptions& o, bool with_gsi);
rockmass::GsiDef checked(const GsiOptions& o);

// The loss of a fit: --loss squared|huber|cauchy and --loss-scale-MPa.
struct LossOptions {
  std::string loss = "squared";
  double scale_MPa = 1.0;
};
void add_loss_options(CLI::App* c, LossOptions& o, const std::string& scope);
fitting::FitDef fit_def(const LossOptions& o);

// --confinement walls|membrane: how a biaxial test confines its specimen (dem/lab/lab.hpp), kept
// by name (summaries and kept runs are compared by it); scope prefixes the help ("dem-gbm: ").
CLI::Option* add_confinement_option(CLI::App* c, std::string& confinement, const std::string& scope = "");
dem::Confinement confinement_of(const std::string& name);

// --threads N: OpenMP threads for this process, at most the cores there are (more only add
// waiting; a warning says so). Unset: OMP_NUM_THREADS, else the cores not busy with other work.
CLI::Option* add_threads_option(CLI::App* c, std::optional<int>& threads);
void apply_threads(const std::optional<int>& threads);

// Ctrl-C while it lives sets a flag a run polls; the previous handler is back when it ends.
class InterruptScope {
public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  const std::atomic<bool>* flag() const;
  bool requested() const { return flag()->load(); }

private:
  void (*previous_)(int);
};

}  // namespace gbmlab::app
