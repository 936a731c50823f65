// The memo's way of flying, end to end through `avfed run`: the example's figures at 0, 10 and
// 20 s (a regression guard taken from the run itself) and their physical consistency (the CLIMB
// law's 10 ft/s descent, the nose on the track, the track held, the groundspeed ramp); the
// approach flown down to the hover over the pad in-process and federated; the memo-style printout.
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "avfed/helicopter.hpp"
#include "avfed/loop.hpp"
#include "federation_support.hpp"
#include "recorded_samples.hpp"

using namespace avfed::testing;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kFt = 0.3048;
constexpr double kRe = 6378163.1;

std::string Example() { return Source("scenarios/tmx3491-example.toml"); }
std::string Approach() { return Source("scenarios/tmx3491-approach.toml"); }

double Wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

struct Flight {
  std::map<std::int64_t, avfed::msg::HelicopterOutput> heli;
  std::map<std::int64_t, avfed::msg::GuidanceCommand> guidance;
  std::map<std::int64_t, avfed::msg::StickCommand> sticks;
};

Flight ReadFlight(const std::string& file) {
  Flight f;
  ReadRecorded(file, Into("helicopter", f.heli), Into("guidance", f.guidance), Into("control_sticks", f.sticks));
  return f;
}

Flight Fly(const std::string& scenario, const std::string& name, std::string* output = nullptr) {
  const std::string file = WriteTemp(name + ".mcap", "");
  const auto r = Avfed({"run", scenario, "--executive", "inprocess", "--record", file});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (output) *output = r.output;
  return ReadFlight(file);
}

double Track(const avfed::msg::HelicopterOutput& h) { return std::atan2(h.velocity_ned_mps[1], h.velocity_ned_mps[0]); }

}  // namespace

TEST(MemoFlight, ExampleFiguresAtZeroTenAndTwentySeconds) {
  const Flight f = Fly(Example(), "memo-figures");
  ASSERT_EQ(f.heli.size(), 641u);
  ASSERT_EQ(f.guidance.size(), 641u);
  const auto& start = f.heli.at(0);
  // Regression guard: the run's own values (they change only with a deliberate model change).
  struct Figure {
    std::int64_t instant;
    double north_ft, east_ft, z_ft, groundspeed_ftps, zdot_ftps, heading_deg, pitch_deg;
    double cmd_groundspeed_ftps, cmd_zdot_ftps, cmd_heading_deg;
  };
  const Figure figures[] = {
      {0, 0.0, 0.0, -1389.96, 103.000, 0.0, 97.525, 3.7265, 99.969, -1.943, 90.000},
      {320, -2.251, 956.258, -1328.232, 90.206, 9.648, 90.335, 6.1055, 90.127, 9.657, 90.057},
      {640, -1.418, 1808.093, -1229.557, 80.289, 9.940, 89.968, 6.4072, 80.284, 9.922, 89.925},
  };
  for (const Figure& x : figures) {
    SCOPED_TRACE("t = " + std::to_string(x.instant / 32.0) + " s");
    const auto& h = f.heli.at(x.instant);
    const auto& g = f.guidance.at(x.instant);
    const double north = (h.latitude_rad - start.latitude_rad) * kRe / kFt;
    const double east = (h.longitude_rad - start.longitude_rad) * kRe * std::cos(start.latitude_rad) / kFt;
    EXPECT_NEAR(north, x.north_ft, 0.01);
    EXPECT_NEAR(east, x.east_ft, 0.01);
    EXPECT_NEAR(h.altitude_down_m / kFt, x.z_ft, 0.01);
    EXPECT_NEAR(h.groundspeed_mps / kFt, x.groundspeed_ftps, 0.001);
    EXPECT_NEAR(h.velocity_ned_mps[2] / kFt, x.zdot_ftps, 0.001);
    EXPECT_NEAR(h.yaw_rad / kDeg, x.heading_deg, 0.001);
    EXPECT_NEAR(h.pitch_rad / kDeg, x.pitch_deg, 0.0001);
    EXPECT_NEAR(g.groundspeed_mps / kFt, x.cmd_groundspeed_ftps, 0.001);
    EXPECT_NEAR(-g.climb_rate_mps / kFt, x.cmd_zdot_ftps, 0.001);
    EXPECT_NEAR(g.heading_rad / kDeg, x.cmd_heading_deg, 0.001);
  }
  // Physical consistency of the memo's laws over the run.
  double max_track_err = 0, max_heading_err = 0, min_descent = 1e9, max_descent = 0;
  for (const auto& [k, h] : f.heli) {
    const auto& g = f.guidance.at(k);
    const double t = k / 32.0;
    max_track_err = std::max(max_track_err, std::fabs(Wrap(Track(h) - g.track_rad)));
    if (t >= 5.0) max_heading_err = std::max(max_heading_err, std::fabs(Wrap(h.yaw_rad - g.track_rad)));
    if (t >= 8.0) {
      min_descent = std::min(min_descent, -g.climb_rate_mps / kFt);
      max_descent = std::max(max_descent, -g.climb_rate_mps / kFt);
    }
    EXPECT_NEAR(g.heading_rad, g.track_rad, 1e-12) << t;  // heading mode "track": PSIHRC = the track
  }
  std::printf(
      "memo example: max track error %.2f deg, heading - track after 5 s <= %.2f deg, descent command after 8 s "
      "%.2f..%.2f ft/s\n",
      max_track_err / kDeg, max_heading_err / kDeg, min_descent, max_descent);
  EXPECT_LE(max_track_err, 1.5 * kDeg);     // the memo holds the track within about 1.4 deg
  EXPECT_LE(max_heading_err, 1.0 * kDeg);   // the nose on the track once the initial step settles
  EXPECT_NEAR(min_descent, 10.0, 0.5);      // CLIMB: 10 ft/s from the start of the leg
  EXPECT_NEAR(max_descent, 10.0, 0.5);
  EXPECT_NEAR(f.guidance.at(0).heading_rad, 90.0 * kDeg, 1e-6);  // PSIHRC = 90 deg at t = 0
  // VELCOM: 100 -> 80 ft/s at the 0.3 m/s^2 (0.98 ft/s^2) bound.
  EXPECT_NEAR(f.guidance.at(0).groundspeed_mps, 30.48 - 0.3 / 32.0, 1e-9);
  const double ramp = (f.guidance.at(32).groundspeed_mps - f.guidance.at(608).groundspeed_mps) / 18.0;
  EXPECT_NEAR(ramp, 0.3, 1e-9);
}

