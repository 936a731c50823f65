// Cyclone DDS's shared memory goes through iceoryx, whose RouDi daemon owns the shared segments:
// one RouDi per host (iceoryx 2.0 names its socket and segments for the whole host), shared by
// every avfed run on it. `avfed run` starts one with avfed's configuration when none answers and
// the last run to leave stops it; every process that uses it holds the users' lock meanwhile
// (docs/time-protocol.md, "Cyclone's shared memory").
#pragma once
#include <memory>
#include <string>

namespace avfed::fedkit::iceoryx {

// True if a RouDi accepts connections on this host.
bool RoudiAnswers();

// A process's hold on the host's RouDi (a shared lock on the users' file): while any process
// holds one, no avfed run stops the daemon.
class RoudiUse {
 public:
  RoudiUse();  // throws TransportError if the lock directory cannot be used
  ~RoudiUse();
  RoudiUse(const RoudiUse&) = delete;
  RoudiUse& operator=(const RoudiUse&) = delete;

 private:
  int fd_ = -1;
};

// `avfed run`'s share of the daemon: starts RouDi (avfed's configuration, written beside the
// locks) unless one answers, waits until it answers, and on destruction stops the one an avfed run
// started if no process uses it any more. A RouDi that avfed did not start is used, never stopped.
class RoudiLease {
 public:
  // Throws TransportError naming what failed (iox-roudi missing, not answering within
  // timeout_s, its log's last lines); `--no-shm` avoids it.
  static std::unique_ptr<RoudiLease> Acquire(double timeout_s = 10.0);
  ~RoudiLease();
  RoudiLease(const RoudiLease&) = delete;
  RoudiLease& operator=(const RoudiLease&) = delete;

 private:
  RoudiLease() = default;
  std::unique_ptr<RoudiUse> use_;
};

// Where the locks, the pid file, the configuration and RouDi's log live.
std::string StateDirectory();

}  // namespace avfed::fedkit::iceoryx
