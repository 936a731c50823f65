// nfq_delay QUEUE DELAY_US MAX_SECONDS: holds every packet of an iptables NFQUEUE for a fixed
// delay, then accepts it (a stand-in for tc netem, which this kernel lacks).
// Exits by itself after MAX_SECONDS, accepting whatever is still queued.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
// After netinet/in.h: these headers would otherwise pull in the kernel's linux/in.h first.
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <sys/socket.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>

namespace {

using Clock = std::chrono::steady_clock;

struct Pending {
  std::uint32_t id;
  Clock::time_point due;
};

std::deque<Pending> g_queue;
std::chrono::microseconds g_delay{0};

int OnPacket(nfq_q_handle*, nfgenmsg*, nfq_data* nfa, void*) {
  if (const nfqnl_msg_packet_hdr* h = nfq_get_msg_packet_hdr(nfa))
    g_queue.push_back({ntohl(h->packet_id), Clock::now() + g_delay});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: nfq_delay QUEUE DELAY_US MAX_SECONDS\n");
    return 2;
  }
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
  while (Clock::now() < end) {
    int timeout_ms = 100;
    if (!g_queue.empty()) {
      const auto wait =
          std::chrono::duration_cast<std::chrono::microseconds>(g_queue.front().due - Clock::now()).count();
      timeout_ms = wait <= 0 ? 0 : static_cast<int>((wait + 999) / 1000);
    }
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN)) {
      const ssize_t n = recv(fd, buf, sizeof buf, 0);
      if (n > 0) nfq_handle_packet(h, buf, static_cast<int>(n));
    }
    const auto now = Clock::now();
    while (!g_queue.empty() && g_queue.front().due <= now) {
      nfq_set_verdict(qh, g_queue.front().id, NF_ACCEPT, 0, nullptr);
      g_queue.pop_front();
    }
  }
  for (const auto& p : g_queue) nfq_set_verdict(qh, p.id, NF_ACCEPT, 0, nullptr);
  nfq_destroy_queue(qh);
  nfq_close(h);
  return 0;
}
