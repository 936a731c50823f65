// The hardware proxy (kind "hardware"): stands in for one module under that module's name, with
// exactly the ports of the kind it replaces, and exchanges each instant's inputs and outputs with
// the equipment over UDP or a serial line (docs/hardware-proxy.md).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <optional>

#include "avfed/fedkit/core.hpp"
#include "avfed/hardware.hpp"
#include "avfed/fedkit/realtime.hpp"
#include "avfed/hardware/link.hpp"
#include "avfed/hardware/wire.hpp"

namespace avfed::hardware {

namespace {

using fedkit::Config;
using fedkit::Context;
using fedkit::ScenarioError;
using fedkit::StepInfo;

enum class OnFault { kHoldLast, kSubstitute, kAbort };

// HardwareLinkEvent.kind and HardwareLinkFrame.outcome (idl/avfed/hardware.idl).
enum EventKind : std::uint8_t { kMissing = 1, kGarbled = 2, kStale = 3, kDuplicate = 4, kOutOfOrder = 5 };
enum Outcome : std::uint8_t { kFromDevice = 0, kHeld = 1, kSubstituted = 2 };

std::int64_t WallNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// What the proxy saw, per frame and per message (docs/hardware-proxy.md, "Checks").
struct Counts {
  std::uint64_t frames = 0, ok = 0, missing = 0, garbled = 0, stale = 0, duplicate = 0, out_of_order = 0;
  std::uint64_t held = 0, substituted = 0, differs = 0;
};

class HardwareProxy : public fedkit::Core {
 public:
  explicit HardwareProxy(Context& ctx)
      : name_(ctx.name()),
        scenario_(ctx.scenario()),
        replaces_(ctx.config().String("replaces")),
        link_kind_(ctx.config().String("link", "udp")),
        timeout_ms_(ctx.config().Number("timeout_ms", 100.0)),
        start_timeout_ms_(ctx.config().Number("start_timeout_ms", 2000.0)) {
    const Config& cfg = ctx.config();
    if (replaces_ == "hardware") cfg.Fail("replaces", "a hardware proxy cannot replace another hardware proxy");
    const fedkit::Registry& registry = fedkit::Registry::Global();
    if (!registry.Find(replaces_)) {
      std::string kinds;
      for (const auto& k : registry.Kinds()) kinds += (kinds.empty() ? "" : ", ") + k;
      cfg.Fail("replaces", "unknown kind '" + replaces_ + "' (known: " + kinds + ")");
    }
    if (registry.IsObserver(replaces_))
      cfg.Fail("replaces", "kind '" + replaces_ + "' is an observer; it has no fixed ports");
    if (link_kind_ == "udp") {
      address_text_ = cfg.String("address");
      try {
        address_ = ParseUdpAddress(address_text_);
      } catch (const std::exception& e) {
        cfg.Fail("address", e.what());
      }
    } else if (link_kind_ == "serial") {
      device_ = cfg.String("device");
      baud_ = static_cast<int>(cfg.Integer("baud", 115200));
    } else {
      cfg.Fail("link", "must be \"udp\" or \"serial\", not \"" + link_kind_ + "\"");
    }
    const std::string on_fault = cfg.String("on_fault", "abort");
    if (on_fault == "hold_last")
      on_fault_ = OnFault::kHoldLast;
    else if (on_fault == "substitute")
      on_fault_ = OnFault::kSubstitute;
    else if (on_fault == "abort")
      on_fault_ = OnFault::kAbort;
    else
      cfg.Fail("on_fault", "must be \"hold_last\", \"substitute\" or \"abort\", not \"" + on_fault + "\"");
    on_fault_name_ = on_fault;
    if (timeout_ms_ <= 0) cfg.Fail("timeout_ms", "must be positive");
    if (start_timeout_ms_ <= 0) cfg.Fail("start_timeout_ms", "must be positive");
    // Each step waits for the equipment's reply up to timeout_ms: the step watchdog allows it.
    ctx.AllowStepWait(timeout_ms_ / 1e3);
    // The replaced kind's own core, constructed with the module's name, rate and `model` config:
    // its ports become the proxy's (nothing is listed twice), and under `substitute` it computes
    // every frame so that its state is current when the equipment fails.
    model_spec_ =
        fedkit::FederateSpec{ctx.name(), replaces_, "", ctx.rate(), "", std::make_shared<Config>(cfg.Table("model"))};
    model_ = std::make_unique<fedkit::FederateInstance>(scenario_, model_spec_, registry);
    for (const auto& in : model_->ports().inputs()) inputs_.push_back(ctx.InRaw(in->topic, *in->type, in->timing));
    for (const auto& out : model_->ports().outputs()) outputs_.push_back(ctx.OutRaw(out->topic, *out->type));
    // The audit of the exchange, one sample per frame: recorded with the run, never digested.
    if (cfg.Bool("audit", true)) audit_.emplace(ctx.Out<msg::HardwareLinkFrame>(cfg.String("audit_topic", name_ + "_link")));
    replies_.resize(outputs_.size());
    held_.resize(outputs_.size());
    shadow_.resize(outputs_.size());
    for (std::size_t k = 0; k < outputs_.size(); ++k) {
      replies_[k].resize(outputs_[k].type().size);
      held_[k].resize(outputs_[k].type().size);
    }
    // The run's base tick follows from the scenario's rates alone (as the schedule derives it):
    // the HELLO tells the device, so that its core sees the same time as the software one.
    std::vector<clock::DeclaredRate> rates;
    for (const auto& f : scenario_.federates) rates.push_back({f.name, f.rate});
    ticks_ = clock::TickBase::Choose(rates, scenario_.duration);
    period_ticks_ = ticks_.PeriodTicks(ctx.rate());
  }

