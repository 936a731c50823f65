// The memo's example run end to end (issue 5): the same run digest in-process, on Cyclone and on
// Fast DDS; the loop's bad inputs end the run with a message naming the key.
#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

std::string Example() { return Source("scenarios/tmx3491-example.toml"); }

std::string ErrorOf(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits,
                    const std::map<std::string, std::string>& env = {}) {
  std::string text = ReadFile(Example());
  for (const auto& [re, rep] : edits) text = std::regex_replace(text, std::regex(re), rep);
  const auto r = Avfed({"run", WriteTemp(name, text), "--executive", "inprocess"}, 30, env);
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
    const auto r = Avfed({"run", Example(), "--dds", dds, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 180);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), digest);
    ExpectNothingLeft(run_id);
  }
}

TEST(MemoExample, PrintsInFeetWithUnitsUs) {
  const auto r = Avfed({"run", Example(), "--executive", "inprocess", "--units", "us"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("altitude_down[ft]"), std::string::npos);
}

TEST(MemoExample, BadLoopInputsNameTheKey) {
  EXPECT_NE(ErrorOf("l1.toml", {{"waypoints = \\[[^\\]]*\\]", "waypoints = []"}}).find("federates.guidance.config"), std::string::npos);
  std::string eleven = "waypoints = [";
  for (int i = 0; i < 11; ++i) eleven += "{ latitude_deg = 40.6" + std::to_string(i) + ", longitude_deg = -74.0, altitude_m = -300.0, velocity_mps = 20.0 },";
  eleven += "]";
  EXPECT_NE(ErrorOf("l2.toml", {{"waypoints = \\[[^\\]]*\\]", eleven}}).find("waypoints"), std::string::npos);
  const auto close = ErrorOf("l3.toml", {{"latitude_deg = 40\\.64, longitude_deg = -74\\.04,", "latitude_deg = 40.64, longitude_deg = -74.0669,"}});
  EXPECT_NE(close.find("turn radius"), std::string::npos) << close;
  const auto pilot = ErrorOf("l4.toml", {{"model = \"enroute\"", "model = \"enroute\"\naccept_pilot_overrides = true"}});
  EXPECT_NE(pilot.find("accept_pilot_overrides"), std::string::npos) << pilot;
  const auto stick = ErrorOf("l5.toml", {{"\\[federates\\.printout\\]",
                                          "[federates.pilot]\nkind = \"pilot\"\nrate = 32\nconfig = { source = \"joystick\", joystick = { device = \"/dev/input/event-none\" } }\n\n[federates.printout]"}},
                             {{"AVFED_REALTIME", "1"}});
  EXPECT_NE(stick.find("/dev/input/event-none"), std::string::npos) << stick;
  const auto batch = ErrorOf("l6.toml", {{"\\[federates\\.printout\\]",
                                          "[federates.pilot]\nkind = \"pilot\"\nrate = 32\nconfig = { source = \"joystick\", joystick = { device = \"/dev/input/event0\" } }\n\n[federates.printout]"}});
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
  // federation whose estimator, guidance and control are live (issue 6 acceptance).
  const std::string file = "/tmp/avfed-" + std::to_string(getpid()) + "-example.mcap";
  const auto rec = Avfed({"run", Example(), "--record", file, "--domain", std::to_string(NextDomain())}, 180);
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  const auto rep = Avfed({"replay", file, "--federates", "helicopter,winds,imu_attitude,imu_rate_gyro,imu_linear_accelerometer,navigator,cockpit",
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
  const auto r = Avfed({"run", WriteTemp("dies.toml", text), "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 60);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_LT(r.seconds, 15) << r.output;
  EXPECT_NE(r.output.find("federate 'control'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gian"), std::string::npos) << r.output;
  ExpectNothingLeft(run_id);
}
