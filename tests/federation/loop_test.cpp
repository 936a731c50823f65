// The memo's example run end to end: the same run digest in-process, on Cyclone and on
// Fast DDS; the loop's bad inputs end the run with a message naming the key.
#include <GeographicLib/Geocentric.hpp>

#include <cmath>
#include <map>
#include <numbers>

#include "avfed/helicopter.hpp"
#include "avfed/loop.hpp"
#include "avfed/navaid.hpp"
#include "avfed/type_ops.hpp"
#include "federation_support.hpp"
#include "recorded_samples.hpp"

using namespace avfed::testing;

namespace {

std::string Example() { return Source("scenarios/tmx3491-example.toml"); }

std::string ErrorOf(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits,
                    const std::vector<std::string>& extra_args = {}) {
  std::string text = ReadFile(Example());
  for (const auto& [re, rep] : edits) text = std::regex_replace(text, std::regex(re), rep);
  std::vector<std::string> args = {"run", WriteTemp(name, text), "--executive", "inprocess"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const auto r = Avfed(args, 30);
  EXPECT_NE(r.exit_code, 0) << r.output;
  return r.output;
}

}  // namespace

TEST(MemoExample, FliesWithTheSameDigestInProcessOnCycloneAndOnFastdds) {
  const auto ref = Avfed({"run", Example(), "--executive", "inprocess"});
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  EXPECT_NE(ref.output.find("==== INITIALIZATION"), std::string::npos);
  EXPECT_NE(ref.output.find("==== TIME = 20.0000 S ===="), std::string::npos);
  const std::string digest = RunDigestOf(ref.output);
  for (const char* dds : {"cyclone", "fastdds"}) {
    SCOPED_TRACE(dds);
    const std::string run_id = NextRunId();
    const auto r =
        Avfed({"run", Example(), "--dds", dds, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 180);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), digest);
    ExpectNothingLeft(run_id);
  }
}

TEST(MemoExample, BadLoopInputsNameTheKey) {
  EXPECT_NE(ErrorOf("l1.toml", {{"waypoints = \\[[^\\]]*\\]", "waypoints = []"}}).find("federates.guidance.config"),
            std::string::npos);
  std::string eleven = "waypoints = [";
  for (int i = 0; i < 11; ++i)
    eleven += "{ latitude_deg = 40.6" + std::to_string(i) +
              ", longitude_deg = -74.0, altitude_m = -300.0, velocity_mps = 20.0 },";
  eleven += "]";
  EXPECT_NE(ErrorOf("l2.toml", {{"waypoints = \\[[^\\]]*\\]", eleven}}).find("waypoints"), std::string::npos);
  const auto close = ErrorOf("l3.toml", {{"latitude_deg = 40\\.64, longitude_deg = -74\\.04,",
                                          "latitude_deg = 40.64, longitude_deg = -74.0669,"}});
  EXPECT_NE(close.find("turn radius"), std::string::npos) << close;
  const auto pilot =
      ErrorOf("l4.toml", {{"model = \"enroute\"", "model = \"enroute\"\naccept_pilot_overrides = true"}});
  EXPECT_NE(pilot.find("accept_pilot_overrides"), std::string::npos) << pilot;
  const auto stick = ErrorOf("l5.toml",
                             {{"\\[federates\\.printout\\]",
                               "[federates.pilot]\nkind = \"pilot\"\nrate = 32\nconfig = { source = \"joystick\", "
                               "joystick = { device = \"/dev/input/event-none\" } }\n\n[federates.printout]"}},
                             {"--realtime", "1"});
  // A real-time run opens the device when it starts: the error names the key and the path.
  EXPECT_NE(stick.find("federates.pilot.config.joystick.device"), std::string::npos) << stick;
  EXPECT_NE(stick.find("/dev/input/event-none"), std::string::npos) << stick;
  const auto batch =
      ErrorOf("l6.toml", {{"\\[federates\\.printout\\]",
                           "[federates.pilot]\nkind = \"pilot\"\nrate = 32\nconfig = { source = \"joystick\", joystick "
                           "= { device = \"/dev/input/event0\" } }\n\n[federates.printout]"}});
  EXPECT_NE(batch.find("real-time run"), std::string::npos) << batch;
}

namespace {
std::string FederateDigest(const std::string& output, const std::string& name) {
  const std::string key = "  federate " + name + " ";
  const auto p = output.find(key);
  if (p == std::string::npos) return "";
  const auto d = output.find("digest ", p);
  return output.substr(d + 7, 16);
}
}  // namespace

TEST(MemoExample, ReplayedSensorsDriveTheLiveLoopBitForBit) {
  // Record the example; then replay the helicopter, winds, IMU, navigator and cockpit topics into a
  // federation whose estimator, guidance and control are live.
  const std::string file = "/tmp/avfed-" + std::to_string(getpid()) + "-example.mcap";
  const auto rec = Avfed({"run", Example(), "--record", file, "--domain", std::to_string(NextDomain())}, 180);
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  const auto rep = Avfed({"replay", file, "--federates",
                          "helicopter,winds,imu_attitude,imu_rate_gyro,imu_linear_accelerometer,navigator,cockpit",
                          "--dds", "mixed", "--domain", std::to_string(NextDomain())},
                         180);
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  for (const char* live : {"estimator", "guidance", "control"}) {
    EXPECT_EQ(FederateDigest(rep.output, live), FederateDigest(rec.output, live)) << live;
    EXPECT_EQ(FederateDigest(rep.output, live).size(), 16u);
  }
  EXPECT_EQ(RunDigestOf(rep.output), RunDigestOf(rec.output));
}