  void Start() override {
    link_ = link_kind_ == "udp" ? ConnectUdp(address_) : OpenSerial(device_, baud_);
    Handshake();
    if (on_fault_ == OnFault::kSubstitute) model_->Start();
  }

  void Step(const StepInfo& s) override {
    if (!(ticks_.tick() == s.tick))
      throw std::logic_error(Who() + ": the run's tick " + s.tick.ToString() + " s is not the scenario's " +
                             ticks_.tick().ToString() + " s");
    const std::uint32_t seq = sequence_++;
    ++counts_.frames;
    audit_frame_ = msg::HardwareLinkFrame{};
    audit_frame_.frame = seq;
    audit_frame_.sent_wall_time_ns = WallNs();
    audit_frame_.round_trip_ns = -1;
    const std::int64_t sent_ns = fedkit::MonotonicNs();
    // The frame's inputs back to back in one write: one datagram, one wake-up of the device.
    request_.clear();
    for (std::size_t i = 0; i < inputs_.size(); ++i) {
      Message m{MessageKind::kInput, static_cast<std::uint16_t>(i), seq, s.instant, {}};
      if (const void* sample = inputs_[i].Get()) inputs_[i].type().encode(sample, m.body);
      const auto bytes = Encode(m);
      request_.insert(request_.end(), bytes.begin(), bytes.end());
    }
    link_->Send(request_);
    if (on_fault_ == OnFault::kSubstitute) RunModel(s.instant);
    std::string fault;
    const bool complete = AwaitReplies(seq, s.instant, sent_ns + static_cast<std::int64_t>(timeout_ms_ * 1e6), fault);
    if (complete) {
      audit_frame_.round_trip_ns = fedkit::MonotonicNs() - sent_ns;
      round_trip_.Add(audit_frame_.round_trip_ns);
      ++counts_.ok;
      for (std::size_t k = 0; k < outputs_.size(); ++k) {
        outputs_[k].Write(replies_[k].data());
        held_[k] = replies_[k];
        if (on_fault_ == OnFault::kSubstitute && !SameAsSoftware(k)) ++counts_.differs;
      }
      have_held_ = true;
      WriteAudit(kFromDevice);
      return;
    }
    const std::string what = "hardware proxy '" + name_ + "' (" + link_->Describe() + "): " + fault + " at instant " +
                             std::to_string(s.instant) + " (frame " + std::to_string(seq) + ", timeout " +
                             std::to_string(static_cast<long>(timeout_ms_)) + " ms)";
    switch (on_fault_) {
      case OnFault::kAbort:
        throw std::runtime_error(what + "; on_fault = abort");
      case OnFault::kHoldLast:
        if (!have_held_) throw std::runtime_error(what + "; on_fault = hold_last, but no earlier reply to hold");
        ++counts_.held;
        for (std::size_t k = 0; k < outputs_.size(); ++k) outputs_[k].Write(held_[k].data());
        WriteAudit(kHeld);
        return;
      case OnFault::kSubstitute:
        ++counts_.substituted;
        for (std::size_t k = 0; k < outputs_.size(); ++k) outputs_[k].Write(shadow_[k].data());
        WriteAudit(kSubstituted);
        return;
    }
  }

