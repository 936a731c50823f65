#include "avfed/hardware/link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "avfed/fedkit/realtime.hpp"
#include "avfed/hardware/wire.hpp"

namespace avfed::hardware {

namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

// Waits until fd is readable or the deadline passes; false at the deadline.
bool WaitReadable(int fd, std::int64_t deadline_ns) {
  for (;;) {
    const std::int64_t left = deadline_ns - fedkit::MonotonicNs();
    if (left <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    timespec ts{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) throw std::runtime_error(Errno("poll"));
  }
}

sockaddr_in ToSockaddr(const UdpAddress& a) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(a.port));
  if (inet_pton(AF_INET, a.host.c_str(), &sa.sin_addr) != 1)
    throw std::invalid_argument("'" + a.host + "' is not a numeric IPv4 address");
  return sa;
}

class UdpLink : public Link {
 public:
  UdpLink(const UdpAddress& a, bool listen) : desc_("udp " + a.host + ":" + std::to_string(a.port)) {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(Errno("socket"));
    const sockaddr_in sa = ToSockaddr(a);
    if (listen) {
      const int one = 1;
      setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      if (bind(fd_, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0)
        throw std::runtime_error(Errno("bind " + desc_));
    } else if (connect(fd_, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
      throw std::runtime_error(Errno("connect " + desc_));
    }
    connected_ = !listen;
  }
  ~UdpLink() override { close(fd_); }
  void Send(const std::vector<std::uint8_t>& m) override {
    ssize_t n;
    if (connected_) {
      n = send(fd_, m.data(), m.size(), 0);
      if (n < 0 && errno == ECONNREFUSED) {  // an ICMP refusal of an earlier datagram: try once more
        problem_ = "connection refused";
        n = send(fd_, m.data(), m.size(), 0);
      }
      if (n < 0 && errno == ECONNREFUSED) return;  // nobody listens (yet): the reply wait times out
    } else {
      if (!have_peer_) return;  // nobody has spoken to this device yet
      n = sendto(fd_, m.data(), m.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    }
    if (n < 0) throw std::runtime_error(Errno("send on " + desc_));
  }
  bool Receive(std::vector<std::uint8_t>& m, std::int64_t deadline_ns) override {
    if (NextQueued(m)) return true;
    while (WaitReadable(fd_, deadline_ns)) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = recvfrom(fd_, buffer_.data(), buffer_.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n < 0) {
        if (errno == ECONNREFUSED) {
          problem_ = "connection refused";
          continue;
        }
        if (errno == EINTR || errno == EAGAIN) continue;
        throw std::runtime_error(Errno("receive on " + desc_));
      }
      datagram_.assign(buffer_.begin(), buffer_.begin() + n);
      at_ = 0;
      if (!connected_) {
        peer_ = from;
        have_peer_ = true;
      }
      if (NextQueued(m)) return true;
    }
    return false;
  }
  std::string Describe() const override { return desc_; }
  std::string LastProblem() const override { return problem_; }

 private:
  // The next message of the last datagram (a datagram holds one or more messages back to back);
  // a length that does not fit makes the rest of the datagram one (garbled) candidate.
  bool NextQueued(std::vector<std::uint8_t>& m) {
    if (at_ >= datagram_.size()) return false;
    std::size_t n = datagram_.size() - at_;
    if (n >= kHeaderSize) {
      std::uint32_t length = 0;
      for (int i = 3; i >= 0; --i) length = (length << 8) | datagram_[at_ + 20 + static_cast<std::size_t>(i)];
      if (length <= kMaxBody && kHeaderSize + length <= n) n = kHeaderSize + length;
    }
    m.assign(datagram_.begin() + static_cast<std::ptrdiff_t>(at_),
             datagram_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
    at_ += n;
    return true;
  }
  // Received into a buffer sized once for the largest datagram (zero-filling 64 KiB per frame
  // showed in the round trip), then copied to the datagram being cut.
  std::vector<std::uint8_t> buffer_ = std::vector<std::uint8_t>(65536);
  std::vector<std::uint8_t> datagram_;
  std::size_t at_ = 0;
  int fd_ = -1;
  bool connected_ = false;
  bool have_peer_ = false;
  sockaddr_in peer_{};
  std::string desc_;
  std::string problem_;
};

// A byte stream: messages are cut at the magic; a length field that cannot be right makes the
// reader skip one byte and look for the next magic (resynchronisation after garbage).
class FdStreamLink : public Link {
 public:
  FdStreamLink(int fd, std::string desc) : fd_(fd), desc_(std::move(desc)) {}
  ~FdStreamLink() override { close(fd_); }
  void Send(const std::vector<std::uint8_t>& m) override {
    std::size_t done = 0;
    while (done < m.size()) {
      const ssize_t n = write(fd_, m.data() + done, m.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN) {
          pollfd p{fd_, POLLOUT, 0};
          poll(&p, 1, 100);
          continue;
        }
        throw std::runtime_error(Errno("write to " + desc_));
      }
      done += static_cast<std::size_t>(n);
    }
  }
  bool Receive(std::vector<std::uint8_t>& m, std::int64_t deadline_ns) override {
    for (;;) {
      if (Cut(m)) return true;
      if (!WaitReadable(fd_, deadline_ns)) {
        // At the deadline an incomplete message is garbage (a corrupted length, or bytes lost):
        // what lies before the next magic goes to the caller as a candidate (it fails to decode
        // and is counted), and without a later magic the buffer is dropped so the next frame
        // starts clean.
        if (buf_.empty()) return false;
        const std::size_t next = NextMagic(1);
        if (next < buf_.size()) return Take(m, next);
        buf_.clear();
        return false;
      }
      std::uint8_t chunk[4096];
      const ssize_t n = read(fd_, chunk, sizeof chunk);
      if (n < 0) {
        if (errno == EINTR || errno == EAGAIN) continue;
        if (errno == EIO) {  // a pseudo-terminal whose other side is closed
          problem_ = "the other side of " + desc_ + " is closed";
          struct timespec ts {
            0, 2'000'000
          };
          nanosleep(&ts, nullptr);
          continue;
        }
        throw std::runtime_error(Errno("read from " + desc_));
      }
      if (n == 0) {
        problem_ = "end of file on " + desc_;
        struct timespec ts {
          0, 2'000'000
        };
        nanosleep(&ts, nullptr);
        continue;
      }
      buf_.insert(buf_.end(), chunk, chunk + n);
    }
  }
  std::string Describe() const override { return desc_; }
  std::string LastProblem() const override { return problem_; }

 private:
  std::size_t NextMagic(std::size_t from) const {
    for (std::size_t at = from; at + 4 <= buf_.size(); ++at)
      if (std::memcmp(buf_.data() + at, kMagic, 4) == 0) return at;
    return buf_.size();
  }
  bool Take(std::vector<std::uint8_t>& m, std::size_t n) {
    m.assign(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(n));
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(n));
    return true;
  }
  // One candidate message from the front of the buffer: a whole message whose CRC holds, or the
  // bytes up to the next magic when the one in front is broken (a false or truncated start).
  bool Cut(std::vector<std::uint8_t>& m) {
    const std::size_t first = NextMagic(0);
    if (first == buf_.size()) {
      // Keep a possible partial magic at the end.
      buf_.erase(buf_.begin(), buf_.end() - static_cast<std::ptrdiff_t>(std::min<std::size_t>(3, buf_.size())));
      return false;
    }
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(first));
    if (buf_.size() < kHeaderSize) return false;
    std::uint32_t length = 0;
    for (int i = 3; i >= 0; --i) length = (length << 8) | buf_[20 + static_cast<std::size_t>(i)];
    const std::size_t next = NextMagic(1);
    if (length > kMaxBody) return Take(m, next);
    if (buf_.size() < kHeaderSize + length) return false;
    if (!Decode(buf_.data(), kHeaderSize + length, nullptr) && next < kHeaderSize + length) return Take(m, next);
    return Take(m, kHeaderSize + length);
  }
  int fd_;
  std::string desc_;
  std::vector<std::uint8_t> buf_;
  std::string problem_;
};

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      throw std::invalid_argument("unsupported baud rate " + std::to_string(baud) +
                                  " (9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600)");
  }
}

}  // namespace

