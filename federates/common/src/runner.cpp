#include "avfed/fedkit/runner.hpp"

#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/fedkit/protocol.hpp"

namespace avfed::fedkit {

namespace {

using Clock = std::chrono::steady_clock;

class FederateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CachedSample {
  Instant instant;
  std::vector<std::uint8_t> plain;
};

struct InputState {
  InputSlot* slot;
  std::unique_ptr<Reader> reader;
  std::int64_t producer_period = 0;
  int peer_count = 0;
  std::deque<CachedSample> cache;  // ordered by instant (one reliable writer)
  std::vector<std::vector<std::uint8_t>> spare;  // buffers of consumed samples, reused
  std::vector<std::uint8_t> scratch;
  std::shared_ptr<std::atomic<bool>> dirty = std::make_shared<std::atomic<bool>>(true);
};

struct OutputState {
  OutputSlot* slot;
  std::unique_ptr<Writer> writer;
  int peer_count = 0;
};

class FederateRunner {
 public:
  FederateRunner(const Registry& registry, const FederateOptions& opt)
      : registry_(registry), opt_(opt), scenario_(LoadScenario(opt.scenario_file)) {
    if (opt_.seed) scenario_.seed = *opt_.seed;
    if (opt_.domain) scenario_.domain = *opt_.domain;
    scenario_.realtime_factor = opt_.realtime_factor;
    scenario_.print_units = opt_.print_units;
    step_in_callback_ = scenario_.callback_stepping;
    spec_ = scenario_.Find(opt_.name);
    if (!spec_) throw FederateError(scenario_.file + ": no federate named '" + opt_.name + "' in [federates]");
    LoadPlugins(scenario_.plugins);
    // `top` and `ps` show which kind a process is (its threads inherit the name).
    prctl(PR_SET_NAME, ("avfed-" + spec_->kind).substr(0, 15).c_str());
    observer_ = registry.IsObserver(spec_->kind);
    if (spec_->rate.IsZero()) throw FederateError("federate '" + opt_.name + "' has rate 0 (off) in " + scenario_.file);
    if (!observer_) instance_ = std::make_unique<FederateInstance>(scenario_, *spec_, registry);
  }

