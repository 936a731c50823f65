#include "avfed/fedkit/runner.hpp"
#include "avfed/fedkit/log.hpp"

#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <thread>

#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/realtime.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/security.hpp"
#include "input_cache.hpp"
#include "protocol_client.hpp"
#include "stepper.hpp"

namespace avfed::fedkit {

namespace {

// An observer (a sink: it may lag) yields the CPU to the federates on the critical path: its
// middleware threads run at this nice, so its receive thread stops preempting them at every sample
// (recording cost of the memo example: 18 % of the frame rate at nice 0, 10 % at nice 19).
constexpr int kObserverNice = 19;

// One federate process: the protocol client, the core's instance with its data endpoints (the
// input cache and the outputs) and the stepper that advances it.
class FederateRunner {
 public:
  FederateRunner(const Registry& registry, const FederateOptions& opt)
      : registry_(registry), opt_(opt), scenario_(LoadScenario(opt.scenario_file, opt.hosts_file)) {
    if (opt_.seed) scenario_.seed = *opt_.seed;
    if (opt_.domain) scenario_.domain = *opt_.domain;
    scenario_.realtime_factor = opt_.realtime_factor;
    scenario_.print_units = opt_.print_units;
    spec_ = scenario_.Find(opt_.name);
    if (!spec_) throw FederateError(scenario_.file + ": no federate named '" + opt_.name + "' in [federates]");
    LoadPlugins(scenario_.plugins);
    // `top` and `ps` show which kind a process is (its threads inherit the name).
    prctl(PR_SET_NAME, ("avfed-" + spec_->kind).substr(0, 15).c_str());
    observer_ = registry.IsObserver(spec_->kind);
    if (spec_->rate.IsZero()) throw FederateError("federate '" + opt_.name + "' has rate 0 (off) in " + scenario_.file);
    // An observer's core is constructed once the master has sent it the run's topics.
    if (!observer_) instance_ = std::make_unique<FederateInstance>(scenario_, *spec_, registry);
    client_ = std::make_unique<ProtocolClient>(scenario_, opt_, *spec_, observer_, wake_);
  }

  int Run() {
    const bool realtime = scenario_.realtime_factor > 0;
    // In real time the [realtime] priority is taken before any thread starts, so that the
    // heartbeat, the middleware's receive and event threads and the stepping thread all inherit
    // it: a frame is a chain of DDS hand-overs, and any of them waiting behind other work of the
    // host is an overrun (observers keep their low priority: they are off the critical path).
    const std::string who = "avfed federate '" + opt_.name + "'";
    if (realtime && !observer_) ApplyRealtimeSettings(who, scenario_.realtime, true);
    // In batch every thread runs SCHED_BATCH (the same inheritance).
    if (!realtime) ApplyBatchScheduling(who);
    // The heartbeat thread first, at the original nice: starving the observer never makes it look
    // dead. Then this thread, which creates the participant and with it every middleware thread,
    // drops to kObserverNice (Linux nice is per thread and inherited).
    client_->StartHeartbeatThread();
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
    pc.shared_memory = scenario_.UsesSharedMemory(opt_.no_shared_memory);
    if (!scenario_.security_directory.empty()) {
      pc.security = SecurityFilesOf(scenario_.security_directory, FederateIdentity(opt_.name), pc.vendor);
      CheckSecurityFiles(pc.security);
    }
    transport_ = opt_.make_transport ? opt_.make_transport(pc) : MakeTransport(pc);
    if (opt_.decorate_transport) transport_ = opt_.decorate_transport(std::move(transport_));
    client_->Open(*transport_, notify_);
    client_->AwaitMaster();
    if (!instance_)
      instance_ = std::make_unique<FederateInstance>(scenario_, *spec_, registry_, client_->AwaitTopics());
    client_->SetInstance(instance_.get());
    client_->SetStepBudget(instance_->step_budget_s());
    client_->Join(DeclaredPorts());
    plan_ = client_->AwaitAccept();
    // Data endpoints follow the plan: which inputs read a decimated copy, which copies the
    // outputs publish besides their full streams.
    CreateDataEndpoints();
    AwaitDataMatches();
    OpenDataStreams();
    instance_->Start();
    client_->SendReady();
    stepper_ = std::make_unique<Stepper>(
        Stepper::Settings{opt_.name, scenario_.step_timeout_s, observer_, scenario_.callback_stepping,
                          // Observers (a recorder) never skip: they would lose what they observe.
                          realtime && !observer_ && scenario_.realtime.overrun == OverrunPolicy::kSkip,
                          [t = transport_.get()] { return t->CallbackThreadMayPublish(); },
                          protocol::ObserverPollMs(scenario_.realtime_factor)},
        plan_, *instance_, *client_, inputs_, outputs_, wake_);
    stepper_ready_ = true;
    stepper_->Loop();
    log::Debug("avfed-" + spec_->kind, "federate '" + opt_.name + "': " + std::to_string(stepper_->callback_steps()) +
                                           " of " + std::to_string(instance_->steps()) +
                                           " instants computed in middleware callbacks");
    for (const auto& i : inputs_.ports())
      if (i.dds_topic != i.slot->topic)
        log::Debug("avfed-" + spec_->kind, "federate '" + opt_.name + "': input '" + i.slot->topic + "' took " +
                                               std::to_string(i.taken) + " samples from its decimated copy '" +
                                               i.dds_topic + "'");
    instance_->SetRunDigest(Hex(client_->run_digest()));
    instance_->Finish();
    client_->SendStopped(client_->completed(), PeakRssKib());
    return 0;
  }