TEST(MemoFlight, ApproachEndsInAHoverOverThePadInProcessAndFederated) {
  std::string output;
  const Flight f = Fly(Approach(), "approach", &output);
  ASSERT_FALSE(f.heli.empty());
  constexpr double kPadLat = 40.6636 * kDeg, kPadLon = -74.025 * kDeg, kHoverHeight = 10.0;
  const double limits[4] = {0.127, 0.127, 0.127, 0.0762};  // full throw (ch47b.toml)
  double max_throw = 0;
  for (const auto& [k, s] : f.sticks) {
    const double v[4] = {s.longitudinal_m, s.collective_m, s.lateral_m, s.directional_m};
    for (int i = 0; i < 4; ++i) max_throw = std::max(max_throw, std::fabs(v[i]) / limits[i]);
  }
  const auto& [last_k, h] = *f.heli.rbegin();
  const auto& g = f.guidance.at(last_k);
  const double n = (h.latitude_rad - kPadLat) * kRe, e = (h.longitude_rad - kPadLon) * kRe * std::cos(kPadLat);
  std::printf("approach at %.1f s: phase %ld, %.2f m from the pad, %.2f m high, groundspeed %.3f m/s, max stick %.0f %%\n",
              last_k / 32.0, static_cast<long>(g.phase), std::hypot(n, e), -h.altitude_down_m, h.groundspeed_mps,
              100.0 * max_throw);
  EXPECT_EQ(g.phase, 3);  // hover over the pad
  EXPECT_LT(std::hypot(n, e), 15.0);
  EXPECT_NEAR(-h.altitude_down_m, kHoverHeight, 3.0);
  EXPECT_LT(h.groundspeed_mps, 1.0);
  EXPECT_LT(max_throw, 0.9);  // no stick near its limit on the way down
  // Federated (Cyclone and Fast DDS together): the same flight.
  const std::string run_id = NextRunId();
  const auto fed =
      Avfed({"run", Approach(), "--dds", "mixed", "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 300);
  EXPECT_EQ(fed.exit_code, 0) << fed.output;
  EXPECT_EQ(RunDigestOf(fed.output), RunDigestOf(output));
  ExpectNothingLeft(run_id);
}

TEST(MemoFlight, UsUnitsPrintTheMemoNames) {
  const auto r = Avfed({"run", Example(), "--executive", "inprocess", "--units", "us"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The columns printed for each topic at 10 s.
  const auto at = r.output.find("==== TIME = 10.0000 S ====");
  ASSERT_NE(at, std::string::npos) << r.output;
  std::map<std::string, std::vector<std::string>> columns;
  std::istringstream lines(r.output.substr(at, r.output.find("==== TIME = 20", at) - at));
  std::string topic;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line.rfind("====", 0) == 0) continue;
    if (line[0] != ' ') {
      topic = line.substr(0, line.find(' '));
      continue;
    }
    std::istringstream words(line);
    std::string name, eq, value, unit;
    while (words >> name >> eq >> value) {
      ASSERT_EQ(eq, "=") << line;
      columns[topic].push_back(name);
      if (name.find('[') == std::string::npos) words >> unit;  // memo names carry a unit word
    }
  }
  using V = std::vector<std::string>;
  EXPECT_EQ(columns["helicopter"],
            (V{"XH", "YH", "ZH", "XDOTVH", "ZDOTH", "UH", "VH", "WH", "THEH", "PHIH", "PSIH", "PH", "QH", "RH"}));
  EXPECT_EQ(columns["guidance"], (V{"XDOTGSC", "ZGSC", "ZDOTGSC", "PSIHRC"}));
  EXPECT_EQ(columns["control_sticks"], (V{"DCC(1)", "DCC(2)", "DCC(3)", "DCC(4)"}));
  EXPECT_EQ(columns["imu_rate_gyro"], (V{"PI", "QI", "RI"}));
  EXPECT_EQ(columns["imu_linear_accelerometer"], (V{"AXI", "AYI", "AZI"}));
  EXPECT_FALSE(columns["navigator"].empty());  // no memo names: every field, in feet
  // Values in the memo's units: PSIHRC in degrees, ZDOTGSC in ft/s positive down.
  EXPECT_NE(r.output.find("PSIHRC  =      90.05667 DEG"), std::string::npos) << r.output.substr(at, 2000);
  EXPECT_NE(r.output.find("ZDOTGSC =       9.65724 FT/S"), std::string::npos);
  // The full field dump stays available.
  std::string text = std::regex_replace(ReadFile(Example()), std::regex("config = \\{ topics = "),
                                        "config = { layout = \"fields\", topics = ");
  const auto fields = Avfed({"run", WriteTemp("fields.toml", text), "--executive", "inprocess", "--units", "us"});
  ASSERT_EQ(fields.exit_code, 0) << fields.output;
  EXPECT_NE(fields.output.find("altitude_down[ft] = "), std::string::npos);
  EXPECT_EQ(fields.output.find("XDOTGSC"), std::string::npos);
}

TEST(MemoFlight, BadGuidanceInputNamesTheKey) {
  auto error_of = [](const std::string& name, const std::string& from, const std::string& to) {
    const std::string text = std::regex_replace(ReadFile(Example()), std::regex(from), to);
    const auto r = Avfed({"run", WriteTemp(name, text), "--executive", "inprocess"}, 30);
    EXPECT_NE(r.exit_code, 0) << r.output;
    return r.output;
  };
  const auto mode = error_of("mode.toml", "model = \"enroute\"", "model = \"enroute\"\nheading_mode = \"nose_first\"");
  EXPECT_NE(mode.find("federates.guidance.config.heading_mode"), std::string::npos) << mode;
  EXPECT_NE(mode.find("track, crab"), std::string::npos) << mode;
  const auto layout =
      error_of("layout.toml", "config = \\{ topics = ", "config = { layout = \"memoir\", topics = ");
  EXPECT_NE(layout.find("federates.printout.config.layout"), std::string::npos) << layout;
  // A waypoint's own descent rate beyond the STABDER table: clamped with a warning naming it.
  const std::string text = std::regex_replace(
      ReadFile(Example()), std::regex("model = \"enroute\""),
      "model = \"enroute\"\nwaypoint_descent_rates = true\nclimb_rate_limit_mps = 12.0");
  const std::string clamped = std::regex_replace(text, std::regex("altitude_m = -426.7, velocity_mps = 30.48 \\}"),
                                                 "altitude_m = -426.7, velocity_mps = 30.48, descent_rate_mps = 15.0 }");
  const auto r = Avfed({"run", WriteTemp("clamp.toml", clamped), "--executive", "inprocess"}, 30);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("federates.guidance.config.waypoints[0].descent_rate_mps"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("clamped to 10.16"), std::string::npos) << r.output;
}
