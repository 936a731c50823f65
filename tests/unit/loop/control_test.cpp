// Control computer: the LQI velocity law on the STABDER linear model. Closed-loop modes over the
// whole table (damping, bandwidth) and step responses of the linear model with the rotor
// flapping lag (memo fig. 3: second order, zeta 0.6, wn 24 rad/s) in the loop.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>

#include "avfed/model_config/control_config.hpp"
#include "avfed/model_config/helicopter_config.hpp"
#include "avfed/models/control.hpp"
#include "config_text.hpp"
#include "avfed/models/sensor_errors.hpp"

using namespace avfed::models;
using namespace avfed::models::control;

namespace {
std::string TablePath() {
  const char* src = std::getenv("AVFED_SOURCE_DIR");
  return std::string(src ? src : ".") + "/models/helicopter/data/stabder_table.toml";
}
std::shared_ptr<const avfed::models::helicopter::StabderTable> Table() {
  static const auto table = std::make_shared<const avfed::models::helicopter::StabderTable>(
      avfed::model_config::ReadStabderTable(TablePath()));
  return table;
}
const ControlComputer& Computer() {
  static const ControlComputer cc = [] {
    ControlConfig c;
    c.table = Table();
    return ControlComputer(c);
  }();
  return cc;
}
constexpr double kKt = 1852.0 / 3600.0;

struct Modes {
  double min_damping = 1e9, slowest = 1e9, fastest = 0;
};
Modes ClosedLoopModes(const ControlComputer& cc, double v, double d) {
  const helicopter::StabderPoint p = cc.table().Evaluate(v, d);
  const double dt = 1.0 / cc.config().rate_hz;
  MatrixZ ad;
  MatrixZ4 bd;
  DiscreteDesignModel(Linearize(p, cc.config().inertia, cc.config().coupled), dt, ad, bd);
  const MatrixZ acl = ad - bd * cc.ScheduledGain(v, d);
  Eigen::EigenSolver<MatrixZ> es(acl);
  Modes m;
  for (int i = 0; i < kNz; ++i) {
    const std::complex<double> s = std::log(es.eigenvalues()(i)) / dt;
    const double wn = std::abs(s);
    m.min_damping = std::min(m.min_damping, -s.real() / wn);
    m.slowest = std::min(m.slowest, wn);
    m.fastest = std::max(m.fastest, wn);
  }
  return m;
}

// Linear model + rotor flapping lag per channel, driven by ControlComputer::Step.
struct StepResult {
  double overshoot = 0, rise_s = -1, settle_s = -1, final = 0, peak_stick = 0;
};
StepResult StepResponse(double v, double d, int channel, double amplitude, double seconds = 40.0, double ramp_s = 0.0) {
  const ControlComputer& cc = Computer();
  const helicopter::StabderPoint p = cc.table().Evaluate(v, d);
  const LinearModel m = Linearize(p, cc.config().inertia, cc.config().coupled);
  constexpr int n = 9 + 8;
  Eigen::Matrix<double, n + 4, n + 4> big = Eigen::Matrix<double, n + 4, n + 4>::Zero();
  big.block<9, 9>(0, 0) = m.a;
  const double wn = 24.0, z = 0.6;
  for (int c = 0; c < 4; ++c) {
    const int y = 9 + 2 * c;  // flapping-equivalent stick and its rate
    big.block<9, 1>(0, y) = m.b.col(c);
    big(y, y + 1) = 1.0;
    big(y + 1, y) = -wn * wn;
    big(y + 1, y + 1) = -2.0 * z * wn;
    big(y + 1, n + c) = wn * wn;
  }
  const double dt = 1.0 / 32.0;
  const Eigen::Matrix<double, n + 4, n + 4> e = (big * dt).exp();
  const Eigen::Matrix<double, n, n> ad = e.block<n, n>(0, 0);
  const Eigen::Matrix<double, n, 4> bd = e.block<n, 4>(0, n);
  Eigen::Matrix<double, n, 1> x = Eigen::Matrix<double, n, 1>::Zero();
  ControlState s = cc.InitialState();
  StepResult r;
  const long steps = static_cast<long>(seconds * 32);
  std::vector<double> y(steps);
  for (long k = 0; k < steps; ++k) {
    ControlInputs in;
    in.roll_rad = p.roll + x(6);
    in.pitch_rad = p.pitch + x(7);
    in.yaw_rad = x(8);
    for (int i = 0; i < 3; ++i) in.rates_radps[i] = x(3 + i);
    for (int i = 0; i < 3; ++i) in.velocity_error_body_mps[i] = -x(i);
    const double cmd = ramp_s > 0.0 ? amplitude * std::min(1.0, k * dt / ramp_s) : amplitude;
    if (channel < 3) in.velocity_error_body_mps[channel] += cmd;
    if (channel == 3) in.heading_cmd_rad = cmd;
    in.schedule_airspeed_mps = v;
    in.schedule_descent_rate_mps = d;
    const ControlOutput o = cc.Step(in, k * dt, dt, s);
    Eigen::Vector4d u;
    for (int i = 0; i < 4; ++i) {
      u(i) = o.stick_m[i] - p.sticks[i];
      r.peak_stick = std::max(r.peak_stick, std::fabs(u(i)));
    }
    y[k] = (channel < 3 ? x(channel) : x(8)) / amplitude;
    x = ad * x + bd * u;
  }
  double peak = 0;
  for (long k = 0; k < steps; ++k) {
    peak = std::max(peak, y[k]);
    if (r.rise_s < 0 && y[k] >= 0.9) r.rise_s = k * dt;
  }
  for (long k = steps - 1; k >= 0; --k)
    if (std::fabs(y[k] - 1.0) > 0.05) {
      r.settle_s = (k + 1) * dt;
      break;
    }
  r.final = y[steps - 1];
  r.overshoot = std::max(0.0, peak - 1.0);
  return r;
}
}  // namespace

