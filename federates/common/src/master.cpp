// The logical-time master: admits the federates of a run, derives the schedule from what they
// declare, grants logical time in windows and collects their digests (docs/time-protocol.md).
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <thread>

#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/rendezvous.hpp"
#include "avfed/fedkit/realtime.hpp"
#include "avfed/fedkit/security.hpp"
#include "master_admission.hpp"
#include "wire_checks.hpp"

namespace avfed::fedkit {

namespace {

using Clock = std::chrono::steady_clock;

class Master {
 public:
  Master(const Scenario& scenario, const MasterOptions& options) : sc_(scenario), opt_(options) {
    if (opt_.seed) sc_.seed = *opt_.seed;
    if (opt_.domain) sc_.domain = *opt_.domain;
  }

  ~Master() {
    {
      std::lock_guard l(beat_mu_);
      beat_stop_ = true;
    }
    beat_cv_.notify_one();
    if (beat_.joinable()) beat_.join();
    join_r_.reset();
    progress_r_.reset();
    control_w_.reset();
    grant_w_.reset();
    topics_w_.reset();
    beat_w_.reset();
    announcer_.reset();
    transport_.reset();
  }

  RunSummary Run() {
    RunSummary summary;
    try {
      Setup();
      Admit();
      Accept(summary);
      AwaitReady();
      if (opt_.realtime_factor > 0)
        RealtimeRelease(summary);
      else
        Grant(summary);
      Stop();
      summary.ok = true;
    } catch (const std::exception& e) {
      summary.ok = false;
      summary.error = e.what();
      Abort(e.what());
    }
    if (summary.realtime.enabled) {
      for (const auto& f : schedule_.federates()) {
        const Member& m = members_.at(f.name);
        RunSummary::RealtimeFederate r;
        r.name = f.name;
        r.overruns = m.overruns;
        r.skipped = m.skipped;
        r.steps = m.step_time.count();
        r.step_p50_ns = m.step_time.Quantile(0.5);
        r.step_p99_ns = m.step_time.Quantile(0.99);
        r.step_max_ns = m.step_time.max();
        summary.realtime.federates.push_back(r);
      }
    }
    for (const auto& f : schedule_.federates()) {
      const Member& m = members_.at(f.name);
      summary.digests.emplace_back(f.name, m.digest);
      summary.samples.push_back(m.samples);
      summary.vendors.push_back(m.join.vendor.str());
      summary.peak_rss_kib.push_back(m.peak_rss_kib);
    }
    summary.master_peak_rss_kib = PeakRssKib();
    summary.run_digest = RunDigest(summary.digests);
    return summary;
  }

