// gbmlab hb params | hb fit | gsi back
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/command.hpp"
#include "app/options.hpp"
#include "common/assert.hpp"
#include "common/error.hpp"
#include "common/json_text.hpp"
#include "reports/json.hpp"
#include "rockmass/back_analysis.hpp"
#include "rockmass/envelope_fits.hpp"
#include "rockmass/gsi.hpp"
#include "rockmass/mohr_coulomb.hpp"

namespace gbmlab::app {
namespace {

using nlohmann::json;
using reports::number_or_null;
using namespace gbmlab::rockmass;

json value_err(double value, double err) { return {{"value", number_or_null(value)}, {"std_err", number_or_null(err)}}; }

// ---------------------------------------------------------------- hb params
struct ParamsOptions {
  GsiOptions gsi;
  std::optional<double> E_i_GPa, sigma3_max_MPa, tunnel_depth_m, slope_height_m;
  double unit_weight_MN_m3 = 0.027;
  bool as_json = false;
};

void run_params(const ParamsOptions& o) {
  const auto def = checked(o.gsi);
  if (o.E_i_GPa) require_positive(*o.E_i_GPa, "--ei-GPa");
  require_positive(o.unit_weight_MN_m3, "--unit-weight-MN-m3");
  const auto hb = hoek_brown_from_gsi(o.gsi.sigma_ci_MPa, def);
  const double sigma_cm = global_strength_MPa(hb);

  std::string sigma3_max_basis = "sigma_ci/4 (default)";
  double sigma3_max = o.gsi.sigma_ci_MPa / 4;
  if (o.sigma3_max_MPa) {
    require_positive(*o.sigma3_max_MPa, "--sigma3-max-MPa");
    sigma3_max = *o.sigma3_max_MPa;
    sigma3_max_basis = "given";
  } else if (o.tunnel_depth_m) {
    require_positive(*o.tunnel_depth_m, "--tunnel-depth-m");
    sigma3_max = sigma3_max_tunnel_MPa(sigma_cm, o.unit_weight_MN_m3, *o.tunnel_depth_m);
    sigma3_max_basis = "tunnel (Hoek et al. 2002, eq. 19)";
  } else if (o.slope_height_m) {
    require_positive(*o.slope_height_m, "--slope-height-m");
    sigma3_max = sigma3_max_slope_MPa(sigma_cm, o.unit_weight_MN_m3, *o.slope_height_m);
    sigma3_max_basis = "slope (Hoek et al. 2002, eq. 20)";
  }
  const auto mc = equivalent_mohr_coulomb(hb, sigma3_max);
  const double E_rm = o.E_i_GPa ? E_rm_generalized_GPa(*o.E_i_GPa, def.gsi, def.D) : E_rm_simplified_GPa(def.gsi, def.D);
  const char* E_basis = o.E_i_GPa ? "Hoek & Diederichs 2006, generalized (from E_i)" : "Hoek & Diederichs 2006, simplified";

  if (o.as_json) {
    print(gbmlab::json_text(json{{"inputs",
                {{"sigma_ci_MPa", o.gsi.sigma_ci_MPa}, {"m_i", def.m_i}, {"gsi", def.gsi}, {"D", def.D},
                 {"C_m", C_m_of(def)}, {"C_s", C_s_of(def)}, {"E_i_GPa", number_or_null(o.E_i_GPa)}}},
               {"m_b", hb.m_b},
               {"s", hb.s},
               {"a", hb.a},
               {"sigma_c_MPa", ucs_MPa(hb)},
               {"sigma_t_MPa", tensile_strength_MPa(hb)},
               {"sigma_cm_MPa", sigma_cm},
               {"sigma3_max_MPa", sigma3_max},
               {"sigma3_max_basis", sigma3_max_basis},
               {"c_MPa", mc.c_MPa},
               {"phi_deg", mc.phi_deg},
               {"E_rm_GPa", E_rm},
               {"E_rm_basis", E_basis}}));
    return;
  }
  print(fmt::format(
      "Generalized Hoek-Brown (Hoek, Carranza-Torres & Corkum 2002)\n"
      "  sigma_ci = {} MPa, m_i = {}, GSI = {}, D = {}, C_m = {:.4g}, C_s = {:.4g}\n"
      "  m_b          {:.6g}\n  s            {:.6g}\n  a            {:.6g}\n"
      "  sigma_c      {:.6g} MPa   (rock-mass UCS)\n  sigma_t      {:.6g} MPa   (tensile, negative)\n"
      "  sigma_cm     {:.6g} MPa   (global strength)\n"
      "  equivalent Mohr-Coulomb over sigma_t < sigma3 < {:.4g} MPa [{}]:\n"
      "  c'           {:.6g} MPa\n  phi'         {:.6g} deg\n"
      "  E_rm         {:.6g} GPa   ({})",
      o.gsi.sigma_ci_MPa, def.m_i, def.gsi, def.D, C_m_of(def), C_s_of(def), hb.m_b, hb.s, hb.a, ucs_MPa(hb),
      tensile_strength_MPa(hb), sigma_cm, sigma3_max, sigma3_max_basis, mc.c_MPa, mc.phi_deg, E_rm, E_basis));
}

// ---------------------------------------------------------------- hb fit
struct FitOptions {
  std::string file, mode = "intact", tension = "include", criterion = "hoek-brown";
  LossOptions loss;
  std::optional<double> sigma_ci_MPa, m_i;
  double D = 0, a = 0.5;
  std::optional<double> C_m, C_s;
  bool as_json = false;
};

void run_fit(const FitOptions& o) {
  const FitDef def = fit_def(o.loss);
  auto data = read_lab_csv(o.file);
  std::vector<TriaxialPoint> tension_rows;
  if (o.tension == "exclude")
    std::erase_if(data.points, [&](const TriaxialPoint& p) {
      if (p.test != TestKind::tension) return false;
      tension_rows.push_back(p);
      return true;
    });

  json out{{"file", o.file}, {"mode", o.mode}, {"objective", "least squares on sigma1"}, {"loss", o.loss.loss}};
  FitResult fit;
  std::string text;
  if (o.criterion == "zhang-zhu" && o.mode != "intact")
    throw_input_error("", 0, "--criterion", "zhang-zhu fits the intact constants: use it with --mode intact");
  out["criterion"] = o.criterion;
  if (o.mode == "intact") {
    if (o.criterion == "zhang-zhu") {
      std::vector<TriaxialPoint> rows = data.points;
      rows.insert(rows.end(), data.true_triaxial.begin(), data.true_triaxial.end());
      fit = fit_intact_zhang_zhu(rows, def, o.file);
      out["true_triaxial_rows_fitted"] = data.true_triaxial.size();
    } else {
      fit = fit_intact(data.points, def, o.file);
    }
    out["sigma_ci_MPa"] = value_err(fit.value("sigma_ci_MPa"), fit.error("sigma_ci_MPa"));
    out["m_i"] = value_err(fit.value("m_i"), fit.error("m_i"));
    text = fmt::format("  sigma_ci     {:.6g} ± {:.3g} MPa\n  m_i          {:.6g} ± {:.3g}\n", fit.value("sigma_ci_MPa"),
                       fit.error("sigma_ci_MPa"), fit.value("m_i"), fit.error("m_i"));
    // The envelope's own tensile strength beside each measured one: with a = 0.5 it is
    // sigma_ci/m_i, which low-m_i rocks do not reach.
    const double sigma_t = tensile_strength_MPa(intact_from_fit(fit));
    json checks = json::array();
    for (const auto& p : data.points)
      if (p.test == TestKind::tension) tension_rows.push_back(p);
    for (const auto& p : tension_rows) {
      checks.push_back({{"line", p.line}, {"sigma_t_measured_MPa", p.sigma3_MPa}, {"sigma_t_envelope_MPa", sigma_t}});
      text += fmt::format("  tension row line {}: measured sigma_t = {:.4g} MPa, envelope sigma_t = {:.4g} MPa{}\n",
                          p.line, p.sigma3_MPa, sigma_t, o.tension == "exclude" ? " (row not fitted)" : "");
    }
    out["tension_rows"] = {{"fitted", o.tension == "include"}, {"checks", checks}};
  } else if (o.mode == "rockmass" || o.mode == "mb-s") {
    if (!o.sigma_ci_MPa) throw_input_error("", 0, "--sigma-ci-MPa", "required with --mode {}", o.mode);
    require_positive(*o.sigma_ci_MPa, "--sigma-ci-MPa");
    if (o.mode == "rockmass") {
      if (!o.m_i) throw_input_error("", 0, "--mi", "required with --mode rockmass");
      const auto gsi_def = checked({*o.sigma_ci_MPa, *o.m_i, 50, o.D, o.C_m, o.C_s});
      fit = fit_gsi(data.points, *o.sigma_ci_MPa, gsi_def, def, o.file);
      const auto e = gsi_envelope(fit, *o.sigma_ci_MPa, gsi_def);
      out["gsi"] = value_err(e.gsi, e.gsi_std_err);
      out["m_b"] = value_err(e.hb.m_b, e.m_b_std_err);
      out["s"] = value_err(e.hb.s, e.s_std_err);
      out["a"] = value_err(e.hb.a, e.a_std_err);
      out["held"] = "sigma_ci and m_i given; m_b, s, a follow GSI";
      text = fmt::format("  GSI          {:.6g} ± {:.3g}\n  m_b          {:.6g}\n  s            {:.6g}\n  a            {:.6g}\n",
                         e.gsi, e.gsi_std_err, e.hb.m_b, e.hb.s, e.hb.a);
    } else {
      require_range(o.a, 1e-6, 1, "--a");
      fit = fit_m_b_s(data.points, *o.sigma_ci_MPa, o.a, def, o.file);
      out["m_b"] = value_err(fit.value("m_b"), fit.error("m_b"));
      out["s"] = value_err(fit.value("s"), fit.error("s"));
      out["a"] = value_err(o.a, fitting::kNaN);
      out["held"] = "sigma_ci and a given; m_b and s free";
      text = fmt::format("  m_b          {:.6g} ± {:.3g}\n  s            {:.6g} ± {:.3g}\n  a            {} (held)\n",
                         fit.value("m_b"), fit.error("m_b"), fit.value("s"), fit.error("s"), o.a);
    }
  } else {
    GBMLAB_ASSERT(false, "--mode is checked by the parser");
  }
  if (!fit.converged) throw NumericalFailure(fmt::format("{}: the fit did not converge: {}", o.file, fit.message));
  // A fit whose data do not fix every parameter has no standard error: not a result to report.
  for (std::size_t k = 0; k < fit.names.size(); ++k)
    if (!std::isfinite(fit.std_err[k]))
      throw NumericalFailure(fmt::format("{}: the data do not determine {} (no finite standard error: {}); give more "
                                         "distinct confinements",
                                         o.file, fit.names[k], fit.message));
  out["n"] = fit.n;
  out["rms_MPa"] = number_or_null(fit.rms);
  out["r2"] = number_or_null(fit.r2);
  out["converged"] = fit.converged;
  out["message"] = fit.message;
  out["true_triaxial_rows_excluded"] = data.true_triaxial_excluded;
  if (o.as_json) {
    print(gbmlab::json_text(out));
  } else {
    print(fmt::format("Hoek-Brown fit ({}) to {}: n = {}, least squares on sigma1, loss {}\n{}"
                      "  rms          {:.4g} MPa\n  r2           {:.6g}\n  converged    {}{}",
                      o.mode, o.file, fit.n, o.loss.loss, text, fit.rms, fit.r2, fit.converged ? "yes" : "no",
                      data.true_triaxial_excluded && o.criterion != "zhang-zhu"
                          ? fmt::format("\n  ({} true-triaxial rows with sigma2 != sigma3 were set aside)",
                                        data.true_triaxial_excluded)
                          : std::string()));
  }


}

// ---------------------------------------------------------------- gsi back
struct BackOptions {
  GsiOptions gsi;
  double ucs_MPa = 0;
  bool as_json = false;
};

void run_back(const BackOptions& o) {
  auto def = checked(o.gsi);
  require_positive(o.ucs_MPa, "--ucs-MPa");
  const auto back = equivalent_gsi(o.gsi.sigma_ci_MPa, o.ucs_MPa, def);
  if (!back.converged)
    throw NumericalFailure(fmt::format("--ucs-MPa {}: {}", o.ucs_MPa, back.message));
  if (o.as_json) {
    print(gbmlab::json_text(json{{"gsi", back.gsi},
               {"m_b", back.hb.m_b},
               {"s", back.hb.s},
               {"a", back.hb.a},
               {"ucs_ratio", o.ucs_MPa / o.gsi.sigma_ci_MPa},
               {"C_m", C_m_of(def)},
               {"C_s", C_s_of(def)},
               {"held", "m_b, s and a all follow GSI"}}));
    return;
  }
  print(fmt::format("Equivalent GSI for a rock-mass UCS of {} MPa (ratio {:.4g} to sigma_ci = {} MPa):\n"
                    "  GSI          {:.6g}\n  m_b          {:.6g}\n  s            {:.6g}\n  a            {:.6g}",
                    o.ucs_MPa, o.ucs_MPa / o.gsi.sigma_ci_MPa, o.gsi.sigma_ci_MPa, back.gsi, back.hb.m_b, back.hb.s,
                    back.hb.a));
}

}  // namespace

void add_hb_commands(CLI::App& app) {
  auto* hb = app.add_subcommand("hb", "Hoek-Brown envelopes: parameters and fits");
  hb->require_subcommand(1);

  auto params = std::make_shared<ParamsOptions>();
  auto* p = hb->add_subcommand("params", "Rock-mass parameters from sigma_ci, m_i, GSI and D");
  require_options(p, add_gsi_options(p, params->gsi, true));
  p->add_option("--ei-GPa", params->E_i_GPa, "intact modulus E_i [GPa]: E_rm by the generalized relation");
  auto* s3 = p->add_option("--sigma3-max-MPa", params->sigma3_max_MPa,
                           "upper sigma3 of the equivalent Mohr-Coulomb fit [MPa] (default sigma_ci/4)");
  auto* tun = p->add_option("--tunnel-depth-m", params->tunnel_depth_m, "sigma3_max from the tunnel relation at this depth [m]");
  auto* slo = p->add_option("--slope-height-m", params->slope_height_m, "sigma3_max from the slope relation for this height [m]");
  s3->excludes(tun)->excludes(slo);
  tun->excludes(slo);
  p->add_option("--unit-weight-MN-m3", params->unit_weight_MN_m3, "rock-mass unit weight for those relations [MN/m^3]")
      ->capture_default_str();
  p->add_flag("--json", params->as_json, "print JSON");
  p->footer("Example: gbmlab hb params --sigma-ci-MPa 74 --mi 6.6 --gsi 75 --json");
  p->callback([params] { run_params(*params); });

  auto fit = std::make_shared<FitOptions>();
  auto* f = hb->add_subcommand("fit", "Fit a Hoek-Brown envelope to peak-strength data (least squares on sigma1)");
  f->add_option("DATA.csv", fit->file, "lab CSV with sigma3_MPa, sigma1_MPa (tension rows: sigma3 = -sigma_t, sigma1 = 0)")
      ->required()
      ->check(CLI::ExistingFile);
  f->add_option("--mode", fit->mode,
                "intact: sigma_ci, m_i free (s = 1, a = 0.5); rockmass: GSI free, sigma_ci and m_i given; "
                "mb-s: m_b and s free, sigma_ci and a given")
      ->check(CLI::IsMember({"intact", "rockmass", "mb-s"}))
      ->capture_default_str();
  add_renamed_option(f, "--sigma-ci-MPa", "--sigma-ci", fit->sigma_ci_MPa, "intact UCS sigma_ci [MPa] (rockmass, mb-s)");
  f->add_option("--mi", fit->m_i, "intact m_i (rockmass)");
  f->add_option("--D", fit->D, "disturbance factor (rockmass)");
  f->add_option("--Cm", fit->C_m, "C_m (rockmass; default 28 - 14 D)");
  f->add_option("--Cs", fit->C_s, "C_s (rockmass; default 9 - 3 D)");
  f->add_option("--a", fit->a, "exponent a (mb-s)")->capture_default_str();
  f->add_option("--tension", fit->tension,
                "include | exclude tension rows (sigma3 = -sigma_t, sigma1 = 0) from the fit")
      ->check(CLI::IsMember({"include", "exclude"}))
      ->capture_default_str();
  add_loss_options(f, fit->loss, "for the fit");
  f->add_option("--criterion", fit->criterion,
                "hoek-brown (conventional rows; true-triaxial rows set aside) or zhang-zhu (3D Hoek-Brown, Zhang & Zhu 2007: "
                "every row, sigma2 included; --mode intact)")
      ->check(CLI::IsMember({"hoek-brown", "zhang-zhu"}))
      ->capture_default_str();
  f->add_flag("--json", fit->as_json, "print JSON");
  f->footer("The objective is least squares on sigma1 at the measured sigma3.\n"
            "Example: gbmlab hb fit data/lab/zigong_sandstone.csv --loss huber --json");
  f->callback([fit] { run_fit(*fit); });

  auto* gsi = app.add_subcommand("gsi", "GSI back-analysis");
  gsi->require_subcommand(1);
  auto back = std::make_shared<BackOptions>();
  auto* b = gsi->add_subcommand("back", "Equivalent GSI whose rock-mass UCS sigma_ci s^a matches a measured UCS");
  require_options(b, add_gsi_options(b, back->gsi, false));
  b->add_option("--ucs-MPa", back->ucs_MPa, "measured rock-mass (damaged) UCS [MPa]")->required();
  b->add_flag("--json", back->as_json, "print JSON");
  b->footer("Example: gbmlab gsi back --sigma-ci-MPa 74 --mi 6.6 --ucs-MPa 18.5 --json");
  b->callback([back] { run_back(*back); });
}

}  // namespace gbmlab::app
