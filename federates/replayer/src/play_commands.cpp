#include "avfed/replayer/play_commands.hpp"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/transport.hpp"
#include "avfed/mcap/cdr_idl.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"
#include "avfed/replayer/play_plan.hpp"
#include "avfed/replayer/playback.hpp"

namespace avfed::replayer {

namespace {

namespace protocol = fedkit::protocol;

// Defaults shared by play and echo, so that the two find each other without options.
constexpr const char* kDefaultRunId = "play";
const int kDefaultDomain = fedkit::ParticipantConfig{}.domain;
// No wait is longer than this slice: a signal or a command is noticed within it.
constexpr auto kWaitSlice = std::chrono::milliseconds(100);

volatile sig_atomic_t g_interrupted = 0;

void OnInterrupt(int) { g_interrupted = 1; }

void InstallInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll(2) returns early with EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

WallNs Now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct NetworkOptions {
  std::string dds = "cyclone";
  int domain = kDefaultDomain;
  std::string run_id = kDefaultRunId;
  std::vector<std::string> peers;
  std::string interface_address;

  void AddTo(CLI::App& app) {
    app.add_option("--dds", dds, "DDS implementation")
        ->check(CLI::IsMember({"cyclone", "fastdds"}))
        ->capture_default_str();
    app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
    app.add_option("--run-id", run_id, "run id: the DDS partition is avfed.<run id>")->capture_default_str();
    app.add_option("--peers", peers, "unicast discovery peers (comma-separated); default: loopback only")
        ->delimiter(',')
        ->allow_extra_args(false);
    app.add_option("--interface", interface_address, "this host's address for DDS traffic (default: loopback)");
  }
  fedkit::ParticipantConfig Participant(const std::string& name) const {
    fedkit::ParticipantConfig pc;
    pc.vendor = dds;
    pc.domain = domain;
    pc.partition = protocol::Partition(run_id);
    pc.name = name;
    pc.peers = peers;
    pc.interface_address = interface_address;
    return pc;
  }
};

// Operator commands from stdin (a terminal or a pipe). End of input stops reading, nothing else.
class CommandInput {
 public:
  CommandInput() {
    // A background job reading its terminal would be stopped by SIGTTIN: do not read then.
    open_ = !(isatty(STDIN_FILENO) && tcgetpgrp(STDIN_FILENO) != getpgrp());
  }
  bool interactive() const { return open_ && isatty(STDIN_FILENO); }

  // Waits for input or until `until` (at most one slice), then buffers whatever was readable.
  void WaitUntil(WallNs until) {
    const WallNs left = std::max<WallNs>(0, until - Now());
    const auto slice = std::min<std::chrono::nanoseconds>(std::chrono::nanoseconds(left), kWaitSlice);
    if (!open_) {
      std::this_thread::sleep_for(slice);
      return;
    }
    pollfd pfd{STDIN_FILENO, POLLIN, 0};
    const int timeout_ms = static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(slice).count());
    const int n = poll(&pfd, 1, timeout_ms);
    if (n <= 0) return;  // timeout, or EINTR (a signal: the caller looks at it)
    if (pfd.revents & POLLNVAL) {
      open_ = false;
      return;
    }
    char buf[4096];
    const ssize_t got = read(STDIN_FILENO, buf, sizeof buf);
    if (got > 0) {
      lines_.Feed(std::string_view(buf, static_cast<std::size_t>(got)));
    } else if (got == 0 || (errno != EINTR && errno != EAGAIN)) {
      lines_.Finish();
      open_ = false;
      std::fprintf(stderr, "avfed play: stdin closed: no more commands (SIGINT or SIGTERM still quits)\n");
    }
  }
  std::optional<std::string> NextLine() { return lines_.NextLine(); }