 private:
  void Setup() {
    // Before the participant exists, so that every middleware thread inherits the priority.
    if (opt_.realtime_factor > 0) ApplyRealtimeSettings("avfed master", sc_.realtime, true);
    ParticipantConfig pc;
    pc.vendor = opt_.vendor;
    pc.domain = sc_.domain;
    pc.partition = protocol::Partition(opt_.run_id);
    pc.name = "avfed:master";
    pc.peers = sc_.peers;
    // DDS's own participant lease stays well above avfed's liveness timeout: on a lossy link a
    // lease that lapses unmatches endpoints and loses reliable data, which avfed's heartbeats
    // already report in time.
    pc.lease_ms = static_cast<int>(std::max(2000.0, 2000.0 * sc_.liveness_timeout_s));
    pc.interface_address = opt_.interface_address.empty() ? sc_.interface_address : opt_.interface_address;
    // On Cyclone the master stays on UDP: its process (avfed run) must never be a client of the
    // RouDi it stops at the end, since RouDi ends its clients with SIGTERM as it stops.
    pc.shared_memory = sc_.UsesSharedMemory(opt_.no_shared_memory) && pc.vendor != "cyclone";
    if (!sc_.security_directory.empty()) {
      pc.security = SecurityFilesOf(sc_.security_directory, MasterIdentity(), pc.vendor);
      CheckSecurityFiles(pc.security);
    }
    transport_ = opt_.make_transport ? opt_.make_transport(pc) : MakeTransport(pc);
    if (opt_.announce)
      announcer_ = pc.security.enabled() && !opt_.make_transport
                       ? std::make_unique<RunAnnouncer>(sc_, *transport_, opt_.run_id)
                       : std::make_unique<RunAnnouncer>(sc_, pc, opt_.run_id, opt_.make_transport);
    join_r_ = transport_->CreateReader(protocol::kJoinTopic, RawEnumOpsOf<msg::Join>(), protocol::Durable(), nullptr);
    progress_r_ =
        transport_->CreateReader(protocol::kProgressTopic, RawEnumOpsOf<msg::Progress>(), protocol::Stream(), [this] {
          {
            std::lock_guard l(wake_mu_);
            wake_ = true;
          }
          wake_cv_.notify_one();
        });
    control_w_ = transport_->CreateWriter(protocol::kControlTopic, RawEnumOpsOf<msg::Control>(), protocol::Durable());
    // Grants and the stop on the same topic from a second writer that keeps only the latest for late
    // joiners: a grant supersedes every earlier one (horizons only grow) and the stop comes after the
    // last, so nobody needs the older ones, and the master's history stays one sample however long
    // the run (keep-all kept every 4 KiB grant: +1 MiB per 4 minutes of logical time at 4 grants/s).
    grant_w_ = transport_->CreateWriter(protocol::kControlTopic, RawEnumOpsOf<msg::Control>(), protocol::LatestDurable());
    topics_w_ = transport_->CreateWriter(protocol::kTopicsTopic, RawEnumOpsOf<msg::TopicCatalog>(), protocol::Durable());
    beat_w_ = transport_->CreateWriter(protocol::kMasterBeatTopic, RawEnumOpsOf<msg::Control>(), protocol::Latest());
    admission_.SetWriters(*control_w_, *topics_w_);
    beat_ = std::thread([this] {
      while (!beat_stop_) {
        msg::Control c{};
        c.run_id.assign(opt_.run_id);
        c.kind = msg::ControlKind::CONTROL_HEARTBEAT;
        try {
          beat_w_->Write(&c);
        } catch (...) {
        }
        std::unique_lock l(beat_mu_);
        beat_cv_.wait_for(l, std::chrono::duration<double>(sc_.liveness_timeout_s / 5),
                          [&] { return beat_stop_.load(); });
      }
    });
  }

  void CheckExternal() {
    if (!opt_.external_failure) return;
    if (const std::string why = opt_.external_failure(); !why.empty()) throw MasterError(why);
  }