TEST(MemoExample, AFederateThatDiesBeforeJoiningEndsTheRunAtOnce) {
  std::string text = std::regex_replace(ReadFile(Example()), std::regex("config = \\{ model = \"velocity\" \\}"),
                                        "config = { model = \"velocity\", gian = 1 }");
  const std::string run_id = NextRunId();
  const auto r =
      Avfed({"run", WriteTemp("dies.toml", text), "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 60);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_LT(r.seconds, 15) << r.output;
  EXPECT_NE(r.output.find("federate 'control'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gian"), std::string::npos) << r.output;
  ExpectNothingLeft(run_id);
}

// Model-2 navaids and the Kalman filter's linearize = "nominal" take the guidance's nominal
// position of the previous instant as the desired position (memo "External Navaids"). Recorded
// from the memo example with a DME added: each nominal range equals the spherical-Earth distance
// (GeographicLib, R = 6378163.1 m, TM X-3491) from the station to guidance's nominal position one
// frame earlier; at the first instant, before guidance has published, to the actual position.
TEST(MemoExample, NavaidNominalMeasurementsUseTheGuidanceNominalPosition) {
  const std::string dme =
      "[federates.dme]\nkind = \"dme\"\nrate = 32\nconfig = { model = \"with_nominal\", noise_sigma_m = 5.0, stations "
      "= [\n"
      "  { name = \"JFK\", lat_deg = 40.63, lon_deg = -73.77, alt_m = 5.0 },\n"
      "  { name = \"LGA\", lat_deg = 40.78, lon_deg = -73.87, alt_m = 5.0 },\n"
      "  { name = \"EWR\", lat_deg = 40.69, lon_deg = -74.17, alt_m = 5.0 } ] }\n\n";
  std::string text = ReadFile(Example());
  text =
      std::regex_replace(text, std::regex("config = \\{ model = \"perfect\" \\}"),
                         "config = { model = \"kalman\", kalman = { linearize = \"nominal\" }, navaids = [\"dme\"] }");
  text = std::regex_replace(text, std::regex("\\[federates\\.printout\\]"), dme + "[federates.printout]");
  const std::string scenario = WriteTemp("nominal.toml", text);
  const std::string file = WriteTemp("nominal.mcap", "");
  const auto ref = Avfed({"run", scenario, "--executive", "inprocess", "--record", file});
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  // The estimator reads guidance too (previous instant): federated runs keep the digest.
  const std::string run_id = NextRunId();
  const auto fed = Avfed({"run", scenario, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 180);
  EXPECT_EQ(fed.exit_code, 0) << fed.output;
  EXPECT_EQ(RunDigestOf(fed.output), RunDigestOf(ref.output));
  ExpectNothingLeft(run_id);

  std::map<std::int64_t, avfed::msg::DmeRanges> ranges;
  std::map<std::int64_t, avfed::msg::GuidanceCommand> guidance;
  std::map<std::int64_t, avfed::msg::HelicopterOutput> truth;
  ReadRecorded(file, Into("dme", ranges), Into("guidance", guidance), Into("helicopter", truth));
  ASSERT_EQ(ranges.size(), 641u);
  ASSERT_EQ(guidance.size(), 641u);
  constexpr double kDeg = std::numbers::pi / 180.0;
  const GeographicLib::Geocentric sphere(6378163.1, 0.0);
  const double stations[3][3] = {{40.63, -73.77, 5.0}, {40.78, -73.87, 5.0}, {40.69, -74.17, 5.0}};
  auto distance = [&](long station, double lat_rad, double lon_rad, double altitude_down_m) {
    double a[3], b[3];
    sphere.Forward(stations[station][0], stations[station][1], stations[station][2], a[0], a[1], a[2]);
    sphere.Forward(lat_rad / kDeg, lon_rad / kDeg, -altitude_down_m, b[0], b[1], b[2]);
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  };
  int checked = 0, far_from_actual = 0;
  for (const auto& [instant, r] : ranges) {
    const auto& h = truth.at(instant);
    for (int c = 0; c < 3; ++c) {
      if (!r.valid[c]) continue;
      const long st = r.station_index[c];
      ASSERT_GE(st, 0);
      ASSERT_LT(st, 3);
      const double actual = distance(st, h.latitude_rad, h.longitude_rad, h.altitude_down_m);
      if (instant == 0) {
        EXPECT_NEAR(r.nominal_range_m[c], actual, 1e-6) << "channel " << c;
        continue;
      }
      const auto& g = guidance.at(instant - 1);
      EXPECT_NEAR(r.nominal_range_m[c],
                  distance(st, g.nominal_latitude_rad, g.nominal_longitude_rad, g.nominal_altitude_down_m), 1e-6)
          << "instant " << instant << " channel " << c;
      far_from_actual += std::abs(r.nominal_range_m[c] - actual) > 0.5;
      ++checked;
    }
  }
  EXPECT_GT(checked, 600);
  // The helicopter starts 30 m behind and 3 m off the nominal path: the two positions differ.
  EXPECT_GT(far_from_actual, checked / 2);
  std::printf("[ nominal ] %d nominal ranges checked, %d more than 0.5 m from the actual-position range\n", checked,
              far_from_actual);
}