 private:
  bool open_ = true;
  LineSplitter lines_;
};

std::string Fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

int PlayMain(int argc, char** argv) {
  CLI::App app{
      "Publish a recording's topics on DDS paced by the wall clock, for viewing (the exact logical-time "
      "replay is `avfed replay`). Controls on stdin, one per line: " +
          std::string(CommandHelp()),
      "avfed play"};
  std::string file;
  double rate = 1.0, start_s = 0, end_s = 0, wait_timeout_s = 10;
  int loops = 1, wait_readers = 0;
  bool loop_forever = false, paused = false, verbose = false;
  std::vector<std::string> topics{"*"};
  NetworkOptions net;
  app.add_option("FILE", file, "MCAP file recorded by avfed (a file cut short plays to its last complete chunk)")
      ->required();
  app.add_option("--rate", rate, "speed factor: 2 = twice as fast")
      ->check(CLI::Range(kMinRate, kMaxRate))
      ->capture_default_str();
  auto* start_opt =
      app.add_option("--start", start_s, "first logical time to play, seconds (log time; default: the file's first)");
  auto* end_opt =
      app.add_option("--end", end_s, "last logical time to play, seconds (inclusive; default: the file's last)");
  auto* loop_opt = app.add_flag("--loop", loop_forever, "repeat until quit");
  auto* loops_opt = app.add_option("--loops", loops, "play the range this many times")
                        ->check(CLI::PositiveNumber)
                        ->capture_default_str();
  loop_opt->excludes(loops_opt);
  // One value per occurrence (comma-separated or repeated), so FILE may follow.
  app.add_option("--topics", topics,
                 "fnmatch patterns of the topics to play, comma-separated or repeated (default: all)")
      ->delimiter(',')
      ->allow_extra_args(false);
  net.AddTo(app);
  app.add_option("--wait-readers", wait_readers, "before playing, wait until every writer matches this many readers")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--wait-timeout", wait_timeout_s, "bound of --wait-readers, seconds (then exit 1)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--paused", paused, "start paused (s steps, r resumes)");
  app.add_flag("-v,--verbose", verbose, "print each published instant on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    PlanOptions po;
    po.topics = topics;
    if (start_opt->count()) po.start_s = start_s;
    if (end_opt->count()) po.end_s = end_s;
    const PlayPlan plan = LoadPlayPlan(file, po);
    for (const auto& w : plan.warnings) std::fprintf(stderr, "avfed play: warning: %s\n", w.c_str());
    if (plan.cut_short)
      std::fprintf(stderr, "avfed play: warning: %s was cut short (%s); it plays to its last complete chunk\n",
                   file.c_str(), plan.cut_short_reason.c_str());

    InstallInterruptHandlers();
    auto transport = fedkit::MakeTransport(net.Participant("avfed-play"));
    std::vector<std::unique_ptr<fedkit::Writer>> writers;
    for (const auto& t : plan.topics) writers.push_back(transport->CreateWriter(t.topic, *t.type, protocol::Stream()));

    if (wait_readers > 0) {
      const auto matched = [&] {
        return std::all_of(writers.begin(), writers.end(),
                           [&](const auto& w) { return w->MatchedReaders() >= wait_readers; });
      };
      const bool all_matched = protocol::WaitUntil([&] { return matched() || g_interrupted; }, wait_timeout_s);
      if (g_interrupted) throw PlayError("interrupted while waiting for readers (--wait-readers)");
      if (!all_matched) {
        std::string missing;
        for (std::size_t i = 0; i < writers.size(); ++i)
          if (writers[i]->MatchedReaders() < wait_readers)
            missing += (missing.empty() ? "" : ", ") + plan.topics[i].topic + " (" +
                       std::to_string(writers[i]->MatchedReaders()) + ")";
        throw PlayError("--wait-readers " + std::to_string(wait_readers) + ": after " + Fixed(wait_timeout_s, 1) +
                        " s (--wait-timeout) these topics have fewer readers: " + missing + " [domain " +
                        std::to_string(net.domain) + ", partition " + protocol::Partition(net.run_id) + ", " + net.dds +
                        "]");
      }
    }

    PlayerSettings ps;
    ps.rate = rate;
    ps.start_ns = plan.start_ns;
    ps.end_ns = plan.end_ns;
    ps.loops = loop_forever ? 0 : loops;
    ps.paused = paused;
    CommandInput input;
    std::fprintf(stderr,
                 "avfed play: ready: %zu instants, %zu messages of %zu topic(s) in [%s, %s] s, rate %g%s%s on %s "
                 "domain %d partition %s\n",
                 plan.instants.size(), plan.samples.size(), plan.topics.size(),
                 Fixed(LogNsToSeconds(plan.start_ns), 3).c_str(), Fixed(LogNsToSeconds(plan.end_ns), 3).c_str(), rate,
                 loop_forever ? ", loop" : "", paused ? ", paused" : "", net.dds.c_str(), net.domain,
                 protocol::Partition(net.run_id).c_str());
    if (input.interactive()) std::fprintf(stderr, "avfed play: commands: %s\n", CommandHelp());

    const WallNs began = Now();
    Player player(plan.InstantTimes(), ps, began);
    std::uint64_t messages = 0;
    std::optional<WallNs> first_publish, last_publish;
    while (!g_interrupted) {
      const PlayerAction action = player.Next(Now());
      if (action.kind == PlayerAction::kFinished) break;
      if (action.kind == PlayerAction::kPublish) {
        const InstantRange& instant = plan.instants[action.instant];
        for (std::size_t i = instant.first; i < instant.first + instant.count; ++i) {
          const PlaySample& s = plan.samples[i];
          writers[s.topic]->Write(s.plain.data());
          ++messages;
        }
        last_publish = Now();
        if (!first_publish) first_publish = last_publish;
        if (verbose)
          std::fprintf(stderr, "avfed play: t = %s s: %zu sample(s)%s\n",
                       Fixed(LogNsToSeconds(instant.log_time_ns), 6).c_str(), instant.count,
                       player.loop() ? (" (loop " + std::to_string(player.loop() + 1) + ")").c_str() : "");
        continue;
      }
      // One command at a time, each applied before the next is read (so "s" three times steps three instants).
      if (auto line = input.NextLine()) {
        const ParsedCommand parsed = ParseCommand(*line);
        if (!parsed.error.empty()) std::fprintf(stderr, "avfed play: %s\n", parsed.error.c_str());
        if (parsed.command) std::fprintf(stderr, "avfed play: %s\n", player.Apply(*parsed.command, Now()).c_str());
        continue;
      }
      input.WaitUntil(action.kind == PlayerAction::kWaitUntil ? action.until : Now() + kWaitSlice.count() * 1'000'000);
    }
    if (g_interrupted) std::fprintf(stderr, "avfed play: interrupted\n");
    // Reliable writers: the last samples are delivered before the participant goes.
    for (auto& w : writers) w->WaitForAcknowledgments(5.0);
    const double wall_s = static_cast<double>(Now() - began) / 1e9;
    const double span_s = first_publish ? static_cast<double>(*last_publish - *first_publish) / 1e9 : 0.0;
    const double logical_s = static_cast<double>(player.logical_played_ns()) / 1e9;
    std::printf("avfed play: %s\n", file.c_str());
    std::printf("instants published: %llu\n", static_cast<unsigned long long>(player.instants_published()));
    std::printf("messages published: %llu\n", static_cast<unsigned long long>(messages));
    std::printf("loops completed: %d\n", player.loops_completed());
    std::printf("logical time played: %s s\n", Fixed(logical_s, 3).c_str());
    std::printf("wall time: %s s (first to last publish %s s)\n", Fixed(wall_s, 3).c_str(), Fixed(span_s, 3).c_str());
    if (span_s > 0)
      std::printf("effective rate: %s\n", Fixed(logical_s / span_s, 3).c_str());
    else
      std::printf("effective rate: n/a\n");
    std::fflush(stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "avfed play: error: %s\n", e.what());
    return 1;
  }
}

namespace {

const TypeOps* TypeByName(const std::string& name) {
  if (const TypeOps* exact = FindType(name)) return exact;
  // A unique unscoped tail is enough: "OscillatorState" for avfed::test::OscillatorState.
  const TypeOps* found = nullptr;
  for (const TypeOps* t : AllTypes()) {
    const std::string_view full(t->name);
    if (full.size() > name.size() + 2 && full.ends_with("::" + name)) {
      if (found) throw PlayError("--type '" + name + "' is ambiguous (" + found->name + ", " + t->name + ")");
      found = t;
    }
  }
  if (!found) {
    std::string known;
    for (const TypeOps* t : AllTypes()) known += (known.empty() ? "" : ", ") + std::string(t->name);
    throw PlayError("--type '" + name + "' is not a type of this build (types: " + known + ")");
  }
  return found;
}

const TypeOps* TypeFromRecording(const std::string& file, const std::string& topic) {
  const TypeOps* found = nullptr;
  try {
    const mcap::MappedFile mapped(file);
    const mcap::ScanReport report = mcap::ScanFile(mapped.bytes());
    for (const auto& [id, ch] : report.channels) {
      if (ch.topic != topic) continue;
      auto it = ch.metadata.find("type");
      if (it == ch.metadata.end()) throw PlayError("channel '" + topic + "' has no avfed 'type' metadata");
      const TypeOps* type = FindType(it->second);
      if (!type)
        throw PlayError("topic '" + topic + "' has type '" + it->second + "', which this program was not built with");
      if (found && found != type) throw PlayError("topic '" + topic + "' is recorded with two types");
      found = type;
    }
  } catch (const std::exception& e) {
    throw PlayError("--from " + file + ": " + e.what());
  }
  if (!found) throw PlayError("--from " + file + ": topic '" + topic + "' is not recorded there");
  return found;
}

}  // namespace

int EchoMain(int argc, char** argv) {
  CLI::App app{
      "Print each sample of a DDS topic as one CSV line (flattened IDL field names in a header line first). "
      "The type comes from --type or from the topic's channel in --from FILE.mcap.",
      "avfed echo"};
  std::string topic, type_name, from_file;
  std::uint64_t count = 0;
  double timeout_s = 10;
  bool no_header = false;
  NetworkOptions net;
  app.add_option("TOPIC", topic, "DDS topic name")->required();
  app.add_option("--type", type_name, "IDL type, scoped (avfed::test::Scalar) or a unique tail (Scalar)");
  app.add_option("--from", from_file, "take the topic's type from this recording");
  app.add_option("--count", count, "exit 0 after this many samples (0 = no limit)");
  app.add_option("--timeout", timeout_s,
                 "exit after this many seconds without a sample (status 1 if nothing, or fewer than --count, arrived)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--no-header", no_header, "omit the header line");
  net.AddTo(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (type_name.empty() && from_file.empty())
      throw PlayError("give the topic's type: --type NAME, or --from FILE.mcap to take it from a recording");
    const TypeOps* type = type_name.empty() ? nullptr : TypeByName(type_name);
    if (!from_file.empty()) {
      const TypeOps* recorded = TypeFromRecording(from_file, topic);
      if (type && type != recorded)
        throw PlayError("--type " + std::string(type->name) + " differs from the type " + recorded->name + " of '" +
                        topic + "' in " + from_file);
      type = recorded;
    }
    // The same flattening as `avfed export --csv`, from the type's own IDL text.
    const mcap::CdrSchema schema = mcap::CdrSchema::Parse(type->idl, type->name);
    if (!no_header) {
      std::string header;
      for (const auto& c : schema.column_names()) {
        if (!header.empty()) header.push_back(',');
        header += mcap::CsvField(c);
      }
      std::printf("%s\n", header.c_str());
      std::fflush(stdout);
    }

    InstallInterruptHandlers();
    std::mutex mutex;
    std::condition_variable data_ready;
    bool pending = true;  // take once at start: samples may be there before the first callback
    auto transport = fedkit::MakeTransport(net.Participant("avfed-echo"));
    auto reader = transport->CreateReader(topic, *type, protocol::Stream(), [&] {
      {
        std::lock_guard lock(mutex);
        pending = true;
      }
      data_ready.notify_one();
    });
    std::fprintf(stderr, "avfed echo: listening on '%s' (%s) on %s domain %d partition %s\n", topic.c_str(), type->name,
                 net.dds.c_str(), net.domain, protocol::Partition(net.run_id).c_str());

    std::vector<std::uint8_t> plain(type->size), cdr;
    std::vector<std::string> values;
    std::uint64_t received = 0;
    auto last_data = std::chrono::steady_clock::now();
    const auto idle_limit = std::chrono::duration<double>(timeout_s);
    while (!g_interrupted && (count == 0 || received < count)) {
      {
        std::unique_lock lock(mutex);
        data_ready.wait_for(lock, kWaitSlice, [&] { return pending; });
        pending = false;
      }
      while ((count == 0 || received < count) && reader->Take(plain.data())) {
        if (type->header(plain.data())->instant == protocol::kOpeningInstant) continue;  // before the run
        cdr.clear();
        type->encode(plain.data(), cdr);
        schema.DecodeToText(cdr, values);
        std::string line;
        for (const auto& v : values) {
          if (!line.empty()) line.push_back(',');
          line += mcap::CsvField(v);
        }
        std::printf("%s\n", line.c_str());
        ++received;
        last_data = std::chrono::steady_clock::now();
      }
      std::fflush(stdout);
      if (std::chrono::steady_clock::now() - last_data > idle_limit) break;
    }
    if (received == 0) {
      std::fprintf(stderr,
                   "avfed echo: no sample on '%s' within %s s [%s domain %d partition %s, %d matched writer(s)]\n",
                   topic.c_str(), Fixed(timeout_s, 1).c_str(), net.dds.c_str(), net.domain,
                   protocol::Partition(net.run_id).c_str(), reader->MatchedWriters());
      return 1;
    }
    if (count > 0 && received < count && !g_interrupted) {
      std::fprintf(stderr, "avfed echo: only %llu of %llu samples on '%s' (nothing for %s s)\n",
                   static_cast<unsigned long long>(received), static_cast<unsigned long long>(count), topic.c_str(),
                   Fixed(timeout_s, 1).c_str());
      return 1;
    }
    std::fprintf(stderr, "avfed echo: %llu sample(s)\n", static_cast<unsigned long long>(received));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "avfed echo: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace avfed::replayer
