// nfq_delay QUEUE DELAY_US MAX_SECONDS [JITTER_US]: holds every packet of an iptables NFQUEUE for
// DELAY_US plus a uniform random 0..JITTER_US, then accepts it (a stand-in for tc netem, which this
// kernel lacks). A jitter larger than the gap between packets reorders them; the number released
// out of arrival order is printed at exit. Exits by itself after MAX_SECONDS, accepting whatever
// is still queued.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
// After netinet/in.h: these headers would otherwise pull in the kernel's linux/in.h first.
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <sys/socket.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "avfed/base/random.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Pending {
  std::uint32_t id;
  std::uint64_t arrival;  // arrival order
};

std::multimap<Clock::time_point, Pending> g_queue;  // by due time
std::chrono::microseconds g_delay{0};
long g_jitter_us = 0;
// The project's counter-based stream: the same jitter sequence on every machine and library.
const avfed::base::RandomStream g_jitter_stream{20261216, "nfq_delay", "jitter"};
std::uint64_t g_jitter_draws = 0;
volatile std::sig_atomic_t g_stop = 0;
std::uint64_t g_arrived = 0, g_released = 0, g_reordered = 0, g_latest_released = 0;

int OnPacket(nfq_q_handle*, nfgenmsg*, nfq_data* nfa, void*) {
  if (const nfqnl_msg_packet_hdr* h = nfq_get_msg_packet_hdr(nfa)) {
    // Uniform on 0..jitter_us whole microseconds.
    const long jitter = g_jitter_us > 0 ? std::min(g_jitter_us, static_cast<long>(g_jitter_stream.Uniform(g_jitter_draws++) *
                                                                                   static_cast<double>(g_jitter_us + 1)))
                                        : 0;
    g_queue.emplace(Clock::now() + g_delay + std::chrono::microseconds(jitter), Pending{ntohl(h->packet_id), ++g_arrived});
  }
  return 0;
}

void Release(nfq_q_handle* qh, const Pending& p) {
  nfq_set_verdict(qh, p.id, NF_ACCEPT, 0, nullptr);
  ++g_released;
  if (p.arrival < g_latest_released) ++g_reordered;
  g_latest_released = std::max(g_latest_released, p.arrival);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: nfq_delay QUEUE DELAY_US MAX_SECONDS [JITTER_US]\n");
    return 2;
  }
  if (argc == 5) g_jitter_us = std::atol(argv[4]);
  const int queue = std::atoi(argv[1]);
  g_delay = std::chrono::microseconds(std::atol(argv[2]));
  const auto end = Clock::now() + std::chrono::seconds(std::atol(argv[3]));
  nfq_handle* h = nfq_open();
  if (!h) {
    std::perror("nfq_open");
    return 1;
  }
  nfq_q_handle* qh = nfq_create_queue(h, static_cast<std::uint16_t>(queue), &OnPacket, nullptr);
  if (!qh || nfq_set_mode(qh, NFQNL_COPY_META, 0) < 0) {
    std::perror("nfq_create_queue");
    return 1;
  }
  const int fd = nfq_fd(h);
  char buf[65536];
  // SIGTERM ends it early, still accepting what is queued and printing the count.
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  while (Clock::now() < end && !g_stop) {
    int timeout_ms = 100;
    if (!g_queue.empty()) {
      const auto wait =
          std::chrono::duration_cast<std::chrono::microseconds>(g_queue.begin()->first - Clock::now()).count();
      timeout_ms = wait <= 0 ? 0 : static_cast<int>((wait + 999) / 1000);
    }
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN)) {
      const ssize_t n = recv(fd, buf, sizeof buf, 0);
      if (n > 0) nfq_handle_packet(h, buf, static_cast<int>(n));
    }
    const auto now = Clock::now();
    while (!g_queue.empty() && g_queue.begin()->first <= now) {
      Release(qh, g_queue.begin()->second);
      g_queue.erase(g_queue.begin());
    }
  }
  for (const auto& [due, p] : g_queue) Release(qh, p);
  std::fprintf(stderr, "nfq_delay: %llu packets, %llu released out of arrival order\n",
               static_cast<unsigned long long>(g_released), static_cast<unsigned long long>(g_reordered));
  nfq_destroy_queue(qh);
  nfq_close(h);
  return 0;
}
