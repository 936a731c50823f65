#include "avfed/fedkit/iceoryx.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit::iceoryx {

namespace {

// iceoryx 2.0's RouDi listens on this Unix socket (its name is fixed at build time).
constexpr const char* kRoudiSocket = "/tmp/roudi";

// avfed's RouDi configuration: one segment whose chunk pools fit every avfed sample (plus the
// chunk and Cyclone's headers) and the queues the grants bound (protocol::SamplesAheadBound: at
// most 256 samples per writer and reader), in 77 MB of /dev/shm instead of the built-in
// configuration's 149 MB (RouDi adds 67 MB of management either way).
struct Mempool {
  int chunk_bytes;
  int chunks;
};
constexpr Mempool kMempools[] = {{512, 16384}, {2048, 8192}, {8192, 2048}, {32768, 512}, {131072, 64}, {1048576, 8}};

std::string RoudiConfig() {
  std::string toml =
      "# Written by avfed run: RouDi for Cyclone DDS's shared memory (docs/time-protocol.md).\n"
      "[general]\nversion = 1\n\n[[segment]]\n";
  for (const auto& pool : kMempools)
    toml += "\n[[segment.mempool]]\nsize = " + std::to_string(pool.chunk_bytes) +
            "\ncount = " + std::to_string(pool.chunks) + "\n";
  return toml;
}

std::string PathIn(const char* name) { return StateDirectory() + "/" + name; }

int OpenLockFile(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(StateDirectory(), ec);
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw TransportError("iceoryx: cannot open " + path + ": " + std::strerror(errno));
  return fd;
}

// flock with a timeout: every wait in avfed has one.
bool LockWithin(int fd, int operation, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (flock(fd, operation | LOCK_NB) == 0) return true;
    if (errno != EWOULDBLOCK && errno != EINTR) return false;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string Tail(const std::string& path, std::size_t lines) {
  std::ifstream in(path);
  std::vector<std::string> all;
  for (std::string l; std::getline(in, l);) all.push_back(l);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += "\n  " + all[i];
  return out;
}

std::string FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::string candidate = (d.empty() ? "." : d) + "/" + program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

bool IsRoudi(pid_t pid) {
  std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(comm, name);
  return name.rfind("iox-roudi", 0) == 0;
}

bool Alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return false;
  const auto close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z';
}

// Starts iox-roudi detached (its own session, reparented to init: any avfed run may stop it) and
// returns its pid.
pid_t Spawn(const std::string& program, const std::string& config, const std::string& log_path) {
  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) throw TransportError(std::string("iceoryx: pipe: ") + std::strerror(errno));
  const pid_t middle = fork();
  if (middle < 0) throw TransportError(std::string("iceoryx: fork: ") + std::strerror(errno));
  if (middle == 0) {
    setsid();
    const pid_t roudi = fork();
    if (roudi == 0) {
      const int log_fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int null_fd = open("/dev/null", O_RDONLY);
      if (log_fd >= 0) {
        dup2(log_fd, STDOUT_FILENO);
        dup2(log_fd, STDERR_FILENO);
      }
      if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
      execl(program.c_str(), program.c_str(), "-c", config.c_str(), "-l", "warning", static_cast<char*>(nullptr));
      _exit(127);
    }
    const pid_t sent = roudi;
    (void)!write(pipe_fds[1], &sent, sizeof sent);
    _exit(roudi > 0 ? 0 : 1);
  }
  close(pipe_fds[1]);
  pid_t roudi = -1;
  const bool got = read(pipe_fds[0], &roudi, sizeof roudi) == static_cast<ssize_t>(sizeof roudi);
  close(pipe_fds[0]);
  int status = 0;
  waitpid(middle, &status, 0);
  if (!got || roudi <= 0) throw TransportError("iceoryx: could not start " + program);
  return roudi;
}

void Stop(pid_t pid) {
  if (!IsRoudi(pid)) return;
  kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (Alive(pid) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (Alive(pid)) kill(pid, SIGKILL);
}

pid_t ReadPid() {
  std::ifstream in(PathIn("roudi.pid"));
  long pid = -1;
  in >> pid;
  return in ? static_cast<pid_t>(pid) : -1;
}

// With control.lock held: if nobody holds users.lock, stops the RouDi an avfed run started (its
// pid in roudi.pid; a RouDi avfed did not start has none), holding users.lock meanwhile.
void StopIfUnused(const std::string& why) {
  const int users = OpenLockFile(PathIn("users.lock"));
  if (flock(users, LOCK_EX | LOCK_NB) == 0) {
    const pid_t pid = ReadPid();
    if (pid > 0) {
      Stop(pid);
      std::error_code ec;
      std::filesystem::remove(PathIn("roudi.pid"), ec);
      log::Debug("avfed", "stopped iceoryx RouDi (pid " + std::to_string(pid) + ")" + why);
    }
  }
  close(users);
}

}  // namespace

