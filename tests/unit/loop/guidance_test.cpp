// Guidance pairs 1 and 2: leg switching, speed and altitude profiles, spiral geometry against the
// closed form, override priority, bad input. The aircraft is a point that flies the commanded
// velocity exactly (perfect tracking), so every check isolates the guidance law.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "avfed/model_config/guidance_config.hpp"
#include "avfed/models/guidance.hpp"
#include "config_text.hpp"
#include "avfed/models/sensor_errors.hpp"

using namespace avfed::models::guidance;
namespace {
constexpr double kD2r = std::numbers::pi / 180.0;
constexpr double kRe = 6378163.1;

GuidanceConfig MemoWaypoints() {
  GuidanceConfig c;
  c.waypoints = {{40.64 * kD2r, -74.067 * kD2r, -426.7, 30.48},
                 {40.64 * kD2r, -74.04 * kD2r, -335.3, 24.38},
                 {40.66 * kD2r, -74.025 * kD2r, -243.8, 19.8}};
  return c;
}

struct PointMass {
  double lat, lon, z;
  std::array<double, 3> v{};
  void Fly(const GuidanceOutput& o, double dt) {
    v = o.velocity_ned_mps;
    lat += v[0] * dt / kRe;
    lon += v[1] * dt / (kRe * std::cos(lat));
    z += v[2] * dt;
  }
  GuidanceInputs Inputs() const {
    GuidanceInputs in;
    in.lat_rad = lat;
    in.lon_rad = lon;
    in.altitude_down_m = z;
    in.velocity_ned_mps = v;
    return in;
  }
};

double DistanceTo(const PointMass& p, const Waypoint& w) {
  const double n = (w.lat_rad - p.lat) * kRe, e = (w.lon_rad - p.lon) * kRe * std::cos(p.lat);
  return std::hypot(n, e);
}
}  // namespace

TEST(Guidance, EnrouteLegSwitchingSpeedAndAltitudeProfiles) {
  const GuidanceConfig c = MemoWaypoints();
  const Guidance g(c);
  GuidanceState s = g.InitialState();
  PointMass p{c.waypoints[0].lat_rad, c.waypoints[0].lon_rad, c.waypoints[0].altitude_down_m};
  const double dt = 1.0 / 32.0;
  const double lead1 = TurnLead(c, 1);
  EXPECT_GT(lead1, 50.0);
  int leg = 0;
  double last_v = c.waypoints[0].velocity_mps, switch_dist = -1, max_accel = 0, max_climb = 0;
  double z_err_max = 0, cross_max = 0;
  bool complete = false;
  for (long k = 0; k < 32L * 400; ++k) {
    const GuidanceOutput o = g.Step(p.Inputs(), k * dt, k == 0 ? 0.0 : dt, s);
    if (k > 0) max_accel = std::max(max_accel, std::fabs(o.groundspeed_mps - last_v) / dt);
    last_v = o.groundspeed_mps;
    max_climb = std::max(max_climb, std::fabs(o.climb_rate_mps));
    if (o.leg_index != leg) {
      ASSERT_EQ(o.leg_index, leg + 1);
      leg = o.leg_index;
      switch_dist = DistanceTo(p, c.waypoints[1]);
    }
    if (o.phase == Phase::kEnroute) {
      z_err_max = std::max(z_err_max, std::fabs(p.z - o.nominal_altitude_down_m));
      if (leg == 0 || o.along_track_to_go_m < LegLength(c, 1) - 2.0 * lead1) {
        cross_max = std::max(cross_max, std::fabs(o.cross_track_m));
      }
    }
    if (o.phase == Phase::kComplete && !complete) {
      complete = true;
      EXPECT_LT(DistanceTo(p, c.waypoints[2]), 2.0);
      EXPECT_NEAR(o.groundspeed_mps, 19.8, 1e-9);
    }
    p.Fly(o, dt);
  }
  // LEGSWCH: switch at the fly-by lead distance before waypoint 2, one step of travel at most.
  EXPECT_EQ(leg, 1);
  EXPECT_NEAR(switch_dist, SwitchDistance(c, 1), 30.48 * dt + 1.0);
  EXPECT_GT(SwitchDistance(c, 1), lead1);
  EXPECT_TRUE(complete);
  // VELCOM bounded at 0.3 m/s^2; CLIMB/ALTHOLD bounded at 3 m/s and on the nominal profile.
  EXPECT_LE(max_accel, 0.3 + 1e-9);
  EXPECT_GT(max_accel, 0.29);
  EXPECT_LE(max_climb, 3.0 + 1e-12);
  EXPECT_LT(z_err_max, 2.5);  // altitude-hold lag behind the along-track progress after the turn
  EXPECT_LT(cross_max, 1.0);
}

