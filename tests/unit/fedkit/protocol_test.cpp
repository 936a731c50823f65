// The clock protocol over the in-memory transport: the master and federate runners as threads of
// this process, and raw protocol messages injected with this test's own endpoints on the bus.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include "avfed/clock.hpp"
#include "avfed/clock/ticks.hpp"
#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/memory_transport.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/runner.hpp"
#include "avfed/testfed.hpp"
#include "avfed/testfeds/oscillator_step.hpp"

using namespace avfed;
using namespace avfed::fedkit;
using Clock = std::chrono::steady_clock;

namespace {

// What the observer core below saw, for the test to inspect.
struct TallyLog {
  std::mutex mu;
  std::vector<PublishedTopic> catalog;
  std::uint64_t samples = 0;
  std::string run_digest;
  void Reset() {
    std::lock_guard l(mu);
    catalog.clear();
    samples = 0;
    run_digest.clear();
  }
};
TallyLog& Log() {
  static TallyLog log;
  return log;
}

// An observer: reads up to `max_inputs` of the run's published topics and counts their samples.
class Tally : public Core {
 public:
  explicit Tally(Context& ctx) : ctx_(ctx) {
    const auto limit = static_cast<std::size_t>(ctx.config().Integer("max_inputs", 32));
    for (const auto& t : ctx.Topics())
      if (t.type && inputs_.size() < limit) inputs_.push_back(ctx.InRaw(t.topic, *t.type));
    std::lock_guard l(Log().mu);
    Log().catalog = ctx.Topics();
  }
  void Step(const StepInfo&) override {
    std::lock_guard l(Log().mu);
    for (const auto& in : inputs_) Log().samples += in.Get() != nullptr;
  }
  void Finish() override {
    std::lock_guard l(Log().mu);
    Log().run_digest = ctx_.run_digest();
  }

 private:
  Context ctx_;  // a copy: the executive's is a temporary
  std::vector<RawInput> inputs_;
};

Registry TestRegistry() {
  Registry r = Registry::Global();  // the test kinds, linked into this test
  r.AddObserver<Tally>("tally");
  return r;
}

std::string WriteScenario(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "protocol_" + name + "_" + std::to_string(getpid()) + ".toml";
  std::ofstream(path) << text;
  return path;
}

std::string Header(const std::string& name,
                   const std::string& timeouts = "join_timeout = 2\nliveness_timeout = 0.5\nstep_timeout = 2") {
  return "[run]\nname = \"" + name + "\"\nduration = 1\nseed = 7\nlookahead = 0.25\n" + timeouts + "\n\n";
}

std::string Federate(const std::string& name, const std::string& kind, int rate, const std::string& config = "") {
  return "[federates." + name + "]\nkind = \"" + kind + "\"\nrate = " + std::to_string(rate) + "\n" +
         (config.empty() ? "" : "config = { " + config + " }\n") + "\n";
}

const std::string kRunId = "memtest";

std::uint64_t JoinHash(const Scenario& sc) { return sc.hash ^ (sc.seed * 0x9E3779B97F4A7C15ull); }

// One run on one bus: the master and any runners are threads; Raw() is a participant of the test's own.
class Bus {
 public:
  Bus() : bus_(MakeMemoryBus()) {}
  TransportFactory Factory() {
    return [bus = bus_](const ParticipantConfig& pc) { return MakeMemoryTransport(bus, pc); };
  }
  std::unique_ptr<Transport> Raw() {
    ParticipantConfig pc;
    pc.partition = protocol::Partition(kRunId);
    return MakeMemoryTransport(bus_, pc);
  }
  void StartMaster(const Scenario& sc) {
    master_ = std::thread([this, sc] {
      MasterOptions mo;
      mo.run_id = kRunId;
      mo.make_transport = Factory();
      summary_ = RunMaster(sc, mo);
    });
  }
  void StartFederate(const std::string& file, const std::string& name, const Registry& registry) {
    auto slot = std::make_shared<int>(-1);
    codes_[name] = slot;
    runners_.emplace_back([this, file, name, &registry, slot] {
      FederateOptions o;
      o.scenario_file = file;
      o.name = name;
      o.run_id = kRunId;
      o.make_transport = Factory();
      *slot = RunFederate(registry, o);
    });
  }
  RunSummary WaitMaster() {
    if (master_.joinable()) master_.join();
    return summary_;
  }
  void JoinAll() {
    for (auto& t : runners_) t.join();
    runners_.clear();
    WaitMaster();
  }
  int Code(const std::string& name) const { return *codes_.at(name); }
  ~Bus() { JoinAll(); }

 private:
  std::shared_ptr<MemoryBus> bus_;
  std::thread master_;
  RunSummary summary_;
  std::vector<std::thread> runners_;
  std::map<std::string, std::shared_ptr<int>> codes_;
};

template <class Pred>
bool Eventually(Pred p, double timeout_s = 2) {
  return protocol::WaitUntil(p, timeout_s, 1);
}

}  // namespace

// --- The in-memory transport itself -----------------------------------------------------------

