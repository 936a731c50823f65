// The byte links a proxy and a device talk over: UDP (one message per datagram) and a serial line
// (termios, raw; messages found in the byte stream by their magic and length). Every receive is
// bounded by an absolute CLOCK_MONOTONIC deadline.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace avfed::hardware {

class Link {
 public:
  virtual ~Link() = default;
  virtual void Send(const std::vector<std::uint8_t>& message) = 0;
  // One candidate message (a datagram, or a frame cut from the serial stream), or false once
  // `deadline_ns` (CLOCK_MONOTONIC) has passed.
  virtual bool Receive(std::vector<std::uint8_t>& message, std::int64_t deadline_ns) = 0;
  // "udp 127.0.0.1:47000", "serial /dev/ttyUSB0": for messages.
  virtual std::string Describe() const = 0;
  // A problem the link saw while receiving (e.g. "connection refused"), for the error of a
  // device that does not answer; empty if none.
  virtual std::string LastProblem() const { return ""; }
};

// "host:port" with a numeric IPv4 host (loopback in this tree's tests).
struct UdpAddress {
  std::string host;
  int port = 0;
};
UdpAddress ParseUdpAddress(const std::string& text);  // throws std::invalid_argument

// The proxy's end: a socket connected to the device's address.
std::unique_ptr<Link> ConnectUdp(const UdpAddress& device);
// The device's end: bound to `local`; replies go to whoever sent the last message.
std::unique_ptr<Link> ListenUdp(const UdpAddress& local);
// A serial device (or a pseudo-terminal's slave) set to raw 8N1 at `baud`.
std::unique_ptr<Link> OpenSerial(const std::string& device, int baud);
// Wraps an open file descriptor of a byte stream (a pseudo-terminal's master side); owns it.
std::unique_ptr<Link> StreamLink(int fd, std::string description);

}  // namespace avfed::hardware
