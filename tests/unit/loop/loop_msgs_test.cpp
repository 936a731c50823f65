// Model outputs -> IDL samples and back, field by field.
#include <gtest/gtest.h>

#include "avfed/models/loop_msgs.hpp"

using namespace avfed::models;

TEST(LoopMsgs, GuidanceToControlInputsRoundTrip) {
  guidance::GuidanceOutput g;
  g.velocity_error_body_mps = {1.0, -2.0, 0.5};
  g.bank_rad = 0.1;
  g.heading_rad = 1.2;
  g.turn_rate_radps = 0.03;
  g.airspeed_mps = 25.0;
  g.climb_rate_mps = -1.5;
  g.leg_index = 2;
  g.phase = guidance::Phase::kSpiral;
  g.source = {guidance::Source::kPilot, guidance::Source::kAtc, guidance::Source::kAuto, guidance::Source::kAuto};
  const avfed::msg::Stamp st{42, 3, 7};
  const auto m = msgs::ToMsg(g, st);
  EXPECT_EQ(m.header.instant, 42);
  EXPECT_EQ(m.leg_index, 2);
  EXPECT_EQ(m.phase, 1);
  EXPECT_EQ(m.command_source[0], 2);
  EXPECT_EQ(m.command_source[1], 1);
  control::ControlInputs in;
  msgs::FromMsg(m, in);
  EXPECT_EQ(in.velocity_error_body_mps[1], -2.0);
  EXPECT_EQ(in.heading_cmd_rad, 1.2);
  EXPECT_EQ(in.schedule_airspeed_mps, 25.0);
  EXPECT_EQ(in.schedule_descent_rate_mps, 1.5);
}

TEST(LoopMsgs, OverrideRoundTrip) {
  guidance::Override o;
  o.track_set = true;
  o.track_rad = 0.5;
  o.climb_rate_set = true;
  o.climb_rate_mps = -1.0;
  const auto m = msgs::ToMsg(o, 2, {5, 1, 0});
  EXPECT_EQ(m.source, 2);
  guidance::Override back;
  msgs::FromMsg(m, back);
  EXPECT_TRUE(back.track_set);
  EXPECT_FALSE(back.groundspeed_set);
  EXPECT_EQ(back.track_rad, 0.5);
  EXPECT_EQ(back.climb_rate_mps, -1.0);
}

TEST(LoopMsgs, StickPilotEstimatorCockpit) {
  control::ControlOutput c;
  c.stick_m = {0.01, 0.02, 0.03, 0.04};
  const auto s = msgs::ToMsg(c, {1, 2, 3});
  EXPECT_EQ(s.collective_m, 0.02);
  EXPECT_EQ(s.directional_m, 0.04);
  EXPECT_TRUE(s.valid);
  pilot::PilotOutput p;
  p.displacement_m = {0.0, 0.01, 0.0, 0.0};
  p.engaged = {false, true, false, false};
  p.source = pilot::PilotSource::kScript;
  const auto pm = msgs::ToMsg(p, {});
  EXPECT_EQ(pm.source, 1);
  control::PilotInput pi;
  msgs::FromMsg(pm, pi);
  EXPECT_TRUE(pi.engaged[1]);
  EXPECT_EQ(pi.displacement_m[1], 0.01);
  estimator::EstimatorOutput e;
  e.model = estimator::EstimatorModel::kKalman;
  e.lat_rad = 0.7;
  e.wind_ned_mps = {1, 2, 3};
  e.covariance_diagonal[14] = 4e-4;
  const auto em = msgs::ToMsg(e, {});
  EXPECT_EQ(em.model_id, 3);
  EXPECT_EQ(em.covariance_diagonal[14], 4e-4);
  guidance::GuidanceInputs gi;
  msgs::FromMsg(em, gi);
  EXPECT_EQ(gi.lat_rad, 0.7);
  EXPECT_EQ(gi.wind_ned_mps[2], 3.0);
  cockpit::CockpitOutput k;
  k.ball_bank_rad = 0.01;
  EXPECT_EQ(msgs::ToMsg(k, {}).ball_bank_rad, 0.01);
}

#include "avfed/models/loop_print.hpp"

TEST(LoopPrint, SiAndUsUnits) {
  guidance::GuidanceOutput g;
  g.groundspeed_mps = 30.48;
  g.altitude_down_m = -426.72;
  const std::string si = print::Guidance(g, 10.0, print::Units::kSI);
  const std::string us = print::Guidance(g, 10.0, print::Units::kUS);
  EXPECT_NE(si.find("30.480 m/s"), std::string::npos) << si;
  EXPECT_NE(us.find("100.000 ft/s"), std::string::npos) << us;
  EXPECT_NE(us.find("-1400.000 ft"), std::string::npos) << us;
  guidance::GuidanceConfig c;
  c.waypoints = {{0.7, -1.29, -426.7, 30.48}, {0.7, -1.2895, -335.3, 24.38}};
  const std::string t = print::Trajectory(c, print::Units::kSI);
  EXPECT_NE(t.find("WAYPOINT  2"), std::string::npos) << t;
  control::ControlOutput o;
  o.stick_m = {0.0254, 0, 0, 0};
  EXPECT_NE(print::Controller(o, 0, print::Units::kUS).find("1.0000"), std::string::npos);
}
