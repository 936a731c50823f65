// The federate-author API. A core declares its ports in its constructor and computes one instant
// in Step(); it never sees DDS, the clock protocol or the wall clock. The same core runs under the
// in-process executive and as a DDS federate process.
//
//   class Oscillator : public avfed::fedkit::Core {
//    public:
//     explicit Oscillator(avfed::fedkit::Context& ctx)
//         : force_(ctx.In<msg::Force>("force", Timing::kPreviousInstant)), state_(ctx.Out<msg::State>("state")) {}
//     void Step(const StepInfo& s) override { msg::State out{}; ...; state_.Write(out); }
//   };
#pragma once
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "avfed/clock/schedule.hpp"
#include "avfed/fedkit/scenario.hpp"
#include "avfed/type_ops.hpp"
#include "avfed/base/random.hpp"

namespace avfed::fedkit {

using clock::Instant;
using clock::Timing;

struct StepInfo {
  Instant instant = 0;     // ticks
  double time_s = 0;       // seconds of this instant (computed from the integer instant, never summed)
  double dt_s = 0;         // this federate's period in seconds
  std::uint64_t step = 0;  // how many steps this federate has taken before this one
  // Seconds per tick of the run's base tick: a sample's header instant times this is its exact
  // logical time (the recorder's MCAP log time; time_s is rounded).
  clock::Rational tick{1, 1};
};

struct InputSlot {
  std::string topic;
  const TypeOps* type;
  Timing timing;
  const void* current = nullptr;  // set by the executive before Step: the scheduled sample or null
};

struct OutputSlot {
  std::string topic;
  const TypeOps* type;
  std::vector<std::uint8_t> staged;  // the plain struct written during this Step
  bool written = false;
  std::uint32_t seq = 0;
  // False for an output of an audit type (RegisterAuditType): published and recorded, never digested.
  bool digested = true;
};

class PortSet {
 public:
  InputSlot& AddInput(std::string topic, const TypeOps& type, Timing timing);
  OutputSlot& AddOutput(std::string topic, const TypeOps& type);
  std::vector<std::unique_ptr<InputSlot>>& inputs() { return inputs_; }
  std::vector<std::unique_ptr<OutputSlot>>& outputs() { return outputs_; }
  const std::vector<std::unique_ptr<InputSlot>>& inputs() const { return inputs_; }
  const std::vector<std::unique_ptr<OutputSlot>>& outputs() const { return outputs_; }

 private:
  std::vector<std::unique_ptr<InputSlot>> inputs_;
  std::vector<std::unique_ptr<OutputSlot>> outputs_;
};

template <class T>
class Input {
 public:
  explicit Input(InputSlot& slot) : slot_(&slot) {}
  // The sample the schedule names for this instant, or nullptr when there is none (no producer,
  // producer off, or a previous-instant input at the first instant).
  const T* Get() const { return static_cast<const T*>(slot_->current); }
  bool Has() const { return slot_->current != nullptr; }
  const T& Value() const {
    if (!slot_->current) throw std::runtime_error("input '" + slot_->topic + "' has no sample at this instant");
    return *Get();
  }
  const std::string& topic() const { return slot_->topic; }

 private:
  InputSlot* slot_;
};

template <class T>
class Output {
 public:
  explicit Output(OutputSlot& slot) : slot_(&slot) {}
  // Publishes this instant's sample; the executive stamps its header. Exactly once per Step.
  void Write(const T& value) {
    if (slot_->written) throw std::logic_error("output '" + slot_->topic + "' written twice in one step");
    slot_->staged.resize(sizeof(T));
    std::memcpy(slot_->staged.data(), &value, sizeof(T));
    slot_->written = true;
  }
  const std::string& topic() const { return slot_->topic; }

 private:
  OutputSlot* slot_;
};

// A topic some other federate of the run publishes: what an observer core (recorder) can read.
struct PublishedTopic {
  std::string topic;
  const TypeOps* type = nullptr;  // nullptr: a type this binary was not built with
  std::string type_name;
  std::uint64_t type_hash = 0;
  std::string producer;
  std::string vendor;  // federated runs only
};

// Type-erased ports, for cores whose topics are known only at run time (recorder, replayer).
class RawInput {
 public:
  explicit RawInput(InputSlot& slot) : slot_(&slot) {}
  const void* Get() const { return slot_->current; }
  const TypeOps& type() const { return *slot_->type; }
  const std::string& topic() const { return slot_->topic; }

 private:
  InputSlot* slot_;
};

class RawOutput {
 public:
  explicit RawOutput(OutputSlot& slot) : slot_(&slot) {}
  // `sample` is a plain struct of the port's type.
  void Write(const void* sample) {
    if (slot_->written) throw std::logic_error("output '" + slot_->topic + "' written twice in one step");
    slot_->staged.assign(static_cast<const std::uint8_t*>(sample),
                         static_cast<const std::uint8_t*>(sample) + slot_->type->size);
    slot_->written = true;
  }
  const TypeOps& type() const { return *slot_->type; }
  const std::string& topic() const { return slot_->topic; }

