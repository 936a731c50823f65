// Real-time support shared by the master, the federates and the hardware proxy: a monotonic
// nanosecond clock with absolute sleeps, a fixed-size duration histogram (constant memory however
// long the run), and the optional SCHED_FIFO / mlockall settings of [realtime] (docs/realtime.md).
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "avfed/fedkit/scenario.hpp"

namespace avfed::fedkit {

// CLOCK_MONOTONIC in nanoseconds.
std::int64_t MonotonicNs();
// Sleeps until CLOCK_MONOTONIC reaches `due_ns` (clock_nanosleep with TIMER_ABSTIME, restarted
// after a signal): an absolute wake-up does not accumulate the drift of relative sleeps.
void SleepUntilNs(std::int64_t due_ns);

// Durations in nanoseconds in log-linear buckets: values below 16 ns exactly, above that 16
// buckets per power of two (a quantile is at most 1/16 = 6.25 % above the true value; the maximum
// is exact). 960 counters: the same memory for a 10-second and a 10-hour run.
class DurationHistogram {
 public:
  void Add(std::int64_t ns);
  std::uint64_t count() const { return count_; }
  std::int64_t max() const { return max_; }
  // The upper bound of the bucket that holds the q-quantile (0 < q <= 1), never above max(); 0
  // when empty.
  std::int64_t Quantile(double q) const;

 private:
  static constexpr int kSub = 16;
  static constexpr int kBuckets = 60 * kSub;
  static int Index(std::int64_t ns);
  static std::int64_t UpperBound(int index);
  std::array<std::uint64_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
};

// "12.3 us", "1.204 ms": a duration for the summary lines.
std::string FormatDuration(std::int64_t ns);

// Applies [realtime] priority (SCHED_FIFO for the calling thread) and lock_memory (mlockall for the
// process). When the system refuses (no CAP_SYS_NICE / RLIMIT_RTPRIO or RLIMIT_MEMLOCK), prints one
// warning line naming `who` and carries on at normal priority: a run must not fail for lack of
// privileges.
void ApplyRealtimeSettings(const std::string& who, const RealtimeSettings& settings, bool lock_memory_here);

// A batch run (not paced to the wall clock) is a chain of hand-overs between processes where
// throughput counts, not the latency of one wake-up (docs/time-protocol.md, "Scheduling of batch
// runs"): SCHED_BATCH for the calling thread and every thread it starts afterwards. A woken
// SCHED_BATCH task never preempts the running one, so a producer writing several topics finishes
// its frame before the readers it woke, one per sample, take the CPU. Needs no privilege and keeps
// the nice value. If refused: one warning naming `who`, and the run goes on.
void ApplyBatchScheduling(const std::string& who);

// A PM QoS request for zero CPU wake-up latency, held while the object lives: with
// /dev/cpu_dma_latency at 0 the kernel's idle loop polls instead of halting the CPU, so a federate
// woken on an idle CPU runs at once (on a VM a halted vCPU first needs an interrupt through the
// hypervisor). Idle CPUs then spin for the run's duration: [run] idle_poll says when avfed run
// asks (docs/time-protocol.md, "Idle CPUs"). Closing the device withdraws the request, also when
// the process dies.
class IdlePollRequest {
 public:
  // nullptr, with the reason in `why`, if the device cannot be opened for writing (by default only
  // root may) or refuses the value.
  static std::unique_ptr<IdlePollRequest> Acquire(std::string& why);
  ~IdlePollRequest();
  IdlePollRequest(const IdlePollRequest&) = delete;
  IdlePollRequest& operator=(const IdlePollRequest&) = delete;

 private:
  explicit IdlePollRequest(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace avfed::fedkit
