// Equipment emulation: the device's end of the hardware-proxy protocol, hosting any registered
// core (avfed-hwemu), with fault injection for tests and benchmarks.
#pragma once
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "avfed/fedkit/realtime.hpp"
#include "avfed/hardware/link.hpp"

namespace avfed::hardware {

// Faults, by frame number f (the sequence, from 0): "every N" applies to frames with (f+1) % N == 0.
struct Faults {
  int drop_every = 0;       // no reply
  int garble_every = 0;     // one body byte of the first output flipped (the CRC no longer matches)
  int duplicate_every = 0;  // every reply message sent twice
  int reorder_every = 0;    // the reply held back and sent after the next frame's reply
  int delay_every = 0;      // the reply sent delay_ms late (every frame when delay_ms > 0 and this is 0)
  int delay_ms = 0;
  double silent_after_s = -1;  // no reply at all for instants at or after this logical time (-1: never)
};

struct EmulatorOptions {
  std::string scenario_file;
  std::string name;  // the federate the device stands in for (a hardware proxy, or any federate)
  std::string kind;  // host this kind instead of the one the scenario gives (tests: ports that differ)
  Faults faults;
  double idle_exit_s = 0;  // exit after this long without a request once a proxy has spoken (0: never)
  std::atomic<bool>* stop = nullptr;
};

struct EmulatorCounts {
  std::uint64_t hellos = 0, frames = 0, replied = 0, dropped = 0, garbled = 0, duplicated = 0, reordered = 0,
                delayed = 0, silent = 0, bad_requests = 0;
  // From a frame's last request message read to its reply written (decoding, the core's step,
  // encoding; injected delays excluded): the device's share of the proxy's round trip.
  fedkit::DurationHistogram service;
};

// Serves requests on `link` until options.stop is set or the idle limit passes. The core is
// constructed (fresh) at every HELLO with the seed the HELLO carries.
EmulatorCounts RunEmulator(Link& link, const EmulatorOptions& options);
std::string Describe(const EmulatorCounts& c);

}  // namespace avfed::hardware