TEST(MemoryTransport, DurableHistoryReachesLateReadersAndKeepLastKeepsTheNewest) {
  auto bus = MakeMemoryBus();
  ParticipantConfig pc;
  pc.partition = "p";
  auto a = MakeMemoryTransport(bus, pc);
  auto b = MakeMemoryTransport(bus, pc);
  auto durable = a->CreateWriter("t", OpsOf<msg::test::Scalar>(), protocol::Durable());
  auto latest = a->CreateWriter("u", OpsOf<msg::test::Scalar>(), {true, false, 2});
  for (int k = 0; k < 5; ++k) {
    msg::test::Scalar s{};
    s.header.instant = k;
    durable->Write(&s);
    latest->Write(&s);
  }
  std::atomic<int> calls{0};
  auto late = b->CreateReader("t", OpsOf<msg::test::Scalar>(), protocol::Durable(), [&] { ++calls; });
  auto late_volatile = b->CreateReader("t", OpsOf<msg::test::Scalar>(), protocol::Stream(), nullptr);
  auto late_last = b->CreateReader("u", OpsOf<msg::test::Scalar>(), protocol::Durable(), nullptr);
  EXPECT_EQ(durable->MatchedReaders(), 2);
  EXPECT_EQ(late->MatchedWriters(), 1);
  msg::test::Scalar s{};
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(late->Take(&s));
    EXPECT_EQ(s.header.instant, k);
  }
  EXPECT_FALSE(late->Take(&s));
  EXPECT_FALSE(late_volatile->Take(&s));  // volatile: no history
  for (int k = 3; k < 5; ++k) {
    ASSERT_TRUE(late_last->Take(&s));
    EXPECT_EQ(s.header.instant, k);
  }
  EXPECT_FALSE(late_last->Take(&s));
  EXPECT_TRUE(Eventually([&] { return calls > 0; }));
  // A durable reader does not match a volatile writer; another type or partition never matches.
  auto volatile_w = a->CreateWriter("v", OpsOf<msg::test::Scalar>(), protocol::Stream());
  auto durable_r = b->CreateReader("v", OpsOf<msg::test::Scalar>(), protocol::Durable(), nullptr);
  EXPECT_EQ(durable_r->MatchedWriters(), 0);
  auto other_type = b->CreateReader("t", OpsOf<msg::test::Force>(), protocol::Stream(), nullptr);
  EXPECT_EQ(other_type->MatchedWriters(), 0);
  pc.partition = "q";
  auto c = MakeMemoryTransport(bus, pc);
  auto other_partition = c->CreateReader("t", OpsOf<msg::test::Scalar>(), protocol::Stream(), nullptr);
  EXPECT_EQ(other_partition->MatchedWriters(), 0);
  EXPECT_EQ(durable->MatchedReaders(), 2);
  late.reset();
  EXPECT_EQ(durable->MatchedReaders(), 1);
}

// --- Whole runs -------------------------------------------------------------------------------

TEST(MemoryRun, MasterAndRunnersGiveTheInProcessDigest) {
  const std::string text = Header("digest") + Federate("oscillator", "oscillator", 40) +
                           Federate("damper", "damper", 20) + Federate("sampler", "sampler", 10) +
                           Federate("tally", "tally", 40);
  const std::string file = WriteScenario("digest", text);
  const Registry registry = TestRegistry();
  const Scenario sc = LoadScenario(file);
  const RunSummary reference = RunInProcess(sc, registry);
  ASSERT_TRUE(reference.ok) << reference.error;
  Log().Reset();
  Bus bus;
  bus.StartMaster(sc);
  for (const char* name : {"oscillator", "damper", "sampler", "tally"}) bus.StartFederate(file, name, registry);
  const RunSummary s = bus.WaitMaster();
  bus.JoinAll();
  ASSERT_TRUE(s.ok) << s.error;
  EXPECT_EQ(s.run_digest, reference.run_digest);
  ASSERT_EQ(s.digests.size(), reference.digests.size());
  for (std::size_t k = 0; k < s.digests.size(); ++k) EXPECT_EQ(s.digests[k], reference.digests[k]);
  for (const char* name : {"oscillator", "damper", "sampler", "tally"}) EXPECT_EQ(bus.Code(name), 0) << name;
  // The observer got its topics from the master (producer and vendor), read them all, and
  // learned the run digest with the stop.
  std::lock_guard l(Log().mu);
  ASSERT_EQ(Log().catalog.size(), 3u);
  EXPECT_EQ(Log().catalog[0].topic, "force");
  EXPECT_EQ(Log().catalog[0].producer, "damper");
  EXPECT_EQ(Log().catalog[0].vendor, "memory");
  EXPECT_EQ(Log().catalog[0].type, &OpsOf<msg::test::Force>());
  EXPECT_EQ(Log().catalog[1].producer, "oscillator");
  EXPECT_EQ(Log().catalog[2].topic, "sample");
  // Same-instant reads at 40/s of producers at 40, 20 and 10/s: at each of the 41 instants the
  // latest sample of each (all three publish at instant 0).
  EXPECT_EQ(Log().samples, 41u * 3);
  EXPECT_EQ(Log().run_digest, Hex(s.run_digest));
}

// More than 32 topics: the catalog, the observer's join and its accept each take two messages.
TEST(MemoryRun, AnObserverOfMoreThan32Topics) {
  std::string text = Header("catalog");
  for (int k = 0; k < 34; ++k)
    text += Federate("n" + std::to_string(k), "noise", 1, "topic = \"n" + std::to_string(k) + "\"");
  text += Federate("tally", "tally", 1, "max_inputs = 40");
  const std::string file = WriteScenario("catalog", text);
  const Registry registry = TestRegistry();
  const Scenario sc = LoadScenario(file);
  const RunSummary reference = RunInProcess(sc, registry);
  Log().Reset();
  Bus bus;
  bus.StartMaster(sc);
  for (const auto& f : sc.federates) bus.StartFederate(file, f.name, registry);
  const RunSummary s = bus.WaitMaster();
  bus.JoinAll();
  ASSERT_TRUE(s.ok) << s.error;
  EXPECT_EQ(s.run_digest, reference.run_digest);
  std::lock_guard l(Log().mu);
  ASSERT_EQ(Log().catalog.size(), 34u);
  std::set<std::string> topics;
  for (const auto& t : Log().catalog) topics.insert(t.topic);
  EXPECT_EQ(topics.size(), 34u);
  EXPECT_TRUE(topics.count("n33"));
  EXPECT_EQ(Log().samples, 34u * 2);  // every topic read at instants 0 and 1
}

// --- A scripted master: the runner under grants, late and malformed control messages ----------

