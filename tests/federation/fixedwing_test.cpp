// The Whirlwind airplane in the federation: the fixed-wing federate in the helicopter's place with
// the unchanged avionics (IMU, air data, DME, navigator, estimator, cockpit, printer), flown by its
// autopilot. Federated runs on Cyclone, Fast DDS and mixed give the digest of the in-process run of
// the same scenario (computed here), and every scenario is physically sane.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>

#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

std::string Scenario(const std::string& name) { return Source("scenarios/whirlwind-" + name + ".toml"); }

ProcessResult RunOk(const std::string& scenario, const std::vector<std::string>& extra, double timeout = 180) {
  const std::string run_id = NextRunId();
  std::vector<std::string> args = {"run", scenario, "--run-id", run_id, "--domain", std::to_string(NextDomain())};
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = Avfed(args, timeout);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ExpectNothingLeft(run_id);
  return r;
}

// The airplane's summary line, parsed.
struct Summary {
  double min_height = 0, max_height = 0, min_airspeed = 0, max_alpha_deg = 0, stall_warning_s = 0;
  int stalls = -1;
  bool on_ground_at_end = false;
  double touchdown_sink = 0;
};

Summary SummaryOf(const std::string& output) {
  static const std::regex re(
      "summary: airborne height ([-0-9.]+) \\.\\. ([-0-9.]+) m, minimum airspeed ([-0-9.]+) m/s, maximum alpha "
      "([-0-9.]+) deg, stalls ([0-9]+), stall warning ([0-9.]+) s, on ground at end (yes|no), last touchdown sink rate "
      "([-0-9.]+) m/s");
  std::smatch m;
  Summary s;
  EXPECT_TRUE(std::regex_search(output, m, re)) << output;
  if (m.empty()) return s;
  s.min_height = std::stod(m[1]), s.max_height = std::stod(m[2]), s.min_airspeed = std::stod(m[3]);
  s.max_alpha_deg = std::stod(m[4]), s.stalls = std::stoi(m[5]), s.stall_warning_s = std::stod(m[6]);
  s.on_ground_at_end = m[7] == "yes", s.touchdown_sink = std::stod(m[8]);
  return s;
}

