#include "process.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace avfed::testing {

namespace {

int Spawn(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env, const std::string& log,
          int* stdin_write_fd = nullptr) {
  int pipe_fds[2] = {-1, -1};
  if (stdin_write_fd && pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);  // own process group: a timeout kills the whole tree
    if (stdin_write_fd) dup2(pipe_fds[0], 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::fprintf(stderr, "cannot exec %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);
  if (stdin_write_fd) {
    close(pipe_fds[0]);
    *stdin_write_fd = pipe_fds[1];
  }
  return pid;
}

std::string TempLog() {
  static int n = 0;
  return "/tmp/avfed-test-" + std::to_string(getpid()) + "-" + std::to_string(n++) + ".log";
}

ProcessResult WaitFor(int pid, double timeout_s, std::chrono::steady_clock::time_point start, const std::string& log) {
  ProcessResult r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Whatever the process group left behind goes too.
  kill(-pid, SIGKILL);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = r.timed_out ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.output = ReadFile(log);
  std::remove(log.c_str());
  return r;
}

}  // namespace

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ProcessResult RunProcess(const std::vector<std::string>& argv, double timeout_s,
                         const std::map<std::string, std::string>& env) {
  const std::string log = TempLog();
  const auto start = std::chrono::steady_clock::now();
  const int pid = Spawn(argv, env, log);
  return WaitFor(pid, timeout_s, start, log);
}

BackgroundProcess::BackgroundProcess(const std::vector<std::string>& argv,
                                     const std::map<std::string, std::string>& env, bool pipe_stdin)
    : log_(TempLog()), start_(std::chrono::steady_clock::now()) {
  pid_ = Spawn(argv, env, log_, pipe_stdin ? &stdin_fd_ : nullptr);
}

BackgroundProcess::~BackgroundProcess() {
  if (!done_) Wait(0);
  CloseStdin();
}

void BackgroundProcess::WriteStdin(const std::string& text) {
  if (stdin_fd_ < 0) throw std::runtime_error("WriteStdin: the process has no stdin pipe");
  signal(SIGPIPE, SIG_IGN);  // a process that already exited must not take the test down
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(stdin_fd_, text.data() + done, text.size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
}

void BackgroundProcess::CloseStdin() {
  if (stdin_fd_ >= 0) close(stdin_fd_);
  stdin_fd_ = -1;
}

std::string BackgroundProcess::Output() const { return ReadFile(log_); }

ProcessResult BackgroundProcess::Wait(double timeout_s) {
  done_ = true;
  return WaitFor(pid_, timeout_s, start_, log_);
}

bool BackgroundProcess::WaitForOutput(const std::string& needle, double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (ReadFile(log_).find(needle) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::string BinDir() {
  if (const char* d = std::getenv("AVFED_BIN_DIR")) return d;
  char buf[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  std::string self = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "./x";
  return self.substr(0, self.rfind('/'));  // tests live in bin/ beside avfed
}
std::string SourceDir() {
  const char* d = std::getenv("AVFED_SOURCE_DIR");
  return d ? d : AVFED_SOURCE_DIR_DEFAULT;
}
std::string Bin(const std::string& name) { return BinDir() + "/" + name; }
std::string Source(const std::string& rel) { return SourceDir() + "/" + rel; }

std::string RunDigestOf(const std::string& output) {
  const std::string key = "run digest: ";
  const auto p = output.find(key);
  if (p == std::string::npos) return "";
  return output.substr(p + key.size(), 16);
}

std::vector<int> ProcessesMatching(const std::string& needle) {
  std::vector<int> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const int pid = std::atoi(e->d_name);
    if (pid <= 0 || pid == getpid()) continue;
    std::string cmd = ReadFile("/proc/" + std::string(e->d_name) + "/cmdline");
    for (auto& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(needle) != std::string::npos) out.push_back(pid);
  }
  closedir(d);
  return out;
}

void CleanFastddsShm() {
  if (access("/usr/bin/fastdds", X_OK) == 0) (void)std::system("/usr/bin/fastdds shm clean > /dev/null 2>&1");
}

}  // namespace avfed::testing
