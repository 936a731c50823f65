// The fixed-wing autopilot closed around the airplane model (both pure): the holds reach and keep
// their targets, the waypoints are flown in order, and a configuration error names its key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "avfed/model_config/fixedwing_config.hpp"
#include "avfed/models/fixedwing/airplane.hpp"
#include "avfed/models/fixedwing/autopilot.hpp"

namespace fw = avfed::models::fixedwing;
namespace mc = avfed::model_config;

namespace {

const std::string kData = std::string(AVFED_TEST_SOURCE_DIR) + "/models/fixedwing/data/";
constexpr double kDeg = M_PI / 180;
constexpr double kRe = 6378163.1;

// Flies `seconds` at 32 Hz from a trim at 50 m/s and 300 m, heading north, from (0, 0).
struct Flight {
  fw::AirplaneModel model{mc::LoadAirplaneFile(kData + "c172_class.toml")};
  fw::State s;
  fw::Inputs in;
  fw::Outputs y;
  fw::AutopilotState ap;
  double min_h = 1e9, max_h = -1e9;
  explicit Flight(double airspeed = 50) {
    auto t = model.Trim({.airspeed_mps = airspeed, .altitude_m = 300});
    s = t.state, in = t.inputs;
    y = model.Observe(s, in);
  }
  void Fly(const fw::Autopilot& pilot, double seconds, double from_s = 0) {
    const double dt = 1.0 / 32;
    for (int k = 0; k < static_cast<int>(seconds * 32); ++k) {
      fw::AutopilotInputs a;
      a.latitude_rad = y.position_ned(0) / kRe, a.longitude_rad = y.position_ned(1) / kRe;
      a.height_m = y.altitude_m, a.climb_rate_mps = y.rate_of_climb, a.airspeed_mps = y.true_airspeed;
      a.roll_rad = y.roll, a.pitch_rad = y.pitch, a.yaw_rad = y.yaw;
      a.p_radps = y.rates_body(0), a.q_radps = y.rates_body(1), a.r_radps = y.rates_body(2);
      a.sideslip_rad = y.beta, a.on_ground = y.on_ground, a.wheel_height_m = y.wheel_height_m;
      a.have_status = true;
      a.elevator_rad = in.elevator, a.aileron_rad = in.aileron_left, a.rudder_rad = in.rudder;
      a.throttle = in.throttle[0];
      const fw::AutopilotOutputs o = pilot.Step(a, from_s + k * dt, dt, ap);
      in.elevator = o.elevator_rad, in.rudder = o.rudder_rad, in.flap = o.flap_rad, in.gear = o.gear_down;
      in.SetAileron(o.aileron_rad);
      in.SetThrottle(o.throttle);
      y = model.Step(in, dt, s);
      min_h = std::min(min_h, y.altitude_m), max_h = std::max(max_h, y.altitude_m);
    }
  }
};

fw::AutopilotConfig Hold(double height, double heading_deg, double airspeed) {
  fw::AutopilotConfig c;
  fw::AutopilotSegment g;
  g.height_m = height, g.heading_rad = heading_deg * kDeg, g.airspeed_mps = airspeed, g.gear_down = 0;
  c.segments = {g};
  return c;
}

}  // namespace

TEST(FixedwingAutopilot, HoldsTheTrimWithoutABump) {
  Flight f;
  f.Fly(fw::Autopilot(Hold(300, 0, 50)), 30);
  EXPECT_LT(f.max_h - f.min_h, 0.5);
  EXPECT_NEAR(f.y.true_airspeed, 50, 0.2);
  EXPECT_NEAR(f.y.yaw, 0, 0.2 * kDeg);
}

TEST(FixedwingAutopilot, ReachesNewHeightHeadingAndAirspeed) {
  Flight f;
  f.Fly(fw::Autopilot(Hold(340, 90, 45)), 90);
  EXPECT_NEAR(f.y.altitude_m, 340, 2.0);
  EXPECT_NEAR(f.y.yaw, 90 * kDeg, 1.0 * kDeg);
  EXPECT_NEAR(f.y.true_airspeed, 45, 1.0);
  EXPECT_NEAR(f.y.roll, 0, 1.0 * kDeg);
  EXPECT_FALSE(f.y.stalled);
  EXPECT_LT(f.max_h, 345);  // no large overshoot
}

TEST(FixedwingAutopilot, FliesTheWaypointsInOrder) {
  fw::AutopilotConfig c = Hold(300, 0, 50);
  c.segments[0].mode = fw::AutopilotMode::kWaypoints;
  // 2 km east, then 2 km north of that, a little higher.
  c.waypoints = {{0, 2000 / kRe, 300, 50}, {2000 / kRe, 2000 / kRe, 330, 45}};
  Flight f;
  const fw::Autopilot pilot(c);
  int reached_first_at = -1;
  for (int k = 0; k < 200 && !f.ap.waypoints_done; ++k) {
    f.Fly(pilot, 1.0, k);
    if (reached_first_at < 0 && f.ap.waypoint == 1) reached_first_at = k;
  }
  EXPECT_TRUE(f.ap.waypoints_done);
  EXPECT_GT(reached_first_at, 30);  // 2 km and a turn at 50 m/s
  EXPECT_NEAR(f.y.position_ned(0), 2000, c.capture_radius_m + 1);
  EXPECT_NEAR(f.y.position_ned(1), 2000, c.capture_radius_m + 1);
  EXPECT_NEAR(f.y.altitude_m, 330, 5);
}

TEST(FixedwingAutopilot, DistanceAndBearing) {
  double d = 0, b = 0;
  fw::Autopilot::DistanceAndBearing(0, 0, 1000 / kRe, 1000 / kRe, kRe, d, b);
  EXPECT_NEAR(d, 1000 * std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(b, 45 * kDeg, 1e-6);
}

TEST(FixedwingAutopilot, ConfigurationErrorsNameTheKey) {
  auto error = [](const std::string& text) {
    try {
      mc::ReadAutopilotConfig(avfed::fedkit::ParseConfigText(text, "ap.toml"));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("mode = \"cruise\"\nairspeed_mps = 50").find("ap.toml:1:8: key 'mode'"), std::string::npos)
      << error("mode = \"cruise\"");
  EXPECT_NE(error("mode = \"waypoints\"").find("needs a `waypoints` list"), std::string::npos);
  EXPECT_NE(error("[[segments]]\nairspeed_mps = 50\n[[segments]]\nstart_s = 0\n").find("segments[1].start_s"),
            std::string::npos);
  EXPECT_NE(error("airspeed_mps = 50\nthrottle = 0.5").find("key 'throttle': applies to mode \"manual\" only"),
            std::string::npos);
}
