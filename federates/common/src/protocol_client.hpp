// The federate's side of the clock protocol (docs/time-protocol.md): its protocol endpoints, the
// join (and an observer's topic catalog), the master's accept, grants, stop and abort, its own
// heartbeats and the master's liveness. It knows nothing of cores or data topics.
#pragma once
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "avfed/clock.hpp"
#include "avfed/fedkit/core.hpp"
#include "avfed/fedkit/runner.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

class FederateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Wakes the federate's main thread: shared by the protocol client and the stepper.
struct Wake {
  std::mutex mu;
  std::condition_variable cv;
  bool activity = false;  // before the run: a protocol message may be available
  bool step = false;      // during the run: the next instant can be computed, or the run ended

  void RaiseActivity() { Raise(activity); }
  void RaiseStep() { Raise(step); }

 private:
  void Raise(bool& flag) {
    {
      std::lock_guard l(mu);
      flag = true;
    }
    cv.notify_one();
  }
};

// A port as the federate declares it in its join.
struct DeclaredPort {
  std::string topic;
  const TypeOps* type;
  msg::PortDirection direction;
  Timing timing;
};

// The master's ACCEPT: the run's tick and end, this federate's period and per port what it needs.
struct AcceptPlan {
  struct Port {
    std::string topic;
    msg::PortDirection direction;
    std::int64_t producer_period;  // inputs: ticks; 0 = no active producer
    int peer_count;                // writers (input) or readers (output) expected to match
    std::int64_t stream_period;    // 0: the full stream; else its decimated copy for readers of this period
    bool iceoryx_tap = false;      // an input read from the producer's iceoryx publisher (EndpointQos::iceoryx_tap)
  };
  clock::TickBase ticks = clock::TickBase::FromTick({1, 1});
  std::int64_t period = 1;
  Instant end = 0;
  std::int64_t report_every = 1;
  std::vector<Port> ports;
};

class ProtocolClient {
 public:
  ProtocolClient(const Scenario& scenario, const FederateOptions& options, const FederateSpec& spec, bool observer,
                 Wake& wake);
  ~ProtocolClient();

  // Starts the heartbeat thread, idle until the first join. Linux nice is per thread and
  // inherited: started before an observer lowers its own priority, it keeps the original nice.
  void StartHeartbeatThread();
  // Creates the protocol endpoints. `on_activity` runs on middleware threads whenever a control
  // message, a master beat or (observers) a catalog may be available.
  void Open(Transport& transport, const std::function<void()>& on_activity);
  // Waits until the master's protocol endpoints match ours (join_timeout).
  void AwaitMaster();
  // Observers: joins without ports, then waits for the master's catalog of the run's topics.
  std::vector<PublishedTopic> AwaitTopics();
  // Declares the ports; starts the heartbeats.
  void Join(const std::vector<DeclaredPort>& ports);
  AcceptPlan AwaitAccept();

  // The source of the digest and sample count in progress reports (null: none yet).
  void SetInstance(const FederateInstance* instance) { instance_ = instance; }

  // During the run, on whichever thread advances the federate: takes the control messages the
  // callbacks flagged (all of them when `all`). Throws on an abort.
  void DrainControl(bool all);
  Instant granted() const { return granted_; }
  bool stop_received() const { return stop_received_; }
  std::uint64_t run_digest() const { return run_digest_; }  // with the stop
  bool master_lost() const { return master_lost_; }
  // Takes the master's beats (the heartbeat thread does so too): for waits outside the run.
  void PollBeats() { DrainBeats(); }
  // How long the master may be silent once the run has started.
  double MasterLimitS() const;

  void SendReady();
  void SendDone(Instant completed);
  void SendStopped(Instant completed, long long peak_rss_kib);
  void SetCompleted(Instant t) { completed_ = t; }
  Instant completed() const { return completed_; }
  void SetWaitingFor(Instant t) { waiting_for_ = t; }
  // Real time: the wall time of the last Step (reported with the next DONE; -1 = the instant was
  // skipped, not computed), and one more frame skipped under the `skip` overrun policy.
  void SetStepNs(long long ns) { step_ns_ = ns; }
  void CountSkipped() { ++skipped_; }
  long long skipped() const { return skipped_; }
  // Tells the master this federate failed, unless it cannot hear or already knows.
  void ReportFailure(const std::string& what);

  // The step watchdog: the heartbeat thread (which keeps running while a step spins) ends the
  // run, and this process, once one Step has computed for longer than the budget.
  void SetStepBudget(double seconds);
  void BeginStep(Instant t);
  void EndStep() { step_began_ns_ = 0; }

  // Stops the heartbeats and deletes the endpoints (before the transport that owns them).
  void Close();

 private:
  bool ForMe(const BoundedString<31>& run_id, const BoundedString<63>& target, std::int32_t target_pid,
             const BoundedString<63>& target_host) const;
  // ACCEPT, GRANT, STOP, ABORT, REJECT before the run: an early grant or stop is kept, an abort
  // or reject throws, an accept is parked for AwaitAccept.
  void HandlePreRunControl(const msg::Control& c);
  void DrainPreRun();
  void CheckControl(const msg::Control& c) const;
  void SendJoin(const std::vector<DeclaredPort>& ports, bool awaiting_topics);
  void SendProgress(msg::ProgressKind kind, Instant completed, const std::string& message, long long peak_rss_kib = 0);
  void HeartbeatLoop();
  void CheckStepWatchdog();
  void WaitForActivity(int ms);
  void DrainBeats();
  // Any message of this run from the master proves it alive, as its beats do.
  void NoteMasterAlive();

  const Scenario& scenario_;
  const FederateOptions& opt_;
  const FederateSpec& spec_;
  const bool observer_;
  Wake& wake_;
  const std::string host_;
  std::string vendor_;
  bool iceoryx_ = false;  // the transport's data endpoints go through iceoryx (the Join says so)

  std::unique_ptr<Writer> join_w_, progress_w_;
  std::unique_ptr<Reader> control_r_, beat_r_, topics_r_;
  std::atomic<const FederateInstance*> instance_{nullptr};
  std::optional<AcceptPlan> accept_;
  std::vector<std::optional<AcceptPlan::Port>> accept_parts_;  // an accept in several messages

  Instant granted_ = -1;
  bool stop_received_ = false;
  std::uint64_t run_digest_ = 0;
  std::atomic<Instant> completed_{-1};
  std::atomic<Instant> waiting_for_{-1};
  std::atomic<long long> step_ns_{-1}, skipped_{0};
  std::atomic<bool> control_dirty_{true}, aborted_by_master_{false}, ready_sent_{false};
  // DrainControl's buffer: a Control is 3.5 KiB, and DrainControl runs at every delivery.
  std::unique_ptr<msg::Control> control_scratch_ = std::make_unique<msg::Control>();
  std::atomic<bool> first_grant_seen_{false};  // the run has started for this federate
  std::atomic<double> step_budget_s_{0};         // 0: no watchdog
  std::atomic<long long> step_began_ns_{0};      // steady clock; 0: not inside a step
  std::atomic<Instant> step_instant_{-1};

  std::mutex beat_mu_;
  std::chrono::steady_clock::time_point last_master_beat_ = std::chrono::steady_clock::now();
  std::atomic<bool> master_lost_{false}, stop_heartbeat_{false}, heartbeat_go_{false};
  std::thread heartbeat_;
  std::mutex send_mu_;
};

}  // namespace avfed::fedkit