  ~FederateRunner() {
    if (stepper_) stepper_->Close();
    // Endpoints before the transport that owns their participant.
    client_->Close();
    inputs_.Clear();
    outputs_.clear();
    transport_.reset();
  }

  void ReportFailure(const std::string& what) { client_->ReportFailure(what); }

 private:
  // Before the run, data callbacks only wake the main thread; during it they step the core.
  void Notify() {
    if (stepper_ready_ && stepper_->running()) {
      stepper_->OnData();
      return;
    }
    wake_.RaiseActivity();
  }

  // The master's plan for a port: an input has one; an output one per stream it publishes (its
  // full stream, stream_period 0, and a decimated copy per slower reader period).
  const AcceptPlan::Port* PlanOf(const std::string& topic, msg::PortDirection direction,
                                 std::int64_t stream_period = 0) const {
    for (const auto& p : plan_.ports)
      if (p.topic == topic && p.direction == direction &&
          (direction == msg::PortDirection::PORT_INPUT || p.stream_period == stream_period))
        return &p;
    return nullptr;
  }

  void CreateDataEndpoints() {
    for (const auto& p : plan_.ports) {
      const bool known =
          p.direction == msg::PortDirection::PORT_INPUT
              ? std::any_of(instance_->ports().inputs().begin(), instance_->ports().inputs().end(),
                            [&](const auto& i) { return i->topic == p.topic; })
              : std::any_of(instance_->ports().outputs().begin(), instance_->ports().outputs().end(),
                            [&](const auto& o) { return o->topic == p.topic; });
      if (!known) throw FederateError("the master's plan names a port '" + p.topic + "' that '" + opt_.name + "' lacks");
    }
    const int ahead = protocol::SamplesAheadBound(spec_->rate, scenario_.lookahead, scenario_.SinkLagSeconds());
    for (auto& o : instance_->ports().outputs()) {
      const auto* full = PlanOf(o->topic, msg::PortDirection::PORT_OUTPUT);
      outputs_.push_back({o.get(), transport_->CreateWriter(o->topic, *o->type, protocol::DataStream(ahead)),
                          full ? full->peer_count : 0, 0});
      for (const auto& p : plan_.ports)
        if (p.topic == o->topic && p.direction == msg::PortDirection::PORT_OUTPUT && p.stream_period > 0)
          outputs_.push_back({o.get(),
                              transport_->CreateWriter(protocol::DecimatedTopic(o->topic, p.stream_period), *o->type,
                                                       protocol::DataStream(ahead)),
                              p.peer_count, p.stream_period});
    }
    // An observer reads every topic of the run, and a callback per sample would cost more than its
    // own work: it takes no callback and its thread polls (Stepper::Loop, every
    // protocol::ObserverPollMs; the master lets sinks lag), through iceoryx taps where the master
    // planned them.
    for (auto& i : instance_->ports().inputs()) {
      const auto* p = PlanOf(i->topic, msg::PortDirection::PORT_INPUT);
      const std::int64_t stream = p ? p->stream_period : 0;
      EndpointQos qos = protocol::DataStream(1);
      qos.iceoryx_tap = p && p->iceoryx_tap;
      inputs_.Add(*i, *transport_, stream > 0 ? protocol::DecimatedTopic(i->topic, stream) : i->topic, qos,
                  observer_ ? std::function<void()>() : notify_);
      inputs_.ports().back().producer_period = p ? p->producer_period : 0;
      inputs_.ports().back().peer_count = p ? p->peer_count : 0;
    }
  }

