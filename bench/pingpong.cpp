// avfed-pingpong: round-trip time through avfed's own transport seam, per vendor, with the
// benchmark's sample type (Vector12, 124 bytes of CDR). The pong echoes from inside the
// middleware's data callback; the ping waits on a condition variable (as a federate does).
//   avfed-pingpong pong --dds cyclone --domain 75
//   avfed-pingpong ping --dds fastdds --domain 75 --count 10000
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <numeric>
#include <thread>

#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/transport.hpp"
#include "avfed/testfed.hpp"

using namespace avfed;
using Vec = msg::test::Vector12;

int main(int argc, char** argv) {
  CLI::App app{"avfed-pingpong: round-trip time through the avfed transport seam"};
  std::string role, vendor = "cyclone";
  int domain = 75, count = 10000, warmup = 1000;
  app.add_option("role", role)->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--dds", vendor)->check(CLI::IsMember({"cyclone", "fastdds"}));
  app.add_option("--domain", domain);
  app.add_option("--count", count);
  app.add_option("--warmup", warmup);
  CLI11_PARSE(app, argc, argv);

  fedkit::ParticipantConfig pc;
  pc.vendor = vendor;
  pc.domain = domain;
  pc.partition = "avfed.pingpong";
  pc.name = "avfed:pingpong-" + role;
  std::unique_ptr<fedkit::Transport> transport;
  try {
    transport = fedkit::MakeTransport(pc);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "avfed-pingpong: %s\n", e.what());
    return 1;
  }
  const auto& ops = fedkit::OpsOf<Vec>();
  const auto qos = fedkit::protocol::Stream();
  std::mutex mu;
  std::condition_variable cv;
  bool got = false, stop = false;

  if (role == "pong") {
    auto out = transport->CreateWriter("pp_pong", ops, qos);
    fedkit::Writer* w = out.get();
    std::unique_ptr<fedkit::Reader> in;
    fedkit::Reader** rp = new fedkit::Reader*(nullptr);
    in = transport->CreateReader("pp_ping", ops, qos, [&, rp] {
      Vec v{};
      while (*rp && (*rp)->Take(&v)) {
        if (v.header.seq == 0xffffffffu) {
          std::lock_guard l(mu);
          stop = true;
          cv.notify_one();
        }
        w->Write(&v);  // echo from the middleware's thread: no hand-off
      }
    });
    *rp = in.get();
    std::unique_lock l(mu);
    cv.wait_for(l, std::chrono::seconds(120), [&] { return stop; });
    *rp = nullptr;
    return 0;
  }

  auto out = transport->CreateWriter("pp_ping", ops, qos);
  std::unique_ptr<fedkit::Reader> in = transport->CreateReader("pp_pong", ops, qos, [&] {
    std::lock_guard l(mu);
    got = true;
    cv.notify_one();
  });
  if (!fedkit::protocol::WaitUntil([&] { return out->MatchedReaders() > 0 && in->MatchedWriters() > 0; }, 20)) {
    std::fprintf(stderr, "avfed-pingpong: no pong matched within 20 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::vector<double> rtt;
  Vec v{};
  for (int i = 0; i < warmup + count; ++i) {
    v.header.seq = static_cast<std::uint32_t>(i);
    const auto t0 = std::chrono::steady_clock::now();
    out->Write(&v);
    for (;;) {
      std::unique_lock l(mu);
      if (!cv.wait_for(l, std::chrono::seconds(2), [&] { return got; })) {
        std::fprintf(stderr, "avfed-pingpong: echo %d lost (2 s)\n", i);
        return 1;
      }
      got = false;
      l.unlock();
      Vec r{};
      bool mine = false;
      while (in->Take(&r)) mine = mine || r.header.seq == static_cast<std::uint32_t>(i);
      if (mine) break;
    }
    if (i >= warmup)
      rtt.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  v.header.seq = 0xffffffffu;
  out->Write(&v);
  std::sort(rtt.begin(), rtt.end());
  const double mean = std::accumulate(rtt.begin(), rtt.end(), 0.0) / static_cast<double>(rtt.size());
  std::printf("pingpong %s: round trips %zu  mean %.1f us  median %.1f us  p99 %.1f us\n", vendor.c_str(), rtt.size(),
              mean, rtt[rtt.size() / 2], rtt[rtt.size() * 99 / 100]);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return 0;
}
