// Record and replay: recording a run leaves its digest unchanged on every vendor mix,
// the file counts every sample, replaying recorded federates into a live federation reproduces
// the run digest exactly, a killed recorder leaves a file readable to its last complete chunk,
// and bad input is refused with names.
#include <signal.h>

#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"
#include "avfed/mcap/writer.hpp"
#include "federation_support.hpp"

using namespace avfed::testing;
namespace mcap = avfed::mcap;

namespace {

std::string Golden() { return ReadFile(Source("tests/data/golden/multirate.digest")).substr(0, 16); }

std::string TempDir() { return "/tmp/avfed-record-" + std::to_string(getpid()); }

std::string TempPath(const std::string& name) {
  std::filesystem::create_directories(TempDir());
  return TempDir() + "/" + name;
}

// Recordings, CSVs and derived scenarios of this process go when it ends.
struct RemoveTempDir : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(TempDir(), ec);
  }
};
const auto* const kRemoveTempDir = ::testing::AddGlobalTestEnvironment(new RemoveTempDir);

// "  federate NAME  digest X  samples N" lines of a run summary.
std::map<std::string, std::uint64_t> SamplesOf(const std::string& output) {
  std::map<std::string, std::uint64_t> out;
  const std::regex re(R"(federate (\S+)\s+digest [0-9a-f]+\s+samples (\d+))");
  for (std::sregex_iterator it(output.begin(), output.end(), re), end; it != end; ++it)
    out[(*it)[1]] = std::stoull((*it)[2]);
  return out;
}

ProcessResult RecordRun(const std::string& file, const std::vector<std::string>& extra) {
  const std::string run_id = NextRunId();
  std::vector<std::string> args = {
      "run",      Source("tests/data/multirate.toml"), "--record", file, "--run-id", run_id,
      "--domain", std::to_string(NextDomain())};
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = Avfed(args, 120);
  ExpectNothingLeft(run_id);
  return r;
}

// Every active federate of multirate.toml has one output: its channel holds all its samples.
void ExpectCountsMatch(const std::string& file, const std::string& run_output) {
  const auto info = Avfed({"mcap", "info", file});
  EXPECT_EQ(info.exit_code, 0) << info.output;
  const auto samples = SamplesOf(run_output);
  // The recorder is listed as publishing nothing (it is left out of the run digest), not here.
  ASSERT_EQ(samples.size(), 7u) << run_output;
  EXPECT_TRUE(std::regex_search(run_output, std::regex("federate recorder +publishes nothing \\(not in the run digest\\)")))
      << run_output;
  const mcap::InfoReport report = mcap::InfoFile(file);
  EXPECT_TRUE(report.complete);
  std::uint64_t total = 0;
  ASSERT_EQ(report.channels.size(), 7u);
  for (const auto& ch : report.channels) {
    const std::string producer = ch.metadata.at("producer");
    EXPECT_EQ(ch.message_count, samples.at(producer)) << ch.topic;
    EXPECT_NE(info.output.find(ch.topic), std::string::npos) << info.output;
    total += ch.message_count;
  }
  EXPECT_EQ(report.message_count, total);
  bool end_seen = false;
  for (const auto& m : report.metadata)
    if (m.name == "avfed.run.end") {
      end_seen = true;
      EXPECT_EQ(m.entries.at("run_digest"), Golden());
      EXPECT_EQ(m.entries.at("messages"), std::to_string(total));
    }
  EXPECT_TRUE(end_seen);
}

// The reference recording every replay test reads (in-process: fast and exact).
const std::string& Recording() {
  static const std::string file = [] {
    const std::string f = TempPath("reference.mcap");
    const auto r = Avfed({"run", Source("tests/data/multirate.toml"), "--executive", "inprocess", "--record", f});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return f;
  }();
  return file;
}

// multirate.toml with oscillator and noise replayed from `file`; every other federate is live
// (damper and mixer consume the replayed topics, damper -> oscillator is the feedback edge).
std::string ReplayScenario(const std::string& name, const std::string& file) {
  return MultirateWith(name, {{R"(kind = "oscillator"\nrate = 40\nconfig = \{[^}]*\})",
                               "kind = \"replay\"\nrate = 40\nconfig = { file = \"" + file + "\" }"},
                              {R"(kind = "noise"\nrate = 8\nconfig = \{[^}]*\})",
                               "kind = \"replay\"\nrate = 8\nconfig = { file = \"" + file + "\" }"}});
}

