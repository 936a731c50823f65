// Onboard sensors: perfect = input exactly, heading and terrain relations, error statistics,
// configuration errors.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numbers>
#include <vector>

#include "avfed/models/onboard_sensors.hpp"
#include "avfed/model_config/onboard_sensors_config.hpp"
#include "config_text.hpp"
#include "stats.hpp"

using namespace avfed::models;
using namespace avfed::models::sensors;
namespace mc = avfed::model_config;
using avfed::fedkit::ScenarioError;
using avfed::test::ReadChecked;
using avfed::testing::MeanTol;
using avfed::testing::MomentsOf;
using avfed::testing::SigmaTol;

TEST(OnboardSensors, PerfectModelsReturnTheirInputs) {
  const RandomContext rc{1, "sensors"};
  AirDataSensor ad(AirDataConfig{}, rc);
  GroundspeedSensor gs(GroundspeedConfig{}, rc);
  HeadingReferenceSensor hr(HeadingConfig{}, rc);
  AbsoluteAltitudeSensor aa(AbsoluteAltitudeConfig{}, rc);
  auto sad = ad.InitialState();
  auto sgs = gs.InitialState();
  auto shr = hr.InitialState();
  auto saa = aa.InitialState();
  for (int i = 0; i < 500; ++i) {
    const double x = 0.37 * i - 40.0;
    const AirDataInputs a{x, -0.5 * x, 0.1 * x, -426.7 + x, 0.01 * x, -0.002 * x};
    const auto o = ad.Step(a, i, 1, sad);
    EXPECT_EQ(o.u_mps, a.u_mps);
    EXPECT_EQ(o.v_mps, a.v_mps);
    EXPECT_EQ(o.w_mps, a.w_mps);
    EXPECT_EQ(o.baro_z_m, a.z_m);
    EXPECT_EQ(o.alpha_rad, a.alpha_rad);
    EXPECT_EQ(o.beta_rad, a.beta_rad);
    const GroundspeedInputs g{x, 2 * x, -0.1 * x};
    const auto og = gs.Step(g, i, 1, sgs);
    EXPECT_EQ(og.north_mps, g.north_mps);
    EXPECT_EQ(og.east_mps, g.east_mps);
    EXPECT_EQ(og.down_mps, g.down_mps);
    EXPECT_EQ(hr.Step({x, 30.0}, i, 1, shr).track_rad, std::atan2(30.0, x));
    EXPECT_EQ(aa.Step({-426.7 + x, 0.0}, i, 1, saa).z_above_terrain_m, -426.7 + x);
  }
  // Ground track quadrants (memo eq. (3)); absolute altitude over 100 m terrain.
  EXPECT_DOUBLE_EQ(hr.Step({1, 1}, 0, 1, shr).track_rad, std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(hr.Step({-1, 1}, 0, 1, shr).track_rad, 3 * std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(hr.Step({0, -1}, 0, 1, shr).track_rad, -std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(aa.Step({-400.0, 100.0}, 0, 1, saa).z_above_terrain_m, -300.0);
}

TEST(OnboardSensors, ZeroSigmaErrorModelsAreBitIdenticalToPerfect) {
  GroundspeedConfig c;
  c.errors.model = ErrorModel::kError;
  GroundspeedSensor gs(c, {9, "gs"});
  auto s = gs.InitialState();
  for (double v : {-0.0, 0.0, 1e-300, 12.5}) {
    const auto o = gs.Step({v, v, v}, 0, 1, s);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(o.north_mps), std::bit_cast<std::uint64_t>(v));
  }
}

TEST(OnboardSensors, ErrorStatisticsFrom1e5Samples) {
  GroundspeedConfig c;
  c.errors.model = ErrorModel::kError;
  c.errors.bias_sigma = {0, 0, 0.2};
  c.errors.noise_sigma = {0.1, 0.3, 0.05};
  c.errors.scale_sigma_pct = {1.0, 0, 0};
  GroundspeedSensor gs(c, {11, "doppler"});
  auto s = gs.InitialState();
  const double bias_d = s.bias[2], scale_n = s.scale[0];
  EXPECT_NE(bias_d, 0.0);
  EXPECT_NE(scale_n, 1.0);
  const std::size_t n = 100000;
  std::vector<double> en, ee, ed;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = 30.0 + std::sin(0.001 * static_cast<double>(i));
    const auto o = gs.Step({x, -x, 0.5}, 0, 1, s);
    en.push_back(o.north_mps - scale_n * x);
    ee.push_back(o.east_mps + x);
    ed.push_back(o.down_mps - 0.5);
  }
  const auto mn = MomentsOf(en), me = MomentsOf(ee), md = MomentsOf(ed);
  EXPECT_NEAR(mn.mean, 0.0, MeanTol(0.1, n));
  EXPECT_NEAR(mn.sigma, 0.1, SigmaTol(0.1, n));
  EXPECT_NEAR(me.sigma, 0.3, SigmaTol(0.3, n));
  EXPECT_NEAR(md.mean, bias_d, MeanTol(0.05, n));
  EXPECT_NEAR(md.sigma, 0.05, SigmaTol(0.05, n));
}

TEST(OnboardSensors, TomlConfigAndBadInput) {
  using avfed::fedkit::Config;
  const auto c = ReadChecked(R"(
    [sensors.air_data]
    enabled = true
    model = "error"
    noise_sigma = [0.1, 0.1, 0.1, 1.0, 0.001, 0.001]
  )",
                             "sensors.air_data", mc::ReadAirDataConfig);
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.errors.noise_sigma[3], 1.0);
  EXPECT_FALSE(ReadChecked("", "sensors.heading_reference", mc::ReadHeadingConfig).enabled);
  try {
    ReadChecked("[sensors.groundspeed]\nmodel = \"error\"\nbias_sigma = -1\n", "sensors.groundspeed",
                mc::ReadGroundspeedConfig);
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.groundspeed.bias_sigma"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.toml:3:"), std::string::npos) << e.what();  // file:line of the key
  }
  EXPECT_THROW(
      ReadChecked("[sensors.groundspeed]\nnoise_sigma = [1, 2]\n", "sensors.groundspeed", mc::ReadGroundspeedConfig),
      ScenarioError);
  EXPECT_THROW(ReadChecked("[sensors.groundspeed]\nnoise_sigm = 1\n", "sensors.groundspeed", mc::ReadGroundspeedConfig),
               ScenarioError);  // unknown key
}

TEST(OnboardSensors, SectionLoader) {
  const auto c = ReadChecked(R"(
      [sensors.groundspeed]
      enabled = true
      rate_hz = 8
      [sensors.absolute_altitude]
      model = "error"
      noise_sigma = 0.5)",
                             "sensors", mc::ReadOnboardSensorsSection);
  EXPECT_FALSE(c.air_data.enabled);
  EXPECT_TRUE(c.groundspeed.enabled);
  EXPECT_EQ(c.groundspeed.rate_hz, 8.0);
  EXPECT_EQ(c.absolute_altitude.errors.noise_sigma[0], 0.5);
  try {
    ReadChecked("[sensors.air_data]\nmodel = \"pitot\"", "sensors", mc::ReadOnboardSensorsSection);
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.air_data.model"), std::string::npos) << e.what();
  }
}