  void Finish() override {
    std::printf(
        "hardware proxy %s (%s, replaces %s, on_fault %s): frames %llu  ok %llu  missing %llu  garbled %llu  stale "
        "%llu  duplicate %llu  out_of_order %llu  held %llu  substituted %llu  differs %llu  round trip p50 %s  "
        "p99 %s  max %s  request %zu B\n",
        name_.c_str(), link_ ? link_->Describe().c_str() : "-", replaces_.c_str(), on_fault_name_.c_str(),
        U(counts_.frames), U(counts_.ok), U(counts_.missing), U(counts_.garbled), U(counts_.stale),
        U(counts_.duplicate), U(counts_.out_of_order), U(counts_.held), U(counts_.substituted), U(counts_.differs),
        fedkit::FormatDuration(round_trip_.Quantile(0.5)).c_str(),
        fedkit::FormatDuration(round_trip_.Quantile(0.99)).c_str(), fedkit::FormatDuration(round_trip_.max()).c_str(),
        request_.size());
    std::fflush(stdout);
    if (on_fault_ == OnFault::kSubstitute) model_->Finish();
  }

 private:
  static unsigned long long U(std::uint64_t v) { return static_cast<unsigned long long>(v); }

  void WriteAudit(Outcome outcome) {
    if (!audit_) return;
    audit_frame_.outcome = outcome;
    audit_->Write(audit_frame_);
  }

  // One message that was not what the frame needed (or, with no bytes, a reply that never came):
  // counted in the frame's audit, the first four kept whole up to 512 bytes.
  void AuditEvent(EventKind kind, const std::vector<std::uint8_t>& raw, std::uint32_t seq, std::int64_t instant) {
    const std::uint16_t n = audit_frame_.event_count;
    if (n < 0xFFFF) audit_frame_.event_count = static_cast<std::uint16_t>(n + 1);
    constexpr std::size_t kKept = sizeof(audit_frame_.events) / sizeof(audit_frame_.events[0]);
    if (n >= kKept) return;
    msg::HardwareLinkEvent& e = audit_frame_.events[n];
    e.kind = kind;
    e.wall_time_ns = WallNs();
    e.frame = seq;
    e.instant = instant;
    e.length = static_cast<std::uint32_t>(raw.size());
    e.raw_count = static_cast<std::uint16_t>(std::min(raw.size(), sizeof(e.raw)));
    std::memcpy(e.raw, raw.data(), e.raw_count);
  }

  std::vector<std::uint8_t> Encoded(std::size_t k, const void* plain) const {
    std::vector<std::uint8_t> out;
    outputs_[k].type().encode(plain, out);
    return out;
  }

  // The device's output k against the software core's, stamps aside: a device may leave its
  // stamps zero (avfed stamps what the proxy publishes), and the core's carry its own.
  bool SameAsSoftware(std::size_t k) const {
    std::vector<std::uint8_t> device = replies_[k], software = shadow_[k];
    *outputs_[k].type().header(device.data()) = msg::Stamp{};
    *outputs_[k].type().header(software.data()) = msg::Stamp{};
    return Encoded(k, device.data()) == Encoded(k, software.data());
  }