  int Run() {
    // An observer (a sink: it may lag) yields the CPU to the federates on the critical path: its
    // middleware threads run at nice 19, so its receive thread stops preempting them at every sample
    // (recording cost of the memo example: 18 % of the frame rate at nice 0, 10 % at nice 19). Linux
    // nice is per thread and inherited: the heartbeat thread is started first, at the original
    // nice, so that starving the observer never makes it look dead; then this thread, which creates
    // the participant and with it every middleware thread, drops to 19.
    heartbeat_ = std::thread([this] {
      while (!heartbeat_go_ && !stop_heartbeat_) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      HeartbeatLoop();
    });
    if (observer_) setpriority(PRIO_PROCESS, 0, kObserverNice);
    ParticipantConfig pc;
    pc.vendor = opt_.vendor;
    pc.domain = scenario_.domain;
    pc.partition = protocol::Partition(opt_.run_id);
    pc.name = "avfed:" + opt_.name;
    pc.peers = scenario_.peers;
    // DDS's own participant lease stays well above avfed's liveness timeout: on a lossy link a
    // lease that lapses unmatches endpoints and loses reliable data, which avfed's heartbeats
    // already report in time.
    pc.lease_ms = static_cast<int>(std::max(2000.0, 2000.0 * scenario_.liveness_timeout_s));
    pc.interface_address = opt_.interface_address.empty() ? scenario_.interface_address : opt_.interface_address;
    transport_ = MakeTransport(pc);
    // Before the run, data callbacks only wake the main thread; during it they step the core.
    auto notify = [this] {
      if (running_) {
        Pump(step_in_callback_);
        return;
      }
      {
        std::lock_guard l(mu_);
        dirty_ = true;
      }
      cv_.notify_one();
    };
    if (!instance_) ObserveTopicsThenConstruct();
    join_w_ = transport_->CreateWriter(protocol::kJoinTopic, OpsOf<msg::Join>(), protocol::Durable());
    control_r_ = transport_->CreateReader(protocol::kControlTopic, OpsOf<msg::Control>(), protocol::Durable(), [this, notify] {
      control_dirty_ = true;
      notify();
    });
    progress_w_ = transport_->CreateWriter(protocol::kProgressTopic, OpsOf<msg::Progress>(), protocol::Stream());
    beat_r_ = transport_->CreateReader(protocol::kMasterBeatTopic, OpsOf<msg::Control>(), protocol::Latest(), notify);
    for (auto& o : instance_->ports().outputs())
      outputs_.push_back({o.get(), transport_->CreateWriter(o->topic, *o->type, protocol::Stream()), 0});
    for (auto& i : instance_->ports().inputs()) {
      InputState s;
      s.slot = i.get();
      // An observer polls its inputs (Loop): it reads every topic of the run, and a callback per
      // sample would cost more than the observer's own work; nobody waits for it (the master lets
      // sinks lag), so a poll's latency costs nothing.
      std::function<void()> on_data;
      if (!observer_)
        on_data = [notify, flag = s.dirty] {
          flag->store(true);
          notify();
        };
      s.reader = transport_->CreateReader(i->topic, *i->type, protocol::Stream(), std::move(on_data));
      s.scratch.resize(i->type->size);
      inputs_.push_back(std::move(s));
    }

    if (!protocol::WaitUntil([&] { return join_w_->MatchedReaders() > 0 && control_r_->MatchedWriters() > 0 &&
                                          progress_w_->MatchedReaders() > 0 && beat_r_->MatchedWriters() > 0; },
                             scenario_.join_timeout_s))
      throw FederateError("no master found for run '" + opt_.run_id + "' in DDS domain " + std::to_string(scenario_.domain) +
                          " within " + std::to_string(scenario_.join_timeout_s) + " s");
    SendJoin();
    {
      std::lock_guard l(mu_);
      last_master_beat_ = Clock::now();
    }
    heartbeat_go_ = true;
    AwaitAccept();
    AwaitDataMatches();
    instance_->Start();
    SendProgress(msg::ProgressKind::PROGRESS_DONE, -1, "ready");
    Loop();
    return 0;
  }

  ~FederateRunner() {
    closing_ = true;
    WaitNotBusy();
    stop_heartbeat_ = true;
    if (heartbeat_.joinable()) heartbeat_.join();
    // Endpoints before the transport that owns their participant.
    inputs_.clear();
    outputs_.clear();
    join_w_.reset();
    control_r_.reset();
    progress_w_.reset();
    beat_r_.reset();
    transport_.reset();
  }

  void ReportFailure(const std::string& what) {
    try {
      if (!progress_w_ || master_lost_ || aborted_by_master_) return;  // nobody to tell, or it knows
      SendProgress(msg::ProgressKind::PROGRESS_FAILED, completed_, what);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // let the report leave
    } catch (...) {
    }
  }

 private:
  // Observers of other executables: two observers (a recorder and a printer) must not wait for
  // each other's joins. Kinds registered as observers in this binary count too.
  static bool IsKnownObserverKind(const std::string& kind) { return kind == "recorder" || kind == "printer"; }

  // An observer (recorder) learns the run's topics from the other federates' joins, which are
  // durable, before it declares its own inputs.
  void ObserveTopicsThenConstruct() {
    auto joins = transport_->CreateReader(protocol::kJoinTopic, OpsOf<msg::Join>(), protocol::Durable(), nullptr);
    std::map<std::string, msg::Join> seen;
    std::set<std::string> expected;
    for (const auto& f : scenario_.federates)
      if (!f.rate.IsZero() && !registry_.IsObserver(f.kind) && !IsKnownObserverKind(f.kind) && f.name != opt_.name)
        expected.insert(f.name);
    msg::Join j{};
    const bool all = protocol::WaitUntil(
        [&] {
          while (joins->Take(&j))
            if (j.run_id.view() == opt_.run_id && expected.count(j.federate.str())) seen[j.federate.str()] = j;
          return seen.size() == expected.size();
        },
        scenario_.join_timeout_s);
    if (!all) {
      std::string missing;
      for (const auto& n : expected)
        if (!seen.count(n)) missing += (missing.empty() ? "'" : ", '") + n + "'";
      throw FederateError("observer '" + opt_.name + "': federate(s) " + missing + " did not join within " +
                          std::to_string(scenario_.join_timeout_s) + " s");
    }
    std::vector<PublishedTopic> topics;
    for (const auto& [name, join] : seen)
      for (int k = 0; k < join.port_count; ++k) {
        const auto& p = join.ports[k];
        if (p.direction != msg::PortDirection::PORT_OUTPUT) continue;
        topics.push_back({p.topic.str(), FindType(p.type_name.view()), p.type_name.str(), p.type_hash, name, join.vendor.str()});
      }
    instance_ = std::make_unique<FederateInstance>(scenario_, *spec_, registry_, topics);
  }

