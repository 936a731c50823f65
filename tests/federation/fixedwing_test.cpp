// The Whirlwind airplane in the federation: the fixed-wing federate in the helicopter's place with
// the unchanged avionics (IMU, air data, DME, navigator, estimator, cockpit, printer), flown by its
// autopilot. Federated runs on Cyclone, Fast DDS and mixed give the digest of the in-process run of
// the same scenario (computed here), and every scenario is physically sane.
#include <regex>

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