  void Admit() {
    const auto start = Clock::now();
    msg::Join j{};
    while (!admission_.AllJoined()) {
      CheckExternal();
      while (join_r_->Take(&j)) admission_.HandleJoin(j);
      admission_.SendCatalogsWhenComplete();
      if (admission_.AllJoined()) break;
      if (protocol::Since(start) > sc_.join_timeout_s)
        throw MasterError("federate(s) " + admission_.Missing(&Member::joined) + " did not join within " +
                          std::to_string(sc_.join_timeout_s) + " s (run '" + opt_.run_id + "', DDS domain " +
                          std::to_string(sc_.domain) + ")");
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  // Whether observer `f` reads input `in` through an iceoryx tap: both it and the producer say their
  // data endpoints go through iceoryx, on the same host, and the producer's writers publish there
  // (their lead fits iceoryx's queues: the rule the Cyclone transport applies to them).
  bool ReadsThroughIceoryxTap(const clock::ScheduledFederate& f, const clock::ScheduledFederate::Input& in) const {
    if (in.producer < 0) return false;
    const Member& reader = members_.at(f.name);
    const Member& producer = members_.at(schedule_.federates()[static_cast<std::size_t>(in.producer)].name);
    return reader.observer && reader.join.iceoryx && producer.join.iceoryx &&
           reader.join.host.view() == producer.join.host.view() &&
           protocol::FitsSharedMemoryQueues(
               protocol::SamplesAheadBound(producer.spec->rate, sc_.lookahead, sc_.SinkLagSeconds()));
  }

  void Accept(RunSummary& summary) {
    // Type agreement per topic: every port on a topic must carry the same IDL type and hash.
    struct TopicUse {
      std::string type;
      std::uint64_t hash;
      std::string who;
    };
    std::map<std::string, TopicUse> topics;
    std::vector<clock::FederateDecl> decls;
    for (auto& [name, m] : members_) {
      clock::FederateDecl d{name, m.spec->rate, {}, {}};
      for (const auto& p : m.ports) {
        const std::string topic = p.topic.str();
        auto [it, fresh] = topics.emplace(topic, TopicUse{p.type_name.str(), p.type_hash, name});
        if (!fresh && (it->second.type != p.type_name.view() || it->second.hash != p.type_hash))
          throw MasterError("type mismatch on topic '" + topic + "': federate '" + it->second.who + "' uses " +
                            it->second.type + " (hash " + Hex(it->second.hash) + ") but '" + name + "' uses " +
                            p.type_name.str() + " (hash " + Hex(p.type_hash) + "): rebuild both from the same IDL");
        if (p.direction == msg::PortDirection::PORT_OUTPUT)
          d.outputs.push_back(topic);
        else
          d.inputs.push_back({topic, p.timing == msg::InputTiming::INPUT_SAME_INSTANT
                                         ? clock::Timing::kSameInstant
                                         : clock::Timing::kPreviousInstant});
      }
      decls.push_back(std::move(d));
    }
    try {
      schedule_ = clock::Schedule::Derive(decls, sc_.duration);
    } catch (const std::exception& e) {
      throw MasterError(sc_.file + ": " + e.what());
    }
    summary.schedule = schedule_.Describe();
    log::Debug("avfed master", "schedule\n" + summary.schedule);
    // Grant windows of `lookahead` seconds (at least one tick): federates step freely inside a
    // window, reading inputs by stamp, and report at each window boundary.
    const clock::Rational w = sc_.lookahead / schedule_.ticks().tick();
    window_ = std::max<std::int64_t>(1, w.num / w.den);
    std::map<std::string, int> consumers;
    for (const auto& f : schedule_.federates())
      for (const auto& in : f.inputs) consumers[in.topic]++;
    // A reader much slower than its producer reads a decimated copy of the topic, which the
    // producer publishes besides the full stream: per topic, the copies and their readers.
    std::map<std::string, std::vector<clock::DecimatedStream>> copies;
    for (auto& d : schedule_.DecimatedStreams()) copies[d.topic].push_back(std::move(d));
    // An observer's input from a writer of its host that publishes through iceoryx is read
    // straight from the writer's iceoryx publisher (an iceoryx tap: no DDS reader, so the writer
    // neither matches nor notifies it). Per stream (topic, stream period), how many taps read it.
    std::map<std::pair<std::string, std::int64_t>, int> taps;
    auto stream_of = [](const clock::ScheduledFederate& f, const clock::ScheduledFederate::Input& in) {
      return clock::Schedule::Decimates(in.producer_period, f.period) ? f.period : std::int64_t{0};
    };
    for (const auto& f : schedule_.federates())
      for (const auto& in : f.inputs)
        if (ReadsThroughIceoryxTap(f, in)) taps[{in.topic, stream_of(f, in)}]++;
    for (const auto& f : schedule_.federates()) {
      Member& m = members_.at(f.name);
      m.sched = &f;
      m.sink = true;
      for (const auto& out : f.outputs) m.sink = m.sink && consumers[out] == 0;
      msg::Control c{};
      c.run_id.assign(opt_.run_id);
      c.kind = msg::ControlKind::CONTROL_ACCEPT;
      c.target.assign(f.name);
      c.target_pid = m.join.pid;
      c.target_host = m.join.host;
      c.end_instant = schedule_.end_instant();
      c.tick_numerator = schedule_.ticks().tick().num;
      c.tick_denominator = schedule_.ticks().tick().den;
      c.federate_index = f.index;
      c.period = f.period;
      // In real time every instant is released on its own and reported on its own (its step
      // time rides on the report).
      c.report_every = opt_.realtime_factor > 0 ? 1 : window_;
      std::vector<msg::PortPlan> plans;
      for (const auto& in : f.inputs) {
        msg::PortPlan p{};
        p.topic.assign(in.topic);
        p.direction = msg::PortDirection::PORT_INPUT;
        p.producer_period = in.producer_period;
        p.producer_index = in.producer;
        p.peer_count = in.producer >= 0 ? 1 : 0;
        if (in.producer >= 0) p.stream_period = stream_of(f, in);
        p.iceoryx_tap = ReadsThroughIceoryxTap(f, in);
        plans.push_back(p);
      }
      for (const auto& out : f.outputs) {
        msg::PortPlan p{};
        p.topic.assign(out);
        p.direction = msg::PortDirection::PORT_OUTPUT;
        p.producer_index = f.index;
        p.peer_count = consumers[out] - taps[{out, 0}];
        for (const auto& d : copies[out]) p.peer_count -= d.readers;
        plans.push_back(p);
        for (const auto& d : copies[out]) {
          p.peer_count = d.readers - taps[{out, d.reader_period}];
          p.stream_period = d.reader_period;
          plans.push_back(p);
        }
      }
      // Up to 32 port plans a message, as the federate declared them; always one message at least.
      const int total = static_cast<int>(plans.size());
      c.port_total = total;
      for (int first = 0; first == 0 || first < total; first += wire::kMaxPorts) {
        c.first_port = first;
        c.port_count = std::min(wire::kMaxPorts, total - first);
        for (int k = 0; k < wire::kMaxPorts; ++k)
          c.ports[k] = k < c.port_count ? plans[static_cast<std::size_t>(first + k)] : msg::PortPlan{};
        control_w_->Write(&c);
      }
    }
    admission_.Scheduled();
  }

  void Pump() {
    msg::Join j{};
    while (join_r_->Take(&j)) admission_.HandleJoin(j);  // a duplicate or intruder ends the run at any time
    msg::Progress p{};
    while (progress_r_->Take(&p)) {
      if (!wire::Terminated(p.run_id) || p.run_id.view() != opt_.run_id) continue;
      auto it = members_.find(p.federate.str());
      if (it == members_.end() || !wire::Terminated(p.federate)) continue;  // nobody of this run
      Member& m = it->second;
      std::string problem = wire::ProgressProblem(p);
      if (problem.empty() && p.completed > schedule_.end_instant())
        problem = "completed instant " + std::to_string(p.completed) + " lies past the run's end " +
                  std::to_string(schedule_.end_instant());
      if (problem.empty() && m.sched && p.completed >= 0 && p.completed % m.sched->period != 0)
        problem = "completed instant " + std::to_string(p.completed) + " is not one of its instants (period " +
                  std::to_string(m.sched->period) + ")";
      if (!problem.empty()) throw MasterError("malformed Progress from federate '" + m.spec->name + "': " + problem);
      m.last_seen = Clock::now();
      m.waiting_for = p.waiting_for;
      switch (p.kind) {
        case msg::ProgressKind::PROGRESS_FAILED:
          throw MasterError("federate '" + m.spec->name + "' failed after instant " + std::to_string(p.completed) +
                            ": " + wire::Printable(p.message));
        case msg::ProgressKind::PROGRESS_DONE:
          if (p.completed < 0) {
            m.ready = true;
          } else if (p.completed > m.completed) {
            if (p.step_ns >= 0 && opt_.realtime_factor > 0) m.step_time.Add(p.step_ns);
            m.skipped = std::max<std::int64_t>(m.skipped, p.skipped);
            m.completed = p.completed;
            m.digest = p.digest;
            m.samples = p.samples;
          }
          break;
        case msg::ProgressKind::PROGRESS_STOPPED:
          m.stopped = true;
          m.peak_rss_kib = static_cast<long>(p.peak_rss_kib);
          break;
        case msg::ProgressKind::PROGRESS_HEARTBEAT:
          break;
      }
    }
  }

  // While endpoints are still being discovered a peer may be silent for a while (mixed-vendor
  // discovery takes up to about 1.4 s); once running, silence means it is gone.
  // The message names every federate gone silent: those past the limit, and those silent for
  // more than two heartbeat periods (a host cut off loses all of its federates at once, and their
  // last heartbeats were up to one period apart).
  void CheckLiveness(clock::Instant frontier, bool running = true) {
    const double limit = running ? sc_.liveness_timeout_s : std::max(sc_.liveness_timeout_s, sc_.join_timeout_s);
    std::string lost, silent;
    for (auto& [name, m] : members_) {
      const double age = protocol::Since(m.last_seen);
      if (age > limit && lost.empty())
        lost = "federate '" + name + "' stopped responding (no heartbeat for " + std::to_string(age).substr(0, 5) +
               " s; last completed instant " + std::to_string(m.completed) + ", run frontier " +
               std::to_string(frontier) + ", granted to instant " + std::to_string(granted_) + ")";
      else if (age > 0.4 * sc_.liveness_timeout_s)
        silent += (silent.empty() ? "" : ", ") + ("'" + name + "' for " + std::to_string(age).substr(0, 5) +
                                                  " s (last completed instant " + std::to_string(m.completed) + ")");
    }
    if (!lost.empty()) throw MasterError(lost + (silent.empty() ? "" : "; also silent: " + silent));
  }

  void AwaitReady() {
    const auto start = Clock::now();
    for (;;) {
      Pump();
      bool all = true;
      for (auto& [n, m] : members_) all = all && m.ready;
      // The master's side of the protocol topics too (discovery is asymmetric: each side matches on
      // its own): a grant or beat written before a federate's reader is matched here would never
      // reach it.
      const int n = static_cast<int>(members_.size());
      const bool protocol_matched =
          control_w_->MatchedReaders() >= n && grant_w_->MatchedReaders() >= n && beat_w_->MatchedReaders() >= n &&
          progress_r_->MatchedWriters() >= n;
      if (all && protocol_matched) {
        log::Debug("avfed master", "every federate is ready: the run starts");
        return;
      }
      if (protocol::Since(start) > sc_.join_timeout_s) {
        if (!all)
          throw MasterError("federate(s) " + admission_.Missing(&Member::ready) +
                            " did not match their data topics within " + std::to_string(sc_.join_timeout_s) + " s");
        throw MasterError("the master's protocol endpoints did not match every federate within " +
                          std::to_string(sc_.join_timeout_s) + " s (control readers " +
                          std::to_string(std::min(control_w_->MatchedReaders(), grant_w_->MatchedReaders())) +
                          ", beat readers " +
                          std::to_string(beat_w_->MatchedReaders()) + ", progress writers " +
                          std::to_string(progress_r_->MatchedWriters()) + " of " + std::to_string(n) + ")");
      }
      CheckLiveness(-1, false);
      CheckExternal();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  // The last instant of federate f that lies at or before instant t (its periods start at 0).
  static clock::Instant LastOwnAtOrBefore(const clock::ScheduledFederate& f, clock::Instant t) {
    return t - t % f.period;
  }

  void SendGrant(clock::Instant horizon) {
    msg::Control c{};
    c.run_id.assign(opt_.run_id);
    c.kind = msg::ControlKind::CONTROL_GRANT;
    c.horizon = horizon;
    c.end_instant = schedule_.end_instant();
    grant_w_->Write(&c);
    granted_ = horizon;
  }

  void Grant(RunSummary& summary) {
    const clock::Instant end = schedule_.end_instant();
    std::vector<std::int64_t> periods;
    for (const auto& f : schedule_.federates()) periods.push_back(f.period);
    summary.frames = CountFrames(periods, end);
    // Two windows in flight: federates never wait for the master's round trip in batch mode.
    constexpr int kWindowsInFlight = protocol::kWindowsInFlight;
    // Sinks (federates nobody reads: the recorder, the printer) may fall protocol::SinkLagSeconds
    // of logical time (at least two windows) behind the others: they then take and compute in
    // batches, off the critical path. Their inputs are reliable KEEP_ALL, so what they read is the
    // same; the bound caps the samples they queue, within the shared-memory queues. The end of the
    // run (their digests, the stop) still waits for them.
    const clock::Rational per_second = clock::Rational{1, 1} / schedule_.ticks().tick();
    // The bound writers size their shared-memory queues by (protocol::SamplesAheadBound).
    const std::int64_t sink_lag_windows =
        protocol::SinkLagWindows(per_second.num / per_second.den, window_, sc_.SinkLagSeconds());
    bool any_sink = false;
    for (const auto& [n, m] : members_) any_sink = any_sink || m.sink;
    if (any_sink) summary.sink_lag_limit_windows = sink_lag_windows;
    std::int64_t windows_granted = 0;
    const std::int64_t windows_total = end / window_ + 1;
    const auto start = Clock::now();
    auto window_horizon = [&](std::int64_t w) { return std::min(end, (w + 1) * window_ - 1); };
    auto grant_next = [&] {
      if (opt_.realtime_factor > 0) {
        // Real time: window w may start once the wall clock reaches its logical start.
        const double due = schedule_.ticks().Seconds(windows_granted * window_) / opt_.realtime_factor;
        if (protocol::Since(start) < due) return false;
      }
      SendGrant(window_horizon(windows_granted++));
      return true;
    };
    for (int k = 0; k < kWindowsInFlight && windows_granted < windows_total; ++k) grant_next();
    // Windows completed by every federate that others read (`ahead`), and by every federate.
    std::int64_t windows_ahead = 0, windows_done = 0;
    auto last_progress = Clock::now();
    clock::Instant frontier = -1;
    auto complete = [&](std::int64_t w, bool include_sinks) {
      const clock::Instant h = window_horizon(w);
      for (auto& [n, m] : members_)
        if ((include_sinks || !m.sink) && m.completed < LastOwnAtOrBefore(*m.sched, h)) return false;
      return true;
    };
    while (windows_done < windows_total) {
      Pump();
      // A window is done when every federate has completed its last instant inside it.
      for (; windows_ahead < windows_total && complete(windows_ahead, false); ++windows_ahead)
        last_progress = Clock::now();
      for (; windows_done < windows_ahead && complete(windows_done, true); ++windows_done) {
        frontier = window_horizon(windows_done);
        last_progress = Clock::now();
      }
      if (any_sink) summary.sink_lag_windows = std::max(summary.sink_lag_windows, windows_ahead - windows_done);
      while (windows_granted < windows_total && windows_granted < windows_ahead + kWindowsInFlight &&
             windows_granted < windows_done + sink_lag_windows)
        if (!grant_next()) break;
      CheckLiveness(frontier);
      if (protocol::Since(last_progress) > sc_.step_timeout_s) {
        std::string who;
        for (auto& [n, m] : members_)
          if (m.completed < LastOwnAtOrBefore(*m.sched, window_horizon(m.sink ? windows_done : windows_ahead)))
            who += (who.empty() ? "'" : ", '") + n + "' (at instant " + std::to_string(m.completed) +
                   (m.waiting_for >= 0 ? ", blocked on instant " + std::to_string(m.waiting_for) : "") + ")";
        throw MasterError("no progress for " + std::to_string(sc_.step_timeout_s) + " s past instant " +
                          std::to_string(frontier) + "; behind: " + who);
      }
      // Grants held by the sinks' lag alone: the time the others waited for a sink.
      const bool sinks_hold = windows_granted < windows_total && windows_granted < windows_ahead + kWindowsInFlight &&
                              windows_granted >= windows_done + sink_lag_windows;
      const auto waited_from = Clock::now();
      if (windows_done < windows_total) WaitForProgress(opt_.realtime_factor > 0 ? 1 : 20);
      if (sinks_hold) summary.sink_held_s += protocol::Since(waited_from);
    }
    summary.wall_s = protocol::Since(start);
  }

  // Real time (docs/realtime.md): instant t is released at T0 + t / scale on CLOCK_MONOTONIC, one
  // GRANT per instant at which anyone runs, with an absolute sleep; inside an instant the
  // federates compute in layer order because each waits for exactly the stamped samples it reads.
  // A frame of federate f at instant t is due by the next release after t of f itself or of any
  // federate that reads it; a frame not reported by then is an overrun.
  void RealtimeRelease(RunSummary& summary) {
    const clock::Instant end = schedule_.end_instant();
    std::vector<std::int64_t> periods;
    for (const auto& f : schedule_.federates()) periods.push_back(f.period);
    summary.frames = CountFrames(periods, end);
    std::map<std::string, std::vector<std::int64_t>> readers;
    for (const auto& f : schedule_.federates())
      for (const auto& in : f.inputs) readers[in.topic].push_back(f.period);
    for (const auto& f : schedule_.federates()) {
      Member& m = members_.at(f.name);
      for (const auto& out : f.outputs)
        for (std::int64_t p : readers[out]) m.consumer_periods.push_back(p);
    }
    auto& rt = summary.realtime;
    rt.enabled = true;
    rt.scale = opt_.realtime_factor;
    rt.policy = OverrunPolicyName(sc_.realtime.overrun);
    const clock::Rational tick = schedule_.ticks().tick();
    // Nanoseconds of wall time per tick at this scale, exact up to the double's rounding of one
    // product per release (no sum of floats).
    const double ns_per_tick =
        1e9 * static_cast<double>(tick.num) / static_cast<double>(tick.den) / opt_.realtime_factor;
    DurationHistogram lateness;
    const auto start = Clock::now();
    const std::int64_t t0 = MonotonicNs();
    auto due_of = [&](clock::Instant t) {
      return t0 + static_cast<std::int64_t>(std::llround(static_cast<double>(t) * ns_per_tick));
    };
    auto next_release = [&](clock::Instant t) {
      clock::Instant next = end + 1;
      for (std::int64_t p : periods) next = std::min(next, (t / p + 1) * p);
      return next;
    };
    std::int64_t last_status = 0;
    auto status = [&](clock::Instant r, bool final_line) {
      if (!opt_.status_line) return;
      const std::int64_t now = MonotonicNs();
      if (!final_line && now - last_status < 250'000'000) return;
      last_status = now;
      std::uint64_t overruns = 0;
      for (const auto& [n, m] : members_) overruns += m.overruns;
      if (final_line) {
        std::printf("\r\033[K");
      } else {
        std::printf("\r\033[Kt %.2f s  lateness p99 %s max %s  overruns %llu", schedule_.ticks().Seconds(r),
                    FormatDuration(lateness.Quantile(0.99)).c_str(), FormatDuration(lateness.max()).c_str(),
                    static_cast<unsigned long long>(overruns));
      }
      std::fflush(stdout);
    };
    // A federate that is behind the releases and has not completed an instant for step_timeout
    // is stuck (alive: its heartbeats come), as in batch mode.
    std::map<std::string, std::pair<clock::Instant, Clock::time_point>> advanced;
    auto check_stuck = [&](clock::Instant r) {
      std::string who;
      for (auto& [n, m] : members_) {
        auto& [completed, when] = advanced.try_emplace(n, m.completed, Clock::now()).first->second;
        if (m.completed != completed) {
          completed = m.completed;
          when = Clock::now();
        }
        if (m.completed < LastOwnAtOrBefore(*m.sched, r) && protocol::Since(when) > sc_.step_timeout_s)
          who += (who.empty() ? "'" : ", '") + n + "' (at instant " + std::to_string(m.completed) +
                 (m.waiting_for >= 0 ? ", blocked on instant " + std::to_string(m.waiting_for) : "") + ")";
      }
      if (!who.empty())
        throw MasterError("no progress for " + std::to_string(sc_.step_timeout_s) + " s up to the release of instant " +
                          std::to_string(r) + "; behind: " + who);
    };
    clock::Instant released = -1;
    for (clock::Instant r = 0; r <= end; r = next_release(r)) {
      const std::int64_t due = due_of(r);
      // Long waits are cut into slices so that a failure report is noticed within 10 ms (a dead
      // federate, as in batch mode, by its missing heartbeats); the last slice ends exactly at the
      // due time.
      for (std::int64_t now = MonotonicNs(); due - now > 20'000'000; now = MonotonicNs()) {
        SleepUntilNs(now + 10'000'000);
        Pump();
        CheckLiveness(released);
      }
      SleepUntilNs(due);
      lateness.Add(MonotonicNs() - due);
      SendGrant(r);
      released = r;
      Pump();
      CheckOverruns(r);
      CheckLiveness(r);
      check_stuck(r);
      status(r, false);
    }
    // The last frames have no later release: wait for them (and for the sinks) within step_timeout.
    for (;;) {
      Pump();
      bool all = true;
      for (auto& [n, m] : members_) all = all && m.completed >= LastOwnAtOrBefore(*m.sched, end);
      if (all) break;
      CheckLiveness(end);
      check_stuck(end);
      WaitForProgress(1);
    }
    status(end, true);
    rt.releases = lateness.count();
    rt.lateness_p50_ns = lateness.Quantile(0.5);
    rt.lateness_p99_ns = lateness.Quantile(0.99);
    rt.lateness_max_ns = lateness.max();
    summary.wall_s = protocol::Since(start);
  }

  // Counts (or, under `abort`, reports) every frame whose deadline lies at or before release r
  // and that is not reported complete. Sinks have no readers and so no deadline.
  void CheckOverruns(clock::Instant r) {
    for (auto& [name, m] : members_) {
      if (m.sink) continue;
      const std::int64_t period = m.sched->period;
      for (clock::Instant t = m.deadline_checked < 0 ? 0 : m.deadline_checked + period; t < r; t += period) {
        clock::Instant deadline = t + period;
        for (std::int64_t p : m.consumer_periods) deadline = std::min(deadline, (t / p + 1) * p);
        if (deadline > r) break;
        m.deadline_checked = t;
        if (m.completed >= t) continue;
        ++m.overruns;
        if (sc_.realtime.overrun == OverrunPolicy::kAbort)
          throw MasterError("federate '" + name + "' overran instant " + std::to_string(t) + " (logical time " +
                            std::to_string(schedule_.ticks().Seconds(t)) +
                            " s): its outputs were not in by the release of instant " + std::to_string(r) +
                            " (overrun policy abort)");
      }
    }
  }

  void Stop() {
    msg::Control c{};
    c.run_id.assign(opt_.run_id);
    c.kind = msg::ControlKind::CONTROL_STOP;
    // Every federate's final digest is in: observers (the recorder) store the run digest.
    std::vector<std::pair<std::string, std::uint64_t>> digests;
    for (const auto& f : schedule_.federates()) digests.emplace_back(f.name, members_.at(f.name).digest);
    c.run_digest = RunDigest(digests);
    grant_w_->Write(&c);
    const bool all = protocol::WaitUntil(
        [&] {
          Pump();
          for (auto& [n, m] : members_)
            if (!m.stopped) return false;
          return true;
        },
        5.0);
    if (!all) log::Warning("avfed master", admission_.Missing(&Member::stopped) + " did not confirm the stop");
  }

  void Abort(const std::string& why) {
    if (!control_w_) return;
    try {
      msg::Control c{};
      c.run_id.assign(opt_.run_id);
      c.kind = msg::ControlKind::CONTROL_ABORT;
      c.message.assign(why.substr(0, 255));
      control_w_->Write(&c);
      control_w_->WaitForAcknowledgments(0.05);  // let the abort leave
    } catch (...) {
    }
  }

  // Sleeps until a progress report arrives or ms pass.
  void WaitForProgress(int ms) {
    std::unique_lock l(wake_mu_);
    wake_cv_.wait_for(l, std::chrono::milliseconds(ms), [&] { return wake_; });
    wake_ = false;
  }

  std::mutex wake_mu_;
  std::condition_variable wake_cv_;
  bool wake_ = false;
  Scenario sc_;
  MasterOptions opt_;
  Admission admission_{sc_, opt_};
  std::map<std::string, Member>& members_ = admission_.members();
  clock::Schedule schedule_;
  std::int64_t window_ = 1;
  clock::Instant granted_ = -1;  // the latest grant's horizon: no sample of the run lies beyond it
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<Reader> join_r_, progress_r_;
  std::unique_ptr<Writer> control_w_, grant_w_, topics_w_, beat_w_;
  std::unique_ptr<RunAnnouncer> announcer_;
  std::thread beat_;
  std::mutex beat_mu_;
  std::condition_variable beat_cv_;
  std::atomic<bool> beat_stop_{false};
};

}  // namespace

RunSummary RunMaster(const Scenario& scenario, const MasterOptions& options,
                     const std::function<void(const RunSummary&)>& on_summary) {
  Master m(scenario, options);
  RunSummary s = m.Run();
  if (on_summary) on_summary(s);
  return s;
}

}  // namespace avfed::fedkit
