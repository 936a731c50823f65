// A process that dies mid-run ends the run quickly, by name and instant, with nothing left over.
#include <signal.h>

#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

// A long run paced to the wall clock, so there is time to kill something in the middle of it.
std::string LongRun() { return MultirateWith("long.toml", {{"duration = 5 ", "duration = 600 "}}); }

int WaitForPid(const std::string& needle, double timeout_s) {
  for (int i = 0; i < timeout_s * 50; ++i) {
    auto p = ProcessesMatching(needle);
    if (!p.empty()) return p.front();
    usleep(20000);
  }
  return -1;
}

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

class KilledFederate : public ::testing::TestWithParam<std::string> {};

TEST_P(KilledFederate, MasterEndsTheRunWithinTwoSecondsNamingItAndTheInstant) {
  const std::string run_id = NextRunId(), domain = std::to_string(NextDomain());
  BackgroundProcess run(
      {Bin("avfed"), "run", LongRun(), "--dds", GetParam(), "--realtime", "1", "--run-id", run_id, "--domain", domain});
  const int victim = WaitForPid("--name damper --run-id " + run_id, 20);
  ASSERT_GT(victim, 0);
  sleep(2);  // well into the run
  const double killed_at = Now();
  kill(victim, SIGKILL);
  // The run ends when the master reports the failure; the processes then tear DDS down and exit.
  ASSERT_TRUE(run.WaitForOutput("run failed:", 10));
  const double reported = Now() - killed_at;
  const auto r = run.Wait(20);
  const double exited = Now() - killed_at;
  std::printf("killed %s federate: run failed after %.2f s, every process gone after %.2f s\n", GetParam().c_str(),
              reported, exited);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_LT(reported, 2.0) << r.output;
  EXPECT_LT(exited, 4.0) << r.output;
  EXPECT_NE(r.output.find("federate 'damper' stopped responding"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("last completed instant"), std::string::npos) << r.output;
  // Shared memory is on (the default): whatever the killed process left behind (a Fast DDS
  // segment, an iceoryx port) must not disturb the next run, started at once on the same domain.
  const auto reference = Avfed({"run", Source("tests/data/multirate.toml"), "--executive", "inprocess"});
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const std::string next_id = NextRunId();
  const auto next =
      Avfed({"run", Source("tests/data/multirate.toml"), "--dds", GetParam(), "--run-id", next_id, "--domain", domain}, 120);
  EXPECT_EQ(next.exit_code, 0) << next.output;
  EXPECT_EQ(RunDigestOf(next.output), RunDigestOf(reference.output)) << next.output;
  ExpectNothingLeft(next_id);
  ExpectNothingLeft(run_id);
}

INSTANTIATE_TEST_SUITE_P(Vendors, KilledFederate, ::testing::Values("cyclone", "fastdds", "mixed"));

TEST(KilledMaster, FederatesNoticeAndExitWithinTwoSeconds) {
  const std::string run_id = NextRunId();
  const std::string domain = std::to_string(NextDomain());
  const std::string s = LongRun();
  BackgroundProcess feds({Bin("avfed"), "run", s, "--no-master", "--run-id", run_id, "--domain", domain});
  BackgroundProcess master(
      {Bin("avfed"), "run", s, "--master-only", "--realtime", "1", "--run-id", run_id, "--domain", domain});
  // Wait until the run is under way: the oscillator has been granted time.
  sleep(3);
  ASSERT_FALSE(ProcessesMatching("--name oscillator --run-id " + run_id).empty());
  const double killed_at = Now();
  kill(master.pid(), SIGKILL);
  ASSERT_TRUE(feds.WaitForOutput("lost the master", 10));
  const double noticed = Now() - killed_at;
  const auto r = feds.Wait(20);
  const double exited = Now() - killed_at;
  std::printf("killed master: first federate noticed after %.2f s, every process gone after %.2f s\n", noticed, exited);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_LT(noticed, 2.0) << r.output;
  EXPECT_LT(exited, 4.0) << r.output;
  EXPECT_NE(r.output.find("lost the master"), std::string::npos) << r.output;
  master.Wait(1);
  ExpectNothingLeft(run_id);
}