std::string InProcessDigest(const std::string& scenario, std::string* output = nullptr) {
  const auto r = Avfed({"run", scenario, "--executive", "inprocess"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (output) *output = r.output;
  const std::string digest = RunDigestOf(r.output);
  EXPECT_EQ(digest.size(), 16u) << r.output;
  return digest;
}

}  // namespace

TEST(Whirlwind, CruiseHoldsItsHeightFederatedOnEveryVendorWithTheInProcessDigest) {
  std::string out;
  const std::string ref = InProcessDigest(Scenario("cruise"), &out);
  const Summary s = SummaryOf(out);
  // Trimmed at 450 m and 70 m/s in turbulence: the autopilot holds the height within a few metres,
  // far from the stall.
  EXPECT_GT(s.min_height, 445);
  EXPECT_LT(s.max_height, 455);
  EXPECT_GT(s.min_airspeed, 60);
  EXPECT_EQ(s.stalls, 0);
  EXPECT_EQ(s.stall_warning_s, 0);
  EXPECT_FALSE(s.on_ground_at_end);
  const auto cyclone = RunOk(Scenario("cruise"), {"--dds", "cyclone"});
  EXPECT_EQ(RunDigestOf(cyclone.output), ref);
  // The avionics ran unchanged on the airplane: each published (the summary lists its digest).
  for (const char* f : {"imu_rate_gyro", "air_data", "dme", "navigator", "estimator", "cockpit"})
    EXPECT_TRUE(std::regex_search(cyclone.output, std::regex(std::string("federate ") + f + " +digest [0-9a-f]{16}")))
        << f << "\n"
        << cyclone.output;
  EXPECT_EQ(RunDigestOf(RunOk(Scenario("cruise"), {"--dds", "fastdds"}).output), ref);
}

TEST(Whirlwind, TheMemosWaypointsAreFlownFederatedWithTheInProcessDigest) {
  std::string out;
  const std::string ref = InProcessDigest(Scenario("waypoints"), &out);
  EXPECT_NE(out.find("waypoints reached 3 of 3"), std::string::npos) << out;
  const Summary s = SummaryOf(out);
  EXPECT_EQ(s.stalls, 0);
  EXPECT_GT(s.min_height, 243.8 - 10);  // never far below the last waypoint's height
  EXPECT_LT(s.max_height, 426.7 + 5);
  // Federated: the first leg and the turn at the second waypoint (30 s, a few seconds of wall time),
  // against the in-process run of the same file.
  std::string text = ReadFile(Scenario("waypoints"));
  text = std::regex_replace(text, std::regex("\nduration = 90\n"), "\nduration = 30\n");
  const std::string short_file = WriteTemp("whirlwind-waypoints-30s.toml", text);
  const std::string short_ref = InProcessDigest(short_file);
  EXPECT_NE(short_ref, ref);
  EXPECT_EQ(RunDigestOf(RunOk(short_file, {"--dds", "mixed"}).output), short_ref);
  EXPECT_EQ(RunDigestOf(RunOk(short_file, {"--dds", "fastdds"}).output), short_ref);
}

// The vehicle interface is self-consistent for the airplane: the latitude, longitude and altitude
// it publishes (the flat field placed on TM X-3491's sphere) are the integral of the NED velocity
// it publishes, as the navigator and the navaids assume. From a recording of the cruise.
TEST(Whirlwind, PublishedPositionIsTheIntegralOfThePublishedVelocity) {
  const std::string mcap = "/tmp/avfed-" + std::to_string(getpid()) + "-cruise.mcap";
  const std::string csv_dir = "/tmp/avfed-" + std::to_string(getpid()) + "-cruise-csv";
  ASSERT_EQ(Avfed({"run", Scenario("cruise"), "--executive", "inprocess", "--record", mcap}).exit_code, 0);
  const auto exported = Avfed({"mcap", "export", mcap, "--csv", csv_dir});
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  std::istringstream in(ReadFile(csv_dir + "/helicopter.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string f; std::getline(h, f, ',');) names.push_back(f);
  }
  auto column = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    EXPECT_NE(it, names.end()) << n;
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t t_c = column("time_s"), lat_c = column("latitude_rad"), lon_c = column("longitude_rad"),
                    alt_c = column("altitude_down_m"), vn_c = column("velocity_ned_mps[0]"),
                    ve_c = column("velocity_ned_mps[1]"), vd_c = column("velocity_ned_mps[2]");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::istringstream l(line);
    for (std::string f; std::getline(l, f, ',');) r.push_back(std::stod(f));
    rows.push_back(r);
  }
  ASSERT_GT(rows.size(), 600u);
  constexpr double kRadius = 6378163.1;  // TM X-3491's Earth
  double north = 0, east = 0, down = 0;  // trapezoidal integrals of the velocity
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double dt = rows[k][t_c] - rows[k - 1][t_c];
    north += 0.5 * dt * (rows[k][vn_c] + rows[k - 1][vn_c]);
    east += 0.5 * dt * (rows[k][ve_c] + rows[k - 1][ve_c]);
    down += 0.5 * dt * (rows[k][vd_c] + rows[k - 1][vd_c]);
  }
  const auto& a = rows.front();
  const auto& b = rows.back();
  EXPECT_GT(east, 1300);  // 20 s at 70 m/s heading east
  EXPECT_NEAR((b[lat_c] - a[lat_c]) * kRadius, north, 0.5);
  EXPECT_NEAR((b[lon_c] - a[lon_c]) * kRadius * std::cos(a[lat_c]), east, 0.5);
  EXPECT_NEAR(b[alt_c] - a[alt_c], down, 0.1);
  std::filesystem::remove_all(csv_dir);
  std::filesystem::remove(mcap);
  std::filesystem::remove(mcap + ".scenario.toml");
}

