// Running avfed executables from tests: every wait has a timeout, output is captured, and
// nothing the test started is left running.
#pragma once
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace avfed::testing {

struct ProcessResult {
  int exit_code = -1;  // -1: killed by the timeout; 128+N: killed by signal N
  std::string output;  // stdout and stderr interleaved
  double seconds = 0;
  bool timed_out = false;
};

// Runs argv[0] (absolute path) with the given extra environment; kills it after timeout_s.
ProcessResult RunProcess(const std::vector<std::string>& argv, double timeout_s,
                         const std::map<std::string, std::string>& env = {});

// A process running in the background until Wait() or destruction (which kills it).
class BackgroundProcess {
 public:
  // pipe_stdin: the process reads what WriteStdin() sends (else it inherits this stdin).
  BackgroundProcess(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env = {},
                    bool pipe_stdin = false);
  ~BackgroundProcess();
  int pid() const { return pid_; }
  void WriteStdin(const std::string& text);
  void CloseStdin();
  std::string Output() const;  // stdout and stderr so far
  ProcessResult Wait(double timeout_s);
  // Polls the output so far until it contains `needle`; true if it did within timeout_s.
  bool WaitForOutput(const std::string& needle, double timeout_s) const;

 private:
  int pid_ = -1;
  int stdin_fd_ = -1;
  std::string log_;
  std::chrono::steady_clock::time_point start_;
  bool done_ = false;
};

std::string BinDir();     // AVFED_BIN_DIR (set by CTest)
std::string SourceDir();  // AVFED_SOURCE_DIR
std::string Bin(const std::string& name);
std::string Source(const std::string& rel);

// The value after "run digest: " in an avfed summary, or "" if absent.
std::string RunDigestOf(const std::string& output);
// Processes whose command line contains `needle` (other than this test).
std::vector<int> ProcessesMatching(const std::string& needle);
// Removes Fast DDS shared-memory leftovers (none are expected: avfed uses UDP only).
void CleanFastddsShm();
std::string ReadFile(const std::string& path);

}  // namespace avfed::testing
