// The loop closed in one process on the helicopter model of the heli branch (the nonlinear
// kinematics with the STABDER derivatives and the actuator/rotor section): memo waypoints,
// initial errors and the shear's top wind, perfect estimator (model 1) and sensors,
// guidance pair 1 and the LQI control computer at 32 Hz. Checks that the control law tracks
// the guidance commands on the model it was designed for, without stick saturation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "avfed/model_config/helicopter_config.hpp"
#include "avfed/models/cockpit.hpp"
#include "avfed/models/control.hpp"
#include "avfed/models/guidance.hpp"
#include "avfed/models/helicopter/helicopter.hpp"

using namespace avfed::models;
namespace mh = avfed::models::helicopter;

namespace {
std::string Src() {
  const char* s = std::getenv("AVFED_SOURCE_DIR");
  return s ? s : ".";
}
constexpr double kD2r = std::numbers::pi / 180.0;
}  // namespace

TEST(ClosedLoop, MemoWaypointsTrackedOnTheHelicopterModel) {
  const std::string params = Src() + "/models/helicopter/data/ch47b.toml";
  const std::string table = Src() + "/models/helicopter/data/stabder_table.toml";
  const mh::HelicopterModel heli = avfed::model_config::LoadHelicopterModel(params, table);
  guidance::GuidanceConfig gc;
  gc.waypoints = {{40.64 * kD2r, -74.067 * kD2r, -426.7, 30.48},
                  {40.64 * kD2r, -74.04 * kD2r, -335.3, 24.38},
                  {40.66 * kD2r, -74.025 * kD2r, -243.8, 19.8}};
  const guidance::Guidance guid(gc);
  control::ControlConfig cc;
  cc.table = std::make_shared<const mh::StabderTable>(avfed::model_config::ReadStabderTable(table));
  const control::ControlComputer ctl(cc);

  // Wind of the shear's top point (6.10 m/s from 235 deg; held above 304.8 m): air-mass velocity.
  const double from = 235.0 * kD2r, ws = 6.10;
  const Eigen::Vector3d wind(-ws * std::cos(from), -ws * std::sin(from), 0.0);
  mh::InitialConditions ic;
  ic.latitude = gc.waypoints[0].lat_rad;
  ic.longitude = gc.waypoints[0].lon_rad;
  ic.altitude_down = gc.waypoints[0].altitude_down_m;
  ic.groundspeed = gc.waypoints[0].velocity_mps;
  ic.ground_track = guidance::LegCourse(gc, 0);
  ic.along_track_error = -30.48;
  ic.altitude_error = 3.040;
  ic.groundspeed_error = 0.9144;
  const double dt = 1.0 / 32.0;
  mh::HelicopterState hs = heli.Initialize(ic, wind, 0.0);
  guidance::GuidanceState gs = guid.InitialState();
  control::ControlState cs = ctl.InitialState();
  mh::HelicopterInputs hin;
  hin.wind_ned = wind;
  mh::HelicopterOutputs y = heli.Observe(hs, hin, 0.0);
  double max_v_err = 0, max_z_err = 0, max_track_err = 0, max_stick = 0;
  const cockpit::Cockpit ck(cockpit::CockpitConfig{});
  cockpit::CockpitState cks = ck.InitialState();
  double max_ball = 0, max_bank_in_turn = 0;
  double leg_v_err = 0, leg_z_err = 0, leg_track_err = 0;  // steady legs: 20-85 s and 120-150 s
  double v_err_20 = 0, z_err_20 = 0;
  bool saturated = false;
  int legs = 0;
  const long steps = 32L * 150;
  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    guidance::GuidanceInputs gi;
    gi.lat_rad = y.kin.latitude;
    gi.lon_rad = y.kin.longitude;
    gi.altitude_down_m = y.kin.altitude_down;
    gi.velocity_ned_mps = {y.kin.velocity_ned.x(), y.kin.velocity_ned.y(), y.kin.velocity_ned.z()};
    gi.wind_ned_mps = {wind.x(), wind.y(), wind.z()};
    gi.roll_rad = y.kin.roll;
    gi.pitch_rad = y.kin.pitch;
    gi.yaw_rad = y.kin.yaw;
    const guidance::GuidanceOutput g = guid.Step(gi, t, k == 0 ? 0.0 : dt, gs);
    legs = g.leg_index;
    control::ControlInputs ci;
    ci.roll_rad = y.kin.roll;
    ci.pitch_rad = y.kin.pitch;
    ci.yaw_rad = y.kin.yaw;
    ci.rates_radps = {y.kin.rates_body.x(), y.kin.rates_body.y(), y.kin.rates_body.z()};
    ci.velocity_error_body_mps = g.velocity_error_body_mps;
    ci.bank_cmd_rad = g.bank_rad;
    ci.heading_cmd_rad = g.heading_rad;
    ci.turn_rate_cmd_radps = g.turn_rate_radps;
    ci.schedule_airspeed_mps = g.airspeed_mps;
    ci.lateral_airspeed_mps = g.lateral_airspeed_mps;
    ci.schedule_descent_rate_mps = -g.climb_rate_mps;
    const control::ControlOutput c = ctl.Step(ci, t, dt, cs);
    for (int i = 0; i < 4; ++i) {
      saturated = saturated || c.saturated[i];
      max_stick = std::max(max_stick, std::fabs(c.perturbation_m[i]));
    }
    const double vg = std::hypot(y.kin.velocity_ned.x(), y.kin.velocity_ned.y());
    const double track = std::atan2(y.kin.velocity_ned.y(), y.kin.velocity_ned.x());
    if (k == 32L * 20) {
      v_err_20 = vg - g.groundspeed_mps;
      z_err_20 = y.kin.altitude_down - g.altitude_down_m;
      std::printf("memo run at 20 s: groundspeed %.3f (cmd %.3f) m/s, Z %.2f (cmd %.2f) m, track %.2f (cmd %.2f) deg\n",
                  vg, g.groundspeed_mps, y.kin.altitude_down, g.altitude_down_m, track / kD2r, g.track_rad / kD2r);
    }
    {
      cockpit::CockpitInputs ki;
      ki.velocity_body_mps = {y.velocity_body.x(), y.velocity_body.y(), y.velocity_body.z()};
      ki.true_airspeed_mps = y.true_airspeed;
      ki.height_m = -y.kin.altitude_down;
      ki.roll_rad = y.kin.roll;
      ki.pitch_rad = y.kin.pitch;
      ki.yaw_rad = y.kin.yaw;
      ki.yaw_rate_radps = y.euler_rates.z();
      ki.specific_force_body_mps2 = {y.specific_force_body.x(), y.specific_force_body.y(), y.specific_force_body.z()};
      const cockpit::CockpitOutput ko = ck.Step(ki, t, k == 0 ? 0.0 : dt, cks);
      if (t >= 20.0) {
        max_ball = std::max(max_ball, std::fabs(ko.ball_bank_rad));
        if (gs.turning) max_bank_in_turn = std::max(max_bank_in_turn, std::fabs(ko.horizon_bank_rad));
      }
    }
    if (t >= 20.0) {
      max_v_err = std::max(max_v_err, std::fabs(vg - g.groundspeed_mps));
      max_z_err = std::max(max_z_err, std::fabs(y.kin.altitude_down - g.altitude_down_m));
      max_track_err = std::max(max_track_err, std::fabs(guidance::WrapPi(track - g.track_rad)));
      if (t < 85.0 || t >= 120.0) {
        leg_v_err = std::max(leg_v_err, std::fabs(vg - g.groundspeed_mps));
        leg_z_err = std::max(leg_z_err, std::fabs(y.kin.altitude_down - g.altitude_down_m));
        leg_track_err = std::max(leg_track_err, std::fabs(guidance::WrapPi(track - g.track_rad)));
      }
    }
    if (std::getenv("AVFED_LOOP_TRACE") && k % 16 == 0 && t > 60)
      std::printf(
          "t %6.2f leg %d turn %d vg %.2f/%.2f trk %.1f/%.1f hdg %.1f/%.1f bank %.1f/%.1f z %.1f/%.1f dstick %+.3f "
          "%+.3f %+.3f %+.3f\n",
          t, g.leg_index, gs.turning, vg, g.groundspeed_mps, track / kD2r, g.track_rad / kD2r, y.kin.yaw / kD2r,
          g.heading_rad / kD2r, y.kin.roll / kD2r, g.bank_rad / kD2r, y.kin.altitude_down, g.altitude_down_m,
          c.perturbation_m[0], c.perturbation_m[1], c.perturbation_m[2], c.perturbation_m[3]);
    hin.stick_m = c.stick_m;
    hin.stick_valid = true;
    hin.commanded_airspeed_mps = g.airspeed_mps;
    hin.commanded_descent_rate_mps = -g.climb_rate_mps;
    y = heli.Step(hin, t, dt, hs);
  }
  std::printf(
      "20-150 s (with the 61 deg turn at waypoint 2): max |groundspeed error| %.3f m/s, max |altitude "
      "error| %.2f m, max |track error| %.2f deg, max stick perturbation %.4f m, legs flown %d\n",
      max_v_err, max_z_err, max_track_err / kD2r, max_stick, legs + 1);
  std::printf(
      "steady legs (20-85 s, 120-150 s): max |groundspeed error| %.3f m/s, max |altitude error| %.2f m, "
      "max |track error| %.2f deg\n",
      leg_v_err, leg_z_err, leg_track_err / kD2r);
  std::printf("cockpit: max |ball bank| %.3f deg with up to %.1f deg of bank in the turn\n", max_ball / kD2r,
              max_bank_in_turn / kD2r);
  EXPECT_LT(max_ball, 2.0 * kD2r);  // the law flies coordinated turns
  EXPECT_GT(max_bank_in_turn, 10.0 * kD2r);
  EXPECT_FALSE(saturated);
  EXPECT_EQ(legs, 1);
  EXPECT_LT(max_v_err, 2.0);
  EXPECT_LT(max_z_err, 3.0);
  EXPECT_LT(max_track_err, 8.0 * kD2r);
  EXPECT_LT(max_stick, 0.06);
  EXPECT_LT(leg_v_err, 0.5);  // the end of the 0.3 m/s^2 deceleration ramp near 20 s
  EXPECT_LT(leg_z_err, 0.5);
  EXPECT_LT(leg_track_err, 1.0 * kD2r);
  EXPECT_LT(std::fabs(v_err_20), 1.0);
  EXPECT_LT(std::fabs(z_err_20), 5.0);
}