  // HELLO until the device answers with its ports, which must be exactly the replaced kind's.
  void Handshake() {
    Hello h;
    h.seed = scenario_.seed;
    h.name = name_;
    const auto& mp = model_->ports();
    for (const auto& in : mp.inputs()) h.inputs.push_back({in->topic, in->type->hash});
    for (const auto& out : mp.outputs()) h.outputs.push_back({out->topic, out->type->hash});
    h.tick_numerator = ticks_.tick().num;
    h.tick_denominator = ticks_.tick().den;
    h.period = period_ticks_;
    const std::vector<std::uint8_t> hello = Encode(Message{MessageKind::kHello, 0, 0, 0, EncodeHello(h)});
    const std::int64_t give_up = fedkit::MonotonicNs() + static_cast<std::int64_t>(start_timeout_ms_ * 1e6);
    std::vector<std::uint8_t> buf;
    std::string last_bad;
    while (fedkit::MonotonicNs() < give_up) {
      link_->Send(hello);
      const std::int64_t retry = std::min(give_up, fedkit::MonotonicNs() + 100'000'000);
      while (link_->Receive(buf, retry)) {
        std::string why;
        const auto m = Decode(buf.data(), buf.size(), &why);
        if (!m || m->kind != MessageKind::kHelloAck) {
          last_bad = m ? "an unexpected message" : why;
          continue;
        }
        const auto ack = DecodeHello(m->body, &why);
        if (!ack) throw std::runtime_error(Who() + ": malformed HELLO reply: " + why);
        CheckPorts("input", h.inputs, ack->inputs);
        CheckPorts("output", h.outputs, ack->outputs);
        return;
      }
    }
    std::string detail = link_->LastProblem();
    if (!last_bad.empty()) detail += (detail.empty() ? "" : "; ") + std::string("unusable replies: ") + last_bad;
    throw std::runtime_error(Who() + ": no answer from " + link_->Describe() + " within " +
                             std::to_string(static_cast<long>(start_timeout_ms_)) + " ms (start_timeout_ms)" +
                             (detail.empty() ? "" : " (" + detail + ")"));
  }

  std::string Who() const { return "hardware proxy '" + name_ + "' (replaces " + replaces_ + ")"; }

  void CheckPorts(const char* what, const std::vector<PortInfo>& mine, const std::vector<PortInfo>& device) const {
    auto list = [](const std::vector<PortInfo>& v) {
      std::string s;
      for (const auto& p : v) s += (s.empty() ? "" : ", ") + p.topic + " (" + fedkit::Hex(p.type_hash) + ")";
      return s.empty() ? std::string("none") : s;
    };
    bool same = mine.size() == device.size();
    for (std::size_t k = 0; same && k < mine.size(); ++k)
      same = mine[k].topic == device[k].topic && mine[k].type_hash == device[k].type_hash;
    if (!same)
      throw std::runtime_error(Who() + ": the device on " + link_->Describe() + " declares the " + what + "s " +
                               list(device) + " but kind '" + replaces_ + "' has " + list(mine));
  }

  void RunModel(clock::Instant t) {
    auto& ins = model_->ports().inputs();
    for (std::size_t i = 0; i < ins.size(); ++i) ins[i]->current = inputs_[i].Get();
    std::size_t k = 0;
    model_->Step(t, ticks_, period_ticks_, [&](fedkit::OutputSlot& slot, const std::vector<std::uint8_t>&) {
      shadow_[k] = slot.staged;
      ++k;
    });
  }