UdpAddress ParseUdpAddress(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) throw std::invalid_argument("'" + text + "' is not host:port");
  UdpAddress a{text.substr(0, colon), 0};
  try {
    std::size_t used = 0;
    a.port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) throw std::invalid_argument("");
  } catch (...) {
    throw std::invalid_argument("'" + text + "' has no numeric port");
  }
  if (a.port < 1 || a.port > 65535) throw std::invalid_argument("port of '" + text + "' is not 1..65535");
  (void)ToSockaddr(a);
  return a;
}

std::unique_ptr<Link> ConnectUdp(const UdpAddress& device) { return std::make_unique<UdpLink>(device, false); }
std::unique_ptr<Link> ListenUdp(const UdpAddress& local) { return std::make_unique<UdpLink>(local, true); }

std::unique_ptr<Link> OpenSerial(const std::string& device, int baud) {
  const speed_t speed = BaudConstant(baud);
  const int fd = open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(Errno("cannot open serial device " + device));
  termios t{};
  if (tcgetattr(fd, &t) != 0) {
    const std::string e = Errno(device + " is not a terminal (tcgetattr)");
    close(fd);
    throw std::runtime_error(e);
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd, TCSANOW, &t) != 0) {
    const std::string e = Errno("cannot configure " + device);
    close(fd);
    throw std::runtime_error(e);
  }
  tcflush(fd, TCIOFLUSH);
  return std::make_unique<FdStreamLink>(fd, "serial " + device);
}

std::unique_ptr<Link> StreamLink(int fd, std::string description) {
  return std::make_unique<FdStreamLink>(fd, std::move(description));
}

}  // namespace avfed::hardware
