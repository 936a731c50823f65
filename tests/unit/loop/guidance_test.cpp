// Guidance pairs 1 and 2: leg switching, speed and altitude profiles, spiral geometry against the
// closed form, override priority, bad input. The aircraft is a point that flies the commanded
// velocity exactly (perfect tracking), so every check isolates the guidance law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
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

GuidanceConfig ReadGuidance(const avfed::fedkit::Config& c) { return avfed::model_config::ReadGuidanceConfig(c); }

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
  // VELCOM bounded at 0.3 m/s^2; CLIMB at its nominal 10 ft/s (ALTHOLD within the limit).
  EXPECT_LE(max_accel, 0.3 + 1e-9);
  EXPECT_GT(max_accel, 0.29);
  EXPECT_LE(max_climb, c.climb_rate_mps + 0.05);
  EXPECT_GT(max_climb, c.climb_rate_mps - 1e-9);
  EXPECT_LT(z_err_max, 2.5);  // altitude-hold lag behind the along-track progress after the turn
  EXPECT_LT(cross_max, 1.0);
}

TEST(Guidance, SpeedProfileTimeAndAltitudeRateMatchClosedForm) {
  const GuidanceConfig c = MemoWaypoints();
  const Guidance g(c);
  GuidanceState s = g.InitialState();
  PointMass p{c.waypoints[0].lat_rad, c.waypoints[0].lon_rad, c.waypoints[0].altitude_down_m};
  const double dt = 1.0 / 32.0;
  // CLIMB, closed form for the 91.4 m descent to waypoint 2 at rate r = 3.048 m/s (10 ft/s),
  // onset a = 0.5 m/s^2, capture gain k = 0.15 /s (k r <= a: the capture is exactly exponential):
  // ramp to r in r/a s, constant rate, capture once the altitude to go is r/k.
  const double r = c.climb_rate_mps, a = c.climb_acceleration_mps2, kc = c.altitude_capture_gain_per_s;
  const double dz = -335.3 + 426.7;
  const double t_ramp = r / a, d_ramp = 0.5 * r * r / a, d_capture = r / kc;
  const double t_capture = t_ramp + (dz - d_ramp - d_capture) / r;
  ASSERT_GT(t_capture, 20.0);  // the memo's 20 s run descends at the full rate
  for (long k = 0; k <= 32L * 60; ++k) {
    const double t = k * dt;
    const GuidanceOutput o = g.Step(p.Inputs(), t, k == 0 ? 0.0 : dt, s);
    // Groundspeed ramps from 30.48 toward 24.38 at exactly 0.3 m/s^2.
    if (t <= 20.0) {
      EXPECT_NEAR(o.groundspeed_mps, std::max(24.38, 30.48 - 0.3 * t), 1e-9);
    }
    // The point mass flies the command one step late, so ALTHOLD adds almost nothing (< 0.02
    // m/s): the descent command is CLIMB's nominal rate (positive down = -climb_rate).
    const double nominal = t < t_ramp ? a * t
                           : t < t_capture ? r
                                           : kc * d_capture * std::exp(-kc * (t - t_capture));
    if (std::fabs(t - t_ramp) > 0.1 && std::fabs(t - t_capture) > 0.1) {
      EXPECT_NEAR(-o.climb_rate_mps, nominal, 0.02) << "t = " << t;
    }
    if (t > t_capture + 0.5) {  // the reference altitude closes on waypoint 2's exponentially
      EXPECT_NEAR(o.altitude_down_m, -335.3 - d_capture * std::exp(-kc * (t - t_capture)), 0.05) << t;
    }
    p.Fly(o, dt);
  }
}

