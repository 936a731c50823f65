// Topic names, QoS and small helpers of the clock protocol (docs/time-protocol.md).
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>

#include "avfed/clock.hpp"
#include "avfed/clock/rational.hpp"
#include "avfed/clock/ticks.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit::protocol {

inline constexpr int kVersion = 5;
inline constexpr const char* kJoinTopic = "avfed_join";
inline constexpr const char* kControlTopic = "avfed_control";
inline constexpr const char* kProgressTopic = "avfed_progress";
inline constexpr const char* kMasterBeatTopic = "avfed_master_beat";
inline constexpr const char* kTopicsTopic = "avfed_topics";  // TopicCatalog, master -> observers

inline EndpointQos Durable() { return {true, true, 1}; }
inline EndpointQos Stream() { return {false, true, 1}; }
// A lockstep data topic: Stream, with the writer's bound on samples ahead of any reader's take
// (EndpointQos::lead_bound; a reader passes 1).
inline EndpointQos DataStream(int lead_bound) { return {false, true, 1, lead_bound}; }
// The stamp of the opening sample a federate writes on each output before the run: a reader drops
// it with every sample stamped before the instants it needs (docs/time-protocol.md, "Opening the
// data streams").
inline constexpr avfed::clock::Instant kOpeningInstant = -1;
inline EndpointQos Latest() { return {false, false, 1}; }
// Transient-local keep-last 1: a late joiner gets the latest sample only (the master's grants).
inline EndpointQos LatestDurable() { return {true, false, 1}; }

// Grant windows the master keeps in flight past the slowest federate that others read; sinks may
// lag further, by SinkLagWindows.
inline constexpr int kWindowsInFlight = 2;
// iceoryx (Cyclone's shared memory) hands each reader its samples through a queue this long.
inline constexpr int kSharedMemoryQueueSamples = 256;
// Whether a data writer whose grants bound its lead to `lead_bound` samples (SamplesAheadBound)
// publishes through iceoryx: its lead must fit the readers' queues. The Cyclone transport decides
// its writers' QoS by it, the master its observers' iceoryx taps.
inline bool FitsSharedMemoryQueues(int lead_bound) {
  return lead_bound > 0 && lead_bound <= kSharedMemoryQueueSamples;
}
// Seconds of logical time a sink (a federate nobody reads: the recorder, a printer) may lag the
// others in a batch run: the longest lag at which the fastest federate's samples ahead
// (SamplesAheadBound) still fit iceoryx's queues, in whole milliseconds and one below the limit
// (so that rounding never tips a writer over it), and at least one second. A sink allowed one
// second only fell that far behind a fast federation (1.3 ms of wall time at 30,000 frames/s) at
// every second of logical time, and the run waited for it each time.
inline double SinkLagSeconds(double fastest_rate, double lookahead_s) {
  if (!(fastest_rate > 0)) return 1.0;  // no active federate
  const double w = std::max(lookahead_s, 1.0 / fastest_rate);
  const double fits_ms = std::floor(((kSharedMemoryQueueSamples - 2) / fastest_rate - w) * 1000.0) - 1.0;
  return std::max(1.0, fits_ms / 1000.0);
}
// Windows a sink may lag: SinkLagSeconds rounded up to whole windows, at least kWindowsInFlight.
inline std::int64_t SinkLagWindows(std::int64_t ticks_per_second, std::int64_t window_ticks, double sink_lag_s) {
  const auto lag_ticks = static_cast<std::int64_t>(std::ceil(sink_lag_s * static_cast<double>(ticks_per_second)));
  return std::max<std::int64_t>(kWindowsInFlight, (lag_ticks + window_ticks - 1) / window_ticks);
}
// How often an observer (a sink: the recorder, the printout) polls its inputs, in milliseconds of
// wall time. In batch every 2 ms, to keep up with thousands of frames a second; in real time,
// samples come at the wall-clock rate, so every 50 ms of logical time over the real-time factor,
// 2 to 20 ms: within a twentieth of the second of logical time a sink may lag (SinkLagWindows), so
// its polling never holds the grants, with a tenth of the batch wake-ups at factor 1.
inline constexpr int kObserverBatchPollMs = 2;
inline int ObserverPollMs(double realtime_factor) {
  if (realtime_factor <= 0) return kObserverBatchPollMs;
  return std::clamp(static_cast<int>(50.0 / realtime_factor), kObserverBatchPollMs, 20);
}
// The most samples a federate at `rate` can have written beyond what any reader has taken, as the
// grants above bound it: its writes stop at the granted horizon, at most SinkLagWindows windows
// past the last window every reader completed, plus the previous-instant sample at the boundary.
// A window is `lookahead` floored to whole ticks, at least one tick, and a tick is at most one
// period, so a window w <= max(lookahead, period) and the lag <= max(2 w, sink_lag_s + w).
inline int SamplesAheadBound(const avfed::clock::Rational& rate, const avfed::clock::Rational& lookahead,
                             double sink_lag_s) {
  const double r = rate.ToDouble();
  const double w = std::max(lookahead.ToDouble(), 1.0 / r);
  const double bound = std::ceil(r * std::max(2.0 * w, sink_lag_s + w)) + 2.0;
  return bound > 1e9 ? 1'000'000'000 : static_cast<int>(bound);
}

inline std::string Partition(const std::string& run_id) { return "avfed." + run_id; }

// The DDS topic of `topic`'s decimated copy for readers every `reader_period` ticks
// (clock::DecimatedStream; PortPlan::stream_period). '/' is the one character a DDS topic name
// may hold that avfed's declared topics may not.
inline std::string DecimatedTopic(const std::string& topic, std::int64_t reader_period) {
  return topic + "/every" + std::to_string(reader_period);
}

// A Join's scenario_hash: the scenario file's hash mixed with the run's seed (times the 64-bit
// golden ratio), so a federate started with another seed is refused like one with another file.
inline std::uint64_t ScenarioFingerprint(std::uint64_t file_hash, std::uint64_t seed) {
  return file_hash ^ (seed * 0x9E3779B97F4A7C15ull);
}

// Polls `done` until it returns true or `timeout_s` passes. Every wait in avfed has a timeout.
template <class Pred>
bool WaitUntil(Pred done, double timeout_s, int poll_ms = 5) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
  }
  return true;
}

inline double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace avfed::fedkit::protocol