namespace {

// The master's side of the protocol, written by hand.
class ScriptedMaster {
 public:
  explicit ScriptedMaster(Bus& bus) : t_(bus.Raw()) {
    join_r_ = t_->CreateReader(protocol::kJoinTopic, OpsOf<msg::Join>(), protocol::Durable(), nullptr);
    progress_r_ = t_->CreateReader(protocol::kProgressTopic, OpsOf<msg::Progress>(), protocol::Stream(), nullptr);
    control_w_ = t_->CreateWriter(protocol::kControlTopic, OpsOf<msg::Control>(), protocol::Durable());
    beat_w_ = t_->CreateWriter(protocol::kMasterBeatTopic, OpsOf<msg::Control>(), protocol::Latest());
    beats_ = std::thread([this] {
      while (!stop_) {
        if (beating_) {
          msg::Control c{};
          c.run_id.assign(kRunId);
          c.kind = msg::ControlKind::CONTROL_HEARTBEAT;
          beat_w_->Write(&c);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
  }
  ~ScriptedMaster() {
    stop_ = true;
    beats_.join();
  }
  msg::Join AwaitJoin() {
    msg::Join j{};
    EXPECT_TRUE(Eventually([&] { return join_r_->Take(&j); }));
    return j;
  }
  msg::Control Addressed(const msg::Join& j, msg::ControlKind kind) {
    msg::Control c{};
    c.run_id.assign(kRunId);
    c.kind = kind;
    c.target = j.federate;
    c.target_pid = j.pid;
    c.target_host = j.host;
    return c;
  }
  // The accept of a federate with one output and no inputs: tick = its period.
  msg::Control Accept(const msg::Join& j, Instant end) {
    msg::Control c = Addressed(j, msg::ControlKind::CONTROL_ACCEPT);
    c.end_instant = end;
    c.tick_numerator = j.rate_denominator;
    c.tick_denominator = j.rate_numerator;
    c.period = 1;
    c.report_every = 1;
    c.port_total = 1;
    c.port_count = 1;
    c.ports[0].topic = j.ports[0].topic;
    c.ports[0].direction = msg::PortDirection::PORT_OUTPUT;
    return c;
  }
  msg::Control Grant(Instant horizon) {
    msg::Control c{};
    c.run_id.assign(kRunId);
    c.kind = msg::ControlKind::CONTROL_GRANT;
    c.horizon = horizon;
    return c;
  }
  void Send(const msg::Control& c) { control_w_->Write(&c); }
  // Takes progress reports until one satisfies `p`; false on timeout.
  template <class Pred>
  bool AwaitProgress(Pred p, double timeout_s = 2) {
    msg::Progress r{};
    return Eventually(
        [&] {
          while (progress_r_->Take(&r)) {
            if (r.kind == msg::ProgressKind::PROGRESS_DONE) max_completed = std::max(max_completed, r.completed);
            if (r.kind == msg::ProgressKind::PROGRESS_FAILED) failure = r.message.str();
            if (p(r)) return true;
          }
          return false;
        },
        timeout_s);
  }
  void StopBeating() { beating_ = false; }
  Transport& transport() { return *t_; }

  Instant max_completed = -1;
  std::string failure;

 private:
  std::unique_ptr<Transport> t_;
  std::unique_ptr<Reader> join_r_, progress_r_;
  std::unique_ptr<Writer> control_w_, beat_w_;
  std::atomic<bool> stop_{false}, beating_{true};
  std::thread beats_;
};

bool Ready(const msg::Progress& p) { return p.kind == msg::ProgressKind::PROGRESS_DONE && p.completed == -1; }
auto Done(Instant t) {
  return [t](const msg::Progress& p) { return p.kind == msg::ProgressKind::PROGRESS_DONE && p.completed == t; };
}
bool Failed(const msg::Progress& p) { return p.kind == msg::ProgressKind::PROGRESS_FAILED; }

// One noise federate at 8/s: one output, no inputs (instants 0..8 over the 1 s run).
// Only the liveness tests use a short liveness timeout: elsewhere a busy host must not make
// anyone look dead.
struct OneFederate {
  explicit OneFederate(const std::string& liveness = "0.5") : liveness_(liveness) {}
  std::string liveness_;
  Registry registry = TestRegistry();
  std::string file = WriteScenario(
      "one" + liveness_, Header("one", "join_timeout = 1\nliveness_timeout = " + liveness_ + "\nstep_timeout = 1") +
                             Federate("noise", "noise", 8));
};

}  // namespace

TEST(ScriptedMaster, AFederateNeverComputesPastItsGrant) {
  OneFederate f;
  Bus bus;
  ScriptedMaster m(bus);
  auto data = m.transport().CreateReader("noise", OpsOf<msg::test::Scalar>(), protocol::Stream(), nullptr);
  bus.StartFederate(f.file, "noise", f.registry);
  const msg::Join j = m.AwaitJoin();
  EXPECT_FALSE(j.observer);
  ASSERT_EQ(j.port_count, 1);
  EXPECT_EQ(j.ports[0].topic.view(), "noise");
  EXPECT_EQ(j.protocol_version, 5);  // 3: Progress.step_ns, skipped; 4: PortPlan.stream_period; 5: iceoryx taps
  // A grant that overtakes the accept is kept, not lost.
  m.Send(m.Grant(1));
  m.Send(m.Accept(j, 8));
  ASSERT_TRUE(m.AwaitProgress(Ready));
  ASSERT_TRUE(m.AwaitProgress(Done(1)));
  m.Send(m.Grant(3));
  m.Send(m.Grant(3));  // duplicate
  m.Send(m.Grant(2));  // late: an older horizon changes nothing
  ASSERT_TRUE(m.AwaitProgress(Done(3)));
  // Another run's abort and an abort for another process of the same name are not for it.
  msg::Control other_run = m.Addressed(j, msg::ControlKind::CONTROL_ABORT);
  other_run.run_id.assign("otherrun");
  m.Send(other_run);
  msg::Control other_pid = m.Addressed(j, msg::ControlKind::CONTROL_ABORT);
  other_pid.target_pid = j.pid + 1;
  m.Send(other_pid);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(m.AwaitProgress(
      [](const msg::Progress& p) { return p.kind == msg::ProgressKind::PROGRESS_DONE && p.completed > 3; }, 0.02));
  EXPECT_EQ(m.max_completed, 3);
  msg::test::Scalar s{};
  // First the opening sample, written before Ready (runner's OpenDataStreams), then instants 0..3.
  ASSERT_TRUE(data->Take(&s));
  EXPECT_EQ(s.header.instant, protocol::kOpeningInstant);
  Instant last = -1;
  while (data->Take(&s)) {
    EXPECT_EQ(s.header.instant, last + 1);
    last = s.header.instant;
  }
  EXPECT_EQ(last, 3) << "published past its grant";
  m.Send(m.Grant(8));
  ASSERT_TRUE(m.AwaitProgress(Done(8)));
  msg::Control stop = m.Addressed(j, msg::ControlKind::CONTROL_STOP);
  stop.target.assign("");
  stop.target_pid = 0;
  stop.run_digest = 0x1234;
  m.Send(stop);
  msg::Progress stopped{};
  ASSERT_TRUE(m.AwaitProgress([&](const msg::Progress& p) {
    stopped = p;
    return p.kind == msg::ProgressKind::PROGRESS_STOPPED;
  }));
  EXPECT_GT(stopped.peak_rss_kib, 0);
  EXPECT_EQ(stopped.completed, 8);
  bus.JoinAll();
  EXPECT_EQ(bus.Code("noise"), 0);
}

// An accept with one more output plan, a decimated copy for readers every 3 ticks: the federate
// publishes the full stream and, on "noise/every3", the opening sample and the instants a reader
// every 3 ticks names: = 0 (same instant) and = 2 (previous instant) mod 3, of 0..8.
TEST(ScriptedMaster, AnOutputPlanForADecimatedCopyIsPublishedBesidesTheFullStream) {
  OneFederate f;
  Bus bus;
  ScriptedMaster m(bus);
  auto full = m.transport().CreateReader("noise", OpsOf<msg::test::Scalar>(), protocol::Stream(), nullptr);
  auto copy = m.transport().CreateReader(protocol::DecimatedTopic("noise", 3), OpsOf<msg::test::Scalar>(),
                                         protocol::Stream(), nullptr);
  bus.StartFederate(f.file, "noise", f.registry);
  const msg::Join j = m.AwaitJoin();
  msg::Control c = m.Accept(j, 8);
  c.port_total = c.port_count = 2;
  c.ports[1] = c.ports[0];
  c.ports[1].stream_period = 3;
  c.ports[1].peer_count = 1;
  m.Send(c);
  ASSERT_TRUE(m.AwaitProgress(Ready));
  m.Send(m.Grant(8));
  ASSERT_TRUE(m.AwaitProgress(Done(8)));
  auto instants = [](Reader& r) {
    std::vector<Instant> out;
    msg::test::Scalar s{};
    while (r.Take(&s)) out.push_back(s.header.instant);
    return out;
  };
  EXPECT_EQ(instants(*copy), (std::vector<Instant>{protocol::kOpeningInstant, 0, 2, 3, 5, 6, 8}));
  EXPECT_EQ(instants(*full), (std::vector<Instant>{protocol::kOpeningInstant, 0, 1, 2, 3, 4, 5, 6, 7, 8}));
  msg::Control stop = m.Addressed(j, msg::ControlKind::CONTROL_STOP);
  m.Send(stop);
  ASSERT_TRUE(m.AwaitProgress([](const msg::Progress& p) { return p.kind == msg::ProgressKind::PROGRESS_STOPPED; }));
  bus.JoinAll();
  EXPECT_EQ(bus.Code("noise"), 0);
}

TEST(ScriptedMaster, ADeadMasterIsNoticed) {
  OneFederate f("0.1");
  Bus bus;
  ScriptedMaster m(bus);
  bus.StartFederate(f.file, "noise", f.registry);
  const msg::Join j = m.AwaitJoin();
  m.Send(m.Accept(j, 8));
  ASSERT_TRUE(m.AwaitProgress(Ready));
  m.Send(m.Grant(2));
  ASSERT_TRUE(m.AwaitProgress(Done(2)));
  ::testing::internal::CaptureStderr();
  const auto silent = Clock::now();
  m.StopBeating();
  bus.JoinAll();
  const double after = std::chrono::duration<double>(Clock::now() - silent).count();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(bus.Code("noise"), 1);
  EXPECT_NE(err.find("lost the master"), std::string::npos) << err;
  EXPECT_NE(err.find("'noise'"), std::string::npos) << err;
  EXPECT_GT(after, 0.08);  // liveness_timeout 0.1 s
  EXPECT_LT(after, 0.4);
}

namespace {

// Sends `bad` (built from the accept the federate would get) and returns what the federate
// reported as its failure.
template <class Spoil>
std::string FailureAfterAccept(Spoil spoil) {
  OneFederate f;
  Bus bus;
  ScriptedMaster m(bus);
  bus.StartFederate(f.file, "noise", f.registry);
  const msg::Join j = m.AwaitJoin();
  msg::Control c = m.Accept(j, 8);
  spoil(c);
  m.Send(c);
  EXPECT_TRUE(m.AwaitProgress(Failed));
  bus.JoinAll();
  EXPECT_EQ(bus.Code("noise"), 1);
  return m.failure;
}

}  // namespace

TEST(ScriptedMaster, MalformedControlMessagesAreClearErrors) {
  std::string e = FailureAfterAccept([](msg::Control& c) { c.port_count = 1000; });
  EXPECT_NE(e.find("malformed control message from the master: port_count 1000 is outside 0..32"), std::string::npos)
      << e;
  e = FailureAfterAccept([](msg::Control& c) { c.port_count = -3; });
  EXPECT_NE(e.find("port_count -3"), std::string::npos) << e;
  e = FailureAfterAccept([](msg::Control& c) { c.kind = static_cast<msg::ControlKind>(7); });
  EXPECT_NE(e.find("'kind' holds 7"), std::string::npos) << e;
  e = FailureAfterAccept([](msg::Control& c) { c.ports[0].direction = static_cast<msg::PortDirection>(7); });
  EXPECT_NE(e.find("'ports[0].direction' holds 7"), std::string::npos) << e;
  e = FailureAfterAccept([](msg::Control& c) { std::memset(c.message.data, 'x', sizeof c.message.data); });
  EXPECT_NE(e.find("string 'message' is not terminated"), std::string::npos) << e;
  e = FailureAfterAccept([](msg::Control& c) { c.tick_denominator = 0; });
  EXPECT_NE(e.find("tick 1/0"), std::string::npos) << e;
}

// --- The master against raw joins and a federate that goes silent -------------------------------

namespace {

// 'a' publishes at 8/s, 'b' reads it and steps slowly (5 ms a step). Admission tests without
// runners use a short join timeout (what they wait for never comes).
struct TwoFederates {
  explicit TwoFederates(const std::string& join_timeout = "0.5", const std::string& liveness = "0.5")
      : join_timeout_(join_timeout), liveness_(liveness) {}
  std::string join_timeout_, liveness_;
  std::string file = WriteScenario(
      "two" + join_timeout_ + "_" + liveness_,
      Header("two", "join_timeout = " + join_timeout_ + "\nliveness_timeout = " + liveness_ + "\nstep_timeout = 1") +
          Federate("a", "noise", 8, "topic = \"a\"") +
          Federate("b", "stats", 8, "input = \"a\", output = \"b\", step_delay_ms = 5"));
  Scenario sc = LoadScenario(file);
  // A well-formed join of `name` as the runner would send it.
  msg::Join Join(const std::string& name, std::int32_t pid = 4242) const {
    msg::Join j{};
    j.header.instant = -1;
    j.run_id.assign(kRunId);
    j.federate.assign(name);
    j.role.assign("noise");
    j.vendor.assign("memory");
    j.host.assign("testhost");
    j.pid = pid;
    j.protocol_version = protocol::kVersion;
    j.rate_numerator = 8;
    j.rate_denominator = 1;
    j.scenario_hash = JoinHash(sc);
    j.port_total = 1;
    j.port_count = 1;
    j.ports[0].topic.assign(name);
    j.ports[0].type_name.assign(OpsOf<msg::test::Scalar>().name);
    j.ports[0].type_hash = OpsOf<msg::test::Scalar>().hash;
    j.ports[0].direction = msg::PortDirection::PORT_OUTPUT;
    return j;
  }
};

// The master's verdict after `joins` are written on the bus.
std::string MasterErrorAfter(const TwoFederates& two, const std::vector<msg::Join>& joins) {
  Bus bus;
  auto raw = bus.Raw();
  auto w = raw->CreateWriter(protocol::kJoinTopic, OpsOf<msg::Join>(), protocol::Durable());
  for (const auto& j : joins) w->Write(&j);
  bus.StartMaster(two.sc);
  const RunSummary s = bus.WaitMaster();
  EXPECT_FALSE(s.ok);
  return s.error;
}

}  // namespace

TEST(MasterAdmission, MalformedJoinsAreClearErrorsNamingTheSender) {
  const TwoFederates two("0.1");
  auto bad = two.Join("a");
  bad.port_count = 1000;
  std::string e = MasterErrorAfter(two, {bad});
  EXPECT_NE(e.find("malformed Join from federate 'a' (pid 4242 on testhost): port_count 1000 is outside 0..32"),
            std::string::npos)
      << e;
  bad = two.Join("a");
  bad.port_count = -1;
  e = MasterErrorAfter(two, {bad});
  EXPECT_NE(e.find("'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("port_count -1"), std::string::npos) << e;
  bad = two.Join("a");
  bad.ports[0].direction = static_cast<msg::PortDirection>(7);
  e = MasterErrorAfter(two, {bad});
  EXPECT_NE(e.find("'ports[0].direction' holds 7, not a value of its enum"), std::string::npos) << e;
  bad = two.Join("a");
  std::memset(bad.ports[0].topic.data, 'q', sizeof bad.ports[0].topic.data);
  e = MasterErrorAfter(two, {bad});
  EXPECT_NE(e.find("federate 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("string 'ports[0].topic' is not terminated within its bound of 63"), std::string::npos) << e;
  bad = two.Join("a");
  std::memset(bad.federate.data, 'z', sizeof bad.federate.data);
  e = MasterErrorAfter(two, {bad});
  EXPECT_NE(e.find("(pid 4242 on testhost): string 'federate' is not terminated"), std::string::npos) << e;
  bad = two.Join("a");
  bad.port_total = 0;
  e = MasterErrorAfter(two, {bad});
  EXPECT_NE(e.find("ports 0..0 lie outside the 0 ports of the declaration"), std::string::npos) << e;
  bad = two.Join("a");
  bad.rate_denominator = 0;
  e = MasterErrorAfter(two, {bad});
  EXPECT_NE(e.find("rate 8/0 is not a positive fraction"), std::string::npos) << e;
}

TEST(MasterAdmission, AnotherRunsJoinIsIgnored) {
  const TwoFederates two("0.05");
  auto other = two.Join("a");
  other.run_id.assign("otherrun");
  auto unterminated = two.Join("a");
  std::memset(unterminated.run_id.data, 'r', sizeof unterminated.run_id.data);
  const std::string e = MasterErrorAfter(two, {other, unterminated, two.Join("b")});
  EXPECT_NE(e.find("federate(s) 'a' did not join"), std::string::npos) << e;
}

TEST(MasterAdmission, ASecondProcessOfTheSameNameIsRejected) {
  const TwoFederates two("0.1");
  const std::string e = MasterErrorAfter(two, {two.Join("a", 100), two.Join("a", 100), two.Join("a", 101)});
  EXPECT_NE(e.find("federate 'a' joined twice: pid 100 on testhost and pid 101 on testhost"), std::string::npos) << e;
}

TEST(MasterAdmission, AJoinDeliveredTwiceIsHarmless) {
  const TwoFederates two;
  const Registry registry = TestRegistry();
  Bus bus;
  auto raw = bus.Raw();
  auto joins = raw->CreateReader(protocol::kJoinTopic, OpsOf<msg::Join>(), protocol::Durable(), nullptr);
  auto w = raw->CreateWriter(protocol::kJoinTopic, OpsOf<msg::Join>(), protocol::Durable());
  bus.StartMaster(two.sc);
  bus.StartFederate(two.file, "a", registry);
  msg::Join j{};
  ASSERT_TRUE(Eventually([&] { return joins->Take(&j); }));
  w->Write(&j);  // the runner's own join again, from the same process
  bus.StartFederate(two.file, "b", registry);
  const RunSummary s = bus.WaitMaster();
  bus.JoinAll();
  EXPECT_TRUE(s.ok) << s.error;
  EXPECT_EQ(bus.Code("a"), 0);
}

TEST(MasterLiveness, AFederateThatStopsBeatingIsDeclaredDead) {
  const TwoFederates two("0.5", "0.1");
  const Registry registry = TestRegistry();
  Bus bus;
  // 'b' is scripted: it joins, says ready, beats for a while, then falls silent.
  auto raw = bus.Raw();
  auto join_w = raw->CreateWriter(protocol::kJoinTopic, OpsOf<msg::Join>(), protocol::Durable());
  auto progress_w = raw->CreateWriter(protocol::kProgressTopic, OpsOf<msg::Progress>(), protocol::Stream());
  auto control_r = raw->CreateReader(protocol::kControlTopic, OpsOf<msg::Control>(), protocol::Durable(), nullptr);
  auto beat_r = raw->CreateReader(protocol::kMasterBeatTopic, OpsOf<msg::Control>(), protocol::Latest(), nullptr);
  auto out_w = raw->CreateWriter("b", OpsOf<msg::test::Scalar>(), protocol::Stream());
  bus.StartMaster(two.sc);
  bus.StartFederate(two.file, "a", registry);
  const msg::Join j = two.Join("b");
  join_w->Write(&j);
  msg::Progress p{};
  p.run_id.assign(kRunId);
  p.federate.assign("b");
  p.kind = msg::ProgressKind::PROGRESS_DONE;
  p.completed = -1;
  p.waiting_for = -1;
  for (int k = 0; k < 2; ++k) {
    progress_w->Write(&p);
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
  }
  const auto silent = Clock::now();
  const RunSummary s = bus.WaitMaster();
  const double after = std::chrono::duration<double>(Clock::now() - silent).count();
  bus.JoinAll();
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("federate 'b' stopped responding"), std::string::npos) << s.error;
  EXPECT_LT(after, 0.4);        // liveness_timeout 0.1 s
  EXPECT_EQ(bus.Code("a"), 1);  // aborted by the master
}

TEST(MasterProgress, AMalformedProgressReportEndsTheRunNamingTheFederate) {
  const TwoFederates two;
  const Registry registry = TestRegistry();
  Bus bus;
  auto raw = bus.Raw();
  auto progress_w = raw->CreateWriter(protocol::kProgressTopic, OpsOf<msg::Progress>(), protocol::Stream());
  auto control_r = raw->CreateReader(protocol::kControlTopic, OpsOf<msg::Control>(), protocol::Durable(), nullptr);
  bus.StartMaster(two.sc);
  bus.StartFederate(two.file, "a", registry);
  bus.StartFederate(two.file, "b", registry);
  // Once the run is scheduled (b steps slowly: it lasts about 45 ms), a report in a's name claims
  // an instant past the end.
  msg::Control c{};
  ASSERT_TRUE(Eventually([&] { return control_r->Take(&c) && c.kind == msg::ControlKind::CONTROL_GRANT; }));
  msg::Progress p{};
  p.run_id.assign(kRunId);
  p.federate.assign("a");
  p.kind = msg::ProgressKind::PROGRESS_DONE;
  p.completed = 1000;
  progress_w->Write(&p);
  const RunSummary s = bus.WaitMaster();
  bus.JoinAll();
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("malformed Progress from federate 'a': completed instant 1000 lies past the run's end 8"),
            std::string::npos)
      << s.error;
}

TEST(MasterProgress, AReportOfAnInstantThatIsNotTheFederatesEndsTheRun) {
  // 'a' runs at 8/s; 'c' at 2/s makes the tick 1/8 s, so a's period is 1 and c's 4.
  const std::string file =
      WriteScenario("periods", Header("periods", "join_timeout = 0.5\nliveness_timeout = 0.1\nstep_timeout = 1") +
                                   Federate("a", "noise", 8, "topic = \"a\"") +
                                   Federate("c", "stats", 2, "input = \"a\", output = \"c\", step_delay_ms = 15"));
  const Scenario sc = LoadScenario(file);
  const Registry registry = TestRegistry();
  Bus bus;
  auto raw = bus.Raw();
  auto progress_w = raw->CreateWriter(protocol::kProgressTopic, OpsOf<msg::Progress>(), protocol::Stream());
  auto control_r = raw->CreateReader(protocol::kControlTopic, OpsOf<msg::Control>(), protocol::Durable(), nullptr);
  bus.StartMaster(sc);
  bus.StartFederate(file, "a", registry);
  bus.StartFederate(file, "c", registry);
  msg::Control c{};
  ASSERT_TRUE(Eventually([&] { return control_r->Take(&c) && c.kind == msg::ControlKind::CONTROL_GRANT; }));
  msg::Progress p{};
  p.run_id.assign(kRunId);
  p.federate.assign("c");
  p.kind = msg::ProgressKind::PROGRESS_DONE;
  p.completed = 6;
  progress_w->Write(&p);
  const RunSummary s = bus.WaitMaster();
  bus.JoinAll();
  EXPECT_FALSE(s.ok);
  EXPECT_NE(
      s.error.find("malformed Progress from federate 'c': completed instant 6 is not one of its instants (period 4)"),
      std::string::npos)
      << s.error;
}

// protocol::SamplesAheadBound against the master's grant rule worked out in ticks, for rates and
// lookaheads from one tick to seconds and both sink lags a run can have (the one-second floor and
// protocol::SinkLagSeconds of the faster rate): a writer's samples in the windows granted past the
// last window every reader completed (SinkLagWindows of them), plus the previous-instant sample,
// never exceed the bound (Cyclone's shared memory sizes its queues by it).
TEST(GrantBound, SamplesAheadBoundCoversTheMastersGrantRule) {
  using clock::Rational;
  const std::vector<Rational> rates = {Rational::Parse("1"),  Rational::Parse("5"),   Rational::Parse("8"),
                                       Rational::Parse("10"), Rational::Parse("32"),  Rational::Parse("40"),
                                       Rational::Parse("100"), Rational::Parse("200"), Rational::Parse("1000"),
                                       Rational::Parse("0.5"), Rational::Parse("64")};
  const std::vector<Rational> lookaheads = {Rational::Parse("0.001"), Rational::Parse("0.025"), Rational::Parse("0.1"),
                                            Rational::Parse("0.25"),  Rational::Parse("1"),     Rational::Parse("3")};
  int checked = 0;
  for (const auto& r : rates)
    for (const auto& other : rates)
      for (const auto& lookahead : lookaheads) {
        const double fastest = std::max(r.ToDouble(), other.ToDouble());
        for (const double lag_s : {1.0, protocol::SinkLagSeconds(fastest, lookahead.ToDouble())}) {
          const auto ticks = clock::TickBase::Choose({{"writer", r}, {"other", other}}, Rational::Parse("600"));
          const Rational w = lookahead / ticks.tick();
          const std::int64_t window = std::max<std::int64_t>(1, w.num / w.den);
          const Rational per_second = Rational{1, 1} / ticks.tick();
          const std::int64_t lag = protocol::SinkLagWindows(per_second.num / per_second.den, window, lag_s);
          const std::int64_t period = ticks.PeriodTicks(r);
          const std::int64_t worst = (lag * window) / period + 1 + 1;
          EXPECT_LE(worst, protocol::SamplesAheadBound(r, lookahead, lag_s))
              << "rate " << r.ToString() << " beside " << other.ToString() << ", lookahead " << lookahead.ToString()
              << ", sink lag " << lag_s << " s";
          ++checked;
        }
      }
  EXPECT_EQ(checked, 11 * 11 * 6 * 2);
  // The examples of docs/time-protocol.md, with the one-second floor.
  EXPECT_EQ(protocol::SamplesAheadBound(Rational::Parse("32"), Rational::Parse("0.25"), 1.0), 42);
  EXPECT_EQ(protocol::SamplesAheadBound(Rational::Parse("100"), Rational::Parse("1"), 1.0), 202);
  EXPECT_EQ(protocol::SamplesAheadBound(Rational::Parse("200"), Rational::Parse("0.25"), 1.0), 252);
  EXPECT_GT(protocol::SamplesAheadBound(Rational::Parse("1000"), Rational::Parse("0.25"), 1.0), 256);
}

// protocol::SinkLagSeconds: a sink may lag as long as the fastest federate's samples ahead still
// fit iceoryx's queues, within a few milliseconds of the longest such lag, and never less than one
// second; every slower writer fits a fortiori (its bound grows with its rate).
TEST(GrantBound, ASinkLagsAsFarAsTheSharedMemoryQueuesAllow) {
  using clock::Rational;
  int longer = 0;
  for (const char* rate : {"0.5", "1", "5", "10", "32", "40", "64", "100", "200", "1000"})
    for (const char* lookahead : {"0.001", "0.025", "0.1", "0.25", "1", "3"}) {
      SCOPED_TRACE(std::string("rate ") + rate + ", lookahead " + lookahead);
      const Rational r = Rational::Parse(rate), la = Rational::Parse(lookahead);
      const double lag = protocol::SinkLagSeconds(r.ToDouble(), la.ToDouble());
      EXPECT_GE(lag, 1.0);
      if (lag == 1.0) continue;
      ++longer;
      EXPECT_LE(protocol::SamplesAheadBound(r, la, lag), protocol::kSharedMemoryQueueSamples);
      EXPECT_GT(protocol::SamplesAheadBound(r, la, lag + 0.002 + 1.0 / r.ToDouble()),
                protocol::kSharedMemoryQueueSamples);
    }
  EXPECT_GT(longer, 30);
  // The memo example (32 Hz, lookahead 1), the multirate test federation (40 Hz, 0.25), alltoall
  // (100 Hz, 1), 200 Hz at 0.25; at 1 kHz the floor (those writers are over 256 and use UDP).
  EXPECT_DOUBLE_EQ(protocol::SinkLagSeconds(32, 1), 6.936);
  EXPECT_DOUBLE_EQ(protocol::SinkLagSeconds(40, 0.25), 6.099);
  EXPECT_DOUBLE_EQ(protocol::SinkLagSeconds(100, 1), 1.539);
  EXPECT_DOUBLE_EQ(protocol::SinkLagSeconds(200, 0.25), 1.019);
  EXPECT_DOUBLE_EQ(protocol::SinkLagSeconds(1000, 0.25), 1.0);
  EXPECT_DOUBLE_EQ(protocol::SinkLagSeconds(0, 0.25), 1.0);  // no active federate
}

// protocol::ObserverPollMs: in real time an observer's poll interval stays within a twentieth of
// the wall time of the one second of logical time a sink may lag (1000 ms over the factor), so its
// polling alone never makes the master hold the grants; it is never under the batch interval nor
// over 20 ms, and batch keeps the 2 ms that lets it follow thousands of frames a second.
TEST(GrantBound, AnObserverPollsWellWithinTheLagASinkIsAllowed) {
  EXPECT_EQ(protocol::ObserverPollMs(0), protocol::kObserverBatchPollMs);
  EXPECT_EQ(protocol::ObserverPollMs(1), 20);
  EXPECT_EQ(protocol::ObserverPollMs(10), 5);
  for (double factor : {0.01, 0.1, 0.5, 1.0, 2.0, 2.5, 4.0, 10.0, 24.0, 25.0, 26.0, 100.0, 1000.0}) {
    const int poll = protocol::ObserverPollMs(factor);
    EXPECT_GE(poll, protocol::kObserverBatchPollMs) << "factor " << factor;
    EXPECT_LE(poll, 20) << "factor " << factor;
    // Above factor 25 the 2 ms floor wins: the lag allowed is then under 40 ms of wall time, and
    // the observer polls as in batch.
    if (factor <= 25.0) {
      EXPECT_LE(poll * 20.0, 1000.0 / factor + 1e-9) << "factor " << factor;
    }
  }
}

// --- iceoryx taps: which observer inputs the master plans as read from the writer's publisher --

namespace {

// Raw joins for a scenario of writers 'near' (8/s, same host, iceoryx), 'far' (8/s, other host),
// 'udp' (8/s, no iceoryx), 'fast' (2 kHz: its lead does not fit iceoryx's queues), a consumer
// 'stats' of 'near' (not an observer) and the observer 'tally' reading them all.
struct TapPlan {
  std::string file = WriteScenario(
      "taps", Header("taps", "join_timeout = 0.5\nliveness_timeout = 0.5\nstep_timeout = 1") +
                  Federate("near", "noise", 8, "topic = \"near\"") + Federate("far", "noise", 8, "topic = \"far\"") +
                  Federate("udp", "noise", 8, "topic = \"udp\"") + Federate("fast", "noise", 2000, "topic = \"fast\"") +
                  Federate("stats", "stats", 8, "input = \"near\", output = \"s\"") +
                  Federate("tally", "tally", 8, "max_inputs = 10"));
  Scenario sc = LoadScenario(file);
  msg::Join Join(const std::string& name, int rate, const std::string& host, bool iceoryx) const {
    msg::Join j{};
    j.header.instant = -1;
    j.run_id.assign(kRunId);
    j.federate.assign(name);
    j.role.assign("noise");
    j.vendor.assign("cyclone");
    j.host.assign(host);
    j.pid = 4000 + rate;
    j.protocol_version = protocol::kVersion;
    j.rate_numerator = rate;
    j.rate_denominator = 1;
    j.scenario_hash = JoinHash(sc);
    j.iceoryx = iceoryx;
    return j;
  }
  static void AddPort(msg::Join& j, const std::string& topic, msg::PortDirection direction) {
    auto& p = j.ports[j.port_count++];
    j.port_total = j.port_count;
    p.topic.assign(topic);
    p.type_name.assign(OpsOf<msg::test::Scalar>().name);
    p.type_hash = OpsOf<msg::test::Scalar>().hash;
    p.direction = direction;
  }
};

}  // namespace

TEST(MasterPlan, AnObserverReadsThroughAnIceoryxTapOnlyAWriterOnIceoryxOnItsHostWhoseLeadFits) {
  const TapPlan t;
  Bus bus;
  auto raw = bus.Raw();
  auto join_w = raw->CreateWriter(protocol::kJoinTopic, OpsOf<msg::Join>(), protocol::Durable());
  auto control_r = raw->CreateReader(protocol::kControlTopic, OpsOf<msg::Control>(), protocol::Durable(), nullptr);
  std::vector<msg::Join> joins;
  for (const auto& [name, host, iceoryx] : std::vector<std::tuple<std::string, std::string, bool>>{
           {"near", "h1", true}, {"far", "h2", true}, {"udp", "h1", false}}) {
    joins.push_back(t.Join(name, 8, host, iceoryx));
    TapPlan::AddPort(joins.back(), name, msg::PortDirection::PORT_OUTPUT);
  }
  joins.push_back(t.Join("fast", 2000, "h1", true));
  TapPlan::AddPort(joins.back(), "fast", msg::PortDirection::PORT_OUTPUT);
  joins.push_back(t.Join("stats", 8, "h1", true));
  TapPlan::AddPort(joins.back(), "s", msg::PortDirection::PORT_OUTPUT);
  TapPlan::AddPort(joins.back(), "near", msg::PortDirection::PORT_INPUT);
  msg::Join asking = t.Join("tally", 8, "h1", true);
  asking.observer = true;
  asking.awaiting_topics = true;
  joins.push_back(asking);
  msg::Join tally = t.Join("tally", 8, "h1", true);
  tally.observer = true;
  for (const std::string topic : {"near", "far", "udp", "fast", "s"})
    TapPlan::AddPort(tally, topic, msg::PortDirection::PORT_INPUT);
  bus.StartMaster(t.sc);
  for (const auto& j : joins) join_w->Write(&j);
  // The observer declares its ports once it has the catalog (sent once everyone has asked or joined).
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  join_w->Write(&tally);
  std::map<std::string, std::vector<msg::PortPlan>> plans;
  ASSERT_TRUE(Eventually([&] {
    msg::Control c{};
    while (control_r->Take(&c))
      if (c.kind == msg::ControlKind::CONTROL_ACCEPT)
        for (int k = 0; k < c.port_count; ++k) plans[c.target.str()].push_back(c.ports[k]);
    return plans.size() == 6;
  })) << plans.size() << " accepts";
  auto plan = [&](const std::string& who, const std::string& topic, msg::PortDirection direction) {
    for (const auto& p : plans[who])
      if (p.topic.view() == topic && p.direction == direction) return p;
    ADD_FAILURE() << who << " has no plan for " << topic;
    return msg::PortPlan{};
  };
  constexpr auto kIn = msg::PortDirection::PORT_INPUT;
  constexpr auto kOut = msg::PortDirection::PORT_OUTPUT;
  // Taps: the writers on iceoryx on the observer's host whose lead fits (8/s: 'near', and 's').
  EXPECT_TRUE(plan("tally", "near", kIn).iceoryx_tap);
  EXPECT_TRUE(plan("tally", "s", kIn).iceoryx_tap);
  EXPECT_FALSE(plan("tally", "far", kIn).iceoryx_tap);   // another host
  EXPECT_FALSE(plan("tally", "udp", kIn).iceoryx_tap);   // its writer is not on iceoryx
  EXPECT_FALSE(plan("tally", "fast", kIn).iceoryx_tap);  // 2 kHz: its writer stays on UDP
  EXPECT_GT(protocol::SamplesAheadBound({2000, 1}, t.sc.lookahead, t.sc.SinkLagSeconds()),
            protocol::kSharedMemoryQueueSamples);
  // A federate that is no observer reads through DDS, whatever its transport.
  EXPECT_FALSE(plan("stats", "near", kIn).iceoryx_tap);
  // A writer waits for the DDS readers only: a tap never matches it.
  EXPECT_EQ(plan("near", "near", kOut).peer_count, 1);  // 'stats'; the tap of 'tally' is not one
  EXPECT_EQ(plan("stats", "s", kOut).peer_count, 0);     // read by the tap of 'tally' only
  EXPECT_EQ(plan("far", "far", kOut).peer_count, 1);
  EXPECT_EQ(plan("udp", "udp", kOut).peer_count, 1);
  // 'tally' reads a decimated copy of 'fast' (its writer on UDP too): the full stream has no reader.
  EXPECT_EQ(plan("fast", "fast", kOut).peer_count, 0);
  const std::int64_t copy = plan("tally", "fast", kIn).stream_period;
  EXPECT_GT(copy, 0);
  int copy_readers = -1;
  for (const auto& p : plans["fast"])
    if (p.stream_period == copy) copy_readers = p.peer_count;
  EXPECT_EQ(copy_readers, 1);
  for (const auto& [who, ports] : plans)
    for (const auto& p : ports) {
      if (p.direction == kOut) {
        EXPECT_FALSE(p.iceoryx_tap) << who;
      }
    }
  bus.WaitMaster();  // nobody says ready: the master gives up after its join timeout
}