  void SendJoin() {
    msg::Join j{};
    j.header.instant = -1;
    j.run_id.assign(opt_.run_id);
    j.federate.assign(opt_.name);
    j.role.assign(spec_->kind.substr(0, 31));
    j.vendor.assign(transport_->vendor());
    j.host.assign(host_);
    j.pid = static_cast<std::int32_t>(getpid());
    j.protocol_version = protocol::kVersion;
    j.rate_numerator = spec_->rate.num;
    j.rate_denominator = spec_->rate.den;
    j.scenario_hash = scenario_.hash ^ (scenario_.seed * 0x9E3779B97F4A7C15ull);
    int n = 0;
    auto add = [&](const std::string& topic, const TypeOps& type, msg::PortDirection dir, Timing timing) {
      if (n >= 32) throw FederateError("federate '" + opt_.name + "' has more than 32 ports");
      auto& p = j.ports[n++];
      p.topic.assign(topic);
      p.type_name.assign(type.name);
      p.type_hash = type.hash;
      // Fault injection for the type-mismatch test (AVFED_FAULT_TYPE_HASH=federate:topic): this
      // federate pretends that port was built from another version of the IDL.
      if (const char* f = std::getenv("AVFED_FAULT_TYPE_HASH"); f && opt_.name + ":" + topic == f) p.type_hash ^= 1;
      p.direction = dir;
      p.timing = timing == Timing::kSameInstant ? msg::InputTiming::INPUT_SAME_INSTANT : msg::InputTiming::INPUT_PREVIOUS_INSTANT;
    };
    for (auto& o : outputs_) add(o.slot->topic, *o.slot->type, msg::PortDirection::PORT_OUTPUT, Timing::kSameInstant);
    for (auto& i : inputs_) add(i.slot->topic, *i.slot->type, msg::PortDirection::PORT_INPUT, i.slot->timing);
    j.port_count = n;
    join_w_->Write(&j);
  }

  bool ForMe(const msg::Control& c) const {
    if (c.run_id.view() != opt_.run_id) return false;
    if (!c.target.view().empty() && c.target.view() != opt_.name) return false;
    // An answer to another process of the same name (a duplicate) is not ours.
    return c.target_pid == 0 || (c.target_pid == getpid() && c.target_host.view() == host_);
  }

  void AwaitAccept() {
    const auto start = Clock::now();
    msg::Control c{};
    for (;;) {
      while (control_r_->Take(&c)) {
        if (!ForMe(c)) continue;
        if (c.kind == msg::ControlKind::CONTROL_REJECT || c.kind == msg::ControlKind::CONTROL_ABORT)
          throw FederateError("the master refused '" + opt_.name + "': " + c.message.str());
        if (c.kind == msg::ControlKind::CONTROL_ACCEPT) {
          ApplyAccept(c);
          return;
        }
      }
      DrainBeats();
      if (master_lost_) throw FederateError("lost the master while waiting to be accepted");
      if (protocol::Since(start) > scenario_.join_timeout_s + 5)
        throw FederateError("joined, but the master did not accept '" + opt_.name + "' within " +
                            std::to_string(scenario_.join_timeout_s + 5) + " s");
      WaitForData(50);
    }
  }

