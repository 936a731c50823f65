#include "stepper.hpp"

#include <cstdio>
#include <mutex>
#include <thread>

#include "avfed/clock/schedule.hpp"
#include "avfed/fedkit/protocol.hpp"

namespace avfed::fedkit {

using Clock = std::chrono::steady_clock;

Stepper::Stepper(Settings settings, const AcceptPlan& plan, FederateInstance& instance, ProtocolClient& client,
                 InputCache& inputs, std::vector<OutputPort>& outputs, Wake& wake)
    : settings_(std::move(settings)),
      plan_(plan),
      instance_(instance),
      client_(client),
      inputs_(inputs),
      outputs_(outputs),
      wake_(wake),
      publish_([this](OutputSlot& slot, const std::vector<std::uint8_t>&) {
        // The core has computed: the step watchdog stops here. A write that waits is the
        // middleware's flow control (a slow or cut-off reader), not a stuck step.
        client_.EndStep();
        const Instant t = slot.type->header(slot.staged.data())->instant;
        for (auto& o : outputs_)
          if (o.slot == &slot &&
              (o.stream_period == 0 || clock::Schedule::DecimatedStreamCarries(t, plan_.period, o.stream_period)))
            o.writer->Write(slot.staged.data());
      }) {}

// Computes every instant that is granted and whose inputs are present; returns kFinished once the
// master's stop has arrived after the last instant. With may_step false (a middleware callback)
// only takes samples and says whether the next instant could be computed: writing from a receive
// thread could wait for acknowledgments that only that thread would process (Cyclone's
// writer-history watermarks), so only the federate's own thread computes and publishes.
Stepper::Progress Stepper::Advance(bool may_step) {
  const bool all = sweep_.exchange(false);
  client_.DrainControl(all);
  inputs_.Take(all);
  for (;;) {
    client_.DrainControl(false);
    inputs_.Take(false);
    if (client_.master_lost())
      throw FederateError("lost the master (no heartbeat for " + std::to_string(client_.MasterLimitS()) +
                          " s) while at instant " + std::to_string(next_));
    const Instant granted = client_.granted();
    if (next_ > plan_.end) {
      if (client_.stop_received()) return Progress::kFinished;
      waiting_on_ = "the master's stop";
    } else if (next_ > granted) {
      waiting_on_ = "a grant beyond instant " + std::to_string(granted);
      client_.SetWaitingFor(next_);
    } else if (settings_.skip_overdue && granted >= next_ + plan_.period && instance_.steps() > 0) {
      // Real time, `skip`: this frame's own next release has come already, so the frame is
      // overdue: drop its computation and republish the last outputs under its stamp (the first
      // frame has nothing to repeat and is computed).
      if (!may_step) return Progress::kReady;
      const Instant t = next_;
      client_.SetWaitingFor(-1);
      instance_.Repeat(t, publish_);
      if (advancing_in_callback_) ++callback_steps_;
      client_.SetStepNs(-1);
      client_.CountSkipped();
      client_.SetCompleted(t);
      next_ = t + plan_.period;
      client_.SendDone(t);
      blocked_since_ = Clock::now();
      continue;
    } else if (inputs_.Resolve(next_)) {
      if (!may_step) return Progress::kReady;
      const Instant t = next_;
      client_.SetWaitingFor(-1);
      TimedStep(t);
      if (advancing_in_callback_) ++callback_steps_;
      client_.SetCompleted(t);
      next_ = t + plan_.period;
      if (next_ > plan_.end || next_ / plan_.report_every != t / plan_.report_every || next_ > granted)
        client_.SendDone(t);
      blocked_since_ = Clock::now();
      continue;
    } else {
      client_.SetWaitingFor(next_);
      waiting_on_.clear();  // an input: named only if the wait times out
    }
    if (protocol::Since(blocked_since_) > settings_.step_timeout_s) {
      if (waiting_on_.empty()) waiting_on_ = inputs_.Missing();
      throw FederateError("federate '" + settings_.name + "' waited " + std::to_string(settings_.step_timeout_s) +
                          " s for " + waiting_on_ + " (next instant " + std::to_string(next_) + ")");
    }
    return Progress::kBlocked;
  }
}

void Stepper::TimedStep(Instant t) {
  // The watchdog times the core's computation (up to its first published output; also when the
  // step throws).
  struct Watch {
    ProtocolClient& client;
    ~Watch() { client.EndStep(); }
  } watch{client_};
  client_.BeginStep(t);
  instance_.Step(t, plan_.ticks, plan_.period, publish_);
  client_.SetStepNs(instance_.last_step_ns());
}

// Exactly one thread advances the federate at a time; a call that finds another one busy leaves
// a note so the busy one goes round again. Callbacks that may not step take samples and wake the
// federate's thread once the next instant can be computed: one wake-up per instant, not one per
// sample.
void Stepper::Pump(bool may_step, bool in_callback) {
  if (!running_ || closing_) return;
  pending_ = true;
  bool ready = false;
  while (pending_.load()) {
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true)) return;
    while (pending_.exchange(false) && !closing_) {
      try {
        if (!finished_ && !failed_) {
          advancing_in_callback_ = in_callback;
          const Progress p = Advance(may_step);
          if (p == Progress::kFinished) finished_ = true;
          ready = p == Progress::kReady;
        }
      } catch (...) {
        std::lock_guard l(wake_.mu);
        if (!error_) error_ = std::current_exception();
        failed_ = true;
      }
    }
    busy_ = false;
  }
  if (ready || finished_ || failed_) wake_.RaiseStep();
}

void Stepper::Loop() {
  blocked_since_ = Clock::now();
  running_ = true;
  auto last_sweep = Clock::now();
  const auto wait = std::chrono::milliseconds(settings_.observer ? settings_.observer_poll_ms : 20);
  for (;;) {
    if (settings_.observer || protocol::Since(last_sweep) > 0.02) {
      sweep_ = true;  // a periodic full sweep: no notification can be lost for long
      last_sweep = Clock::now();
    }
    Pump(true);
    {
      std::unique_lock l(wake_.mu);
      wake_.cv.wait_for(l, wait, [&] { return wake_.step || finished_.load() || error_ || client_.master_lost(); });
      wake_.step = false;
      if (error_) {
        l.unlock();
        Close();
        std::rethrow_exception(error_);
      }
    }
    if (finished_) break;
  }
  Close();
}

void Stepper::Close() {
  closing_ = true;
  WaitNotBusy();
}

// A callback still inside Advance after a second (a model step that does not return) would race
// with teardown: say so instead of carrying on as if it had finished.
void Stepper::WaitNotBusy() {
  constexpr double kLimitS = 1.0;
  const auto start = Clock::now();
  while (busy_.load()) {
    if (protocol::Since(start) > kLimitS) {
      std::fprintf(
          stderr,
          "avfed federate '%s': warning: a middleware callback was still stepping the federate %.1f s after the "
          "stop; tearing down regardless\n",
          settings_.name.c_str(), kLimitS);
      return;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

}  // namespace avfed::fedkit
