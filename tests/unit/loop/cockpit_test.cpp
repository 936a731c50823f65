// Cockpit instruments (Whirlwind Summary Report 1, eqs. (49)-(56)) against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "avfed/model_config/cockpit_config.hpp"
#include "avfed/models/cockpit.hpp"
#include "config_text.hpp"
#include "avfed/models/sensor_errors.hpp"

using namespace avfed::models::cockpit;
constexpr double kD2r = std::numbers::pi / 180.0;

TEST(Cockpit, StandardDensityHandValues) {
  EXPECT_NEAR(StandardDensity(0.0), 1.225, 1e-12);
  // US Std. Atm. 1976 table: 1000 m 1.1117, 3000 m 0.90925 kg/m^3.
  EXPECT_NEAR(StandardDensity(1000.0), 1.1117, 2e-4);
  EXPECT_NEAR(StandardDensity(3000.0), 0.90925, 2e-4);
}

TEST(Cockpit, EachEquationAgainstHandComputedValues) {
  const Cockpit ck(CockpitConfig{});
  CockpitState s = ck.InitialState();
  CockpitInputs in;
  in.velocity_body_mps = {30.0, 1.0, 2.0};
  in.true_airspeed_mps = 40.0;
  in.height_m = 1000.0;
  in.pitch_rad = 5.0 * kD2r;
  in.roll_rad = 10.0 * kD2r;
  in.yaw_rad = -30.0 * kD2r;
  in.yaw_rate_radps = 0.05;
  in.specific_force_body_mps2 = {0.5, 0.3, -9.7};
  const CockpitOutput o = ck.Step(in, 0.0, 0.0, s);
  // (49) 40 sqrt(1.11166 / 1.225) = 38.1045
  EXPECT_NEAR(o.indicated_airspeed_mps, 38.1045, 2e-3);
  // (50) 30 sin5 - 1 cos5 sin10 - 2 cos5 cos10 = 2.614672 - 0.172987 - 1.962121 = 0.479564
  EXPECT_NEAR(o.rate_of_climb_mps, 0.479564, 2e-6);
  EXPECT_DOUBLE_EQ(o.altimeter_m, 1000.0);
  EXPECT_DOUBLE_EQ(o.pitch_bar_rad, 5.0 * kD2r);                            // (52)
  EXPECT_NEAR(o.horizon_bank_rad, std::asin(0.9961947 * 0.1736482), 1e-7);  // (53) 9.962 deg
  EXPECT_NEAR(o.horizon_bank_rad / kD2r, 9.9619, 1e-3);
  EXPECT_DOUBLE_EQ(o.rate_of_turn_radps, 0.05);            // (54)
  EXPECT_NEAR(o.ball_bank_rad / kD2r, 1.77155, 1e-4);      // (55) atan(0.3 / 9.7)
  EXPECT_NEAR(o.compass_heading_rad / kD2r, 330.0, 1e-9);  // (56) wrapped to [0, 360)
  // (51): a second step integrates the rate of climb (trapezoid).
  in.velocity_body_mps = {30.0, 1.0, 0.0};
  const CockpitOutput o2 = ck.Step(in, 0.5, 0.5, s);
  EXPECT_NEAR(o2.altimeter_m, 1000.0 + 0.25 * (o.rate_of_climb_mps + o2.rate_of_climb_mps), 1e-12);
}

TEST(Cockpit, BallCentredInCoordinatedTurn) {
  // Level coordinated turn at bank phi: the specific force is along body z only,
  // f = (0, 0, -g / cos phi); the ball is centred, the horizon shows the bank.
  const Cockpit ck(CockpitConfig{});
  CockpitState s = ck.InitialState();
  CockpitInputs in;
  const double phi = 25.0 * kD2r, v = 40.0, g = 9.80665;
  in.roll_rad = phi;
  in.velocity_body_mps = {v, 0.0, 0.0};
  in.specific_force_body_mps2 = {0.0, 0.0, -g / std::cos(phi)};
  in.yaw_rate_radps = g * std::tan(phi) / v;
  const CockpitOutput o = ck.Step(in, 0.0, 0.0, s);
  EXPECT_NEAR(o.ball_bank_rad, 0.0, 1e-15);
  EXPECT_NEAR(o.horizon_bank_rad, phi, 1e-12);
  EXPECT_NEAR(o.rate_of_climb_mps, 0.0, 1e-12);
  EXPECT_NEAR(o.rate_of_turn_radps, 0.114323, 1e-6);  // g tan 25 deg / 40
}

TEST(Cockpit, BadInputNamesTheKey) {
  try {
    (void)avfed::test::ReadChecked("[cockpit]\nsea_level_density_kgpm3 = -1\n", "cockpit",
                                   avfed::model_config::ReadCockpitConfig);
    FAIL();
  } catch (const avfed::fedkit::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("cockpit.sea_level_density_kgpm3"), std::string::npos);
  }
  EXPECT_THROW(
      (void)avfed::test::ReadChecked("[cockpit]\nairspeed = 1\n", "cockpit", avfed::model_config::ReadCockpitConfig),
      avfed::fedkit::ScenarioError);
  CockpitConfig c;
  c.sea_level_density_kgpm3 = 0;
  EXPECT_THROW(Cockpit{c}, avfed::models::ConfigError);  // the model checks its plain struct too
}
