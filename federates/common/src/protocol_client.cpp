#include "protocol_client.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>

#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "wire_checks.hpp"

namespace avfed::fedkit {

namespace {

using Clock = std::chrono::steady_clock;

// Observers judge the master by a longer limit: its beats reach them through a nice-19 receive
// thread that a busy host may starve for seconds (the master judges them by their own beats).
constexpr double kObserverMasterLimitFactor = 10;

long long SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

std::string HostName() {
  char host[64] = {};
  gethostname(host, sizeof host - 1);
  return std::string(host).substr(0, 63);
}

}  // namespace

ProtocolClient::ProtocolClient(const Scenario& scenario, const FederateOptions& options, const FederateSpec& spec,
                               bool observer, Wake& wake)
    : scenario_(scenario), opt_(options), spec_(spec), observer_(observer), wake_(wake), host_(HostName()) {}

ProtocolClient::~ProtocolClient() { Close(); }

void ProtocolClient::StartHeartbeatThread() {
  heartbeat_ = std::thread([this] {
    while (!heartbeat_go_ && !stop_heartbeat_) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    HeartbeatLoop();
  });
}

void ProtocolClient::Open(Transport& transport, const std::function<void()>& on_activity) {
  vendor_ = transport.vendor();
  iceoryx_ = transport.UsesIceoryx();
  join_w_ = transport.CreateWriter(protocol::kJoinTopic, RawEnumOpsOf<msg::Join>(), protocol::Durable());
  control_r_ =
      transport.CreateReader(protocol::kControlTopic, RawEnumOpsOf<msg::Control>(), protocol::Durable(), [this, on_activity] {
        control_dirty_ = true;
        on_activity();
      });
  progress_w_ = transport.CreateWriter(protocol::kProgressTopic, RawEnumOpsOf<msg::Progress>(), protocol::Stream());
  beat_r_ = transport.CreateReader(protocol::kMasterBeatTopic, RawEnumOpsOf<msg::Control>(), protocol::Latest(), on_activity);
  if (observer_)
    topics_r_ =
        transport.CreateReader(protocol::kTopicsTopic, RawEnumOpsOf<msg::TopicCatalog>(), protocol::Durable(), on_activity);
}

void ProtocolClient::AwaitMaster() {
  if (!protocol::WaitUntil(
          [&] {
            return join_w_->MatchedReaders() > 0 && control_r_->MatchedWriters() > 0 &&
                   progress_w_->MatchedReaders() > 0 && beat_r_->MatchedWriters() > 0 &&
                   (!topics_r_ || topics_r_->MatchedWriters() > 0);
          },
          scenario_.join_timeout_s))
    throw FederateError("no master found for run '" + opt_.run_id + "' in DDS domain " +
                        std::to_string(scenario_.domain) + " within " + std::to_string(scenario_.join_timeout_s) +
                        " s");
}

bool ProtocolClient::ForMe(const BoundedString<31>& run_id, const BoundedString<63>& target, std::int32_t target_pid,
                           const BoundedString<63>& target_host) const {
  if (!wire::Terminated(run_id) || run_id.view() != opt_.run_id) return false;  // another run's
  if (!target.view().empty() && target.view() != opt_.name) return false;
  // An answer to another process of the same name (a duplicate) is not ours.
  return target_pid == 0 || (target_pid == getpid() && target_host.view() == host_);
}

void ProtocolClient::CheckControl(const msg::Control& c) const {
  if (const std::string p = wire::ControlProblem(c); !p.empty())
    throw FederateError("federate '" + opt_.name + "': malformed control message from the master: " + p);
}

void ProtocolClient::SendJoin(const std::vector<DeclaredPort>& ports, bool awaiting_topics) {
  if (ports.size() > static_cast<std::size_t>(wire::kMaxDeclaredPorts))
    throw FederateError("federate '" + opt_.name + "' has " + std::to_string(ports.size()) + " ports, more than " +
                        std::to_string(wire::kMaxDeclaredPorts));
  msg::Join j{};
  j.header.instant = -1;
  j.run_id.assign(opt_.run_id);
  j.federate.assign(opt_.name);
  j.role.assign(spec_.kind.substr(0, 31));
  j.vendor.assign(vendor_);
  j.host.assign(host_);
  j.pid = static_cast<std::int32_t>(getpid());
  j.protocol_version = protocol::kVersion;
  j.rate_numerator = spec_.rate.num;
  j.rate_denominator = spec_.rate.den;
  j.scenario_hash = protocol::ScenarioFingerprint(scenario_.hash, scenario_.seed);
  j.observer = observer_;
  j.awaiting_topics = awaiting_topics;
  j.iceoryx = iceoryx_;
  const int total = static_cast<int>(ports.size());
  j.port_total = total;
  // Up to 32 ports a message; always at least one message.
  for (int first = 0; first == 0 || first < total; first += wire::kMaxPorts) {
    j.first_port = first;
    j.port_count = std::min(wire::kMaxPorts, total - first);
    for (int k = 0; k < wire::kMaxPorts; ++k) j.ports[k] = msg::PortDecl{};
    for (int k = 0; k < j.port_count; ++k) {
      const auto& port = ports[static_cast<std::size_t>(first + k)];
      auto& p = j.ports[k];
      p.topic.assign(port.topic);
      p.type_name.assign(port.type->name);
      p.type_hash = port.type->hash;
      p.direction = port.direction;
      p.timing = port.timing == Timing::kSameInstant ? msg::InputTiming::INPUT_SAME_INSTANT
                                                     : msg::InputTiming::INPUT_PREVIOUS_INSTANT;
    }
    join_w_->Write(&j);
  }
  {
    std::lock_guard l(beat_mu_);
    last_master_beat_ = Clock::now();
  }
  heartbeat_go_ = true;
}

void ProtocolClient::Join(const std::vector<DeclaredPort>& ports) { SendJoin(ports, false); }

void ProtocolClient::HandlePreRunControl(const msg::Control& c) {
  if (!ForMe(c.run_id, c.target, c.target_pid, c.target_host)) return;
  CheckControl(c);
  NoteMasterAlive();
  switch (c.kind) {
    case msg::ControlKind::CONTROL_REJECT:
    case msg::ControlKind::CONTROL_ABORT:
      aborted_by_master_ = true;
      throw FederateError("the master refused '" + opt_.name + "': " + wire::Printable(c.message));
    case msg::ControlKind::CONTROL_ACCEPT: {
      if (accept_) return;  // the same accept delivered again
      // The plan may come in parts (more than 32 ports): complete once every port has one.
      if (accept_parts_.empty()) accept_parts_.resize(static_cast<std::size_t>(c.port_total));
      if (accept_parts_.size() != static_cast<std::size_t>(c.port_total))
        throw FederateError("federate '" + opt_.name + "': the master's accept changed its port count from " +
                            std::to_string(accept_parts_.size()) + " to " + std::to_string(c.port_total));
      for (int k = 0; k < c.port_count; ++k) {
        const auto& p = c.ports[k];
        auto& slot = accept_parts_[static_cast<std::size_t>(c.first_port + k)];
        if (!slot) slot = AcceptPlan::Port{p.topic.str(), p.direction, p.producer_period, p.peer_count, p.stream_period,
                                             p.iceoryx_tap};
      }
      for (const auto& part : accept_parts_)
        if (!part) return;
      AcceptPlan plan;
      plan.ticks = clock::TickBase::FromTick(clock::Rational::Make(c.tick_numerator, c.tick_denominator));
      plan.period = c.period;
      plan.end = c.end_instant;
      plan.report_every = std::max<std::int64_t>(1, c.report_every);
      for (auto& part : accept_parts_) plan.ports.push_back(std::move(*part));
      accept_ = std::move(plan);
      return;
    }
    // A grant or stop that overtook the accept (another writer's history, a replay) is kept.
    case msg::ControlKind::CONTROL_GRANT:
      granted_ = std::max(granted_, c.horizon);
      first_grant_seen_ = true;
      return;
    case msg::ControlKind::CONTROL_STOP:
      stop_received_ = true;
      run_digest_ = c.run_digest;
      return;
    case msg::ControlKind::CONTROL_HEARTBEAT:
      return;
  }
}

void ProtocolClient::DrainPreRun() {
  msg::Control c{};
  while (control_r_->Take(&c)) HandlePreRunControl(c);
  DrainBeats();
  if (master_lost_) throw FederateError("lost the master while waiting to be accepted");
}

std::vector<PublishedTopic> ProtocolClient::AwaitTopics() {
  SendJoin({}, true);
  const auto start = Clock::now();
  const double limit = scenario_.join_timeout_s + 5;
  std::vector<std::optional<PublishedTopic>> entries;
  std::size_t have = 0;
  bool sized = false;
  msg::TopicCatalog cat{};
  for (;;) {
    while (topics_r_->Take(&cat)) {
      if (!ForMe(cat.run_id, cat.target, cat.target_pid, cat.target_host)) continue;
      if (const std::string p = wire::CatalogProblem(cat); !p.empty())
        throw FederateError("observer '" + opt_.name + "': malformed topic catalog from the master: " + p);
      if (!sized) {
        entries.resize(static_cast<std::size_t>(cat.total_count));
        sized = true;
      } else if (entries.size() != static_cast<std::size_t>(cat.total_count)) {
        throw FederateError("observer '" + opt_.name + "': the master's topic catalog changed size from " +
                            std::to_string(entries.size()) + " to " + std::to_string(cat.total_count));
      }
      for (int k = 0; k < cat.entry_count; ++k) {
        auto& slot = entries[static_cast<std::size_t>(cat.first + k)];
        if (slot) continue;  // the same part delivered again
        const auto& e = cat.entries[k];
        slot = PublishedTopic{e.topic.str(),     FindType(e.type_name.view()),
                              e.type_name.str(), e.type_hash,
                              e.producer.str(),  e.vendor.str()};
        ++have;
      }
    }
    if (sized && have == entries.size()) break;
    DrainPreRun();
    if (protocol::Since(start) > limit)
      throw FederateError("observer '" + opt_.name + "': the master sent no complete topic catalog within " +
                          std::to_string(limit) + " s (" + std::to_string(have) + " of " +
                          (sized ? std::to_string(entries.size()) : std::string("?")) + " topics)");
    WaitForActivity(50);
  }
  std::vector<PublishedTopic> topics;
  for (auto& e : entries) topics.push_back(std::move(*e));
  return topics;
}

AcceptPlan ProtocolClient::AwaitAccept() {
  const auto start = Clock::now();
  for (;;) {
    DrainPreRun();
    if (accept_) return *accept_;
    if (protocol::Since(start) > scenario_.join_timeout_s + 5)
      throw FederateError("joined, but the master did not accept '" + opt_.name + "' within " +
                          std::to_string(scenario_.join_timeout_s + 5) + " s");
    WaitForActivity(50);
  }
}

void ProtocolClient::DrainControl(bool all) {
  if (!all && !control_dirty_.load()) return;
  msg::Control& c = *control_scratch_;
  while ((control_dirty_.exchange(false) || all) && control_r_->Take(&c)) {
    control_dirty_ = true;
    if (!ForMe(c.run_id, c.target, c.target_pid, c.target_host)) continue;
    CheckControl(c);
    NoteMasterAlive();
    switch (c.kind) {
      case msg::ControlKind::CONTROL_GRANT:
        granted_ = std::max(granted_, c.horizon);
        first_grant_seen_ = true;
        break;
      case msg::ControlKind::CONTROL_STOP:
        stop_received_ = true;
        run_digest_ = c.run_digest;
        break;
      case msg::ControlKind::CONTROL_ABORT:
      case msg::ControlKind::CONTROL_REJECT:
        aborted_by_master_ = true;
        throw FederateError("the master aborted the run: " + wire::Printable(c.message));
      default:
        break;
    }
  }
}

double ProtocolClient::MasterLimitS() const {
  return scenario_.liveness_timeout_s * (observer_ ? kObserverMasterLimitFactor : 1);
}

void ProtocolClient::SendProgress(msg::ProgressKind kind, Instant completed, const std::string& message,
                                  long long peak_rss_kib) {
  msg::Progress p{};
  p.header.instant = completed;
  p.run_id.assign(opt_.run_id);
  p.federate.assign(opt_.name);
  p.kind = kind;
  p.completed = completed;
  p.waiting_for = waiting_for_.load();
  if (const FederateInstance* inst = instance_.load()) {
    p.digest = inst->digest();
    p.samples = inst->samples();
  }
  p.peak_rss_kib = peak_rss_kib;
  p.step_ns = step_ns_.load();
  p.skipped = skipped_.load();
  p.message.assign(message.substr(0, 255));
  std::lock_guard l(send_mu_);
  progress_w_->Write(&p);
}

void ProtocolClient::SendReady() {
  SendProgress(msg::ProgressKind::PROGRESS_DONE, -1, "ready");
  ready_sent_ = true;
}

void ProtocolClient::SendDone(Instant completed) { SendProgress(msg::ProgressKind::PROGRESS_DONE, completed, ""); }

void ProtocolClient::SendStopped(Instant completed, long long peak_rss_kib) {
  SendProgress(msg::ProgressKind::PROGRESS_STOPPED, completed, "", peak_rss_kib);
  // Reliable delivery of the last report before the participant goes away.
  progress_w_->WaitForAcknowledgments(0.05);
}

void ProtocolClient::ReportFailure(const std::string& what) {
  try {
    if (!progress_w_ || master_lost_ || aborted_by_master_) return;  // nobody to tell, or it knows
    SendProgress(msg::ProgressKind::PROGRESS_FAILED, completed_, what);
    progress_w_->WaitForAcknowledgments(0.1);  // let the report leave
  } catch (...) {
  }
}

// An observer steps on a nice-19 thread that a busy host may starve for seconds while its
// heartbeat thread (normal nice) runs on: it gets the same longer limit as for the master's beats.
void ProtocolClient::SetStepBudget(double seconds) {
  step_budget_s_ = seconds * (observer_ ? kObserverMasterLimitFactor : 1);
}

void ProtocolClient::BeginStep(Instant t) {
  step_instant_ = t;
  step_began_ns_ = std::max(1LL, SteadyNs());
}

// A step that does not return within its budget (a model that loops or deadlocks while the
// middleware's threads still answer) is reported from here, by name and instant. Nothing can
// unwind the stepping thread, so the process ends itself: it could neither take the master's abort
// nor tear its endpoints down.
void ProtocolClient::CheckStepWatchdog() {
  const long long began = step_began_ns_.load();
  const double budget = step_budget_s_.load();
  if (began == 0 || budget <= 0) return;
  const double in_step = static_cast<double>(SteadyNs() - began) * 1e-9;
  if (in_step <= budget) return;
  const Instant t = step_instant_.load();
  const std::string at =
      accept_ ? " (logical time " + std::to_string(accept_->ticks.Seconds(t)).substr(0, 10) + " s)" : std::string();
  const std::string what = "step watchdog: federate '" + opt_.name + "' has computed instant " + std::to_string(t) +
                           at + " for " + std::to_string(static_cast<long long>(in_step * 1e3)) +
                           " ms, over its step budget of " + std::to_string(static_cast<long long>(budget * 1e3)) +
                           " ms (step_budget_ms in [federates." + opt_.name + "])";
  log::Error("avfed federate '" + opt_.name + "'", what + "; ending the process");
  ReportFailure(what);
  std::_Exit(1);
}

// Sends a heartbeat every liveness/5 and watches the master's beats every 25 ms, on its own
// thread: a long model step cannot make this federate look dead, nor hide a dead master; and
// watches the step (CheckStepWatchdog).
void ProtocolClient::HeartbeatLoop() {
  const double period = scenario_.liveness_timeout_s / 5;
  auto last_sent = Clock::now() - std::chrono::hours(1);
  while (!stop_heartbeat_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (stop_heartbeat_) break;
    if (protocol::Since(last_sent) >= period) {
      last_sent = Clock::now();
      try {
        // Until the first grant, "ready" is repeated in place of a heartbeat: a sample written
        // while the master's reader had not yet matched this writer (asymmetric discovery) is
        // lost on a volatile topic, and the master would wait for it until join_timeout.
        if (ready_sent_ && !first_grant_seen_)
          SendProgress(msg::ProgressKind::PROGRESS_DONE, -1, "ready");
        else
          SendProgress(msg::ProgressKind::PROGRESS_HEARTBEAT, completed_.load(), "");
      } catch (...) {
      }
    }
    if (first_grant_seen_) CheckStepWatchdog();
    double age;
    try {
      DrainBeats();
    } catch (...) {
    }
    {
      std::lock_guard l(beat_mu_);
      age = protocol::Since(last_master_beat_);
    }
    // Before the run starts the master's beat writer may still be discovering this reader
    // (asymmetric discovery): the same lenient limit as the master's own check.
    const double limit = first_grant_seen_ ? MasterLimitS() : std::max(MasterLimitS(), scenario_.join_timeout_s);
    if (age > limit) {
      master_lost_ = true;
      std::lock_guard l(wake_.mu);
      wake_.cv.notify_one();
    }
  }
}

void ProtocolClient::WaitForActivity(int ms) {
  std::unique_lock l(wake_.mu);
  wake_.cv.wait_for(l, std::chrono::milliseconds(ms), [&] { return wake_.activity || master_lost_.load(); });
  wake_.activity = false;
}

void ProtocolClient::DrainBeats() {
  msg::Control c{};
  while (beat_r_->Take(&c)) {
    if (!wire::Terminated(c.run_id) || c.run_id.view() != opt_.run_id) continue;
    std::lock_guard l(beat_mu_);
    last_master_beat_ = Clock::now();
  }
}

// A lost discovery message can keep the master's beat writer from matching this federate's reader
// for seconds (a lossy link; Fast DDS repairs discovery every 3 s), while the grants already come:
// without this, the first grant switched to the strict limit against the time of the Join, and a
// live master was reported lost.
void ProtocolClient::NoteMasterAlive() {
  std::lock_guard l(beat_mu_);
  last_master_beat_ = Clock::now();
}

void ProtocolClient::Close() {
  stop_heartbeat_ = true;
  if (heartbeat_.joinable()) heartbeat_.join();
  join_w_.reset();
  control_r_.reset();
  progress_w_.reset();
  beat_r_.reset();
  topics_r_.reset();
}

}  // namespace avfed::fedkit
