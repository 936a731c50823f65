// `avfed play` and `avfed echo` as real processes over real DDS: a recorded run
// played back in a time window reaches a reader as exactly the file's instants, in order, with
// the values `avfed export --csv` prints; --rate paces it; --loops repeats it; pause / step / quit
// work through a stdin pipe; end of stdin neither quits nor spins; Fast DDS and Cyclone interoperate;
// bad input is refused with names. Domains 90..99, a run id (partition) per test.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <sstream>
#include <thread>

#include "federation_support.hpp"

using namespace avfed::testing;
using Clock = std::chrono::steady_clock;

namespace {

std::string TempDir() { return "/tmp/avfed-play-" + std::to_string(getpid()); }

struct RemoveTempDir : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(TempDir(), ec);
  }
};
const auto* const kRemoveTempDir = ::testing::AddGlobalTestEnvironment(new RemoveTempDir);

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

// A row of `avfed export --csv`: log time and the field values (the CSV after the first three columns).
struct Row {
  std::uint64_t log_time_ns = 0;
  std::string fields;
};

// The CSV data lines of an echo's output (its own notes start with "avfed echo:"; the header first).
struct EchoOutput {
  std::string header;
  std::vector<std::string> rows;
};
EchoOutput ParseEcho(const std::string& output) {
  EchoOutput e;
  for (const auto& l : Lines(output)) {
    if (l.empty() || l.rfind("avfed echo:", 0) == 0) continue;
    if (e.header.empty())
      e.header = l;
    else
      e.rows.push_back(l);
  }
  return e;
}

std::uint64_t SummaryValue(const std::string& output, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex(key + ": (\\d+)"))) return ~std::uint64_t{0};
  return std::stoull(m[1]);
}