// Documented requirement (models/LOOP.md): every closed-loop mode of the design model has damping
// ratio >= 0.5 and natural frequency >= 0.25 rad/s across the whole table (airspeed -40..160 kt,
// descent rate +-10.16 m/s), at and between the grid points.
TEST(Control, ClosedLoopModesMeetDampingAndBandwidthOverTheTable) {
  const ControlComputer& cc = Computer();
  double min_damping = 1e9, slowest = 1e9;
  for (double d : cc.schedule().descent_rates_mps)
    for (double v : cc.schedule().airspeeds_mps) {
      const Modes m = ClosedLoopModes(cc, v, d);
      min_damping = std::min(min_damping, m.min_damping);
      slowest = std::min(slowest, m.slowest);
    }
  // Between grid points (scheduled, interpolated gains).
  for (double v : {10.0, 30.0, 50.0, 70.0, 90.0, 110.0, 130.0, 150.0})
    for (double d : {-3.8, 1.2, 6.3}) {
      const Modes m = ClosedLoopModes(cc, v * kKt, d);
      min_damping = std::min(min_damping, m.min_damping);
      slowest = std::min(slowest, m.slowest);
    }
  std::printf("closed loop over the table: min damping %.3f, slowest mode %.3f rad/s\n", min_damping, slowest);
  EXPECT_GE(min_damping, 0.5);
  EXPECT_GE(slowest, 0.25);
}

TEST(Control, CoupledDesignMeetsTheSameRequirement) {
  ControlConfig c;
  c.table = Table();
  c.coupled = true;  // memo eq. 15 coupling blocks in the design and check model
  const ControlComputer cc(c);
  double min_damping = 1e9, slowest = 1e9;
  for (double d : cc.schedule().descent_rates_mps)
    for (double v : cc.schedule().airspeeds_mps) {
      const Modes m = ClosedLoopModes(cc, v, d);
      min_damping = std::min(min_damping, m.min_damping);
      slowest = std::min(slowest, m.slowest);
    }
  std::printf("coupled design over the table: min damping %.3f, slowest mode %.3f rad/s\n", min_damping, slowest);
  EXPECT_GE(min_damping, 0.5);
  EXPECT_GE(slowest, 0.25);
}