  void ApplyAccept(const msg::Control& c) {
    ticks_ = clock::TickBase::FromTick(clock::Rational::Make(c.tick_numerator, c.tick_denominator));
    period_ = c.period;
    end_ = c.end_instant;
    report_every_ = std::max<std::int64_t>(1, c.report_every);
    for (int k = 0; k < c.port_count; ++k) {
      const auto& p = c.ports[k];
      bool found = false;
      if (p.direction == msg::PortDirection::PORT_INPUT) {
        for (auto& i : inputs_)
          if (i.slot->topic == p.topic.view()) {
            i.producer_period = p.producer_period;
            i.peer_count = p.peer_count;
            found = true;
          }
      } else {
        for (auto& o : outputs_)
          if (o.slot->topic == p.topic.view()) {
            o.peer_count = p.peer_count;
            found = true;
          }
      }
      if (!found) throw FederateError("the master's plan names a port '" + p.topic.str() + "' that '" + opt_.name + "' lacks");
    }
  }

  void AwaitDataMatches() {
    std::string missing;
    auto ok = [&] {
      for (auto& o : outputs_)
        if (o.writer->MatchedReaders() < o.peer_count) {
          missing = "output '" + o.slot->topic + "' has " + std::to_string(o.writer->MatchedReaders()) + " of " +
                    std::to_string(o.peer_count) + " readers";
          return false;
        }
      for (auto& i : inputs_)
        if (i.reader->MatchedWriters() < i.peer_count) {
          missing = "input '" + i.slot->topic + "' has no producer yet";
          return false;
        }
      return true;
    };
    if (!protocol::WaitUntil([&] { DrainBeats(); return master_lost_ || ok(); }, scenario_.join_timeout_s) || master_lost_)
      throw FederateError("federate '" + opt_.name + "': data endpoints did not match in time: " + missing);
  }

  void SendProgress(msg::ProgressKind kind, Instant completed, const std::string& message) {
    msg::Progress p{};
    p.header.instant = completed;
    p.run_id.assign(opt_.run_id);
    p.federate.assign(opt_.name);
    p.kind = kind;
    p.completed = completed;
    p.waiting_for = waiting_for_.load();
    p.digest = instance_->digest();
    p.samples = instance_->samples();
    p.message.assign(message.substr(0, 255));
    std::lock_guard l(send_mu_);
    progress_w_->Write(&p);
  }

  // Sends a heartbeat every liveness/5 and watches the master's beats every 25 ms, on its own
  // thread: a long model step cannot make this federate look dead, nor hide a dead master.
  void HeartbeatLoop() {
    const double period = scenario_.liveness_timeout_s / 5;
    auto last_sent = Clock::now() - std::chrono::hours(1);
    while (!stop_heartbeat_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
      if (stop_heartbeat_) break;
      if (protocol::Since(last_sent) >= period) {
        last_sent = Clock::now();
        try {
          // Until the first grant, "ready" is repeated in place of a heartbeat: a sample written
          // while the master's reader had not yet matched this writer (asymmetric discovery, DDS-NOTES
          // §3) is lost on a volatile topic, and the master would wait for it until join_timeout.
          if (running_ && !first_grant_seen_)
            SendProgress(msg::ProgressKind::PROGRESS_DONE, -1, "ready");
          else
            SendProgress(msg::ProgressKind::PROGRESS_HEARTBEAT, completed_.load(), "");
        } catch (...) {
        }
      }
      double age;
      try {
        DrainBeats();
      } catch (...) {
      }
      {
        std::lock_guard l(mu_);
        age = protocol::Since(last_master_beat_);
      }
      // Before the run starts the master's beat writer may still be discovering this reader
      // (asymmetric discovery, DDS-NOTES §3): the same lenient limit as the master's own check.
      // An observer's beats come through its nice-19 receive thread, which a busy host may starve
      // for seconds: it judges the master by a longer limit (the master judges it by its beats,
      // which this nice-0 thread sends).
      const double limit = first_grant_seen_ ? MasterLimitS() : std::max(MasterLimitS(), scenario_.join_timeout_s);
      if (age > limit) {
        master_lost_ = true;
        std::lock_guard l(mu_);
        cv_.notify_one();
      }
    }
  }