TEST(Guidance, SpeedProfileTimeAndAltitudeRateMatchClosedForm) {
  const GuidanceConfig c = MemoWaypoints();
  const Guidance g(c);
  GuidanceState s = g.InitialState();
  PointMass p{c.waypoints[0].lat_rad, c.waypoints[0].lon_rad, c.waypoints[0].altitude_down_m};
  const double dt = 1.0 / 32.0;
  for (long k = 0; k <= 32L * 10; ++k) {
    const GuidanceOutput o = g.Step(p.Inputs(), k * dt, k == 0 ? 0.0 : dt, s);
    // Groundspeed ramps from 30.48 toward 24.38 at exactly 0.3 m/s^2.
    EXPECT_NEAR(o.groundspeed_mps, 30.48 - 0.3 * k * dt, 1e-9);
    if (k > 32) {
      // On the nominal profile the climb rate is the leg gradient times the groundspeed.
      // Descending (Z down increases) over the straight part of the leg (turn lead at waypoint 2).
      const double grad = (-335.3 + 426.7) / (LegLength(c, 0) - TurnLead(c, 1));
      EXPECT_NEAR(o.climb_rate_mps, -grad * o.groundspeed_mps, 0.05);
    }
    p.Fly(o, dt);
  }
}

TEST(Guidance, SpiralGeometryMatchesClosedForm) {
  GuidanceConfig c;
  c.model = GuidanceModel::kSpiralDescent;
  const double lat0 = 40.65 * kD2r, lon0 = -74.03 * kD2r, radius = 400.0, v = 20.0;
  c.spiral.pad_lat_rad = lat0;
  c.spiral.pad_lon_rad = lon0;
  c.spiral.pad_altitude_down_m = 0.0;
  c.spiral.radius_m = radius;
  c.spiral.airspeed_mps = v;
  // One waypoint on the circle, north of the centre: spiral at once (right turn: flying east).
  c.waypoints = {{lat0 + radius / kRe, lon0, -300.0, v}};
  const Guidance g(c);
  GuidanceState s = g.InitialState();
  PointMass p{c.waypoints[0].lat_rad, c.waypoints[0].lon_rad, -300.0, {0.0, v, 0.0}};
  const double dt = 1.0 / 32.0;
  double beta_prev = 0, turned = 0, r_dev = 0, bank_dev = 0, zrate_dev = 0;
  bool final_seen = false, landed = false;
  double landed_dist = 1e9, landed_z = 1e9;
  const double bank_closed = std::atan(v * v / (9.80665 * radius));
  for (long k = 0; k < 32L * 320; ++k) {
    const GuidanceOutput o = g.Step(p.Inputs(), k * dt, k == 0 ? 0.0 : dt, s);
    if (o.phase == Phase::kLanded && !landed) {
      landed = true;
      landed_dist = std::hypot((p.lat - lat0) * kRe, (p.lon - lon0) * kRe * std::cos(lat0));
      landed_z = p.z;
    }
    const double n = (p.lat - lat0) * kRe, e = (p.lon - lon0) * kRe * std::cos(lat0);
    const double beta = std::atan2(e, n);
    if (k > 0 && o.phase == Phase::kSpiral) turned += WrapPi(beta - beta_prev);
    beta_prev = beta;
    if (k == 0) {
      EXPECT_EQ(o.phase, Phase::kSpiral);
    }
    if (o.phase == Phase::kSpiral && k > 32 * 20) {  // after the roll-in transient
      r_dev = std::max(r_dev, std::fabs(std::hypot(n, e) - radius));
      bank_dev = std::max(bank_dev, std::fabs(o.bank_rad - bank_closed));
      if (p.z < -40.0) zrate_dev = std::max(zrate_dev, std::fabs(-o.climb_rate_mps - 2.54));
    }
    if (o.phase == Phase::kFinal) final_seen = true;
    p.Fly(o, dt);
  }
  EXPECT_LT(r_dev, 0.5);            // radius R
  EXPECT_LT(bank_dev, 0.2 * kD2r);  // bank atan(V^2 / (g R))
  EXPECT_LT(zrate_dev, 0.01);       // descent rate
  EXPECT_GT(turned, 0.0);           // clockwise (right) seen from above
  EXPECT_TRUE(final_seen);          // reached final_height above the pad
  EXPECT_TRUE(landed);              // final approach and vertical descent onto the pad
  EXPECT_LT(landed_dist, 3.0);
  EXPECT_NEAR(landed_z, 0.0, 0.5);
  // Time to descend 270 m at 2.54 m/s: the angle turned is V/R per second.
  EXPECT_NEAR(turned / (v / radius), 270.0 / 2.54, 3.0);
}

