// The machine's floors for bench/realtime.sh: the lateness of bare absolute clock_nanosleep
// wake-ups at a rate (what no real-time release can beat), and the round trip of a bare UDP
// ping-pong on loopback of a given size (what no hardware proxy can beat).
//   avfed-rtfloor sleep --rate 1000 --seconds 10 [--fifo 50]
//   avfed-rtfloor udp --size 400 --count 20000
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "avfed/fedkit/realtime.hpp"

using avfed::fedkit::DurationHistogram;
using avfed::fedkit::FormatDuration;
using avfed::fedkit::MonotonicNs;

namespace {

void Print(const char* what, const DurationHistogram& h) {
  std::printf("%s: p50 %s  p99 %s  max %s  (%llu samples)\n", what, FormatDuration(h.Quantile(0.5)).c_str(),
              FormatDuration(h.Quantile(0.99)).c_str(), FormatDuration(h.max()).c_str(),
              static_cast<unsigned long long>(h.count()));
}

int Sleep(double rate, double seconds, int fifo) {
  if (fifo > 0) {
    sched_param sp{};
    sp.sched_priority = fifo;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      std::fprintf(stderr, "avfed-rtfloor: warning: SCHED_FIFO refused (%s)\n", std::strerror(errno));
  }
  DurationHistogram h;
  const std::int64_t t0 = MonotonicNs() + 1'000'000;
  const auto n = static_cast<std::int64_t>(rate * seconds);
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  std::int64_t later_than_period = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t due = t0 + static_cast<std::int64_t>(static_cast<double>(k) * 1e9 / rate);
    avfed::fedkit::SleepUntilNs(due);
    const std::int64_t late = MonotonicNs() - due;
    h.Add(late);
    later_than_period += late > period_ns;
  }
  Print("bare wake-up lateness", h);
  // A wake-up later than a whole period is a frame that no release on this machine could have
  // kept: the floor of real-time overruns.
  std::printf("bare wake-ups later than one period (%s): %lld of %lld\n", FormatDuration(period_ns).c_str(),
              static_cast<long long>(later_than_period), static_cast<long long>(n));
  return 0;
}

int Udp(int size, int count) {
  const int a = socket(AF_INET, SOCK_DGRAM, 0), b = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof sa;
  sockaddr_in sb = sa;
  bind(a, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
  bind(b, reinterpret_cast<sockaddr*>(&sb), sizeof sb);
  getsockname(a, reinterpret_cast<sockaddr*>(&sa), &len);
  getsockname(b, reinterpret_cast<sockaddr*>(&sb), &len);
  connect(a, reinterpret_cast<sockaddr*>(&sb), sizeof sb);
  connect(b, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
  // The echo side is another process, as the emulator is.
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char> buf(65536);
    for (int k = 0; k < count; ++k) {
      const ssize_t n = recv(b, buf.data(), buf.size(), 0);
      if (n <= 0 || send(b, buf.data(), static_cast<std::size_t>(n), 0) < 0) _exit(1);
    }
    _exit(0);
  }
  std::vector<char> msg(static_cast<std::size_t>(size), 'x'), buf(65536);
  DurationHistogram h;
  for (int k = 0; k < count; ++k) {
    const std::int64_t t = MonotonicNs();
    if (send(a, msg.data(), msg.size(), 0) < 0 || recv(a, buf.data(), buf.size(), 0) <= 0) return 1;
    h.Add(MonotonicNs() - t);
  }
  waitpid(pid, nullptr, 0);
  Print(("bare UDP ping-pong " + std::to_string(size) + " B").c_str(), h);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"avfed-rtfloor: bare wake-up and UDP round-trip floors"};
  app.require_subcommand(1);
  double rate = 1000, seconds = 10;
  int fifo = 0, size = 400, count = 20000;
  auto* s = app.add_subcommand("sleep", "absolute clock_nanosleep wake-ups at a rate");
  s->add_option("--rate", rate)->capture_default_str();
  s->add_option("--seconds", seconds)->capture_default_str();
  s->add_option("--fifo", fifo, "SCHED_FIFO priority (0: off)");
  auto* u = app.add_subcommand("udp", "loopback UDP ping-pong with another process");
  u->add_option("--size", size)->capture_default_str();
  u->add_option("--count", count)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (s->parsed()) return Sleep(rate, seconds, fifo);
  return Udp(size, count);
}
