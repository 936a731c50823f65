// Advances a federate through its granted instants: who computes on which thread. Exactly one
// thread advances at a time; middleware callbacks take samples and wake the federate's own thread
// (or, per [run] callback_stepping, compute themselves); the federate's thread loops in Loop().
#pragma once
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "avfed/fedkit/core.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/transport.hpp"
#include "input_cache.hpp"
#include "protocol_client.hpp"

namespace avfed::fedkit {

// One DDS writer of an output: its full stream, or a decimated copy for slower readers.
struct OutputPort {
  OutputSlot* slot;
  std::unique_ptr<Writer> writer;
  int peer_count = 0;             // from the master's accept
  std::int64_t stream_period = 0;  // 0: the full stream; else the copy's readers' period (ticks)
};

class Stepper {
 public:
  struct Settings {
    std::string name;
    double step_timeout_s;
    bool observer;              // polls its inputs every observer_poll_ms instead of waiting for callbacks
    CallbackStepping callback_stepping;  // [run] callback_stepping: which callbacks compute and publish
    bool skip_overdue = false;           // real time with [realtime] overrun = "skip"
    // kShared: asked in each callback whether its thread may publish (Transport::CallbackThreadMayPublish).
    std::function<bool()> callback_thread_may_publish = [] { return false; };
    int observer_poll_ms = protocol::kObserverBatchPollMs;  // protocol::ObserverPollMs(the real-time factor)
  };
  Stepper(Settings settings, const AcceptPlan& plan, FederateInstance& instance, ProtocolClient& client,
          InputCache& inputs, std::vector<OutputPort>& outputs, Wake& wake);

  bool running() const { return running_; }
  // Advances as far as possible on the calling thread: the federate's own (may_step) or a
  // middleware callback (may compute only with callback stepping).
  void Pump(bool may_step, bool in_callback = false);
  // A middleware data or control callback: takes samples, and computes where callback stepping
  // allows it.
  void OnData() {
    const CallbackStepping mode = settings_.callback_stepping;
    Pump(mode == CallbackStepping::kAlways ||
             (mode == CallbackStepping::kShared && settings_.callback_thread_may_publish()),
         true);
  }
  // Instants computed (or, skipping, repeated) by a middleware callback rather than the federate's thread.
  std::int64_t callback_steps() const { return callback_steps_; }
  // Steps until the master's stop has arrived after the last instant; throws the first error.
  void Loop();
  // No thread advances after this returns (or a warning on stderr says one still did).
  void Close();


 private:
  enum class Progress { kBlocked, kReady, kFinished };
  Progress Advance(bool may_step);
  void WaitNotBusy();
  void TimedStep(Instant t);  // steps the core and records its computing time for the next report

  const Settings settings_;
  const AcceptPlan& plan_;
  FederateInstance& instance_;
  ProtocolClient& client_;
  InputCache& inputs_;
  std::vector<OutputPort>& outputs_;
  Wake& wake_;
  const FederateInstance::Publish publish_;

  Instant next_ = 0;
  std::chrono::steady_clock::time_point blocked_since_ = std::chrono::steady_clock::now();
  std::string waiting_on_;
  std::atomic<bool> running_{false}, closing_{false}, busy_{false}, pending_{false}, finished_{false}, failed_{false};
  std::atomic<bool> sweep_{true};
  bool advancing_in_callback_ = false;  // set by the one thread that advances (busy_)
  std::atomic<std::int64_t> callback_steps_{0};
  std::exception_ptr error_;  // guarded by wake_.mu
};

}  // namespace avfed::fedkit
