#include "app/options.hpp"

#include <csignal>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>
#include <omp.h>

#include "common/cores.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"

namespace gbmlab::app {
namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }
}  // namespace

std::string HelpFormatter::make_option_opts(const CLI::Option* opt) const {
  std::string text = CLI::Formatter::make_option_opts(opt);
  const std::string label = " " + get_label("Excludes") + ":";
  const auto at = text.find(label);  // CLI11 prints the excludes last
  if (at == std::string::npos) return text;
  text.erase(at);
  std::string shown;
  for (const auto* other : opt->get_excludes())
    if (!other->get_group().empty()) shown += " " + other->get_name();
  return shown.empty() ? text : text + label + shown;
}

void require_options(CLI::App* c, std::vector<CLI::Option*> options) {
  c->parse_complete_callback([c, options] {
    for (const auto* o : options) {
      bool given = o->count() > 0;
      for (const auto* other : o->get_excludes()) given |= other->count() > 0;  // its old spelling
      if (!given) throw CLI::RequiredError(o->get_name());
    }
    (void)c;
  });
}

std::pair<double, double> parse_size_mm(const std::string& text, const std::string& flag) {
  const auto x = text.find('x');
  const auto w = x == std::string::npos ? std::nullopt : parse_finite(text.substr(0, x));
  const auto h = x == std::string::npos ? std::nullopt : parse_finite(text.substr(x + 1));
  if (!w || !h || !(*w > 0) || !(*h > 0))
    throw_input_error("", 0, flag, "expected WIDTHxHEIGHT in mm, e.g. 20x50; got '{}'", text);
  return {*w * 1e-3, *h * 1e-3};
}

std::vector<CLI::Option*> add_gsi_options(CLI::App* c, GsiOptions& o, bool with_gsi) {
  std::vector<CLI::Option*> required{add_renamed_option(c, "--sigma-ci-MPa", "--sigma-ci", o.sigma_ci_MPa, "intact UCS sigma_ci [MPa]"),
                                     c->add_option("--mi", o.m_i, "intact Hoek-Brown constant m_i [-]")};
  if (with_gsi) required.push_back(c->add_option("--gsi", o.gsi, "Geological Strength Index [0-100]"));
  c->add_option("--D", o.D, "disturbance factor [0-1] (default 0)");
  c->add_option("--Cm", o.C_m, "degradation constant C_m (default 28 - 14 D)");
  c->add_option("--Cs", o.C_s, "degradation constant C_s (default 9 - 3 D)");
  return required;
}

rockmass::GsiDef checked(const GsiOptions& o) {
  require_positive(o.sigma_ci_MPa, "--sigma-ci-MPa");
  if (o.sigma_ci_MPa > 1e5) throw_input_error("", 0, "--sigma-ci-MPa", "{} MPa is beyond any rock (limit 1e5 MPa)", o.sigma_ci_MPa);
  require_range(o.m_i, 1e-3, 1e3, "--mi");
  require_range(o.gsi, 0, 100, "--gsi");
  require_range(o.D, 0, 1, "--D");
  if (o.C_m) require_positive(*o.C_m, "--Cm");
  if (o.C_s) require_positive(*o.C_s, "--Cs");
  return {o.gsi, o.m_i, o.D, o.C_m, o.C_s};
}

void add_loss_options(CLI::App* c, LossOptions& o, const std::string& scope) {
  c->add_option("--loss", o.loss, "squared | huber | cauchy (robust losses down-weight outliers), " + scope)
      ->check(CLI::IsMember({"squared", "huber", "cauchy"}))
      ->capture_default_str();
  add_renamed_option(c, "--loss-scale-MPa", "--loss-scale", o.scale_MPa, "residual [MPa] where a robust loss starts to bend")
      ->capture_default_str();
}

fitting::FitDef fit_def(const LossOptions& o) {
  const auto loss = fitting::parse_loss(o.loss);
  if (!loss) throw_input_error("", 0, "--loss", "unknown loss '{}' (squared, huber or cauchy)", o.loss);
  require_positive(o.scale_MPa, "--loss-scale-MPa");
  return {.loss = *loss, .loss_scale = o.scale_MPa};
}

CLI::Option* add_confinement_option(CLI::App* c, std::string& confinement, const std::string& scope) {
  return c->add_option("--confinement", confinement,
                       scope + "biaxial tests between walls (two rigid servo walls, PFC's standard) or under a membrane (sigma3 "
                               "as forces on the outermost particle of strips one particle diameter high: the sides may bulge and spall)")
      ->check(CLI::IsMember({"walls", "membrane"}))
      ->capture_default_str();
}

dem::Confinement confinement_of(const std::string& name) {
  return name == dem::confinement_name(dem::Confinement::membrane) ? dem::Confinement::membrane : dem::Confinement::walls;
}

CLI::Option* add_threads_option(CLI::App* c, std::optional<int>& threads) {
  return c->add_option("--threads", threads, "OpenMP threads, at most the cores (default: OMP_NUM_THREADS, else the idle cores)");
}

void apply_threads(const std::optional<int>& threads) {
  const int cores = std::max(1, omp_get_num_procs());
  if (!threads) {
    if (!std::getenv("OMP_NUM_THREADS")) omp_set_num_threads(idle_cores(cores));  // else the user's standing choice
    return;
  }
  if (*threads < 1) throw_input_error("", 0, "--threads", "must be at least 1, got {}", *threads);
  int n = *threads;
  if (n > cores) {
    fmt::print(stderr, "gbmlab: --threads {} capped at the {} core(s) of this machine (more threads only wait)\n", n, cores);
    n = cores;
  }
  omp_set_num_threads(n);
}

InterruptScope::InterruptScope() : previous_(std::signal(SIGINT, on_interrupt)) { g_interrupted = false; }
InterruptScope::~InterruptScope() { std::signal(SIGINT, previous_); }
const std::atomic<bool>* InterruptScope::flag() const { return &g_interrupted; }

}  // namespace gbmlab::app
