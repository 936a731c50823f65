// avfed-stabder: trims the nonlinear CH-47B tandem-rotor model on the STABDER grid, computes the
// quasi-static derivatives and writes (or checks) the committed table.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/model_config/common.hpp"
#include "avfed/model_config/helicopter_config.hpp"
#include "avfed/models/helicopter/stabder_table.hpp"
#include "avfed/stabder/report.hpp"
#include "avfed/stabder/trim.hpp"

namespace mh = avfed::models::helicopter;
namespace st = avfed::stabder;
namespace mc = avfed::model_config;

int main(int argc, char** argv) {
  CLI::App app{"avfed-stabder: CH-47B trim-and-linearize tool for the STABDER table (NASA TM X-3491)"};
  std::string params = std::string(AVFED_SOURCE_DIR) + "/models/helicopter/data/ch47b.toml";
  std::string table = std::string(AVFED_SOURCE_DIR) + "/models/helicopter/data/stabder_table.toml";
  bool check = false, write = false, summary = false, trim_only = false;
  double trim_kt = 0, trim_descent = 0, step_scale = 1;
  app.add_option("--params", params, "parameter file (TOML)");
  app.add_option("--table", table, "table file to write or check");
  app.add_flag("--check", check, "regenerate and exit 0 only if equal to the committed table within tolerance");
  app.add_flag("--write", write, "regenerate and write the table");
  app.add_flag("--summary", summary, "print residuals, fit quality and eigenvalues");
  auto* trim_opt = app.add_option("--trim-kt", trim_kt, "trim one point at this airspeed (kt) and print it");
  app.add_option("--trim-descent", trim_descent, "descent rate for --trim-kt (m/s, positive down)");
  app.add_option("--step-scale", step_scale, "scale of the finite-difference steps for --trim-kt");
  CLI11_PARSE(app, argc, argv);
  trim_only = trim_opt->count() > 0;
  try {
    const auto pf = avfed::fedkit::LoadConfigFile(params);
    const st::TandemModel model(st::TandemParameters::FromFile(pf));
    if (trim_only) {
      const auto r = st::Trim(model, {trim_kt * st::kKnot, trim_descent});
      std::printf("converged %d iterations %d pitch %.4f deg roll %.4f deg heading %.4f deg\n", r.converged,
                  r.iterations, r.pitch * 180 / M_PI, r.roll * 180 / M_PI, r.heading * 180 / M_PI);
      std::printf("sticks B %.5f C %.5f S %.5f R %.5f m\n", r.sticks.longitudinal, r.sticks.collective,
                  r.sticks.lateral, r.sticks.directional);
      std::printf("residual force %.3g N moment %.3g N m\n", r.residual_force_n.cwiseAbs().maxCoeff(),
                  r.residual_moment_nm.cwiseAbs().maxCoeff());
      for (int j = 0; j < 2; ++j) {
        const auto& rr = r.loads.rotor[j];
        std::printf("rotor %d: T %.0f N P %.0f kW vi %.2f m/s k %.3f a0 %.3f bc %.4f bs %.4f mu %.3f vrs %.3f\n", j,
                    rr.thrust_n, rr.power_w / 1000, rr.induced_velocity_mps, rr.interference_ratio, rr.coning,
                    rr.flap_cos, rr.flap_sin, rr.advance_ratio, rr.vrs_factor);
      }
      const auto D = st::Linearize(model, r, step_scale);
      std::cout << "derivatives (rows X/m Y/m Z/m L/Ixx M/Iyy N/Izz; cols u v w p q r dB dC dS dR):\n" << D << "\n";
      return r.converged ? 0 : 1;
    }
    // The h/2 step check (A2) only feeds the diagnostics section, which --check does not compare.
    const bool step_check = write || summary || !check;
    st::Table t = st::BuildTable(model, mc::ParameterNumbers(pf, "stabder.airspeeds_kt"),
                                 mc::ParameterNumbers(pf, "stabder.descent_rates"), step_check);
    t.parameter_file = "models/helicopter/data/ch47b.toml";
    t.parameter_hash = mc::FileHash(params);
    const std::string text = st::WriteTable(t);
    if (summary || (!check && !write)) std::cout << st::Summarize(model, t);
    if (write) {
      std::ofstream out(table);
      out << text;
      if (!out) throw std::runtime_error("cannot write " + table);
      std::cout << "wrote " << table << "\n";
    }
    if (check) {
      const auto fresh = mc::ReadStabderTable(avfed::fedkit::ParseConfigText(text, "regenerated"));
      const auto committed = mc::ReadStabderTable(table);
      int bad = 0;
      if (fresh.ParameterHash() != committed.ParameterHash()) {
        std::cerr << "parameter hash differs: committed " << committed.ParameterHash() << ", parameter file "
                  << fresh.ParameterHash() << " (regenerate with --write)\n";
        ++bad;
      }
      if (fresh.AirspeedsKt() != committed.AirspeedsKt() || fresh.DescentRates() != committed.DescentRates()) {
        std::cerr << "grid differs\n";
        return 1;
      }
      double worst = 0;
      for (int i = 0; i < mh::kItemCount; ++i) {
        double lo = 1e300, hi = -1e300;
        const std::size_t nd = fresh.DescentRates().size(), nv = fresh.AirspeedsKt().size();
        for (std::size_t d = 0; d < nd; ++d)
          for (std::size_t v = 0; v < nv; ++v) {
            lo = std::min(lo, fresh.Raw(i, d, v));
            hi = std::max(hi, fresh.Raw(i, d, v));
          }
        const double tol = 1e-6 * (hi - lo) + 1e-9;
        for (std::size_t d = 0; d < nd; ++d) {
          for (std::size_t v = 0; v < nv; ++v) {
            const double diff = std::abs(fresh.Raw(i, d, v) - committed.Raw(i, d, v));
            worst = std::max(worst, diff / tol);
            if (!(diff <= tol)) {
              if (bad < 20)
                std::cerr << "item " << mh::ItemName(i) << " descent " << d << " airspeed " << v << ": committed "
                          << committed.Raw(i, d, v) << " regenerated " << fresh.Raw(i, d, v) << "\n";
              ++bad;
            }
          }
        }
      }
      std::printf("check: %d mismatches; worst difference %.3g of tolerance; generation %.2f s\n", bad, worst,
                  t.generation_seconds);
      return bad == 0 ? 0 : 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "avfed-stabder: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
