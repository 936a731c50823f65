#include "avfed/hardware/emulator.hpp"

#include <time.h>

#include <cstdio>

#include <map>
#include <set>
#include <memory>
#include <stdexcept>

#include "avfed/fedkit/core.hpp"
#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/realtime.hpp"
#include "avfed/hardware/wire.hpp"

namespace avfed::hardware {

namespace {

bool Every(int n, std::uint32_t frame) { return n > 0 && (frame + 1) % static_cast<std::uint32_t>(n) == 0; }

class Device {
 public:
  Device(Link& link, const EmulatorOptions& o)
      : link_(link), opt_(o), scenario_(fedkit::LoadScenario(o.scenario_file)) {
    const fedkit::FederateSpec* spec = scenario_.Find(o.name);
    if (!spec) throw std::runtime_error(scenario_.file + ": no federate named '" + o.name + "' in [federates]");
    spec_ = *spec;
    // A hardware proxy's table names the kind the device is and its `model` config; any other
    // federate is hosted as it is.
    if (spec->kind == "hardware") {
      spec_.kind = spec->config->String("replaces");
      spec_.config = std::make_shared<fedkit::Config>(spec->config->Table("model"));
      for (const auto& k : spec->config->Keys()) spec->config->Claim(k);
    }
    if (!o.kind.empty()) {  // another kind: its own defaults (the scenario's config is for the other one)
      spec_.kind = o.kind;
      spec_.config = std::make_shared<fedkit::Config>(scenario_.file, "", scenario_.root, nullptr);
    }
  }

  EmulatorCounts Serve() {
    std::vector<std::uint8_t> buf;
    std::int64_t last_request = fedkit::MonotonicNs();
    while (!(opt_.stop && opt_.stop->load())) {
      if (!link_.Receive(buf, fedkit::MonotonicNs() + 100'000'000)) {
        if (opt_.idle_exit_s > 0 && counts_.hellos > 0 &&
            fedkit::MonotonicNs() - last_request > static_cast<std::int64_t>(opt_.idle_exit_s * 1e9))
          break;
        continue;
      }
      last_request = fedkit::MonotonicNs();
      received_ns_ = last_request;
      std::string why;
      const auto m = Decode(buf.data(), buf.size(), &why);
      if (!m) {
        ++counts_.bad_requests;
        log::Warning("avfed-hwemu", "dropped a malformed request: " + why);
        continue;
      }
      if (m->kind == MessageKind::kHello)
        OnHello(*m);
      else if (m->kind == MessageKind::kInput && instance_)
        OnInput(*m);
      else
        ++counts_.bad_requests;
    }
    return counts_;
  }

 private:
  void OnHello(const Message& m) {
    std::string why;
    const auto h = DecodeHello(m.body, &why);
    if (!h) {
      ++counts_.bad_requests;
      log::Warning("avfed-hwemu", "malformed HELLO: " + why);
      return;
    }
    ++counts_.hellos;
    // A HELLO repeated while the first reply travels must not reset a core that has started.
    if (!instance_ || sequence_started_) {
      scenario_.seed = h->seed;
      instance_ = std::make_unique<fedkit::FederateInstance>(scenario_, spec_, fedkit::Registry::Global());
      instance_->Start();
      ticks_ = clock::TickBase::FromTick(clock::Rational::Make(h->tick_numerator, h->tick_denominator));
      period_ = h->period;
      pending_.clear();
      held_back_.clear();
      sequence_started_ = false;
    }
    Hello ack = *h;
    ack.inputs.clear();
    ack.outputs.clear();
    for (const auto& in : instance_->ports().inputs()) ack.inputs.push_back({in->topic, in->type->hash});
    for (const auto& out : instance_->ports().outputs()) ack.outputs.push_back({out->topic, out->type->hash});
    link_.Send(Encode(Message{MessageKind::kHelloAck, 0, 0, 0, EncodeHello(ack)}));
  }

  void OnInput(const Message& m) {
    auto& ins = instance_->ports().inputs();
    if (m.topic >= ins.size()) {
      ++counts_.bad_requests;
      return;
    }
    sequence_started_ = true;
    auto& frame = pending_[m.sequence];
    frame.instant = m.instant;
    if (frame.bodies.empty()) frame.bodies.resize(ins.size());
    frame.bodies[m.topic] = m.body;
    frame.have.insert(m.topic);
    if (frame.have.size() < ins.size()) return;
    Frame f = std::move(frame);
    pending_.erase(pending_.begin(), pending_.upper_bound(m.sequence));  // older incomplete frames are gone
    Compute(m.sequence, f);
  }

  struct Frame {
    std::int64_t instant = 0;
    std::vector<std::vector<std::uint8_t>> bodies;
    std::set<std::uint16_t> have;
  };