// The approach variant: the three waypoints, then the spiral descent to a pad near waypoint 3, the
// final approach into the wind and the hover over the pad, on the helicopter model (perfect
// estimator, the same wind), without a stick at its limit on the way.
TEST(ClosedLoop, ApproachSpiralDescentOnTheHelicopterModel) {
  const std::string params = Src() + "/models/helicopter/data/ch47b.toml";
  const std::string table = Src() + "/models/helicopter/data/stabder_table.toml";
  const mh::HelicopterModel heli = avfed::model_config::LoadHelicopterModel(params, table);
  guidance::GuidanceConfig gc;
  gc.model = guidance::GuidanceModel::kSpiralDescent;
  gc.waypoints = {{40.64 * kD2r, -74.067 * kD2r, -426.7, 30.48},
                  {40.64 * kD2r, -74.04 * kD2r, -335.3, 24.38},
                  {40.66 * kD2r, -74.025 * kD2r, -243.8, 19.8}};
  // Pad 400 m to the right of waypoint 3's arrival track (about 30 deg): waypoint 3 lies on the
  // right-hand spiral circle (default radius 400 m).
  gc.spiral.pad_lat_rad = 40.658203 * kD2r;
  gc.spiral.pad_lon_rad = -74.020902 * kD2r;
  gc.spiral.pad_altitude_down_m = 0.0;
  const guidance::Guidance guid(gc);
  control::ControlConfig cc;
  cc.table = std::make_shared<const mh::StabderTable>(avfed::model_config::ReadStabderTable(table));
  const control::ControlComputer ctl(cc);
  const double from = 235.0 * kD2r, ws = 6.10;
  const Eigen::Vector3d wind(-ws * std::cos(from), -ws * std::sin(from), 0.0);
  mh::InitialConditions ic;
  ic.latitude = gc.waypoints[0].lat_rad;
  ic.longitude = gc.waypoints[0].lon_rad;
  ic.altitude_down = gc.waypoints[0].altitude_down_m;
  ic.groundspeed = gc.waypoints[0].velocity_mps;
  ic.ground_track = guidance::LegCourse(gc, 0);
  const double dt = 1.0 / 32.0;
  mh::HelicopterState hs = heli.Initialize(ic, wind, 0.0);
  guidance::GuidanceState gs = guid.InitialState();
  control::ControlState cs = ctl.InitialState();
  mh::HelicopterInputs hin;
  hin.wind_ned = wind;
  mh::HelicopterOutputs y = heli.Observe(hs, hin, 0.0);
  bool saturated = false, final_seen = false, hover_seen = false;
  double spiral_r_err = 0, spiral_z_err = 0, spiral_time = 0, max_stick = 0;
  const double lat_c = gc.spiral.pad_lat_rad, lon_c = gc.spiral.pad_lon_rad, re = 6378163.1;
  guidance::GuidanceOutput g;
  const long steps = 32L * 560;
  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    guidance::GuidanceInputs gi;
    gi.lat_rad = y.kin.latitude;
    gi.lon_rad = y.kin.longitude;
    gi.altitude_down_m = y.kin.altitude_down;
    gi.velocity_ned_mps = {y.kin.velocity_ned.x(), y.kin.velocity_ned.y(), y.kin.velocity_ned.z()};
    gi.wind_ned_mps = {wind.x(), wind.y(), wind.z()};
    gi.roll_rad = y.kin.roll;
    gi.pitch_rad = y.kin.pitch;
    gi.yaw_rad = y.kin.yaw;
    g = guid.Step(gi, t, k == 0 ? 0.0 : dt, gs);
    control::ControlInputs ci;
    ci.roll_rad = y.kin.roll;
    ci.pitch_rad = y.kin.pitch;
    ci.yaw_rad = y.kin.yaw;
    ci.rates_radps = {y.kin.rates_body.x(), y.kin.rates_body.y(), y.kin.rates_body.z()};
    ci.velocity_error_body_mps = g.velocity_error_body_mps;
    ci.bank_cmd_rad = g.bank_rad;
    ci.heading_cmd_rad = g.heading_rad;
    ci.turn_rate_cmd_radps = g.turn_rate_radps;
    ci.schedule_airspeed_mps = g.airspeed_mps;
    ci.lateral_airspeed_mps = g.lateral_airspeed_mps;
    ci.schedule_descent_rate_mps = -g.climb_rate_mps;
    const control::ControlOutput c = ctl.Step(ci, t, dt, cs);
    for (int i = 0; i < 4; ++i) {
      if (c.saturated[i] && !saturated && std::getenv("AVFED_LOOP_TRACE"))
        std::printf("saturated channel %d at %.2f s (phase %d, vg cmd %.2f, heading cmd %.1f deg)\n", i, t,
                    static_cast<int>(g.phase), g.groundspeed_mps, g.heading_rad / kD2r);
      saturated = saturated || c.saturated[i];
      max_stick = std::max(max_stick, std::fabs(c.perturbation_m[i]));
    }
    if (g.phase == guidance::Phase::kSpiral) {
      spiral_time += dt;
      if (spiral_time > 20.0) {  // after the entry onto the circle
        const double n = (y.kin.latitude - lat_c) * re, e = (y.kin.longitude - lon_c) * re * std::cos(lat_c);
        spiral_r_err = std::max(spiral_r_err, std::fabs(std::hypot(n, e) - gc.spiral.radius_m));
        spiral_z_err = std::max(spiral_z_err, std::fabs(y.kin.altitude_down - g.altitude_down_m));
      }
    }
    if (g.phase == guidance::Phase::kFinal) final_seen = true;
    if (g.phase == guidance::Phase::kHover) hover_seen = true;
    if (std::getenv("AVFED_LOOP_TRACE") && k % 320 == 0)
      std::printf("t %6.1f phase %d leg %d Z %8.2f/%8.2f vg %6.2f/%6.2f xtk %7.2f\n", t, static_cast<int>(g.phase),
                  g.leg_index, y.kin.altitude_down, g.altitude_down_m,
                  std::hypot(y.kin.velocity_ned.x(), y.kin.velocity_ned.y()), g.groundspeed_mps, g.cross_track_m);
    hin.stick_m = c.stick_m;
    hin.stick_valid = true;
    hin.commanded_airspeed_mps = g.airspeed_mps;
    hin.commanded_descent_rate_mps = -g.climb_rate_mps;
    y = heli.Step(hin, t, dt, hs);
  }
  const double n = (y.kin.latitude - lat_c) * re, e = (y.kin.longitude - lon_c) * re * std::cos(lat_c);
  const double pad_dist = std::hypot(n, e);
  const double height = gc.spiral.pad_altitude_down_m - y.kin.altitude_down;
  const double vg_end = std::hypot(y.kin.velocity_ned.x(), y.kin.velocity_ned.y());
  std::printf(
      "approach: %.0f s in the spiral, radius error <= %.1f m and altitude error <= %.2f m after 20 s in it, "
      "phase at 560 s %d, %.2f m from the pad at %.2f m (hover height %.1f m), groundspeed %.3f m/s, max stick "
      "perturbation %.4f m, saturation: %s\n",
      spiral_time, spiral_r_err, spiral_z_err, static_cast<int>(g.phase), pad_dist, height, gc.spiral.hover_height_m,
      vg_end, max_stick, saturated ? "yes" : "no");
  EXPECT_FALSE(saturated);
  EXPECT_GT(spiral_time, 60.0);
  EXPECT_LT(spiral_r_err, 30.0);
  EXPECT_LT(spiral_z_err, 3.0);
  EXPECT_TRUE(final_seen);
  EXPECT_TRUE(hover_seen);
  EXPECT_EQ(g.phase, guidance::Phase::kHover);
  EXPECT_LT(pad_dist, 15.0);
  EXPECT_NEAR(height, gc.spiral.hover_height_m, 3.0);
  EXPECT_LT(vg_end, 1.0);
}
