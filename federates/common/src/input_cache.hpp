// A federate's inputs: per input, the samples taken from its reader ordered by instant, the one
// the schedule names for an instant, and the buffers of consumed samples kept for reuse.
#pragma once
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "avfed/fedkit/core.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

class InputCache {
 public:
  struct CachedSample {
    Instant instant;
    std::vector<std::uint8_t> plain;
  };
  struct Port {
    InputSlot* slot;
    std::unique_ptr<Reader> reader;
    std::string dds_topic;             // the slot's topic, or its decimated copy
    std::int64_t taken = 0;            // samples taken, the opening one included
    std::int64_t producer_period = 0;  // from the master's accept
    int peer_count = 0;
    std::deque<CachedSample> cache;                // ordered by instant (one reliable writer)
    std::vector<std::vector<std::uint8_t>> spare;  // buffers of consumed samples, reused
    std::vector<std::uint8_t> scratch;
    std::shared_ptr<std::atomic<bool>> dirty = std::make_shared<std::atomic<bool>>(true);
  };

  // Creates the input's reader on DDS topic `dds_topic` (the slot's topic or its decimated copy).
  // With `notify`, the reader's callback flags the input and calls it; without, the input is
  // only polled.
  void Add(InputSlot& slot, Transport& transport, const std::string& dds_topic, const EndpointQos& qos,
           const std::function<void()>& notify);

  // Takes every sample of the inputs flagged by their callbacks (of every input when `all`).
  // Throws if a producer's samples arrive out of instant order.
  void Take(bool all);
  // Points every input at the sample the schedule names for instant t; false if one has not
  // arrived yet. Throws if the producer skipped it.
  bool Resolve(Instant t);
  // The input and instant the last Resolve that returned false waits for.
  std::string Missing() const;

  std::vector<Port>& ports() { return ports_; }
  const std::vector<Port>& ports() const { return ports_; }
  void Clear() { ports_.clear(); }

 private:
  std::vector<Port> ports_;
  std::size_t missing_input_ = 0;
  Instant missing_instant_ = 0;
};

}  // namespace avfed::fedkit