  // How long the master may be silent once the run has started.
  double MasterLimitS() const { return scenario_.liveness_timeout_s * (observer_ ? kObserverMasterLimitFactor : 1); }

  void WaitForData(int ms) {
    std::unique_lock l(mu_);
    cv_.wait_for(l, std::chrono::milliseconds(ms), [&] { return dirty_ || master_lost_.load(); });
    dirty_ = false;
  }

  void DrainBeats() {
    msg::Control c{};
    while (beat_r_->Take(&c)) {
      if (c.run_id.view() != opt_.run_id) continue;
      std::lock_guard l(mu_);
      last_master_beat_ = Clock::now();
    }
  }

  // Takes everything available: control messages, master beats, input samples.
  // Takes what the callbacks flagged (everything when `all`): control messages, master beats,
  // input samples. Empty takes on idle readers are most of the cost of a small frame.
  void Drain(bool all = false) {
    msg::Control c{};
    while ((control_dirty_.exchange(false) || all) && control_r_->Take(&c)) {
      control_dirty_ = true;
      if (!ForMe(c)) continue;
      switch (c.kind) {
        case msg::ControlKind::CONTROL_GRANT:
          granted_ = std::max(granted_, c.horizon);
          first_grant_seen_ = true;
          break;
        case msg::ControlKind::CONTROL_STOP:
          stop_received_ = true;
          if (c.message.view().starts_with("run_digest=")) instance_->SetRunDigest(c.message.str().substr(11));
          break;
        case msg::ControlKind::CONTROL_ABORT:
        case msg::ControlKind::CONTROL_REJECT:
          aborted_by_master_ = true;
          throw FederateError("the master aborted the run: " + c.message.str());
        default: break;
      }
    }
    for (auto& i : inputs_) {
      if (!i.dirty->exchange(false) && !all) continue;
      while (i.reader->Take(i.scratch.data())) {
        const Instant t = i.slot->type->header(i.scratch.data())->instant;
        if (!i.cache.empty() && t <= i.cache.back().instant)
          throw FederateError("input '" + i.slot->topic + "': sample stamped " + std::to_string(t) + " arrived after " +
                              std::to_string(i.cache.back().instant));
        std::vector<std::uint8_t> buf;
        if (!i.spare.empty()) {
          buf = std::move(i.spare.back());
          i.spare.pop_back();
        }
        buf.assign(i.scratch.begin(), i.scratch.end());
        i.cache.push_back({t, std::move(buf)});
      }
    }
  }

  // Points every input at the sample the schedule names for instant t; false if one is missing.
  bool ResolveInputs(Instant t) {
    for (auto& i : inputs_) {
      const auto src = clock::Schedule::SourceInstant(t, i.producer_period, i.slot->timing);
      i.slot->current = nullptr;
      if (!src) continue;
      while (!i.cache.empty() && i.cache.front().instant < *src) {
        i.spare.push_back(std::move(i.cache.front().plain));
        i.cache.pop_front();
      }
      if (i.cache.empty() || i.cache.front().instant != *src) {
        if (!i.cache.empty() && i.cache.front().instant > *src)
          throw FederateError("input '" + i.slot->topic + "': sample for instant " + std::to_string(*src) +
                              " was skipped by its producer");
        missing_input_ = &i - inputs_.data();
        missing_instant_ = *src;
        return false;
      }
      i.slot->current = i.cache.front().plain.data();
    }
    return true;
  }