TEST(Guidance, WaypointDescentRatesHonouredWhenAsked) {
  GuidanceConfig c = MemoWaypoints();
  c.waypoints[0].descent_rate_mps = 1.5;
  for (const bool honour : {false, true}) {
    c.waypoint_descent_rates = honour;
    const Guidance g(c);
    GuidanceState s = g.InitialState();
    PointMass p{c.waypoints[0].lat_rad, c.waypoints[0].lon_rad, c.waypoints[0].altitude_down_m};
    GuidanceOutput o;
    for (long k = 0; k <= 32L * 12; ++k) {
      o = g.Step(p.Inputs(), k / 32.0, k == 0 ? 0.0 : 1.0 / 32.0, s);
      p.Fly(o, 1.0 / 32.0);
    }
    EXPECT_NEAR(-o.climb_rate_mps, honour ? 1.5 : 3.048, 0.01);
  }
}

TEST(Guidance, WaypointDescentRateOutsideTheTableIsClampedWithAWarning) {
  const char* src = std::getenv("AVFED_SOURCE_DIR");
  const std::string table = std::string(src ? src : ".") + "/models/helicopter/data/stabder_table.toml";
  const std::string text =
      "[guidance]\nwaypoint_descent_rates=true\nclimb_rate_limit_mps=12\n"
      "[[guidance.waypoints]]\nlatitude_deg=40\nlongitude_deg=-74\naltitude_m=-900\nvelocity_mps=30\n"
      "descent_rate_mps=14\n"
      "[[guidance.waypoints]]\nlatitude_deg=40.05\nlongitude_deg=-74\naltitude_m=-300\nvelocity_mps=30\n"
      "descent_rate_mps=4\n";
  testing::internal::CaptureStderr();
  const GuidanceConfig c = avfed::test::ReadChecked(
      text, "guidance", [&](const avfed::fedkit::Config& v) { return avfed::model_config::ReadGuidanceConfig(v, table); });
  const std::string warning = testing::internal::GetCapturedStderr();
  EXPECT_DOUBLE_EQ(c.waypoints[0].descent_rate_mps, 10.16);  // the table's largest descent rate
  EXPECT_DOUBLE_EQ(c.waypoints[1].descent_rate_mps, 4.0);
  EXPECT_NE(warning.find("guidance.waypoints[0].descent_rate_mps"), std::string::npos) << warning;
  EXPECT_NE(warning.find("clamped to 10.16"), std::string::npos) << warning;
}

