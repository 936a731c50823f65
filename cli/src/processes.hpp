// The federate processes `avfed run` starts on this host: start, watch, reap. An interrupt of the
// launcher (SIGINT, SIGTERM) takes them down too, and a child never outlives the launcher.
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

namespace avfed::cli {

// "exited with status 1", "was killed by signal 9 (Killed)".
std::string DescribeWaitStatus(int status);

// What a process's threads are doing, from /proc: one line per thread, "TID NAME STATE in WAIT"
// (the kernel function it sleeps in), for a child that will not exit. Empty if it is gone.
std::vector<std::string> DescribeThreads(pid_t pid);

// Its threads' call stacks, as gdb prints them ("Thread ..." and "#N ..." lines), when gdb is on
// PATH; empty without gdb or if gdb cannot attach within timeout_s.
std::vector<std::string> ThreadStacks(pid_t pid, double timeout_s);

class ChildProcesses {
 public:
  ChildProcesses();   // installs the SIGINT/SIGTERM handlers
  ~ChildProcesses();  // kills and reaps any child still running
  ChildProcesses(const ChildProcesses&) = delete;
  ChildProcesses& operator=(const ChildProcesses&) = delete;

  // Starts argv[0] (an absolute path) as the process of federate `name`.
  void Start(const std::string& name, const std::vector<std::string>& argv);
  // A child that has exited unsuccessfully, described with its name ("" if none has).
  std::string PollFailure();
  // Waits up to timeout_s for every child, then kills the ones still running, saying first what
  // their threads were doing (DescribeThreads; ThreadStacks for the first few).
  void ReapAll(double timeout_s);
  // One line per child that did not exit with status 0 (after ReapAll).
  std::vector<std::string> Failures() const;

 private:
  struct Child {
    std::string name;
    pid_t pid;
    int status = -1;
    bool exited = false;
  };
  bool Poll(Child& c);
  std::vector<Child> children_;
};

}  // namespace avfed::cli
