#include "avfed/fedkit/core.hpp"

#include <fnmatch.h>
#include <xxhash.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace avfed::fedkit {

namespace {
// '/' names a topic's decimated copies on DDS (protocol::DecimatedTopic), never a declared topic.
void CheckTopicName(const std::string& topic) {
  if (topic.empty()) throw std::invalid_argument("a port has an empty topic name");
  if (topic.find('/') != std::string::npos)
    throw std::invalid_argument("topic '" + topic + "': '/' is reserved for avfed's decimated copies of topics");
}
}  // namespace

InputSlot& PortSet::AddInput(std::string topic, const TypeOps& type, Timing timing) {
  CheckTopicName(topic);
  for (const auto& i : inputs_)
    if (i->topic == topic) throw std::logic_error("input '" + topic + "' declared twice");
  inputs_.push_back(std::make_unique<InputSlot>(InputSlot{std::move(topic), &type, timing, nullptr}));
  return *inputs_.back();
}

OutputSlot& PortSet::AddOutput(std::string topic, const TypeOps& type) {
  CheckTopicName(topic);
  for (const auto& o : outputs_)
    if (o->topic == topic) throw std::logic_error("output '" + topic + "' declared twice");
  outputs_.push_back(
      std::make_unique<OutputSlot>(OutputSlot{std::move(topic), &type, {}, false, 0, !IsAuditType(type.name)}));
  return *outputs_.back();
}

namespace {
std::set<std::string>& AuditTypes() {
  static std::set<std::string> types;  // constructed on first use: registrars run during static initialisation
  return types;
}
}  // namespace

void RegisterAuditType(const std::string& type_name) { AuditTypes().insert(type_name); }
bool IsAuditType(const std::string& type_name) { return AuditTypes().count(type_name) > 0; }

Registry& Registry::Global() {
  static Registry r;  // constructed on first use: registrars run during static initialisation
  return r;
}

void Registry::Add(const std::string& kind, CoreFactory factory, bool observer) {
  if (factories_.count(kind)) duplicates_.insert(kind);
  factories_[kind] = std::move(factory);
  if (observer) observers_.insert(kind);
}

const CoreFactory* Registry::Find(const std::string& kind) const {
  if (duplicates_.count(kind))
    throw ScenarioError("federate kind '" + kind + "' is registered twice (two loaded plugins define it)");
  auto it = factories_.find(kind);
  return it == factories_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::Kinds() const {
  std::vector<std::string> k;
  for (const auto& [n, f] : factories_) k.push_back(n);
  return k;
}

std::uint64_t ChainDigest(std::uint64_t digest, const std::vector<std::uint8_t>& cdr) {
  return XXH3_64bits_withSeed(cdr.data(), cdr.size(), digest);
}

std::uint64_t RunDigest(const std::vector<std::pair<std::string, std::uint64_t>>& federate_digests) {
  std::uint64_t d = 0;
  for (const auto& [name, digest] : federate_digests) {
    if (digest == 0) continue;  // published nothing (see the header)
    d = XXH3_64bits_withSeed(name.data(), name.size(), d);
    unsigned char le[8];
    for (int i = 0; i < 8; ++i) le[i] = static_cast<unsigned char>(digest >> (8 * i));
    d = XXH3_64bits_withSeed(le, 8, d);
  }
  return d;
}

bool MatchesAny(const std::vector<std::string>& patterns, const std::string& topic) {
  for (const auto& p : patterns)
    if (fnmatch(p.c_str(), topic.c_str(), 0) == 0) return true;
  return false;
}

std::string Hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

FederateInstance::FederateInstance(const Scenario& scenario, const FederateSpec& spec, const Registry& registry,
                                   std::vector<PublishedTopic> topics)
    : scenario_(scenario), spec_(spec), topics_(std::move(topics)) {
  const CoreFactory* factory = registry.Find(spec.kind);
  if (!factory) {
    std::string kinds;
    for (const auto& k : registry.Kinds()) kinds += (kinds.empty() ? "" : ", ") + k;
    throw ScenarioError(scenario.file + ": federate '" + spec.name + "': unknown kind '" + spec.kind +
                        "' (this program knows: " + kinds + ")");
  }
  Context ctx(scenario_, spec_, ports_, &topics_, &run_digest_, &step_wait_s_);
  core_ = (*factory)(ctx);
  producer_id_ = static_cast<std::uint32_t>(XXH32(spec.name.data(), spec.name.size(), 0));
  spec_.config->RejectUnknownKeys();
}

clock::FederateDecl FederateInstance::Declaration() const {
  clock::FederateDecl d{spec_.name, spec_.rate, {}, {}};
  for (const auto& i : ports_.inputs()) d.inputs.push_back({i->topic, i->timing});
  for (const auto& o : ports_.outputs()) d.outputs.push_back(o->topic);
  return d;
}

void FederateInstance::Step(Instant t, const clock::TickBase& ticks, std::int64_t period, const Publish& publish) {
  StepInfo info{t, ticks.Seconds(t), ticks.Seconds(period), steps_, ticks.tick()};
  const auto begin = std::chrono::steady_clock::now();
  core_->Step(info);
  last_step_ns_ =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - begin).count();
  ++steps_;
  for (auto& o : ports_.outputs())
    if (!o->written)
      throw std::runtime_error("federate '" + spec_.name + "' did not publish '" + o->topic + "' at instant " +
                               std::to_string(t) + " (every output is written once per step)");
  PublishStaged(t, publish);
}

bool FederateInstance::Repeat(Instant t, const Publish& publish) {
  if (steps_ == 0) return false;
  PublishStaged(t, publish);
  return true;
}

void FederateInstance::PublishStaged(Instant t, const Publish& publish) {
  for (auto& o : ports_.outputs()) {
    o->written = false;
    msg::Stamp* h = o->type->header(o->staged.data());
    h->instant = t;
    // A stable id of the federate (not its schedule index): adding or removing other federates,
    // a recorder or a replayer, never changes the bytes this federate publishes.
    h->producer = producer_id_;
    h->seq = o->seq++;
    o->type->encode(o->staged.data(), cdr_);
    if (o->digested) {
      digest_ = ChainDigest(digest_, cdr_);
      ++samples_;
    }
    publish(*o, cdr_);
  }
}

}  // namespace avfed::fedkit
