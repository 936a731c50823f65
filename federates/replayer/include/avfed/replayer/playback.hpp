// The wall-clock-paced player behind `avfed play`, without any DDS: which
// recorded instants to play, when each is due, and the pause / step / loop / rate state machine
// driven by operator commands. Viewing only: the exact replay under the logical-time master is the
// replayer federate (replayer.hpp).
//
// Pacing: while playing, the instant with log time t is due at wall W + (t - L) / rate, where
// (W, L) is the anchor set when playback starts, resumes, changes rate or starts a loop. Each
// re-anchoring keeps the logical position continuous, so a rate change never jumps or repeats.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace avfed::replayer {

// Nanoseconds of a monotonic clock (any epoch): the player never reads a clock itself.
using WallNs = std::int64_t;

// Rates outside this range are refused (--rate, "rate F") or clamped ("+", "-"): beyond it the
// arithmetic stays exact but nobody can view the result.
inline constexpr double kMinRate = 1e-3;
inline constexpr double kMaxRate = 1e6;

// Seconds of logical time as log-time nanoseconds (rounded to the nearest ns).
std::uint64_t SecondsToLogNs(double seconds);
double LogNsToSeconds(std::uint64_t ns);

// Distinct log times of `sorted_times` (ascending) within [start_ns, end_ns], as index ranges of
// the input: samples of one instant are published together.
struct InstantRange {
  std::uint64_t log_time_ns = 0;
  std::size_t first = 0;  // index of its first sample
  std::size_t count = 0;
};
std::vector<InstantRange> GroupInstants(const std::vector<std::uint64_t>& sorted_times, std::uint64_t start_ns,
                                        std::uint64_t end_ns);

// Operator commands, one per line on stdin.
enum class CommandKind { kPause, kResume, kStep, kFaster, kSlower, kSetRate, kQuit };
struct Command {
  CommandKind kind = CommandKind::kPause;
  double rate = 0;  // kSetRate
};
struct ParsedCommand {
  std::optional<Command> command;  // empty with an empty error: a blank line
  std::string error;               // why the line is not a command
};
// p|pause, r|resume, s|step, +|faster, -|slower, rate F, q|quit (surrounding blanks ignored).
ParsedCommand ParseCommand(std::string_view line);
// The help text listing the commands above.
const char* CommandHelp();

// Splits a byte stream (stdin read in pieces) into lines; a final line without '\n' is kept
// until more bytes come or Finish().
class LineSplitter {
 public:
  void Feed(std::string_view bytes);
  std::optional<std::string> NextLine();
  void Finish();  // end of input: the partial line becomes a line

 private:
  std::string pending_;
  std::vector<std::string> lines_;
  std::size_t next_ = 0;
};

struct PlayerSettings {
  double rate = 1.0;
  std::uint64_t start_ns = 0;  // pacing origin of every loop (<= the first instant's time)
  std::uint64_t end_ns = 0;    // end of a loop (>= the last instant's time): the next loop starts there
  int loops = 1;               // 0 = forever
  bool paused = false;
};

struct PlayerAction {
  enum Kind {
    kPublish,         // publish `instant` now (already counted as published), then ask again
    kWaitUntil,       // nothing due before `until` (a command may come first)
    kWaitForCommand,  // paused
    kFinished,        // every loop played, or quit
  };
  Kind kind = kFinished;
  std::size_t instant = 0;
  WallNs until = 0;
};

class Player {
 public:
  // `instant_times_ns`: the log times of the instants to play, ascending, not empty.
  Player(std::vector<std::uint64_t> instant_times_ns, const PlayerSettings& settings, WallNs now);

  PlayerAction Next(WallNs now);
  // Returns a note for the operator ("paused at 1.25 s", "rate 2", "already paused"), never throws.
  std::string Apply(const Command& command, WallNs now);

  bool paused() const { return paused_; }
  bool finished() const;
  double rate() const { return rate_; }
  int loop() const { return loop_; }  // 0-based loop being played
  int loops_completed() const { return loops_completed_; }
  std::uint64_t instants_published() const { return published_; }
  // Logical time advanced by publishing (sum over loops), for the effective rate.
  std::uint64_t logical_played_ns() const { return logical_played_ns_; }
  // Wall time at which instant `index` of the current loop is due while playing.
  WallNs DueTime(std::size_t index) const;
  // Logical position at `now` (the last published instant's time while paused).
  double PositionNs(WallNs now) const;

 private:
  void Publish(std::size_t index);
  void Anchor(WallNs wall, double logical_ns);
  bool MoreLoops() const { return loops_ == 0 || loop_ + 1 < loops_; }
  double NextLogicalNs() const;  // the next instant's time, or the loop's end

  std::vector<std::uint64_t> times_;
  std::uint64_t start_ns_, end_ns_;
  int loops_;
  double rate_;
  bool paused_;
  bool quit_ = false;
  int steps_pending_ = 0;
  std::size_t next_ = 0;
  int loop_ = 0;
  int loops_completed_ = 0;
  std::uint64_t published_ = 0;
  std::uint64_t logical_played_ns_ = 0;
  std::optional<std::uint64_t> last_published_ns_;  // in the current loop
  WallNs anchor_wall_ = 0;
  double anchor_logical_ns_ = 0;
  double paused_position_ns_ = 0;
};

}  // namespace avfed::replayer