// The same messages as the in-process recording, byte for byte (log times, sequences, payloads).
mcap::ScanReport ExpectSameMessagesAsInProcess(const std::string& file) {
  const mcap::MappedFile a(file), b(Recording());
  std::vector<std::string> ma, mb;
  auto collect = [](std::vector<std::string>& out) {
    return [&out](const mcap::MessageView& m) {
      out.push_back(std::to_string(m.log_time) + "/" + std::to_string(m.sequence) + "/" +
                    std::string(m.data.begin(), m.data.end()));
    };
  };
  auto ra = mcap::ScanFile(a.bytes(), collect(ma));
  mcap::ScanFile(b.bytes(), collect(mb));
  std::sort(ma.begin(), ma.end());
  std::sort(mb.begin(), mb.end());
  EXPECT_EQ(ma.size(), mb.size());
  EXPECT_TRUE(ma == mb) << "federated and in-process recordings differ";
  return ra;
}

// The recorder's iceoryx taps, from its debug log (--verbose); 0 if it logged none.
long RecorderTaps(const std::string& output) {
  std::smatch m;
  return std::regex_search(output, m, std::regex("participant 'avfed:recorder': (\\d+) iceoryx taps")) ? std::stol(m[1]) : 0;
}
bool IsCycloneRecorder(const std::string& output) {
  return std::regex_search(output, std::regex("federate recorder +publishes nothing \\(not in the run digest\\) +dds cyclone"));
}
// Writers of the run summary that are Cyclone federates.
long CycloneWriters(const std::string& output) {
  const auto writers = SamplesOf(output);
  return std::count_if(writers.begin(), writers.end(), [&](const auto& w) {
    return std::regex_search(output, std::regex("federate " + w.first + " +digest [0-9a-f]+ +samples \\d+ +dds cyclone"));
  });
}

}  // namespace

