// Flat memory: every process's peak resident set (VmHWM, as the run summary reports it) must not
// depend on how long a run lasts. The approach scenario is run for 20 and for 80 s of logical time
// (641 and 2,561 frames) on each vendor; a per-frame leak of one sample per writer (4 KiB a
// frame) adds about 7 MiB to a federate in the extra 60 s, well past the 10 % tolerated here.
#include <map>

#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

// Process name -> peak MiB, from the summary's "federate NAME ... peak X MiB" lines and its
// "peak memory: master X MiB" line.
std::map<std::string, double> PeaksOf(const std::string& output) {
  std::map<std::string, double> peaks;
  // A publisher's line ("digest X  samples N  dds V  peak P MiB") or an observer's ("publishes nothing
  // (not in the run digest)  dds V  peak P MiB").
  const std::regex fed(R"(federate (\S+) [^\n]*\s+dds \S+\s+peak ([0-9.]+) MiB)");
  for (auto it = std::sregex_iterator(output.begin(), output.end(), fed); it != std::sregex_iterator(); ++it)
    peaks[(*it)[1].str()] = std::stod((*it)[2].str());
  std::smatch m;
  if (std::regex_search(output, m, std::regex(R"(peak memory: master ([0-9.]+) MiB)")))
    peaks["(master)"] = std::stod(m[1].str());
  return peaks;
}

std::string ApproachFor(int seconds) {
  const std::string text = std::regex_replace(ReadFile(Source("scenarios/tmx3491-approach.toml")),
                                              std::regex(R"(\nduration = \d+)"), "\nduration = " + std::to_string(seconds));
  return WriteTemp("approach" + std::to_string(seconds) + ".toml", text);
}

}  // namespace

TEST(Memory, PeakResidentSetDoesNotGrowWithTheRunsLength) {
  const std::string short_run = ApproachFor(20), long_run = ApproachFor(80);
  for (const char* dds : {"cyclone", "fastdds"}) {
    SCOPED_TRACE(dds);
    std::map<std::string, double> peaks[2];
    int k = 0;
    for (const auto& file : {short_run, long_run}) {
      const std::string run_id = NextRunId();
      const auto r =
          Avfed({"run", file, "--dds", dds, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 300);
      ASSERT_EQ(r.exit_code, 0) << r.output;
      peaks[k++] = PeaksOf(r.output);
      ExpectNothingLeft(run_id);
    }
    // The master and the 11 federates, each with a figure in both runs.
    ASSERT_EQ(peaks[0].size(), 12u);
    ASSERT_EQ(peaks[1].size(), 12u);
    for (const auto& [who, mib] : peaks[0]) {
      ASSERT_TRUE(peaks[1].count(who)) << who;
      EXPECT_GT(mib, 1.0) << who;  // a figure was reported at all
      EXPECT_LE(peaks[1][who], 1.10 * mib) << who << ": " << mib << " MiB after 20 s, " << peaks[1][who]
                                           << " MiB after 80 s";
    }
  }
}