TEST(Whirlwind, TakeOffLeavesTheGroundAndClimbs) {
  std::string out;
  InProcessDigest(Scenario("takeoff"), &out);
  const Summary s = SummaryOf(out);
  EXPECT_FALSE(s.on_ground_at_end);
  EXPECT_GT(s.max_height, 200);  // climbing toward 300 m after 60 s
  EXPECT_EQ(s.stalls, 0);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("last lift-off at ([-0-9.]+) s, ([-0-9.]+) m from the start")))
      << out;
  EXPECT_GT(std::stod(m[1]), 5);
  // A DC-3 class twin at full power lifts off after several hundred metres, not 50 m, not 2 km.
  EXPECT_GT(std::stod(m[2]), 300);
  EXPECT_LT(std::stod(m[2]), 1500);
}

TEST(Whirlwind, LandingTouchesDownGentlyAndStops) {
  std::string out;
  InProcessDigest(Scenario("landing"), &out);
  const Summary s = SummaryOf(out);
  EXPECT_TRUE(s.on_ground_at_end);
  EXPECT_GT(s.touchdown_sink, 0);
  EXPECT_LT(s.touchdown_sink, 2.0);  // flared: below the 3 deg approach's 2.4 m/s sink
  EXPECT_EQ(s.stalls, 0);
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(out, m, std::regex("touchdowns 1, the last at ([0-9.]+) s, final groundspeed ([0-9.]+)")))
      << out;
  EXPECT_LT(std::stod(m[2]), 0.5);
}

TEST(Whirlwind, StallWarnsStallsAndRecoversAndThePilotFeelsIt) {
  std::string out;
  InProcessDigest(Scenario("stall"), &out);
  const Summary s = SummaryOf(out);
  EXPECT_GE(s.stalls, 1);
  EXPECT_GT(s.stall_warning_s, 1);
  EXPECT_GT(s.min_height, 300);  // recovered with height to spare
  EXPECT_FALSE(s.on_ground_at_end);
  // The pilot federate read control_feel: the buffet at full intensity while stalled.
  EXPECT_TRUE(
      std::regex_search(out, std::regex("avfed pilot 'pilot': control feel: peak column [0-9.]+ N, .*buffet 1\\.00")))
      << out;
  // Alpha beyond the tables' axes is clamped, counted and reported by the airplane federate.
  EXPECT_NE(out.find("table lookups out of range, clamped to the tables' ends"), std::string::npos) << out;
}

TEST(Whirlwind, BadConfigurationNamesTheFileAndKey) {
  auto error = [](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = ReadFile(Scenario("cruise"));
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const auto r = Avfed({"run", WriteTemp(name, text), "--executive", "inprocess"}, 30);
    EXPECT_NE(r.exit_code, 0) << r.output;
    return r.output;
  };
  const auto mode = error("w1.toml", "mode = \"hold\"", "mode = \"cruise\"");
  EXPECT_NE(mode.find("key 'federates.autopilot.config.mode'"), std::string::npos) << mode;
  const auto data = error("w2.toml", "airplane = \"dc3_class\"", "data = \"no-such-airplane.toml\"");
  EXPECT_NE(data.find("key 'federates.airplane.config.data': cannot open the airplane data file"), std::string::npos)
      << data;
  const auto set = error("w5.toml", "airplane = \"dc3_class\"", "airplane = \"b52_class\"");
  EXPECT_NE(set.find("key 'federates.airplane.config.airplane': no coefficient set 'b52_class'"), std::string::npos)
      << set;
  const auto slow = error("w3.toml", "height_m = 450.0, airspeed_mps = 70.0, heading_deg",
                          "height_m = 450.0, airspeed_mps = 5.0, heading_deg");
  EXPECT_NE(slow.find("federates.airplane.config.initial"), std::string::npos) << slow;
  const auto typo = error("w4.toml", "heading_deg = 90.0, airspeed_mps = 70.0 }",
                          "heading_deg = 90.0, airspeed_mps = 70.0, hight_m = 1 }");
  EXPECT_NE(typo.find("hight_m"), std::string::npos) << typo;
}