std::string StateDirectory() { return "/tmp/avfed-iceoryx"; }

bool RoudiAnswers() {
  for (const int type : {SOCK_DGRAM, SOCK_STREAM}) {
    const int fd = socket(AF_UNIX, type | SOCK_CLOEXEC, 0);
    if (fd < 0) return false;
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, kRoudiSocket, sizeof addr.sun_path - 1);
    const int rc = connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    const int err = errno;
    close(fd);
    if (rc == 0) return true;
    if (err != EPROTOTYPE) return false;
  }
  return false;
}

RoudiUse::RoudiUse() : fd_(OpenLockFile(PathIn("users.lock"))) {
  // Exclusive only while a run checks that nobody uses the daemon before stopping it.
  if (!LockWithin(fd_, LOCK_SH, 10.0)) {
    close(fd_);
    throw TransportError("iceoryx: " + PathIn("users.lock") + " stayed locked for 10 s");
  }
}

RoudiUse::~RoudiUse() {
  if (fd_ >= 0) close(fd_);  // releases the lock
}

std::unique_ptr<RoudiLease> RoudiLease::Acquire(double timeout_s) {
  std::unique_ptr<RoudiLease> lease(new RoudiLease());
  const int control = OpenLockFile(PathIn("control.lock"));
  struct Closer {
    int fd;
    ~Closer() { close(fd); }
  } closer{control};
  if (!LockWithin(control, LOCK_EX, timeout_s))
    throw TransportError("iceoryx: another avfed run held " + PathIn("control.lock") + " for " +
                         std::to_string(timeout_s) + " s while starting or stopping RouDi");
  if (RoudiAnswers()) {
    // A RouDi an avfed run started that nobody uses was left by a killed run (a run that ends
    // stops it). It may still be removing that run's dead clients, and then for tens of seconds
    // answers no registration (seen after an interrupted recording run: every federate of the next
    // run failed to join). Replace it; a RouDi in use, or one avfed did not start, is used as is.
    StopIfUnused(" left by a killed run");
  }
  lease->use_ = std::make_unique<RoudiUse>();
  if (RoudiAnswers()) return lease;  // a RouDi runs (one in use, or not ours): use it
  const std::string program = FindOnPath("iox-roudi");
  if (program.empty())
    throw TransportError(
        "Cyclone DDS's shared memory needs iceoryx's RouDi, and iox-roudi is not on PATH (Debian package "
        "iceoryx); or run with --no-shm (UDP)");
  const std::string config = PathIn("roudi.toml");
  const std::string log_path = PathIn("roudi.log");
  {
    std::ofstream out(config, std::ios::trunc);
    out << RoudiConfig();
    if (!out) throw TransportError("iceoryx: cannot write " + config);
  }
  const pid_t pid = Spawn(program, config, log_path);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!RoudiAnswers()) {
    if (!Alive(pid) || std::chrono::steady_clock::now() > deadline) {
      if (Alive(pid)) kill(pid, SIGKILL);
      throw TransportError("iceoryx: " + program + " did not answer on " + kRoudiSocket + " within " +
                           std::to_string(timeout_s) + " s; the end of " + log_path + ":" + Tail(log_path, 6) +
                           "\n(or run with --no-shm: UDP)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::ofstream(PathIn("roudi.pid"), std::ios::trunc) << pid << "\n";
  log::Debug("avfed", "started iceoryx RouDi (pid " + std::to_string(pid) + ") for Cyclone DDS's shared memory");
  return lease;
}

RoudiLease::~RoudiLease() {
  try {
    const int control = OpenLockFile(PathIn("control.lock"));
    const bool locked = LockWithin(control, LOCK_EX, 10.0);
    use_.reset();  // our own shared lock would block the check below (locks are per open file)
    if (locked) StopIfUnused("");
    close(control);
  } catch (const std::exception& e) {
    log::Warning("avfed", std::string("iceoryx: ") + e.what());
  }
}

}  // namespace avfed::fedkit::iceoryx