TEST(Record, InProcessRecordingKeepsTheDigestAndCountsEverySample) {
  const std::string f = TempPath("inprocess.mcap");
  const auto r = RecordRun(f, {"--executive", "inprocess"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden());
  ExpectCountsMatch(f, r.output);
}

TEST(Record, ReadOnlyCommandsLeaveTheRecordingByteIdentical) {
  // Cores open their files in Start(), never in their constructors: scheduling the recorded
  // scenario (which constructs the recorder) and inspecting the file must not touch it.
  const std::string f = TempPath("readonly.mcap");
  const auto r = RecordRun(f, {"--executive", "inprocess"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string before = ReadFile(f);
  ASSERT_GT(before.size(), 10000u);
  const auto s = Avfed({"schedule", f + ".scenario.toml"});
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("recorder"), std::string::npos) << "the recorder is scheduled (after every publisher)\n"
                                                          << s.output;
  EXPECT_EQ(s.output.find("warning"), std::string::npos) << "the recorder sees the run's topics\n" << s.output;
  EXPECT_EQ(Avfed({"mcap", "info", f}).exit_code, 0);
  EXPECT_EQ(Avfed({"mcap", "check", f}).exit_code, 0);
  EXPECT_TRUE(ReadFile(f) == before) << "the recording changed";
}

// Parameters: a `--dds` value, or "cyclone-udp" (Cyclone with --no-shm).
class RecordVendor : public ::testing::TestWithParam<std::string> {
 protected:
  std::string Vendor() const { return GetParam() == "cyclone-udp" ? "cyclone" : GetParam(); }
};

TEST_P(RecordVendor, FederatedRecordingKeepsTheDigestAndCountsEverySample) {
  const std::string f = TempPath("fed-" + GetParam() + ".mcap");
  std::vector<std::string> args = {"--dds", Vendor(), "--verbose"};
  if (GetParam() == "cyclone-udp") args.push_back("--no-shm");
  const auto r = RecordRun(f, args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden()) << r.output;
  ExpectCountsMatch(f, r.output);
  // A Cyclone recorder with shared memory reads every topic whose writer publishes through
  // iceoryx (a Cyclone writer: all of them here, 40 Hz at most) straight from the writer's iceoryx
  // publisher, through an iceoryx tap, with no DDS reader; without shared memory, or from a Fast
  // DDS writer, through DDS.
  const long taps = RecorderTaps(r.output);
  std::printf("[ record ] %s: %ld iceoryx taps\n", GetParam().c_str(), taps);
  if (GetParam() == "cyclone") {
    EXPECT_EQ(taps, 7) << r.output;
  } else if (GetParam() == "mixed") {
    // Each Cyclone writer of this host, if the recorder is a Cyclone federate too.
    EXPECT_EQ(taps, IsCycloneRecorder(r.output) ? CycloneWriters(r.output) : 0) << r.output;
  } else {
    EXPECT_EQ(taps, 0) << r.output;
  }
  std::printf("[ record ] %s: %ju bytes\n", GetParam().c_str(),
              static_cast<std::uintmax_t>(std::filesystem::file_size(f)));
  const auto ra = ExpectSameMessagesAsInProcess(f);
  std::map<std::string, std::string> vendors;
  for (const auto& m : ra.metadata)
    for (const auto& [k, v] : m.entries)
      if (k.rfind("vendor.", 0) == 0) vendors[k] = v;
  EXPECT_EQ(vendors.size(), 7u);
  if (GetParam() != "mixed") {
    for (const auto& [k, v] : vendors) EXPECT_EQ(v, Vendor()) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, RecordVendor, ::testing::Values("cyclone", "cyclone-udp", "fastdds", "mixed"),
                         [](const auto& info) { return std::regex_replace(info.param, std::regex("-"), "_"); });

// `--dds mixed` makes the recorder (the last federate) a Fast DDS one. Here it is a Cyclone
// federate of another `avfed run` on the same host, recording a mixed federation: it taps the
// Cyclone writers and reads the Fast DDS ones through DDS readers, and loses nothing of either.
TEST(Record, ACycloneRecorderTapsTheCycloneWritersOfAMixedFederation) {
  const std::string f = TempPath("cyclone-recorder-of-mixed.mcap");
  // The scenario `--record` derives (written beside the recording, its recorder writing `f`).
  const auto derive = Avfed({"run", Source("tests/data/multirate.toml"), "--executive", "inprocess", "--record", f});
  ASSERT_EQ(derive.exit_code, 0) << derive.output;
  const std::string scenario = f + ".scenario.toml";
  ASSERT_TRUE(std::filesystem::exists(scenario));
  std::string writers;
  for (const auto& [name, samples] : SamplesOf(derive.output)) writers += (writers.empty() ? "" : ",") + name;

  const std::string run_id = NextRunId();
  const std::string domain = std::to_string(NextDomain());
  BackgroundProcess feds({Bin("avfed"), "run", scenario, "--dds", "mixed", "--only", writers, "--no-master",
                          "--run-id", run_id, "--domain", domain});
  const auto r = Avfed({"run", scenario, "--dds", "cyclone", "--only", "recorder", "--run-id", run_id, "--domain",
                        domain, "--verbose"},
                       120);
  const auto w = feds.Wait(30);
  EXPECT_EQ(w.exit_code, 0) << w.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ExpectNothingLeft(run_id);
  EXPECT_EQ(RunDigestOf(r.output), Golden()) << r.output;
  ASSERT_TRUE(IsCycloneRecorder(r.output)) << r.output;
  const long cyclone_writers = CycloneWriters(r.output);
  EXPECT_GT(cyclone_writers, 0) << r.output;
  EXPECT_LT(cyclone_writers, 7) << r.output;
  const long taps = RecorderTaps(r.output);
  std::printf("[ record ] a Cyclone recorder of a mixed federation: %ld iceoryx taps, %ld Cyclone writers of 7\n",
              taps, cyclone_writers);
  EXPECT_EQ(taps, cyclone_writers) << r.output;
  ExpectCountsMatch(f, r.output);
  ExpectSameMessagesAsInProcess(f);
}

TEST(Replay, InProcessReplayOfOscillatorAndNoiseGivesTheOriginalDigest) {
  const auto r = Avfed({"run", ReplayScenario("replay-inproc.toml", Recording()), "--executive", "inprocess"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden()) << r.output;
}

TEST(Replay, FederatedReplayGivesTheOriginalDigest) {
  for (const std::string dds : {"cyclone", "mixed"}) {
    SCOPED_TRACE(dds);
    const std::string run_id = NextRunId();
    const auto r = Avfed({"run", ReplayScenario("replay-fed.toml", Recording()), "--dds", dds, "--run-id", run_id,
                          "--domain", std::to_string(NextDomain())});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), Golden()) << r.output;
    ExpectNothingLeft(run_id);
  }
}

TEST(Replay, RefusesASchemaWhoseHashDiffersFromTheLiveIdl) {
  // A copy of the recording whose 'noise' channel claims another type hash.
  const std::string bad = TempPath("badhash.mcap");
  std::string type_name, live_hash;
  {
    const mcap::MappedFile in(Recording());
    const auto scan = mcap::ScanFile(in.bytes());
    mcap::Writer w(bad);
    std::map<std::uint16_t, std::uint16_t> schema_ids, channel_ids;
    for (const auto& [id, s] : scan.schemas) schema_ids[id] = w.AddSchema(s.name, s.encoding, s.data);
    for (auto [id, c] : scan.channels) {
      if (c.topic == "noise") {
        type_name = c.metadata.at("type");
        live_hash = c.metadata.at("type_hash");
        c.metadata["type_hash"] = "0x0123456789abcdef";
      }
      channel_ids[id] = w.AddChannel(schema_ids.at(c.schema_id), c.topic, c.message_encoding, c.metadata);
    }
    mcap::ScanFile(in.bytes(), [&](const mcap::MessageView& m) {
      w.WriteMessage(channel_ids.at(m.channel_id), m.sequence, m.log_time, m.publish_time, m.data);
    });
    w.Close();
  }
  const auto r = Avfed({"run", ReplayScenario("replay-badhash.toml", bad), "--executive", "inprocess"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(type_name), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0123456789abcdef"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(live_hash.substr(2)), std::string::npos) << r.output;
}

TEST(Replay, ATruncatedRecordingFailsAtTheFirstMissingInstantNamingTopicAndInstant) {
  const std::string cut = TempPath("cut.mcap");
  const std::string bytes = ReadFile(Recording());
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const auto info = Avfed({"mcap", "info", cut});
  EXPECT_EQ(info.exit_code, 3) << info.output;
  EXPECT_NE(info.output.find("CUT SHORT"), std::string::npos) << info.output;
  const auto r = Avfed({"run", ReplayScenario("replay-cut.toml", cut), "--executive", "inprocess"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("has no sample of topic '"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at instant "), std::string::npos) << r.output;
}

TEST(BadInput, NotMcapIsRefusedByInfoAndReplay) {
  const std::string junk = TempPath("junk.mcap");
  std::ofstream(junk) << "this is not an MCAP file, just text\n";
  const auto info = Avfed({"mcap", "info", junk});
  EXPECT_EQ(info.exit_code, 1) << info.output;
  const auto r = Avfed({"run", ReplayScenario("replay-junk.toml", junk), "--executive", "inprocess"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(junk), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("federate '"), std::string::npos) << r.output;
}

TEST(BadInput, AFilterMatchingNothingIsAWarningAndALowRateIsAnError) {
  const std::string f = TempPath("empty.mcap");
  const std::string s = WriteTemp("filter.toml", ReadFile(Source("tests/data/multirate.toml")));
  std::ofstream(s, std::ios::app) << "\n[federates.rec]\nkind = \"recorder\"\nrate = 40\nconfig = { file = \"" << f
                                  << "\", include = [\"no_such_topic*\"] }\n";
  const auto r = Avfed({"run", s, "--executive", "inprocess"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden());
  EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("matches none"), std::string::npos) << r.output;
  // -q: errors only; the warning goes, the summary stays (it is the run's result, on stdout).
  const auto quiet = Avfed({"-q", "run", s, "--executive", "inprocess"});
  EXPECT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("warning"), std::string::npos) << quiet.output;
  EXPECT_EQ(RunDigestOf(quiet.output), Golden());

  const std::string slow = WriteTemp("slow.toml", ReadFile(Source("tests/data/multirate.toml")));
  std::ofstream(slow, std::ios::app) << "\n[federates.rec]\nkind = \"recorder\"\nrate = 10\nconfig = { file = \"" << f
                                     << "\" }\n";
  const auto r2 = Avfed({"run", slow, "--executive", "inprocess"});
  EXPECT_NE(r2.exit_code, 0);
  EXPECT_NE(r2.output.find("federate 'rec': key 'rate' 10 is below the rate"), std::string::npos) << r2.output;
}

TEST(Tools, ExportAndReport) {
  const std::string dir = TempPath("csv");
  const auto e = Avfed({"mcap", "export", Recording(), "--csv", dir});
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const std::string osc = ReadFile(dir + "/oscillator.csv");
  std::uint64_t recorded = 0;
  for (const auto& ch : mcap::InfoFile(Recording()).channels)
    if (ch.topic == "oscillator") recorded = ch.message_count;
  EXPECT_EQ(static_cast<std::uint64_t>(std::count(osc.begin(), osc.end(), '\n')), recorded + 1);  // + the header
  EXPECT_EQ(recorded, 201u);                                                                      // 40 Hz over [0, 5] s
  EXPECT_EQ(osc.substr(0, osc.find('\n')).find("log_time_ns,publish_time_ns,sequence"), 0u);
  const std::string html = TempPath("report.html");
  const auto r = Avfed({"mcap", "report", Recording(), "-o", html});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string page = ReadFile(html);
  EXPECT_NE(page.find("<svg"), std::string::npos);
  EXPECT_NE(page.find("Topic oscillator"), std::string::npos);
  EXPECT_NE(page.find("run_digest"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_EQ(page.find("http://"), page.find("http://www.w3.org/2000/svg"));  // no external resources
}

TEST(Crash, KilledRecorderLeavesAFileReadableToItsLastCompleteChunk) {
  const std::string f = TempPath("killed.mcap");
  const std::string run_id = NextRunId();
  const std::string s = MultirateWith("long-record.toml", {{"duration = 5 ", "duration = 600 "}});
  BackgroundProcess run({Bin("avfed"), "run", s, "--record", f, "--realtime", "1", "--run-id", run_id, "--domain",
                         std::to_string(NextDomain())});
  int victim = -1;
  for (int i = 0; i < 1000 && victim < 0; ++i) {
    for (int pid : ProcessesMatching("--name recorder --run-id " + run_id)) victim = pid;
    if (victim < 0) usleep(20000);
  }
  ASSERT_GT(victim, 0);
  sleep(4);  // about 3 s of logical time: at least two 1 s chunks are on disk
  // An observer yields the CPU: its middleware threads (Cyclone's "recvUC" receives the samples)
  // run at nice 19; its heartbeat thread keeps the original nice, so starving it never makes it
  // look dead. Field 19 of /proc/<pid>/task/<tid>/stat (after the parenthesised name) is the nice.
  std::map<std::string, std::set<std::string>> nice_by_thread;
  for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(victim) + "/task")) {
    const std::string stat = ReadFile(task.path().string() + "/stat");
    const std::string name = stat.substr(stat.find('(') + 1, stat.rfind(')') - stat.find('(') - 1);
    std::istringstream rest(stat.substr(stat.rfind(')') + 2));
    std::string field;
    for (int k = 3; k <= 19 && rest >> field; ++k) {
    }
    nice_by_thread[name].insert(field);
  }
  EXPECT_EQ(nice_by_thread["recvUC"], std::set<std::string>{"19"});
  EXPECT_TRUE(nice_by_thread["avfed-recorder"].count("19")) << "the main thread";
  EXPECT_TRUE(nice_by_thread["avfed-recorder"].count("0")) << "the heartbeat thread";
  kill(victim, SIGKILL);
  const auto r = run.Wait(30);
  EXPECT_NE(r.exit_code, 0) << r.output;
  ExpectNothingLeft(run_id);
  const auto info = Avfed({"mcap", "info", f});
  EXPECT_EQ(info.exit_code, 3) << info.output;
  EXPECT_NE(info.output.find("CUT SHORT"), std::string::npos) << info.output;
  const mcap::InfoReport report = mcap::InfoFile(f);
  EXPECT_TRUE(report.cut_short);
  EXPECT_FALSE(report.corrupt) << report.error;
  EXPECT_GE(report.chunk_count, 1u);
  EXPECT_GT(report.message_count, 0u);
  std::printf(
      "[ crash ] killed after ~4 s wall: %ju bytes on disk, %llu messages in %llu complete chunk(s), up to %.3f s "
      "logical\n",
      static_cast<std::uintmax_t>(std::filesystem::file_size(f)), static_cast<unsigned long long>(report.message_count),
      static_cast<unsigned long long>(report.chunk_count), static_cast<double>(report.message_end_time) * 1e-9);
  // Every message that is there is whole: the export reads it all and says it was cut short.
  const auto e = Avfed({"mcap", "export", f, "--csv", TempPath("killed-csv")});
  EXPECT_EQ(e.exit_code, 3) << e.output;
}

TEST(Crash, KillingTheWholeFederationLeavesAReadableFile) {
  const std::string f = TempPath("killed-all.mcap");
  const std::string run_id = NextRunId();
  const std::string s = MultirateWith("long-record-all.toml", {{"duration = 5 ", "duration = 600 "}});
  BackgroundProcess run({Bin("avfed"), "run", s, "--record", f, "--dds", "mixed", "--realtime", "1", "--run-id", run_id,
                         "--domain", std::to_string(NextDomain())});
  bool started = false;
  for (int i = 0; i < 1000 && !started; ++i) {
    started = !ProcessesMatching("--name recorder --run-id " + run_id).empty();
    if (!started) usleep(20000);
  }
  ASSERT_TRUE(started);
  // Kill once the recorder has a complete chunk on disk (read while it is being written), not
  // after a fixed time: on a loaded host start-up and the recorder's permitted lag vary.
  bool chunk_on_disk = false;
  for (int i = 0; i < 300 && !chunk_on_disk; ++i) {
    usleep(100000);
    try {
      chunk_on_disk = std::filesystem::exists(f) && mcap::InfoFile(f).message_count > 0;
    } catch (const std::exception&) {
    }
  }
  ASSERT_TRUE(chunk_on_disk) << "no complete chunk within 30 s";
  usleep(500000);
  kill(run.pid(), SIGKILL);  // the launcher: its children get SIGTERM (PR_SET_PDEATHSIG)
  for (int i = 0; i < 500 && !ProcessesMatching(run_id).empty(); ++i) usleep(20000);
  for (int pid : ProcessesMatching(run_id)) kill(pid, SIGKILL);
  (void)run.Wait(10);
  ExpectNothingLeft(run_id);
  const auto info = Avfed({"mcap", "info", f});
  EXPECT_TRUE(info.exit_code == 3 || info.exit_code == 0) << info.output;
  const mcap::InfoReport report = mcap::InfoFile(f);
  EXPECT_FALSE(report.corrupt) << report.error;
  EXPECT_GT(report.message_count, 0u);
  std::printf("[ crash ] whole federation killed 0.5 s after its first chunk: %s, %llu messages, %llu chunk(s)\n",
              report.cut_short ? "cut short" : "complete", static_cast<unsigned long long>(report.message_count),
              static_cast<unsigned long long>(report.chunk_count));
}

TEST(Replay, ReplayCommandRebuildsTheRecordedScenario) {
  const auto a = Avfed({"replay", Recording(), "--federates", "oscillator,noise", "--executive", "inprocess"});
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_EQ(RunDigestOf(a.output), Golden()) << a.output;
  const std::string derived = ReadFile(Recording() + ".replay.toml");
  // Two replayers (written by toml++: either quote style), and the recorder left out.
  const std::regex replay_kind(R"(kind = ['"]replay['"])"), recorder_kind(R"(kind = ['"]recorder['"])");
  EXPECT_EQ(std::distance(std::sregex_iterator(derived.begin(), derived.end(), replay_kind), std::sregex_iterator()), 2)
      << derived;
  EXPECT_FALSE(std::regex_search(derived, recorder_kind)) << derived;
  const std::string run_id = NextRunId();
  const auto b = Avfed({"replay", Recording(), "--federates", "noise", "--dds", "fastdds", "--run-id", run_id,
                        "--domain", std::to_string(NextDomain())});
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(RunDigestOf(b.output), Golden()) << b.output;
  ExpectNothingLeft(run_id);
  const auto c = Avfed({"replay", Recording(), "--federates", "nobody", "--executive", "inprocess"});
  EXPECT_NE(c.exit_code, 0);
  EXPECT_NE(c.output.find("'nobody'"), std::string::npos) << c.output;
}

TEST(Replay, AFederateWithSameInstantInputsKeepsItsLayerAndTheDigest) {
  // mixer reads sample and noise in the same instant (layer 2); sampler reads oscillator (layer 1).
  const auto r = Avfed({"replay", Recording(), "--federates", "mixer,sampler", "--executive", "inprocess"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden()) << r.output;
  const std::string derived = ReadFile(Recording() + ".replay.toml");
  EXPECT_NE(derived.find("inputs = [ 'sample', 'noise' ]"), std::string::npos) << derived;
}

TEST(Replay, TopicsChooseTheFederatesThatPublishedThem) {
  const auto a = Avfed({"replay", Recording(), "--topics", "osc*,noise", "--executive", "inprocess"});
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_EQ(RunDigestOf(a.output), Golden()) << a.output;
  const std::string derived = ReadFile(Recording() + ".replay.toml");
  auto section = [&](const std::string& name) {
    const auto at = derived.find("[federates." + name + "]");
    return at == std::string::npos ? std::string() : derived.substr(at, derived.find("[federates.", at + 1) - at);
  };
  const std::regex replayer("kind = ['\"]replay['\"]");
  EXPECT_TRUE(std::regex_search(section("oscillator"), replayer)) << derived;
  EXPECT_TRUE(std::regex_search(section("noise"), replayer)) << derived;
  EXPECT_FALSE(std::regex_search(section("damper"), replayer)) << derived;
  EXPECT_FALSE(section("damper").empty()) << derived;
  const auto none = Avfed({"replay", Recording(), "--topics", "no_such_*", "--executive", "inprocess"});
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.output.find("'no_such_*' matches no recorded topic"), std::string::npos) << none.output;
  const auto neither = Avfed({"replay", Recording(), "--executive", "inprocess"});
  EXPECT_NE(neither.exit_code, 0);
  EXPECT_NE(neither.output.find("--federates or --topics"), std::string::npos) << neither.output;

  // A federate with two recorded topics is replayed whole or not at all: a copy of the recording
  // in which 'oscillator' also published an 'oscillator_copy'.
  const std::string two = TempPath("two-topics.mcap");
  {
    const mcap::MappedFile in(Recording());
    const auto scan = mcap::ScanFile(in.bytes());
    mcap::Writer w(two);
    std::map<std::uint16_t, std::uint16_t> schema_ids, channel_ids;
    for (const auto& [id, s] : scan.schemas) schema_ids[id] = w.AddSchema(s.name, s.encoding, s.data);
    for (const auto& [id, c] : scan.channels) {
      channel_ids[id] = w.AddChannel(schema_ids.at(c.schema_id), c.topic, c.message_encoding, c.metadata);
      if (c.topic == "oscillator")
        w.AddChannel(schema_ids.at(c.schema_id), "oscillator_copy", c.message_encoding, c.metadata);
    }
    for (const auto& m : scan.metadata) w.WriteMetadata(m.name, m.entries);
    w.Close();
  }
  const auto partial = Avfed({"replay", two, "--topics", "oscillator", "--executive", "inprocess"});
  EXPECT_NE(partial.exit_code, 0);
  EXPECT_NE(partial.output.find("federate 'oscillator' but not its 'oscillator_copy'"), std::string::npos)
      << partial.output;
}