 private:
  OutputSlot* slot_;
};

class Context {
 public:
  Context(const Scenario& scenario, const FederateSpec& spec, PortSet& ports,
          const std::vector<PublishedTopic>* topics = nullptr, const std::string* run_digest = nullptr,
          double* step_wait_s = nullptr)
      : scenario_(scenario),
        spec_(spec),
        ports_(ports),
        topics_(topics),
        run_digest_(run_digest),
        step_wait_s_(step_wait_s) {}
  const std::string& name() const { return spec_.name; }
  const Scenario& scenario() const { return scenario_; }
  const Config& config() const { return *spec_.config; }
  std::uint64_t seed() const { return scenario_.seed; }
  const clock::Rational& rate() const { return spec_.rate; }
  double period_s() const { return 1.0 / spec_.rate.ToDouble(); }
  // An independent random stream for one error source of this federate.
  base::RandomStream Random(std::string_view stream) const { return {scenario_.seed, spec_.name, stream}; }

  template <class T>
  Input<T> In(std::string topic, Timing timing = Timing::kSameInstant) {
    return Input<T>(ports_.AddInput(std::move(topic), OpsOf<T>(), timing));
  }
  template <class T>
  Output<T> Out(std::string topic) {
    return Output<T>(ports_.AddOutput(std::move(topic), OpsOf<T>()));
  }
  RawInput InRaw(std::string topic, const TypeOps& type, Timing timing = Timing::kSameInstant) {
    return RawInput(ports_.AddInput(std::move(topic), type, timing));
  }
  RawOutput OutRaw(std::string topic, const TypeOps& type) {
    return RawOutput(ports_.AddOutput(std::move(topic), type));
  }

  // Observer kinds only: every topic the run's other federates publish (empty for other kinds).
  const std::vector<PublishedTopic>& Topics() const {
    static const std::vector<PublishedTopic> none;
    return topics_ ? *topics_ : none;
  }
  // The run digest, known once the run has completed (empty before; read it in Finish()).
  std::string run_digest() const { return run_digest_ ? *run_digest_ : std::string(); }
  // A core whose Step legitimately waits for something outside the federation (equipment, up to
  // a timeout of its own) declares that wait: the step watchdog then allows the federate's
  // step_budget_ms plus this much before it ends the run. Calls add up.
  void AllowStepWait(double seconds) {
    if (step_wait_s_ && seconds > 0) *step_wait_s_ += seconds;
  }

 private:
  const Scenario& scenario_;
  const FederateSpec& spec_;
  PortSet& ports_;
  const std::vector<PublishedTopic>* topics_;
  const std::string* run_digest_;
  double* step_wait_s_;
};

// The lifecycle of a core, in the process that steps it:
//   constructor  declare ports, read and check config: nothing else (no file, device or socket is
//                opened: `avfed schedule` and other read-only commands construct cores too);
//   Start()      once, before the first Step: open files, devices, sockets;
//   Step()       once per instant of the federate's rate;
//   Finish()     once after the last instant: close what Start opened, print summaries.
// A core whose run fails before its end is destroyed without Finish: its destructor must leave
// what Start opened usable (a recorder's file readable to its last complete chunk).
class Core {
 public:
  virtual ~Core() = default;
  virtual void Start() {}
  virtual void Step(const StepInfo& step) = 0;
  virtual void Finish() {}
};

using CoreFactory = std::function<std::unique_ptr<Core>(Context&)>;

// Kinds of core a process can host. `Registry::Global()` holds every kind registered by
// AVFED_REGISTER_FEDERATE / AVFED_REGISTER_OBSERVER in the code linked into the process or loaded
// with a federate plugin (fedkit/plugins.hpp): there is no central list of kinds.
class Registry {
 public:
  static Registry& Global();

  // Adding a kind twice is an error (two plugins that define one kind), reported by Find.
  void Add(const std::string& kind, CoreFactory factory, bool observer = false);
  template <class C>
  void Add(const std::string& kind) {
    Add(kind, [](Context& ctx) { return std::make_unique<C>(ctx); });
  }
  // An observer is constructed after the run's other federates have declared their ports, and
  // sees their topics through Context::Topics() (the recorder, the printer). The federate says so
  // in its Join; the master hands it the topic list.
  template <class C>
  void AddObserver(const std::string& kind) {
    Add(
        kind, [](Context& ctx) { return std::make_unique<C>(ctx); }, true);
  }
  bool IsObserver(const std::string& kind) const { return observers_.count(kind) > 0; }
  const CoreFactory* Find(const std::string& kind) const;
  std::vector<std::string> Kinds() const;