TEST(Guidance, LeftSpiralTurnsCounterClockwise) {
  GuidanceConfig c;
  c.model = GuidanceModel::kSpiralDescent;
  const double lat0 = 40.65 * kD2r, lon0 = -74.03 * kD2r;
  c.spiral.pad_lat_rad = lat0;
  c.spiral.pad_lon_rad = lon0;
  c.spiral.direction = -1;
  c.waypoints = {{lat0 + 400.0 / kRe, lon0, -300.0, 20.0}};
  const Guidance g(c);
  GuidanceState s = g.InitialState();
  PointMass p{c.waypoints[0].lat_rad, lon0, -300.0, {0.0, -20.0, 0.0}};
  GuidanceOutput o;
  for (long k = 0; k < 320; ++k) {
    o = g.Step(p.Inputs(), k / 32.0, k == 0 ? 0.0 : 1.0 / 32.0, s);
    p.Fly(o, 1.0 / 32.0);
  }
  EXPECT_LT(o.bank_rad, 0.0);
  EXPECT_LT(o.turn_rate_radps, 0.0);
}

TEST(Guidance, OverridePriorityPilotOverAtc) {
  const Guidance g(MemoWaypoints());
  GuidanceState s = g.InitialState();
  const GuidanceConfig& c = g.config();
  GuidanceInputs in;
  in.lat_rad = c.waypoints[0].lat_rad;
  in.lon_rad = c.waypoints[0].lon_rad;
  in.altitude_down_m = -426.7;
  in.atc.groundspeed_set = true;
  in.atc.groundspeed_mps = 20.0;
  in.atc.altitude_set = true;
  in.atc.altitude_down_m = -500.0;
  in.pilot.groundspeed_set = true;
  in.pilot.groundspeed_mps = 35.0;
  GuidanceOutput o = g.Step(in, 0.0, 0.0, s);
  for (int k = 1; k <= 32 * 30; ++k) o = g.Step(in, k / 32.0, 1.0 / 32.0, s);
  EXPECT_EQ(o.source[0], Source::kPilot);
  EXPECT_EQ(o.source[1], Source::kAuto);
  EXPECT_EQ(o.source[2], Source::kAtc);
  EXPECT_NEAR(o.groundspeed_mps, 35.0, 1e-9);  // pilot wins, reached at the bounded rate
  EXPECT_DOUBLE_EQ(o.altitude_down_m, -500.0);
  EXPECT_NEAR(o.climb_rate_mps, 3.0, 1e-12);  // 73 m below the ATC altitude: climb at the bound
  in.pilot.climb_rate_set = true;
  in.pilot.climb_rate_mps = -1.0;
  o = g.Step(in, 31.0, 1.0 / 32.0, s);
  EXPECT_EQ(o.source[3], Source::kPilot);
  EXPECT_DOUBLE_EQ(o.climb_rate_mps, -1.0);
}

