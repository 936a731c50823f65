// Helicopter, winds, IMU, onboard sensors, navaids and navigator federates:
// the same digest in-process, on Cyclone, on Fast DDS and mixed, whatever the start order.
#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

std::string Scenario() { return Source("tests/data/avionics.toml"); }

std::string DigestOf(const std::vector<std::string>& extra, double timeout = 180) {
  const std::string run_id = NextRunId();
  std::vector<std::string> args = {"run", Scenario(), "--run-id", run_id, "--domain", std::to_string(NextDomain())};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = Avfed(args, timeout);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ExpectNothingLeft(run_id);
  return RunDigestOf(r.output);
}

std::string ErrorOf(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = ReadFile(Scenario());
  for (const auto& [re, rep] : edits) text = std::regex_replace(text, std::regex(re), rep);
  const auto r = Avfed({"run", WriteTemp(name, text), "--executive", "inprocess"}, 30);
  EXPECT_NE(r.exit_code, 0) << r.output;
  return r.output;
}

}  // namespace

TEST(Avionics, EveryExecutiveAndVendorGivesTheSameDigest) {
  const auto ref = Avfed({"run", Scenario(), "--executive", "inprocess"});
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  const std::string digest = RunDigestOf(ref.output);
  ASSERT_EQ(digest.size(), 16u);
  EXPECT_EQ(DigestOf({"--dds", "cyclone"}), digest);
  EXPECT_EQ(DigestOf({"--dds", "fastdds"}), digest);
  EXPECT_EQ(DigestOf({"--dds", "mixed", "--shuffle", "--shuffle-seed", "5", "--max-start-delay", "0.3"}), digest);
}

TEST(Avionics, BadConfigurationNamesTheKey) {
  EXPECT_NE(ErrorOf("a1.toml", {{"bias_sigma = 0\\.003048", "bias_sigma = -1.0"}})
                .find("federates.imu_linear_accelerometer.config"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a2.toml", {{"module = \"attitude\"", "module = \"compass\""}})
                .find("key 'federates.imu_attitude.config.module'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a3.toml", {{"model = \"seven_state\"", "model = \"eleven_state\""}}).find("eleven_state"),
            std::string::npos);
  const auto winds_rate = ErrorOf("a4.toml", {{"\\[federates\\.winds\\]\nkind = \"winds\"\nrate = 32",
                                               "[federates.winds]\nkind = \"winds\"\nrate = 16"}});
  EXPECT_NE(winds_rate.find("the winds run at the helicopter's rate"), std::string::npos) << winds_rate;
  const auto no_stations = ErrorOf("a5.toml", {{"stations = \\[[^\\]]*\\] \\}", "stations = [] }"}});
  EXPECT_NE(no_stations.find("stations"), std::string::npos) << no_stations;
  const auto table =
      ErrorOf("a6.toml", {{"ground_track_deg = 90\\.0",
                           "ground_track_deg = 90.0\n[federates.helicopter.config]\ntable_method = \"spline\""}});
  EXPECT_NE(table.find("table_method"), std::string::npos) << table;
}

TEST(Avionics, ANonFiniteStateStopsTheRunNamingFederateStateAndInstant) {
  // A NaN wind (TOML allows nan) poisons the helicopter's state at its first step.
  std::string text = std::regex_replace(ReadFile(Scenario()), std::regex("shear_speeds_mps = \\[3\\.05, 6\\.10\\]"),
                                        "shear_speeds_mps = [nan, nan]");
  const std::string s = WriteTemp("nan.toml", text);
  const std::string run_id = NextRunId();
  const auto r = Avfed({"run", s, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 60);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("federate 'helicopter' failed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at instant 5: helicopter state 'velocity_north' is not finite"), std::string::npos)
      << r.output;
  ExpectNothingLeft(run_id);
}