 private:
  std::map<std::string, CoreFactory> factories_;
  std::set<std::string> observers_;
  std::set<std::string> duplicates_;
};

// Registers a kind at static initialisation, next to the core that implements it:
//   AVFED_REGISTER_FEDERATE(Damper, "damper");
struct KindRegistrar {
  KindRegistrar(const char* kind, CoreFactory factory, bool observer) {
    Registry::Global().Add(kind, std::move(factory), observer);
  }
};

#define AVFED_REGISTRAR_NAME2(a, b) a##b
#define AVFED_REGISTRAR_NAME(a, b) AVFED_REGISTRAR_NAME2(a, b)
#define AVFED_REGISTER_KIND_(CoreClass, kind, observer)                                                 \
  static const ::avfed::fedkit::KindRegistrar AVFED_REGISTRAR_NAME(avfed_kind_registrar_, __COUNTER__)( \
      kind, [](::avfed::fedkit::Context& ctx) { return std::make_unique<CoreClass>(ctx); }, observer)
#define AVFED_REGISTER_FEDERATE(CoreClass, kind) AVFED_REGISTER_KIND_(CoreClass, kind, false)
#define AVFED_REGISTER_OBSERVER(CoreClass, kind) AVFED_REGISTER_KIND_(CoreClass, kind, true)

// Audit types: samples of what happened on the wall clock (a device's replies and their timing),
// which differ between runs that computed the same thing. An output of an audit type is written
// every step, published and recorded like any other (by the federate, or by a replayer of its
// recording), but left out of the federate's digest and sample count, so such a run keeps the
// digest of the run without it. Registered next to the core that publishes them:
//   AVFED_REGISTER_AUDIT_TYPE(msg::HardwareLinkFrame);
void RegisterAuditType(const std::string& type_name);
bool IsAuditType(const std::string& type_name);
struct AuditTypeRegistrar {
  explicit AuditTypeRegistrar(const char* type_name) { RegisterAuditType(type_name); }
};
#define AVFED_REGISTER_AUDIT_TYPE(T)                                                                     \
  static const ::avfed::fedkit::AuditTypeRegistrar AVFED_REGISTRAR_NAME(avfed_audit_registrar_, __COUNTER__)( \
      ::avfed::TypeTraits<T>::kName)

// Chained digest of everything a federate publishes (XXH3-64 over each sample's XCDR1 bytes),
// outputs of audit types excepted.
std::uint64_t ChainDigest(std::uint64_t digest, const std::vector<std::uint8_t>& cdr);
// One hash over all federates' digests in schedule order. Federates that publish nothing (a
// recorder) are left out, so observing a run never changes its digest.
std::uint64_t RunDigest(const std::vector<std::pair<std::string, std::uint64_t>>& federate_digests);
std::string Hex(std::uint64_t v);
// fnmatch(3) over a list of topic patterns (recorder include/exclude, replayer and printer topics):
// true if any pattern matches `topic`.
bool MatchesAny(const std::vector<std::string>& patterns, const std::string& topic);

// A core with its ports, its digest and its step counter: what both executives drive.
class FederateInstance {
 public:
  FederateInstance(const Scenario& scenario, const FederateSpec& spec, const Registry& registry,
                   std::vector<PublishedTopic> topics = {});
  void SetRunDigest(const std::string& digest) { run_digest_ = digest; }
  const std::string& name() const { return spec_.name; }
  const FederateSpec& spec() const { return spec_; }
  PortSet& ports() { return ports_; }
  const PortSet& ports() const { return ports_; }
  clock::FederateDecl Declaration() const;

  using Publish = std::function<void(OutputSlot&, const std::vector<std::uint8_t>& cdr)>;
  // Runs one instant: inputs must already be set. Stamps, encodes and digests every output, in
  // declaration order, and hands each to `publish`. Throws if an output was not written or a
  // published value is not finite... (NaN checks are the models' business; see docs).
  void Step(Instant t, const clock::TickBase& ticks, std::int64_t period, const Publish& publish);
  // Real time, `skip` overrun policy: publishes the previous step's outputs again under instant t
  // (stamped, encoded and digested like a step's) without running the core. False, with nothing
  // published, when there is no previous step.
  bool Repeat(Instant t, const Publish& publish);
  void Start() { core_->Start(); }
  void Finish() { core_->Finish(); }
  std::uint64_t digest() const { return digest_; }
  std::uint64_t samples() const { return samples_; }
  std::uint64_t steps() const { return steps_; }
  // Wall time of the core's last Step (its computation alone, not the publishing), ns.
  std::int64_t last_step_ns() const { return last_step_ns_; }
  // The longest one Step may take: the federate's step_budget_ms plus what its core declared
  // with Context::AllowStepWait.
  double step_budget_s() const { return spec_.step_budget_s + step_wait_s_; }

 private:
  void PublishStaged(Instant t, const Publish& publish);
  const Scenario& scenario_;
  const FederateSpec& spec_;
  PortSet ports_;
  std::vector<PublishedTopic> topics_;
  std::string run_digest_;
  std::unique_ptr<Core> core_;
  std::uint64_t digest_ = 0;
  std::uint32_t producer_id_ = 0;  // XXH32 of the federate's name
  std::uint64_t samples_ = 0;
  std::uint64_t steps_ = 0;
  std::int64_t last_step_ns_ = -1;
  double step_wait_s_ = 0;
  std::vector<std::uint8_t> cdr_;
};

}  // namespace avfed::fedkit