// Documented step-response requirements (linear model with the rotor lag, 0..140 kt):
//   u, v: 90 % rise <= 5 s, overshoot <= 35 % (the integral action's zero; guidance never steps
//         the speed: with its 0.3 m/s^2 ramp of 3 m/s the overshoot is <= 20 % of the change),
//   w:    90 % rise <= 1.5 s, overshoot <= 5 %,
//   psi:  90 % rise <= 10 s, overshoot <= 5 %;  5 % settling <= 12 s; no steady-state error;
//   peak stick displacement <= 0.05 m for a 1 m/s or 0.1 rad step (throw +-0.127 m).
TEST(Control, StepResponsesOnTheLinearModelWithRotorLag) {
  const char* names[4] = {"u", "w", "v", "psi"};
  const int channels[4] = {0, 2, 1, 3};
  const double amplitude[4] = {1.0, 1.0, 1.0, 0.1};
  const double rise_max[4] = {5.0, 1.5, 5.0, 10.0};
  const double overshoot_max[4] = {0.35, 0.05, 0.35, 0.05};
  for (double vkt : {0.0, 40.0, 60.0, 100.0, 140.0})
    for (int c = 0; c < 4; ++c) {
      const StepResult r = StepResponse(vkt * kKt, 0.0, channels[c], amplitude[c]);
      std::printf(
          "%5.0f kt step %-3s: rise(90%%) %.2f s  overshoot %.1f%%  settle(5%%) %.2f s  final %.4f  peak stick %.4f "
          "m\n",
          vkt, names[c], r.rise_s, 100 * r.overshoot, r.settle_s, r.final, r.peak_stick);
      EXPECT_GT(r.rise_s, 0.0) << vkt << " kt " << names[c];
      EXPECT_LE(r.rise_s, rise_max[c]) << vkt << " kt " << names[c];
      EXPECT_LE(r.overshoot, overshoot_max[c]) << vkt << " kt " << names[c];
      EXPECT_LE(r.settle_s, 12.0) << vkt << " kt " << names[c];
      EXPECT_NEAR(r.final, 1.0, 0.01) << vkt << " kt " << names[c];
      EXPECT_LE(r.peak_stick, 0.05) << vkt << " kt " << names[c];
    }
  // The guidance's speed change: 3 m/s at 0.3 m/s^2.
  for (double vkt : {0.0, 60.0, 140.0}) {
    const StepResult r = StepResponse(vkt * kKt, 0.0, 0, 3.0, 60.0, 10.0);
    std::printf("%5.0f kt ramp u 3 m/s at 0.3 m/s^2: overshoot %.1f%%  final %.4f\n", vkt, 100 * r.overshoot, r.final);
    EXPECT_LE(r.overshoot, 0.20);
    EXPECT_NEAR(r.final, 1.0, 0.01);
  }
}

TEST(Control, PilotEngagedChannelPassesThroughTrimPlusDisplacement) {
  const ControlComputer& cc = Computer();
  ControlState s = cc.InitialState();
  ControlInputs in;
  in.schedule_airspeed_mps = 30.0;
  in.velocity_error_body_mps = {1.0, 0.0, 0.0};
  in.pilot.engaged[1] = true;
  in.pilot.displacement_m[1] = 0.01;
  in.pilot.displacement_m[3] = 0.002;
  const ControlOutput o = cc.Step(in, 0.0, 1.0 / 32, s);
  EXPECT_DOUBLE_EQ(o.stick_m[1], o.trim_stick_m[1] + 0.01);
  EXPECT_NE(o.stick_m[0], o.trim_stick_m[0]);
  EXPECT_DOUBLE_EQ(s.integral_m[0], 0.0);  // integrators hold while the pilot has a channel
  ControlInputs auto_in = in;
  auto_in.pilot = {};
  ControlState s2 = cc.InitialState();
  const ControlOutput o2 = cc.Step(auto_in, 0.0, 1.0 / 32, s2);
  EXPECT_NEAR(o.stick_m[3], o2.stick_m[3] + 0.002, 1e-15);  // added to the automatic command
}

TEST(Control, BadInputNamesTheKey) {
  auto expect_key = [](const std::string& text, const std::string& key) {
    try {
      (void)avfed::test::ReadChecked(text, "control", [](const avfed::fedkit::Config& c) {
        return avfed::model_config::ReadControlConfig(c, "");
      });
      ADD_FAILURE() << key;
    } catch (const avfed::fedkit::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_key("[control]\nmodel='pid'\ntable='x'\n", "control.model");
  expect_key("[control]\n", "control.table");
  expect_key("[control]\ntable='x'\nrate_hz=0\n", "control.rate_hz");
  expect_key("[control]\ntable='/nonexistent/table.toml'\n", "control.table");
  expect_key("[control]\ntable='/nonexistent/table.toml'\n", "/nonexistent/table.toml");
  ControlConfig c;  // no table
  EXPECT_THROW(ControlComputer{c}, ConfigError);
}