  void Compute(std::uint32_t seq, const Frame& f) {
    ++counts_.frames;
    auto& ins = instance_->ports().inputs();
    scratch_.resize(ins.size());
    for (std::size_t i = 0; i < ins.size(); ++i) {
      ins[i]->current = nullptr;
      if (f.bodies[i].empty()) continue;
      scratch_[i].resize(ins[i]->type->size);
      ins[i]->type->decode(f.bodies[i].data(), f.bodies[i].size(), scratch_[i].data());
      ins[i]->current = scratch_[i].data();
    }
    std::vector<std::vector<std::uint8_t>> replies;
    std::uint16_t k = 0;
    instance_->Step(f.instant, ticks_, period_, [&](fedkit::OutputSlot&, const std::vector<std::uint8_t>& cdr) {
      replies.push_back(Encode(Message{MessageKind::kOutput, k++, seq, f.instant, cdr}));
    });
    const Faults& fx = opt_.faults;
    if (fx.silent_after_s >= 0 && ticks_.Seconds(f.instant) >= fx.silent_after_s) {
      // The first unanswered request's arrival on CLOCK_MONOTONIC (system-wide): what a test
      // measures the proxy's reaction from.
      if (counts_.silent == 0) {
        std::printf("avfed-hwemu: silent from frame %u (instant %lld) at monotonic %lld ns\n", seq,
                    static_cast<long long>(f.instant), static_cast<long long>(received_ns_));
        std::fflush(stdout);
      }
      ++counts_.silent;
      return;
    }
    if (Every(fx.drop_every, seq)) {
      ++counts_.dropped;
      return;
    }
    if (Every(fx.garble_every, seq) && !replies.empty()) {
      ++counts_.garbled;
      replies[0].back() ^= 0x5A;
    }
    std::int64_t delayed_ns = 0;
    if (fx.delay_ms > 0 && (fx.delay_every == 0 || Every(fx.delay_every, seq))) {
      ++counts_.delayed;
      const std::int64_t before = fedkit::MonotonicNs();
      timespec ts{fx.delay_ms / 1000, static_cast<long>(fx.delay_ms % 1000) * 1'000'000};
      nanosleep(&ts, nullptr);
      delayed_ns = fedkit::MonotonicNs() - before;
    }
    if (Every(fx.reorder_every, seq)) {
      ++counts_.reordered;
      held_back_ = std::move(replies);
      return;
    }
    const int copies = Every(fx.duplicate_every, seq) ? 2 : 1;
    if (copies == 2) ++counts_.duplicated;
    // The frame's outputs back to back in one write (one datagram), a held-back frame after them.
    std::vector<std::uint8_t> out;
    for (int c = 0; c < copies; ++c)
      for (const auto& r : replies) out.insert(out.end(), r.begin(), r.end());
    for (const auto& r : held_back_) out.insert(out.end(), r.begin(), r.end());
    link_.Send(out);
    counts_.service.Add(fedkit::MonotonicNs() - received_ns_ - delayed_ns);
    ++counts_.replied;
    held_back_.clear();
  }

  Link& link_;
  const EmulatorOptions& opt_;
  fedkit::Scenario scenario_;
  fedkit::FederateSpec spec_;
  std::unique_ptr<fedkit::FederateInstance> instance_;
  clock::TickBase ticks_ = clock::TickBase::FromTick({1, 1});
  std::int64_t period_ = 1;
  bool sequence_started_ = false;
  std::map<std::uint32_t, Frame> pending_;
  std::vector<std::vector<std::uint8_t>> held_back_;
  std::vector<std::vector<std::uint8_t>> scratch_;
  std::int64_t received_ns_ = 0;  // when the last request message was read
  EmulatorCounts counts_;
};

}  // namespace

EmulatorCounts RunEmulator(Link& link, const EmulatorOptions& options) {
  Device d(link, options);
  return d.Serve();
}

std::string Describe(const EmulatorCounts& c) {
  auto n = [](std::uint64_t v) { return std::to_string(v); };
  return "hellos " + n(c.hellos) + "  frames " + n(c.frames) + "  replied " + n(c.replied) + "  dropped " +
         n(c.dropped) + "  garbled " + n(c.garbled) + "  duplicated " + n(c.duplicated) + "  reordered " +
         n(c.reordered) + "  delayed " + n(c.delayed) + "  silent " + n(c.silent) + "  bad requests " +
         n(c.bad_requests) + "  service p50 " + fedkit::FormatDuration(c.service.Quantile(0.5)) + "  p99 " +
         fedkit::FormatDuration(c.service.Quantile(0.99));
}

}  // namespace avfed::hardware