  std::vector<DeclaredPort> DeclaredPorts() const {
    std::vector<DeclaredPort> ports;
    for (const auto& o : instance_->ports().outputs())
      ports.push_back({o->topic, o->type, msg::PortDirection::PORT_OUTPUT, Timing::kSameInstant});
    for (const auto& i : instance_->ports().inputs())
      ports.push_back({i->topic, i->type, msg::PortDirection::PORT_INPUT, i->timing});
    return ports;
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
      for (auto& i : inputs_.ports())
        if (i.reader->MatchedWriters() < i.peer_count) {
          missing = "input '" + i.slot->topic + "' has no producer yet";
          return false;
        }
      return true;
    };
    auto done = [&] {
      client_->PollBeats();
      return client_->master_lost() || ok();
    };
    if (!protocol::WaitUntil(done, scenario_.join_timeout_s) || client_->master_lost())
      throw FederateError("federate '" + opt_.name + "': data endpoints did not match in time: " + missing);
  }

  // Writes one opening sample (stamped protocol::kOpeningInstant) on every output and waits until
  // every reader has acknowledged it. RTPS leaves undefined where a reliable session with a
  // volatile reader starts: Cyclone DDS starts it at the last sequence number of the first
  // heartbeat the reader sees, so samples lost on the wire before that heartbeat would be skipped
  // for good (a lossy link's first instants). A reader acknowledges only in answer to a heartbeat,
  // so once the opening sample is acknowledged every later sample is repaired.
  void OpenDataStreams() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(scenario_.join_timeout_s);
    for (auto& o : outputs_) {
      std::vector<std::uint8_t> opening(o.slot->type->size, 0);
      o.slot->type->header(opening.data())->instant = protocol::kOpeningInstant;
      o.writer->Write(opening.data());
    }
    for (auto& o : outputs_) {
      const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      if (!o.writer->WaitForAcknowledgments(std::max(left, 0.0)))
        throw FederateError("federate '" + opt_.name + "': output '" + o.slot->topic +
                            "': its readers did not acknowledge the opening sample within join_timeout (" +
                            std::to_string(scenario_.join_timeout_s) + " s)");
    }
  }

  const Registry& registry_;
  FederateOptions opt_;
  Scenario scenario_;
  const FederateSpec* spec_ = nullptr;
  bool observer_ = false;  // a kind registered as an observer
  Wake wake_;
  std::unique_ptr<ProtocolClient> client_;
  std::unique_ptr<FederateInstance> instance_;
  std::unique_ptr<Transport> transport_;
  std::vector<OutputPort> outputs_;
  InputCache inputs_;
  AcceptPlan plan_;
  std::unique_ptr<Stepper> stepper_;
  std::atomic<bool> stepper_ready_{false};
  std::function<void()> notify_ = [this] { Notify(); };
  // An observer's batch of samples has arrived: its own thread sweeps every input (Stepper::Loop).
};

}  // namespace

int RunFederate(const Registry& registry, const FederateOptions& options) {
  std::unique_ptr<FederateRunner> runner;
  try {
    runner = std::make_unique<FederateRunner>(registry, options);
    return runner->Run();
  } catch (const std::exception& e) {
    log::Error("avfed federate '" + options.name + "'", e.what());
    if (runner) runner->ReportFailure(e.what());
    return 1;
  }
}

int FederateMain(const Registry& registry, int argc, char** argv, const TransportDecorator& decorate_transport) {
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
  app.add_option("--hosts", o.hosts_file, "the run's hosts file, as given to avfed run");
  app.add_option("--realtime", o.realtime_factor, "the run's real-time factor (0 = batch), as given to avfed run");
  app.add_flag("--no-shm", o.no_shared_memory, "UDP even between participants on this host, as given to avfed run");
  app.add_option("--units", o.print_units, "printout units of printer federates (si, us), as given to avfed run")
      ->check(CLI::IsMember({"si", "us"}));
  std::string log_level;
  app.add_option("--log-level", log_level,
                 "messages from this level up (debug, info, warning, error), as given to avfed run")
      ->check(CLI::IsMember({"debug", "info", "warning", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (domain >= 0) o.domain = domain;
  if (seed >= 0) o.seed = static_cast<std::uint64_t>(seed);
  if (!log_level.empty()) log::SetLevel(log::ParseLevel(log_level));
  o.decorate_transport = decorate_transport;
  return RunFederate(registry, o);
}

}  // namespace avfed::fedkit