  // Reads replies until every output of frame `seq` has arrived (true) or something is wrong with
  // the frame or the deadline passes (false, `fault` says what). Replies to other frames are
  // counted and dropped.
  bool AwaitReplies(std::uint32_t seq, clock::Instant t, std::int64_t deadline, std::string& fault) {
    std::vector<bool> got(outputs_.size(), false);
    std::size_t have = 0, garbled = 0;
    std::vector<std::uint8_t> buf;
    std::string first_garble;
    while (have + garbled < outputs_.size() && link_->Receive(buf, deadline)) {
      std::string why;
      auto m = Decode(buf.data(), buf.size(), &why);
      if (m && m->kind != MessageKind::kOutput)
        why = "message kind " + std::to_string(static_cast<int>(m->kind));
      else if (m && m->topic >= outputs_.size())
        why = "output index " + std::to_string(m->topic);
      else if (m && m->sequence == seq && m->instant != t)
        why = "instant " + std::to_string(m->instant) + " for frame " + std::to_string(seq);
      else if (m && static_cast<std::int32_t>(m->sequence - seq) > 0)
        why = "frame " + std::to_string(m->sequence) + " not yet asked for";
      if (!why.empty()) {
        ++counts_.garbled;
        ++garbled;
        if (first_garble.empty()) first_garble = why;
        AuditEvent(kGarbled, buf, m ? m->sequence : seq, m ? m->instant : t);
        continue;
      }
      if (m->sequence != seq) {
        EventKind kind = kStale;
        if (m->sequence == last_seq_ && last_got_.size() > m->topic && last_got_[m->topic])
          kind = kDuplicate;
        else if (have_accepted_ && static_cast<std::int32_t>(m->sequence - highest_accepted_) < 0)
          kind = kOutOfOrder;
        ++(kind == kDuplicate ? counts_.duplicate : kind == kOutOfOrder ? counts_.out_of_order : counts_.stale);
        AuditEvent(kind, buf, m->sequence, m->instant);
        continue;
      }
      if (got[m->topic]) {
        ++counts_.duplicate;
        AuditEvent(kDuplicate, buf, m->sequence, m->instant);
        continue;
      }
      // The body must be exactly one sample of the port's type: decoding and encoding again gives
      // the same bytes.
      const fedkit::TypeOps& type = outputs_[m->topic].type();
      bool body_ok = !m->body.empty() && m->body.size() <= type.max_cdr_size;
      if (body_ok) {
        try {
          type.decode(m->body.data(), m->body.size(), replies_[m->topic].data());
          body_ok = Encoded(m->topic, replies_[m->topic].data()) == m->body;
        } catch (const std::exception&) {
          body_ok = false;
        }
      }
      if (!body_ok) {
        ++counts_.garbled;
        ++garbled;
        AuditEvent(kGarbled, buf, m->sequence, m->instant);
        if (first_garble.empty())
          first_garble = "output '" + outputs_[m->topic].topic() + "' body of " + std::to_string(m->body.size()) +
                         " bytes is not one " + type.name;
        continue;
      }
      got[m->topic] = true;
      ++have;
      if (!have_accepted_ || static_cast<std::int32_t>(seq - highest_accepted_) > 0) highest_accepted_ = seq;
      have_accepted_ = true;
    }
    last_seq_ = seq;
    last_got_ = got;
    if (have == outputs_.size()) return true;
    if (!first_garble.empty()) {
      fault = "malformed reply (" + first_garble + ")";
    } else {
      ++counts_.missing;
      AuditEvent(kMissing, {}, seq, t);
      std::string which;
      for (std::size_t k = 0; k < got.size(); ++k)
        if (!got[k]) which += (which.empty() ? "'" : ", '") + outputs_[k].topic() + "'";
      fault = "no reply for output " + which;
    }
    return false;
  }

  std::string name_;
  const fedkit::Scenario& scenario_;
  std::string replaces_, link_kind_, address_text_, device_, on_fault_name_;
  UdpAddress address_;
  int baud_ = 115200;
  double timeout_ms_, start_timeout_ms_;
  OnFault on_fault_ = OnFault::kAbort;
  clock::TickBase ticks_ = clock::TickBase::FromTick({1, 1});
  std::int64_t period_ticks_ = 1;
  fedkit::FederateSpec model_spec_;
  std::unique_ptr<fedkit::FederateInstance> model_;
  std::vector<fedkit::RawInput> inputs_;
  std::vector<fedkit::RawOutput> outputs_;
  std::unique_ptr<Link> link_;
  std::vector<std::vector<std::uint8_t>> replies_, held_, shadow_;
  bool have_held_ = false;
  std::uint32_t sequence_ = 0, last_seq_ = 0xFFFFFFFFu, highest_accepted_ = 0;
  bool have_accepted_ = false;
  std::vector<bool> last_got_;
  Counts counts_;
  fedkit::DurationHistogram round_trip_;
  std::vector<std::uint8_t> request_;  // the last frame's inputs, headers included
  std::optional<fedkit::Output<msg::HardwareLinkFrame>> audit_;
  msg::HardwareLinkFrame audit_frame_{};
};

}  // namespace

AVFED_REGISTER_FEDERATE(HardwareProxy, "hardware");
AVFED_REGISTER_AUDIT_TYPE(msg::HardwareLinkFrame);

}  // namespace avfed::hardware
