// Topic names, QoS and small helpers of the clock protocol (docs/time-protocol.md).
#pragma once
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "avfed/clock.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit::protocol {

inline constexpr int kVersion = 3;
inline constexpr const char* kJoinTopic = "avfed_join";
inline constexpr const char* kControlTopic = "avfed_control";
inline constexpr const char* kProgressTopic = "avfed_progress";
inline constexpr const char* kMasterBeatTopic = "avfed_master_beat";
inline constexpr const char* kTopicsTopic = "avfed_topics";  // TopicCatalog, master -> observers

inline EndpointQos Durable() { return {true, true, 1}; }
inline EndpointQos Stream() { return {false, true, 1}; }
inline EndpointQos Latest() { return {false, false, 1}; }
// Transient-local keep-last 1: a late joiner gets the latest sample only (the master's grants).
inline EndpointQos LatestDurable() { return {true, false, 1}; }

inline std::string Partition(const std::string& run_id) { return "avfed." + run_id; }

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
