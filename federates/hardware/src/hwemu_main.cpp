// avfed-hwemu: equipment on the other end of a hardware proxy, hosting any registered core
// (docs/hardware-proxy.md). Ends on SIGINT / SIGTERM or after --idle-exit, printing its counts.
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>

#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/fedkit/scenario.hpp"
#include "avfed/hardware/emulator.hpp"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace avfed;
  CLI::App app{"avfed-hwemu: emulated equipment for a hardware proxy"};
  hardware::EmulatorOptions o;
  std::string udp, serial;
  int baud = 115200;
  bool pty = false;
  app.add_option("--scenario", o.scenario_file, "scenario TOML file")->required();
  app.add_option("--name", o.name, "the federate this device stands in for")->required();
  app.add_option("--kind", o.kind, "host this kind instead of the scenario's");
  app.add_option("--udp", udp, "listen on this host:port");
  app.add_option("--serial", serial, "serve on this serial device");
  app.add_option("--baud", baud, "serial baud rate")->capture_default_str();
  app.add_flag("--pty", pty, "create a pseudo-terminal pair, print 'serial device: PATH' and serve its master side");
  app.add_option("--drop-every", o.faults.drop_every, "no reply to every Nth frame");
  app.add_option("--garble-every", o.faults.garble_every, "flip a byte of every Nth reply");
  app.add_option("--duplicate-every", o.faults.duplicate_every, "send every Nth reply twice");
  app.add_option("--reorder-every", o.faults.reorder_every, "send every Nth reply after the next one");
  app.add_option("--delay-ms", o.faults.delay_ms, "delay replies by this many ms");
  app.add_option("--delay-every", o.faults.delay_every, "delay only every Nth reply (default: all)");
  app.add_option("--silent-after", o.faults.silent_after_s, "no replies from this logical time (s) on");
  app.add_option("--idle-exit", o.idle_exit_s, "exit after this many seconds without a request (once spoken to)");
  CLI11_PARSE(app, argc, argv);
  try {
    if ((udp.empty() ? 0 : 1) + (serial.empty() ? 0 : 1) + (pty ? 1 : 0) != 1)
      throw std::runtime_error("give exactly one of --udp, --serial, --pty");
    const fedkit::Scenario sc = fedkit::LoadScenario(o.scenario_file);
    fedkit::LoadDefaultPlugins();
    fedkit::LoadPlugins(sc.plugins);
    signal(SIGINT, OnSignal);
    signal(SIGTERM, OnSignal);
    o.stop = &g_stop;
    std::unique_ptr<hardware::Link> link;
    int slave_fd = -1;
    if (!udp.empty()) {
      link = hardware::ListenUdp(hardware::ParseUdpAddress(udp));
    } else if (!serial.empty()) {
      link = hardware::OpenSerial(serial, baud);
    } else {
      const int master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
      if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) throw std::runtime_error("posix_openpt failed");
      const std::string path = ptsname(master);
      // Held open (raw) so that the master side never reads EIO between two users of the slave.
      slave_fd = open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
      termios t{};
      tcgetattr(slave_fd, &t);
      cfmakeraw(&t);
      tcsetattr(slave_fd, TCSANOW, &t);
      link = hardware::StreamLink(master, "pty " + path);
      std::printf("serial device: %s\n", path.c_str());
    }
    std::printf("avfed-hwemu: %s on %s\n", o.name.c_str(), link->Describe().c_str());
    std::fflush(stdout);
    const hardware::EmulatorCounts c = hardware::RunEmulator(*link, o);
    std::printf("avfed-hwemu: %s\n", hardware::Describe(c).c_str());
    std::fflush(stdout);
    if (slave_fd >= 0) close(slave_fd);
    return 0;
  } catch (const std::exception& e) {
    log::Error("avfed-hwemu", e.what());
    return 1;
  }
}