// Polls the echo's output until it holds `rows` data lines; returns when the first and the last
// were seen (a lower bound on the play's pacing, measured outside the player).
struct Arrival {
  bool complete = false;
  Clock::time_point first, last;
};
Arrival WaitForRows(const BackgroundProcess& echo, std::size_t rows, double timeout_s) {
  Arrival a;
  bool seen_first = false;
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    const std::size_t n = ParseEcho(echo.Output()).rows.size();
    if (n > 0 && !seen_first) {
      a.first = Clock::now();
      seen_first = true;
    }
    if (n >= rows) {
      a.last = Clock::now();
      a.complete = true;
      return a;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return a;
}

// CPU seconds a process used so far (/proc/PID/stat utime + stime).
double CpuSeconds(int pid) {
  std::stringstream ss(ReadFile("/proc/" + std::to_string(pid) + "/stat"));
  std::string field;
  std::vector<std::string> f;
  while (ss >> field) f.push_back(field);
  if (f.size() < 15) return -1;
  return static_cast<double>(std::stoull(f[13]) + std::stoull(f[14])) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

class PlayTest : public ::testing::Test {
 protected:
  // One recording for every test: multirate.toml (5 s; oscillator 40/s, energy 5/s ...), in-process.
  static void SetUpTestSuite() {
    std::filesystem::create_directories(TempDir());
    file_ = TempDir() + "/multirate.mcap";
    const auto r = Avfed({"run", Source("tests/data/multirate.toml"), "--executive", "inprocess", "--record", file_,
                          "--run-id", NextRunId()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto e = Avfed({"mcap", "export", file_, "--csv", TempDir() + "/csv"});
    ASSERT_EQ(e.exit_code, 0) << e.output;
  }

  // The exported rows of `topic` with start <= log time <= end, and the exported field header.
  static std::vector<Row> Exported(const std::string& topic, std::uint64_t start_ns, std::uint64_t end_ns,
                                   std::string* header = nullptr) {
    const auto lines = Lines(ReadFile(TempDir() + "/csv/" + topic + ".csv"));
    EXPECT_FALSE(lines.empty()) << topic;
    std::vector<Row> rows;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      std::size_t comma = 0;
      for (int c = 0; c < 3; ++c) comma = lines[i].find(',', comma) + 1;
      if (i == 0) {
        if (header) *header = lines[i].substr(comma);
        continue;
      }
      const std::uint64_t t = std::stoull(lines[i].substr(0, lines[i].find(',')));
      if (t >= start_ns && t <= end_ns) rows.push_back({t, lines[i].substr(comma)});
    }
    return rows;
  }

  static std::vector<std::string> Fields(const std::vector<Row>& rows) {
    std::vector<std::string> out;
    for (const auto& r : rows) out.push_back(r.fields);
    return out;
  }

  static BackgroundProcess StartEcho(const std::string& topic, const std::string& dds, int domain,
                                     const std::string& run_id, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        Bin("avfed"),           "echo",     topic, "--from", file_, "--dds", dds, "--domain",
        std::to_string(domain), "--run-id", run_id};
    args.insert(args.end(), extra.begin(), extra.end());
    return BackgroundProcess(args);
  }

  static std::vector<std::string> PlayArgs(const std::string& dds, int domain, const std::string& run_id,
                                           std::vector<std::string> extra) {
    std::vector<std::string> args = {Bin("avfed"),           "play",     file_, "--dds", dds, "--domain",
                                     std::to_string(domain), "--run-id", run_id};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  static std::string file_;
};
std::string PlayTest::file_;

constexpr std::uint64_t kSec = 1'000'000'000;

}  // namespace

// Fast DDS publishes, Cyclone reads: the instants of [1, 2] s, in order, equal to the export,
// no faster than the rate allows.
TEST_F(PlayTest, WindowArrivesInOrderWithTheExportedValuesAndIsPaced) {
  const std::string run_id = NextRunId();
  auto echo = StartEcho("oscillator", "cyclone", 91, run_id, {"--count", "41", "--timeout", "30"});
  ASSERT_TRUE(echo.WaitForOutput("listening", 20)) << echo.Output();
  BackgroundProcess play(PlayArgs("fastdds", 91, run_id,
                                  {"--topics", "oscillator", "--start", "1", "--end", "2", "--rate", "2",
                                   "--wait-readers", "1", "--wait-timeout", "20"}));
  const Arrival arrival = WaitForRows(echo, 41, 40);
  const auto played = play.Wait(30);
  const auto echoed = echo.Wait(10);
  ASSERT_TRUE(arrival.complete) << played.output << echoed.output;
  EXPECT_EQ(played.exit_code, 0) << played.output;
  EXPECT_EQ(echoed.exit_code, 0) << echoed.output;

  std::string header;
  const auto expected = Exported("oscillator", 1 * kSec, 2 * kSec, &header);
  ASSERT_EQ(expected.size(), 41u);  // 40/s, both ends included
  const EchoOutput got = ParseEcho(echoed.output);
  EXPECT_EQ(got.header, header);
  EXPECT_EQ(got.rows, Fields(expected));
  EXPECT_EQ(SummaryValue(played.output, "instants published"), 41u) << played.output;
  EXPECT_EQ(SummaryValue(played.output, "messages published"), 41u) << played.output;
  // 1 s of logical time at rate 2: at least 0.8 x 0.5 s between the first and the last arrival.
  const double span = std::chrono::duration<double>(arrival.last - arrival.first).count();
  EXPECT_GE(span, 0.8 * 1.0 / 2) << played.output;
  ExpectNothingLeft(run_id);
}

TEST_F(PlayTest, LoopsDeliverTheSequenceTwice) {
  const std::string run_id = NextRunId();
  auto echo = StartEcho("energy", "cyclone", 92, run_id, {"--count", "12", "--timeout", "30"});
  ASSERT_TRUE(echo.WaitForOutput("listening", 20)) << echo.Output();
  const auto played = RunProcess(PlayArgs("cyclone", 92, run_id,
                                          {"--topics", "energy", "--start", "0", "--end", "1", "--rate", "8", "--loops",
                                           "2", "--wait-readers", "1", "--wait-timeout", "20"}),
                                 60);
  const auto echoed = echo.Wait(20);
  EXPECT_EQ(played.exit_code, 0) << played.output;
  EXPECT_EQ(echoed.exit_code, 0) << echoed.output;
  auto once = Fields(Exported("energy", 0, 1 * kSec));
  ASSERT_EQ(once.size(), 6u);  // 5/s over [0, 1]
  auto twice = once;
  twice.insert(twice.end(), once.begin(), once.end());
  EXPECT_EQ(ParseEcho(echoed.output).rows, twice);
  EXPECT_EQ(SummaryValue(played.output, "messages published"), 12u) << played.output;
  EXPECT_EQ(SummaryValue(played.output, "loops completed"), 2u) << played.output;
  ExpectNothingLeft(run_id);
}

// Cyclone publishes, Fast DDS reads. --paused, three steps: exactly three instants, nothing more
// for 300 ms; an unknown command is reported and ignored; resume plays the rest.
TEST_F(PlayTest, PausedStepsThroughStdinThenResumes) {
  const std::string run_id = NextRunId();
  auto echo = StartEcho("oscillator", "fastdds", 93, run_id, {"--count", "21", "--timeout", "30"});
  ASSERT_TRUE(echo.WaitForOutput("listening", 20)) << echo.Output();
  BackgroundProcess play(
      PlayArgs("cyclone", 93, run_id,
               {"--topics", "oscillator", "--end", "0.5", "--paused", "--wait-readers", "1", "--wait-timeout", "20"}),
      {}, /*pipe_stdin=*/true);
  ASSERT_TRUE(play.WaitForOutput("ready:", 30)) << play.Output();
  play.WriteStdin("bogus\n");
  play.WriteStdin("s\ns\ns\n");
  ASSERT_TRUE(WaitForRows(echo, 3, 10).complete) << echo.Output() << play.Output();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(ParseEcho(echo.Output()).rows.size(), 3u) << play.Output();
  EXPECT_TRUE(play.WaitForOutput("unknown command 'bogus'", 5)) << play.Output();
  play.WriteStdin("r\n");
  const Arrival rest = WaitForRows(echo, 21, 20);
  const auto played = play.Wait(20);
  const auto echoed = echo.Wait(10);
  ASSERT_TRUE(rest.complete) << played.output << echoed.output;
  EXPECT_EQ(played.exit_code, 0) << played.output;
  EXPECT_EQ(echoed.exit_code, 0) << echoed.output;
  EXPECT_EQ(ParseEcho(echoed.output).rows, Fields(Exported("oscillator", 0, kSec / 2)));
  EXPECT_EQ(SummaryValue(played.output, "instants published"), 21u) << played.output;
  ExpectNothingLeft(run_id);
}

TEST_F(PlayTest, QuitStopsPlaybackAndReportsWhatWasPublished) {
  const std::string run_id = NextRunId();
  auto echo = StartEcho("oscillator", "cyclone", 94, run_id, {"--count", "1", "--timeout", "30"});
  ASSERT_TRUE(echo.WaitForOutput("listening", 20)) << echo.Output();
  BackgroundProcess play(
      PlayArgs("cyclone", 94, run_id, {"--topics", "osc*", "--paused", "--wait-readers", "1", "--wait-timeout", "20"}),
      {}, true);
  ASSERT_TRUE(play.WaitForOutput("ready:", 30)) << play.Output();
  play.WriteStdin("step\nrate 0\n");
  ASSERT_TRUE(WaitForRows(echo, 1, 10).complete) << play.Output();
  play.WriteStdin("q\n");
  const auto played = play.Wait(20);
  EXPECT_EQ(played.exit_code, 0) << played.output;
  EXPECT_NE(played.output.find("'rate': 0 is outside"), std::string::npos) << played.output;
  EXPECT_EQ(SummaryValue(played.output, "instants published"), 1u) << played.output;
  EXPECT_EQ(echo.Wait(10).exit_code, 0);
  ExpectNothingLeft(run_id);
}

// End of stdin stops reading, nothing else: a paused player stays paused without using the CPU,
// and SIGTERM still ends it with its summary.
TEST_F(PlayTest, EndOfStdinNeitherQuitsNorSpins) {
  const std::string run_id = NextRunId();
  BackgroundProcess play(PlayArgs("cyclone", 95, run_id, {"--paused"}), {}, true);
  ASSERT_TRUE(play.WaitForOutput("ready:", 30)) << play.Output();
  play.CloseStdin();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double cpu_before = CpuSeconds(play.pid());
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  const double cpu_used = CpuSeconds(play.pid()) - cpu_before;
  EXPECT_EQ(play.Output().find("instants published"), std::string::npos) << play.Output();
  EXPECT_LT(cpu_used, 0.2) << "a paused player with stdin at EOF spins";
  kill(play.pid(), SIGTERM);
  const auto played = play.Wait(20);
  EXPECT_EQ(played.exit_code, 0) << played.output;
  EXPECT_EQ(SummaryValue(played.output, "instants published"), 0u) << played.output;
  ExpectNothingLeft(run_id);
}

TEST_F(PlayTest, BadInputIsRefusedWithNames) {
  const std::string run_id = NextRunId();
  const auto play = [&](std::vector<std::string> extra, const std::string& file = "") {
    std::vector<std::string> args = PlayArgs("cyclone", 96, run_id, std::move(extra));
    if (!file.empty()) args[2] = file;
    return RunProcess(args, 60);
  };
  const auto expect_error = [](const ProcessResult& r, const std::string& text) {
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
  };
  expect_error(play({"--start", "9"}), "--start 9 is outside the recording's time range [0, 5] s");
  expect_error(play({"--end", "-1"}), "--end");
  expect_error(play({"--start", "2", "--end", "1"}), "--start 2 must be before --end 1");
  expect_error(play({"--rate", "0"}), "--rate");
  expect_error(play({"--loop", "--loops", "2"}), "--loop");
  expect_error(play({"--topics", "nothing*"}), "no recorded topic matches --topics");
  const std::string text = TempDir() + "/not.mcap";
  std::ofstream(text) << "plain text\n";
  expect_error(play({}, text), text);
  // Nobody reads: --wait-readers gives up after --wait-timeout.
  const auto lonely = play({"--topics", "energy", "--wait-readers", "1", "--wait-timeout", "1"});
  expect_error(lonely, "--wait-readers 1: after 1.0 s (--wait-timeout) these topics have fewer readers: energy (0)");
  EXPECT_LT(lonely.seconds, 15);

  // A pattern that matches nothing is a warning; a file cut short plays to its last complete chunk.
  const auto warned = play({"--topics", "energy,nothing*", "--rate", "1000"});
  EXPECT_EQ(warned.exit_code, 0) << warned.output;
  EXPECT_NE(warned.output.find("pattern 'nothing*' matches no recorded topic"), std::string::npos) << warned.output;
  const std::string cut = TempDir() + "/cut.mcap";
  std::filesystem::copy_file(file_, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, std::filesystem::file_size(file_) * 2 / 3);
  const auto cut_play = play({"--topics", "energy", "--rate", "1000"}, cut);
  EXPECT_EQ(cut_play.exit_code, 0) << cut_play.output;
  EXPECT_NE(cut_play.output.find("was cut short"), std::string::npos) << cut_play.output;
  const auto published = SummaryValue(cut_play.output, "instants published");
  EXPECT_GT(published, 0u) << cut_play.output;
  EXPECT_LT(published, 26u) << cut_play.output;  // energy has 26 instants in the whole file

  const auto echo = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {Bin("avfed"), "echo", "--domain", "96", "--run-id", run_id};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunProcess(args, 60);
  };
  expect_error(echo({"energy"}), "--type NAME, or --from FILE.mcap");
  expect_error(echo({"energy", "--type", "Nope"}), "--type 'Nope' is not a type of this build");
  expect_error(echo({"energy", "--from", file_, "--type", "avfed::test::OscillatorState"}), "differs from the type");
  expect_error(echo({"absent", "--from", file_}), "topic 'absent' is not recorded there");
  const auto silent = echo({"energy", "--type", "Scalar", "--timeout", "1"});
  expect_error(silent, "no sample on 'energy' within 1.0 s");
  EXPECT_LT(silent.seconds, 15);
  ExpectNothingLeft(run_id);
}
