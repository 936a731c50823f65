// avfed-control-gains: writes the gain schedule a scenario's control computer designs at start
// (the LQI gains at every STABDER grid point) with the settings its online step uses, as TOML.
// Equipment that stands in for the control computer loads this file instead of designing its
// gains itself, as the memo's flight computer was loaded with gains computed off-line; numbers
// are written with 17 significant digits, so every reader gets the same doubles back.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/fedkit/scenario.hpp"
#include "avfed/model_config/control_config.hpp"
#include "avfed/models/control.hpp"

namespace {

std::string Number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  // A TOML float, never an integer: "-0" would come back as +0.
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

template <typename Range>
std::string List(const Range& values) {
  std::string s = "[";
  for (const double v : values) s += (s.size() > 1 ? ", " : "") + Number(v);
  return s + "]";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace avfed;
  CLI::App app{"avfed-control-gains: the gain schedule of a scenario's control computer, as TOML"};
  std::string scenario_file, name = "control", output;
  app.add_option("--scenario", scenario_file, "scenario TOML file")->required();
  app.add_option("--name", name, "the control computer's federate (kind \"control\", or a hardware proxy replacing it)")
      ->capture_default_str();
  app.add_option("-o,--output", output, "write here instead of standard output");
  CLI11_PARSE(app, argc, argv);
  try {
    const fedkit::Scenario sc = fedkit::LoadScenario(scenario_file);
    const fedkit::FederateSpec* spec = sc.Find(name);
    if (!spec) throw std::runtime_error(sc.file + ": no federate named '" + name + "' in [federates]");
    // A hardware proxy's table carries the replaced module's own config under `model`.
    fedkit::Config config = *spec->config;
    std::string kind = spec->kind;
    if (kind == "hardware") {
      kind = spec->config->String("replaces");
      config = spec->config->Table("model");
    }
    if (kind != "control")
      throw std::runtime_error(sc.file + ": federate '" + name + "' is a '" + kind + "', not a control computer");
    const std::string default_table = config.Has("table") ? std::string() : fedkit::DataFile("helicopter/stabder_table.toml");
    const std::string table = std::filesystem::absolute(config.Path("table", default_table)).string();
    auto cfg = model_config::ReadControlConfig(config, default_table);
    cfg.rate_hz = spec->rate.ToDouble();
    const models::control::ControlComputer computer(cfg);
    const auto& s = computer.schedule();

    std::string out;
    out += "# Gain schedule of the control computer '" + name + "' of " + sc.file + ", written by avfed-control-gains.\n";
    out += "# LQI gains K (stick displacement = -K z) at every STABDER grid point, designed at rate_hz on the\n";
    out += "# table below. Each gain is 4 x 12, row-major: rows dB dC dS dR; columns u v w p q r phi theta psi\n";
    out += "# (errors) and the three integrals of the body velocity error. gains[d * len(airspeeds) + a].\n\n";
    out += "[design]\n";
    out += "table = \"" + table + "\"\n";
    out += "rate_hz = " + Number(cfg.rate_hz) + "\n";
    out += "coupled = " + std::string(cfg.coupled ? "true" : "false") + "\n";
    out += "inertia_kgm2 = " + List(std::array{cfg.inertia.ixx, cfg.inertia.iyy, cfg.inertia.izz, cfg.inertia.ixz}) +
           "  # ixx iyy izz ixz\n";
    out += "stick_limit_m = " + List(cfg.stick_limit_m) + "\n";
    out += "max_integral_abs_m = " + Number(cfg.max_integral_abs_m) + "\n\n";
    out += "[schedule]\n";
    out += "airspeeds_mps = " + List(s.airspeeds_mps) + "\n";
    out += "descent_rates_mps = " + List(s.descent_rates_mps) + "\n";
    out += "gains = [\n";
    for (const auto& k : s.gains) {
      std::vector<double> row_major;
      for (int r = 0; r < k.rows(); ++r)
        for (int c = 0; c < k.cols(); ++c) row_major.push_back(k(r, c));
      out += "  " + List(row_major) + ",\n";
    }
    out += "]\n";
    if (output.empty()) {
      std::fputs(out.c_str(), stdout);
    } else {
      std::ofstream f(output);
      if (!(f << out)) throw std::runtime_error("cannot write " + output);
    }
    return 0;
  } catch (const std::exception& e) {
    log::Error("avfed-control-gains", e.what());
    return 1;
  }
}