TEST(Guidance, OverrideScriptsAndSources) {
  auto commands = [](const std::string& text) {
    return avfed::test::ReadChecked(text, "atc", [](const avfed::fedkit::Config& c) {
      return avfed::model_config::ReadOverrideScript(c, "commands");
    });
  };
  const OverrideScript s = commands(
      "[atc]\n[[atc.commands]]\nstart_s=10\nend_s=20\ngroundspeed_mps=25\n"
      "[[atc.commands]]\nstart_s=15\nend_s=30\naltitude_m=-500\ntrack_deg=45\n");
  EXPECT_FALSE(s.At(5.0).groundspeed_set);
  EXPECT_TRUE(s.At(12.0).groundspeed_set);
  EXPECT_FALSE(s.At(12.0).altitude_set);
  const Override o = s.At(17.0);
  EXPECT_TRUE(o.groundspeed_set && o.altitude_set && o.track_set);
  EXPECT_NEAR(o.track_rad, std::numbers::pi / 4, 1e-15);
  EXPECT_FALSE(s.At(20.0).groundspeed_set);
  try {
    (void)commands("[atc]\n[[atc.commands]]\nstart_s=3\nend_s=2\n");
    ADD_FAILURE();
  } catch (const avfed::fedkit::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("atc.commands[0].end_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(commands("[atc]\n[[atc.commands]]\nstart_s=3\nend_s=4\nspeed=3\n"), avfed::fedkit::ScenarioError);
  // Pilot override without a pilot federate.
  GuidanceConfig c = MemoWaypoints();
  c.accept_pilot_overrides = true;
  try {
    ValidateOverrideSources(c, false, false);
    ADD_FAILURE();
  } catch (const avfed::models::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("guidance.accept_pilot_overrides"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ValidateOverrideSources(c, false, true));
}

TEST(Guidance, VelocityPerturbationRotatedToBody) {
  const Guidance g(MemoWaypoints());
  GuidanceState s = g.InitialState();
  GuidanceInputs in;
  in.lat_rad = g.config().waypoints[0].lat_rad;
  in.lon_rad = g.config().waypoints[0].lon_rad;
  in.altitude_down_m = -426.7;
  in.yaw_rad = std::numbers::pi / 2;  // heading east, the leg's course
  in.velocity_ned_mps = {0.0, 29.48, 0.5};
  const GuidanceOutput o = g.Step(in, 0.0, 0.0, s);
  // Commanded east 30.48 at track 90 deg; body x = east: du = +1, dv = 0 (north error 0), dw = vz_cmd - 0.5.
  EXPECT_NEAR(o.velocity_error_body_mps[0], 30.48 - 29.48, 1e-9);
  EXPECT_NEAR(o.velocity_error_body_mps[1], -o.velocity_ned_mps[0], 1e-9);
  EXPECT_NEAR(o.velocity_error_body_mps[2], o.velocity_ned_mps[2] - 0.5, 1e-9);
  EXPECT_NEAR(o.heading_rad, std::numbers::pi / 2, 1e-12);  // no wind: heading = track
  EXPECT_NEAR(o.airspeed_mps, 30.48, 1e-9);                 // signed, along the heading
}

TEST(Guidance, BadInputNamesTheKey) {
  auto expect_key = [](const std::string& text, const std::string& key) {
    try {
      (void)avfed::test::ReadChecked(text, "guidance", avfed::model_config::ReadGuidanceConfig);
      ADD_FAILURE() << "no error for " << key;
    } catch (const avfed::fedkit::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_key("[guidance]\nmodel='enroute'\n", "guidance.waypoints");
  std::string many = "[guidance]\n";
  for (int k = 0; k < 11; ++k)
    many += "[[guidance.waypoints]]\nlatitude_deg=" + std::to_string(40.0 + 0.05 * k) +
            "\nlongitude_deg=-74\naltitude_m=-300\nvelocity_mps=30\n";
  expect_key(many, "guidance.waypoints");
  expect_key(
      "[guidance]\n[[guidance.waypoints]]\nlatitude_deg=40\nlongitude_deg=-74\naltitude_m=-300\nvelocity_mps=30\n"
      "[[guidance.waypoints]]\nlatitude_deg=40.0005\nlongitude_deg=-74\naltitude_m=-300\nvelocity_mps=30\n",
      "guidance.waypoints[1]");
  expect_key("[guidance]\nmodel='zigzag'\n", "guidance.model");
  expect_key(
      "[guidance]\nmodel='spiral_descent'\n[[guidance.waypoints]]\nlatitude_deg=40\nlongitude_deg=-74\n"
      "altitude_m=-300\nvelocity_mps=30\n[guidance.spiral]\nradius_m=20\n",
      "guidance.spiral.radius_m");
  expect_key("[guidance]\n[[guidance.waypoints]]\nlatitude_deg=40\nlongitude_deg=-74\naltitude_m=-300\n",
             "velocity_mps");
  // The memo's three waypoints load.
  const auto ok = avfed::test::ReadChecked(
      "[guidance]\n[[guidance.waypoints]]\nlatitude_deg=40.64\nlongitude_deg=-74.067\naltitude_m=-426.7\nvelocity_mps="
      "30.48\n"
      "[[guidance.waypoints]]\nlatitude_deg=40.64\nlongitude_deg=-74.04\naltitude_m=-335.3\nvelocity_mps=24.38\n"
      "[[guidance.waypoints]]\nlatitude_deg=40.66\nlongitude_deg=-74.025\naltitude_m=-243.8\nvelocity_mps=19.8\n",
      "guidance", avfed::model_config::ReadGuidanceConfig);
  EXPECT_EQ(ok.waypoints.size(), 3u);
}
