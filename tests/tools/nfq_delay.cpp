// nfq_delay QUEUE DELAY_US MAX_SECONDS [JITTER_US [DROP_WRITERS_MS [WHICH]]]: holds every packet of an
// iptables NFQUEUE for DELAY_US plus a uniform random 0..JITTER_US, then accepts it (a stand-in for
// tc netem, which this kernel lacks). A jitter larger than the gap between packets reorders them;
// the number released out of arrival order is printed at exit. Exits by itself after MAX_SECONDS,
// accepting whatever is still queued.
// With DROP_WRITERS_MS, every RTPS packet that carries a DATA, DATA_FRAG or HEARTBEAT submessage of
// the chosen writers is dropped for DROP_WRITERS_MS from the first such packet. WHICH is
// "application" (the default: every non-builtin writer; a reliable session whose first heartbeats
// and samples are all lost, while discovery goes on) or "subscriptions" (the SEDP writer that
// announces the sender's readers: its peers match those readers late, all else flows).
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
#include <cstring>
#include <map>
#include <optional>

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
std::chrono::milliseconds g_drop_writers{0};
bool g_subscriptions_only = false;
std::optional<Clock::time_point> g_drop_until;
std::uint64_t g_dropped = 0;

// An EntityId's last octet is its kind: 0x02/0x03 an application writer, with the builtin bit 0xc0
// clear (RTPS 2.x, OMG formal/2019-04-03, 9.3.1.2).
bool IsChosenWriter(const unsigned char* entity_id) {
  // ENTITYID_SEDP_BUILTIN_SUBSCRIPTIONS_ANNOUNCER = {00,00,04,c2} (9.3.1.4).
  if (g_subscriptions_only)
    return entity_id[0] == 0 && entity_id[1] == 0 && entity_id[2] == 4 && entity_id[3] == 0xc2;
  const unsigned char kind = entity_id[3];
  return (kind & 0xc0) == 0 && (kind == 0x02 || kind == 0x03);
}

// RTPS: a 20-byte header ("RTPS", version, vendor, GUID prefix), then submessages of a 4-byte
// header (id, flags with bit 0 = little endian, octetsToNextHeader). The writer's EntityId is 12
// bytes from the start of a DATA (0x15) or DATA_FRAG (0x16) submessage, 8 from that of a HEARTBEAT
// (0x07).
bool CarriesChosenWriterTraffic(const unsigned char* ip, int length) {
  if (length < 20 || (ip[0] >> 4) != 4 || ip[9] != IPPROTO_UDP) return false;
  const int udp = (ip[0] & 0x0f) * 4;
  const unsigned char* rtps = ip + udp + 8;
  const int n = length - udp - 8;
  if (n < 20 || std::memcmp(rtps, "RTPS", 4) != 0) return false;
  for (int at = 20; at + 4 <= n;) {
    const unsigned char id = rtps[at], flags = rtps[at + 1];
    const int size = (flags & 1) ? rtps[at + 2] | (rtps[at + 3] << 8) : (rtps[at + 2] << 8) | rtps[at + 3];
    const int writer_at = id == 0x07 ? 8 : (id == 0x15 || id == 0x16) ? 12 : -1;
    if (writer_at >= 0 && at + writer_at + 4 <= n && IsChosenWriter(rtps + at + writer_at)) return true;
    if (size == 0) break;  // the last submessage extends to the end of the packet
    at += 4 + size;
  }
  return false;
}

int OnPacket(nfq_q_handle* qh, nfgenmsg*, nfq_data* nfa, void*) {
  if (const nfqnl_msg_packet_hdr* h = nfq_get_msg_packet_hdr(nfa)) {
    unsigned char* payload = nullptr;
    const int length = g_drop_writers.count() > 0 ? nfq_get_payload(nfa, &payload) : -1;
    if (length > 0 && CarriesChosenWriterTraffic(payload, length)) {
      if (!g_drop_until) g_drop_until = Clock::now() + g_drop_writers;
      if (Clock::now() < *g_drop_until) {
        nfq_set_verdict(qh, ntohl(h->packet_id), NF_DROP, 0, nullptr);
        ++g_dropped;
        return 0;
      }
    }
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
  if (argc < 4 || argc > 7 || (argc == 7 && std::strcmp(argv[6], "application") != 0 &&
                                std::strcmp(argv[6], "subscriptions") != 0)) {
    std::fprintf(stderr,
                 "usage: nfq_delay QUEUE DELAY_US MAX_SECONDS [JITTER_US [DROP_WRITERS_MS [application|subscriptions]]]\n");
    return 2;
  }
  g_subscriptions_only = argc == 7 && std::strcmp(argv[6], "subscriptions") == 0;
  if (argc >= 5) g_jitter_us = std::atol(argv[4]);
  if (argc >= 6) g_drop_writers = std::chrono::milliseconds(std::atol(argv[5]));
  const int queue = std::atoi(argv[1]);
  g_delay = std::chrono::microseconds(std::atol(argv[2]));
  const auto end = Clock::now() + std::chrono::seconds(std::atol(argv[3]));
  nfq_handle* h = nfq_open();
  if (!h) {
    std::perror("nfq_open");
    return 1;
  }
  nfq_q_handle* qh = nfq_create_queue(h, static_cast<std::uint16_t>(queue), &OnPacket, nullptr);
  if (!qh || nfq_set_mode(qh, g_drop_writers.count() > 0 ? NFQNL_COPY_PACKET : NFQNL_COPY_META, 0xffff) < 0) {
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
  if (g_drop_writers.count() > 0)
    std::fprintf(stderr, "nfq_delay: %llu packets of %s writers dropped\n", static_cast<unsigned long long>(g_dropped),
                 g_subscriptions_only ? "subscription-announcing" : "application");
  nfq_destroy_queue(qh);
  nfq_close(h);
  return 0;
}
