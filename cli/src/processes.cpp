#include "processes.hpp"

#include "avfed/fedkit/log.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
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

}  // namespace

std::string DescribeWaitStatus(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  return "ended with wait status " + std::to_string(status);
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
  for (auto& c : children_)
    if (!c.exited) {
      log::Warning("avfed", "federate '" + c.name + "' (pid " + std::to_string(c.pid) + ") did not exit within " +
                                std::to_string(static_cast<int>(timeout_s)) + " s; killing it");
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