TEST(Guidance, HeadingModeTrackOrCrab) {
  // 6.1 m/s from 235 deg on the eastbound leg: "track" holds the nose on the 90 deg track with a
  // sideslip; "crab" turns it into the wind by asin(crosswind / airspeed) south of the track.
  const std::array<double, 3> wind = {-6.10 * std::cos(235.0 * kD2r), -6.10 * std::sin(235.0 * kD2r), 0.0};
  for (const HeadingMode mode : {HeadingMode::kTrack, HeadingMode::kCrab}) {
    GuidanceConfig c = MemoWaypoints();
    c.heading_mode = mode;
    const Guidance g(c);
    GuidanceState s = g.InitialState();
    PointMass p{c.waypoints[0].lat_rad, c.waypoints[0].lon_rad, c.waypoints[0].altitude_down_m};
    GuidanceOutput o;
    for (long k = 0; k <= 32L * 30; ++k) {
      GuidanceInputs in = p.Inputs();
      in.wind_ned_mps = wind;
      o = g.Step(in, k / 32.0, k == 0 ? 0.0 : 1.0 / 32.0, s);
      p.Fly(o, 1.0 / 32.0);
    }
    const double an = o.velocity_ned_mps[0] - wind[0], ae = o.velocity_ned_mps[1] - wind[1];
    if (mode == HeadingMode::kTrack) {
      EXPECT_NEAR(o.heading_rad, o.track_rad, 1e-12);
      EXPECT_NEAR(o.lateral_airspeed_mps, -an * std::sin(o.heading_rad) + ae * std::cos(o.heading_rad), 1e-12);
      EXPECT_NEAR(o.lateral_airspeed_mps, wind[0], 0.05);  // the crosswind from the right (south): v > 0
    } else {
      EXPECT_NEAR(o.heading_rad, std::atan2(ae, an), 1e-9);
      EXPECT_GT(o.heading_rad, o.track_rad + 5.0 * kD2r);
      EXPECT_NEAR(o.lateral_airspeed_mps, 0.0, 1e-9);
    }
    EXPECT_NEAR(o.airspeed_mps, std::hypot(an, ae) * (mode == HeadingMode::kCrab ? 1.0 : std::cos(std::atan2(ae, an) - o.heading_rad)), 1e-9);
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
  bool final_seen = false, hover = false;
  double hover_dist = 1e9, hover_z = 1e9;
  const double bank_closed = std::atan(v * v / (9.80665 * radius));
  for (long k = 0; k < 32L * 320; ++k) {
    const GuidanceOutput o = g.Step(p.Inputs(), k * dt, k == 0 ? 0.0 : dt, s);
    if (o.phase == Phase::kHover && !hover) {
      hover = true;
      hover_dist = std::hypot((p.lat - lat0) * kRe, (p.lon - lon0) * kRe * std::cos(lat0));
      hover_z = p.z;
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
      // Constant rate until the capture of final_height (30 m) begins r/k = 16.9 m above it.
      if (p.z < -50.0) zrate_dev = std::max(zrate_dev, std::fabs(-o.climb_rate_mps - 2.54));
    }
    if (o.phase == Phase::kFinal) final_seen = true;
    p.Fly(o, dt);
  }
  EXPECT_LT(r_dev, 0.5);            // radius R
  EXPECT_LT(bank_dev, 0.2 * kD2r);  // bank atan(V^2 / (g R))
  EXPECT_LT(zrate_dev, 0.01);       // descent rate
  EXPECT_GT(turned, 0.0);           // clockwise (right) seen from above
  EXPECT_TRUE(final_seen);          // reached final_height above the pad
  EXPECT_TRUE(hover);               // final approach to the hover over the pad
  EXPECT_LT(hover_dist, 5.0);
  EXPECT_NEAR(hover_z, -c.spiral.hover_height_m, 2.0);
  const double end_dist = std::hypot((p.lat - lat0) * kRe, (p.lon - lon0) * kRe * std::cos(lat0));
  EXPECT_LT(end_dist, 0.5);  // the hover holds the pad
  EXPECT_NEAR(p.z, -c.spiral.hover_height_m, 0.1);
  // Time to descend 270 m at 2.54 m/s (ramp r/a, capture to within 0.5 m from r/k): the angle
  // turned is V/R per second (no wind: the final approach starts where the descent ends).
  const double r = c.spiral.descent_rate_mps, a = c.climb_acceleration_mps2, kc = c.altitude_capture_gain_per_s;
  const double t_descent = r / a + (270.0 - 0.5 * r * r / a - r / kc) / r + std::log((r / kc) / 0.5) / kc;
  EXPECT_NEAR(turned / (v / radius), t_descent, 3.0);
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
  EXPECT_NEAR(o.climb_rate_mps, c.climb_rate_limit_mps, 1e-12);  // far below the ATC altitude: the bound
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
      (void)avfed::test::ReadChecked(text, "guidance", ReadGuidance);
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
  expect_key("[guidance]\nheading_mode='nose_first'\n", "guidance.heading_mode");
  expect_key(
      "[guidance]\nclimb_rate_mps=9\n[[guidance.waypoints]]\nlatitude_deg=40\nlongitude_deg=-74\naltitude_m=-300\n"
      "velocity_mps=30\n[[guidance.waypoints]]\nlatitude_deg=40.05\nlongitude_deg=-74\naltitude_m=-300\nvelocity_mps=30\n",
      "guidance.climb_rate_mps");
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
      "guidance", ReadGuidance);
  EXPECT_EQ(ok.waypoints.size(), 3u);
}