  // Computes every instant that is granted and whose inputs are present; returns true once the
  // master's stop has arrived after the last instant. Runs on whichever thread calls Pump().
  enum class Progress { kBlocked, kReady, kFinished };
  // With may_step false (a middleware callback) only takes samples and says whether the next
  // instant could be computed: writing from a receive thread could wait for acknowledgments that
  // only that thread would process (Cyclone's writer-history watermarks), so only the federate's
  // own thread computes and publishes.
  Progress Advance(bool may_step) {
    Drain(sweep_.exchange(false));
    for (;;) {
      Drain();
      if (master_lost_)
        throw FederateError("lost the master (no heartbeat for " + std::to_string(MasterLimitS()) + " s) while at instant " +
                            std::to_string(next_));
      if (next_ > end_) {
        if (stop_received_) return Progress::kFinished;
        waiting_on_ = "the master's stop";
      } else if (next_ > granted_) {
        waiting_on_ = "a grant beyond instant " + std::to_string(granted_);
        waiting_for_ = next_;
      } else if (ResolveInputs(next_)) {
        if (!may_step) return Progress::kReady;
        const Instant t = next_;
        waiting_for_ = -1;
        instance_->Step(t, ticks_, period_, [&](OutputSlot& slot, const std::vector<std::uint8_t>&) {
          for (auto& o : outputs_)
            if (o.slot == &slot) o.writer->Write(slot.staged.data());
        });
        completed_ = t;
        next_ = t + period_;
        if (next_ > end_ || next_ / report_every_ != t / report_every_ || next_ > granted_)
          SendProgress(msg::ProgressKind::PROGRESS_DONE, t, "");
        blocked_since_ = Clock::now();
        continue;
      } else {
        waiting_for_ = next_;
        waiting_on_.clear();  // an input: named only if the wait times out
      }
      if (protocol::Since(blocked_since_) > scenario_.step_timeout_s) {
        if (waiting_on_.empty() && missing_input_ < inputs_.size())
          waiting_on_ = "input '" + inputs_[missing_input_].slot->topic + "' instant " + std::to_string(missing_instant_);
        throw FederateError("federate '" + opt_.name + "' waited " + std::to_string(scenario_.step_timeout_s) +
                            " s for " + waiting_on_ + " (next instant " + std::to_string(next_) + ")");
      }
      return Progress::kBlocked;
    }
  }

  // Exactly one thread advances the federate at a time; a call that finds another one busy leaves
  // a note so the busy one goes round again. Callbacks (may_step false) take samples and wake the
  // federate's thread once the next instant can be computed: one wake-up per instant, not one per
  // sample (LOCKSTEP-NOTES §7.2).
  void Pump(bool may_step) {
    if (!running_ || closing_) return;
    pending_ = true;
    bool ready = false;
    while (pending_.load()) {
      bool expected = false;
      if (!busy_.compare_exchange_strong(expected, true)) return;
      while (pending_.exchange(false) && !closing_) {
        try {
          if (!finished_ && !failed_) {
            const Progress p = Advance(may_step);
            if (p == Progress::kFinished) finished_ = true;
            ready = p == Progress::kReady;
          }
        } catch (...) {
          std::lock_guard l(mu_);
          if (!error_) error_ = std::current_exception();
          failed_ = true;
        }
      }
      busy_ = false;
    }
    if (ready || finished_ || failed_) {
      std::lock_guard l(mu_);
      wake_ = true;
      cv_.notify_one();
    }
  }

  void Loop() {
    blocked_since_ = Clock::now();
    running_ = true;
    auto last_sweep = Clock::now();
    const auto wait = std::chrono::milliseconds(observer_ ? kObserverPollMs : 20);
    for (;;) {
      if (observer_ || protocol::Since(last_sweep) > 0.02) {
        sweep_ = true;  // a periodic full sweep: no notification can be lost for long
        last_sweep = Clock::now();
      }
      Pump(true);
      {
        std::unique_lock l(mu_);
        cv_.wait_for(l, wait,
                     [&] { return wake_ || finished_.load() || error_ || master_lost_.load(); });
        wake_ = false;
        if (error_) {
          closing_ = true;
          WaitNotBusy();
          std::rethrow_exception(error_);
        }
      }
      if (finished_) break;
    }
    closing_ = true;
    WaitNotBusy();
    instance_->Finish();
    SendProgress(msg::ProgressKind::PROGRESS_STOPPED, completed_, "vmhwm_kib=" + std::to_string(PeakRssKib()));
    // Reliable delivery of the last report before the participant goes away.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  void WaitNotBusy() {
    for (int i = 0; i < 10000 && busy_.load(); ++i) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }

  static std::string HostName() {
    char host[64] = {};
    gethostname(host, sizeof host - 1);
    return std::string(host).substr(0, 63);
  }

  const Registry& registry_;
  FederateOptions opt_;
  std::string host_ = HostName();
  Scenario scenario_;
  const FederateSpec* spec_ = nullptr;
  std::unique_ptr<FederateInstance> instance_;
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<Writer> join_w_, progress_w_;
  std::unique_ptr<Reader> control_r_, beat_r_;
  std::vector<OutputState> outputs_;
  std::vector<InputState> inputs_;

  clock::TickBase ticks_ = clock::TickBase::FromTick({1, 1});
  std::int64_t period_ = 1;
  Instant end_ = 0;
  std::int64_t report_every_ = 1;
  Instant granted_ = -1;
  bool stop_received_ = false;
  std::atomic<Instant> completed_{-1};
  Instant next_ = 0;
  Clock::time_point blocked_since_ = Clock::now();
  std::string waiting_on_;
  std::atomic<bool> running_{false}, closing_{false}, busy_{false}, pending_{false}, finished_{false}, failed_{false};
  std::exception_ptr error_;
  bool wake_ = false;  // guarded by mu_
  // [run] callback_stepping: compute on the middleware's receive thread (faster; see docs).
  bool step_in_callback_ = false;
  // Observer kinds (recorder, printer): inputs taken every kObserverPollMs instead of on callbacks,
  // middleware threads at kObserverNice, the master judged by a longer limit (see Run, HeartbeatLoop).
  static constexpr int kObserverPollMs = 2;
  static constexpr int kObserverNice = 19;
  static constexpr double kObserverMasterLimitFactor = 10;
  bool observer_ = false;  // a kind registered as an observer
  std::atomic<bool> control_dirty_{true}, sweep_{true}, aborted_by_master_{false};
  std::size_t missing_input_ = 0;
  Instant missing_instant_ = 0;
  std::atomic<Instant> waiting_for_{-1};

  std::mutex mu_;
  std::condition_variable cv_;
  bool dirty_ = false;
  Clock::time_point last_master_beat_ = Clock::now();
  std::atomic<bool> master_lost_{false};
  std::atomic<bool> stop_heartbeat_{false};
  std::atomic<bool> heartbeat_go_{false};
  std::atomic<bool> first_grant_seen_{false};  // the run has started for this federate
  std::thread heartbeat_;
  std::mutex send_mu_;
};

}  // namespace

int RunFederate(const Registry& registry, const FederateOptions& options) {
  std::unique_ptr<FederateRunner> runner;
  try {
    runner = std::make_unique<FederateRunner>(registry, options);
    return runner->Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "avfed federate '%s': error: %s\n", options.name.c_str(), e.what());
    if (runner) runner->ReportFailure(e.what());
    return 1;
  }
}

int FederateMain(const Registry& registry, int argc, char** argv) {
  CLI::App app{"avfed federate: joins a run of the logical-time master and steps one core"};
  FederateOptions o;
  int domain = -1;
  std::int64_t seed = -1;
  app.add_option("--scenario", o.scenario_file, "scenario TOML file")->required();
  app.add_option("--name", o.name, "federate name in the scenario's [federates]")->required();
  app.add_option("--run-id", o.run_id, "run id given by the master / avfed run")->required();
  app.add_option("--dds", o.vendor, "DDS implementation")->check(CLI::IsMember({"cyclone", "fastdds"}));
  app.add_option("--domain", domain, "DDS domain id (overrides the scenario)");
  app.add_option("--seed", seed, "run seed (overrides the scenario)");
  app.add_option("--interface", o.interface_address, "this host's address for DDS traffic (default: loopback)");
  app.add_option("--realtime", o.realtime_factor, "the run's real-time factor (0 = batch), as given to avfed run");
  app.add_option("--units", o.print_units, "printout units of printer federates (si, us), as given to avfed run")
      ->check(CLI::IsMember({"si", "us"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (domain >= 0) o.domain = domain;
  if (seed >= 0) o.seed = static_cast<std::uint64_t>(seed);
  return RunFederate(registry, o);
}

}  // namespace avfed::fedkit
