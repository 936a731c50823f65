#include "processes.hpp"

#include "avfed/fedkit/log.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace avfed::cli {

namespace {

// The children's pids, for the signal handler: a fixed array and an atomic count, so the handler
// never reads a container that the main thread is growing.
constexpr int kMaxChildren = 1024;
pid_t g_pids[kMaxChildren];
std::atomic<int> g_count{0};

void OnSignal(int sig) {
  const int n = g_count.load();
  for (int i = 0; i < n; ++i) kill(g_pids[i], SIGTERM);
  _exit(128 + sig);
}

bool ExitedCleanly(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

std::string FirstLine(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

// An executable `name` in one of PATH's directories, or "".
std::string OnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && access((dir + "/" + name).c_str(), X_OK) == 0) return dir + "/" + name;
  return "";
}

// Stacks are taken for this many stragglers at most: each gdb attach costs seconds.
constexpr int kStacksAtMost = 3;
constexpr double kStacksTimeoutS = 20;

}  // namespace

std::string DescribeWaitStatus(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  return "ended with wait status " + std::to_string(status);
}

std::vector<std::string> DescribeThreads(pid_t pid) {
  std::vector<std::string> out;
  const std::filesystem::path task = "/proc/" + std::to_string(pid) + "/task";
  std::error_code ec;
  std::vector<std::filesystem::path> threads;
  for (const auto& e : std::filesystem::directory_iterator(task, ec)) threads.push_back(e.path());
  std::sort(threads.begin(), threads.end(), [](const auto& a, const auto& b) {
    return std::stol(a.filename().string()) < std::stol(b.filename().string());
  });
  for (const auto& t : threads) {
    // stat: "TID (COMM) STATE ...": the state follows the last ')' (a name may hold one).
    const std::string stat = FirstLine(t / "stat");
    const auto close = stat.rfind(')');
    const std::string state = close != std::string::npos && close + 2 < stat.size() ? stat.substr(close + 2, 1) : "?";
    const std::string wchan = FirstLine(t / "wchan");
    std::string line = t.filename().string() + " " + FirstLine(t / "comm") + " " + state;
    if (!wchan.empty() && wchan != "0") line += " in " + wchan;
    out.push_back(line);
  }
  return out;
}

std::vector<std::string> ThreadStacks(pid_t pid, double timeout_s) {
  std::vector<std::string> out;
  const std::string gdb = OnPath("gdb"), timeout = OnPath("timeout");
  if (gdb.empty() || timeout.empty()) return out;
  // Only digits and known paths go into the command line.
  const std::string cmd = timeout + " -k 2 " + std::to_string(static_cast<int>(timeout_s)) + " " + gdb +
                          " -nx -q -batch -p " + std::to_string(pid) +
                          " -ex 'thread apply all bt 25' </dev/null 2>/dev/null";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[1024];
  while (std::fgets(buf, sizeof buf, p)) {
    std::string line(buf);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (line.rfind("Thread ", 0) == 0 || line.rfind("#", 0) == 0) out.push_back(line);
  }
  pclose(p);
  return out;
}

ChildProcesses::ChildProcesses() {
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
}

ChildProcesses::~ChildProcesses() {
  for (auto& c : children_)
    if (!c.exited) kill(c.pid, SIGKILL);
  for (auto& c : children_)
    if (!c.exited) waitpid(c.pid, &c.status, 0);
  g_count = 0;
}

void ChildProcesses::Start(const std::string& name, const std::vector<std::string>& args) {
  if (g_count.load() >= kMaxChildren)
    throw std::runtime_error("avfed run: more than 1024 federate processes on one host");
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start federate '" + name + "': fork failed: " + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the launcher
    execv(argv[0], argv.data());
    std::fprintf(stderr, "avfed: cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  children_.push_back({name, pid});
  g_pids[g_count.load()] = pid;
  g_count.fetch_add(1);
}

bool ChildProcesses::Poll(Child& c) {
  if (c.exited) return true;
  int st = 0;
  if (waitpid(c.pid, &st, WNOHANG) != c.pid) return false;
  c.exited = true;
  c.status = st;
  return true;
}

std::string ChildProcesses::PollFailure() {
  for (auto& c : children_) {
    if (c.exited || !Poll(c)) continue;
    if (!ExitedCleanly(c.status))
      return "federate '" + c.name + "' (pid " + std::to_string(c.pid) + ") " + DescribeWaitStatus(c.status) +
             " before the run started";
  }
  return "";
}

void ChildProcesses::ReapAll(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    bool all = true;
    for (auto& c : children_) all = Poll(c) && all;
    if (all) return;
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  int stacks = 0;
  for (auto& c : children_)
    if (!c.exited && !Poll(c)) {
      const std::string who = "federate '" + c.name + "' (pid " + std::to_string(c.pid) + ")";
      log::Warning("avfed", who + " did not exit within " + std::to_string(static_cast<int>(timeout_s)) +
                                " s; its threads (id, name, state, kernel wait):");
      for (const auto& line : DescribeThreads(c.pid)) log::Warning("avfed", "  " + line);
      if (stacks++ < kStacksAtMost) {
        const auto bt = ThreadStacks(c.pid, kStacksTimeoutS);
        if (!bt.empty()) log::Warning("avfed", who + ": its threads' stacks (gdb):");
        for (const auto& line : bt) log::Warning("avfed", "  " + line);
      }
      if (Poll(c)) continue;  // it exited while being looked at
      log::Warning("avfed", who + ": killing it");
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &c.status, 0);
      c.exited = true;
    }
}

std::vector<std::string> ChildProcesses::Failures() const {
  std::vector<std::string> out;
  for (const auto& c : children_)
    if (c.exited && !ExitedCleanly(c.status))
      out.push_back("federate '" + c.name + "' (pid " + std::to_string(c.pid) + ") " + DescribeWaitStatus(c.status));
  return out;
}

}  // namespace avfed::cli
