#include "avfed/replayer/playback.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace avfed::replayer {

std::uint64_t SecondsToLogNs(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds))
    throw std::invalid_argument("time must be a non-negative number of seconds");
  return static_cast<std::uint64_t>(std::llround(seconds * 1e9));
}

double LogNsToSeconds(std::uint64_t ns) { return static_cast<double>(ns) / 1e9; }

std::vector<InstantRange> GroupInstants(const std::vector<std::uint64_t>& sorted_times, std::uint64_t start_ns,
                                        std::uint64_t end_ns) {
  std::vector<InstantRange> out;
  for (std::size_t i = 0; i < sorted_times.size(); ++i) {
    const std::uint64_t t = sorted_times[i];
    if (t < start_ns || t > end_ns) continue;
    if (out.empty() || out.back().log_time_ns != t) out.push_back({t, i, 0});
    ++out.back().count;
  }
  return out;
}

namespace {

std::string_view Trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string FormatRate(double rate) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", rate);
  return buf;
}

std::string FormatSeconds(double ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", ns / 1e9);
  return buf;
}

}  // namespace

const char* CommandHelp() {
  return "p|pause, r|resume, s|step (publish the next instant; pauses first), +|faster (rate x2), "
         "-|slower (rate /2), rate F, q|quit";
}

ParsedCommand ParseCommand(std::string_view line) {
  line = Trim(line);
  if (line.empty()) return {};
  const auto space = line.find_first_of(" \t");
  const std::string_view word = line.substr(0, space);
  const std::string_view arg = space == std::string_view::npos ? std::string_view() : Trim(line.substr(space));
  const auto simple = [&](CommandKind kind) -> ParsedCommand {
    if (!arg.empty()) {
      std::string error = "'";
      error.append(word).append("' takes no argument (got '").append(arg).append("')");
      return {std::nullopt, error};
    }
    return {Command{kind, 0}, {}};
  };
  if (word == "p" || word == "pause") return simple(CommandKind::kPause);
  if (word == "r" || word == "resume") return simple(CommandKind::kResume);
  if (word == "s" || word == "step") return simple(CommandKind::kStep);
  if (word == "+" || word == "faster") return simple(CommandKind::kFaster);
  if (word == "-" || word == "slower") return simple(CommandKind::kSlower);
  if (word == "q" || word == "quit") return simple(CommandKind::kQuit);
  if (word == "rate") {
    if (arg.empty()) return {std::nullopt, "'rate' needs a factor, e.g. 'rate 2'"};
    const std::string text(arg);
    char* end = nullptr;
    const double rate = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !std::isfinite(rate))
      return {std::nullopt, "'rate': '" + text + "' is not a number"};
    if (rate < kMinRate || rate > kMaxRate)
      return {std::nullopt,
              "'rate': " + text + " is outside [" + FormatRate(kMinRate) + ", " + FormatRate(kMaxRate) + "]"};
    return {Command{CommandKind::kSetRate, rate}, {}};
  }
  return {std::nullopt, "unknown command '" + std::string(line) + "' (commands: " + CommandHelp() + ")"};
}

void LineSplitter::Feed(std::string_view bytes) {
  for (char c : bytes) {
    if (c == '\n') {
      lines_.push_back(std::move(pending_));
      pending_.clear();
    } else {
      pending_.push_back(c);
    }
  }
}

std::optional<std::string> LineSplitter::NextLine() {
  if (next_ == lines_.size()) {
    lines_.clear();
    next_ = 0;
    return std::nullopt;
  }
  return std::move(lines_[next_++]);
}

void LineSplitter::Finish() {
  if (!pending_.empty()) lines_.push_back(std::move(pending_));
  pending_.clear();
}

Player::Player(std::vector<std::uint64_t> instant_times_ns, const PlayerSettings& s, WallNs now)
    : times_(std::move(instant_times_ns)),
      start_ns_(s.start_ns),
      end_ns_(s.end_ns),
      loops_(s.loops),
      rate_(s.rate),
      paused_(s.paused) {
  if (times_.empty()) throw std::invalid_argument("nothing to play");
  if (!std::is_sorted(times_.begin(), times_.end())) throw std::invalid_argument("instants out of order");
  if (start_ns_ > times_.front() || end_ns_ < times_.back())
    throw std::invalid_argument("instants outside [start, end]");
  if (!(rate_ >= kMinRate && rate_ <= kMaxRate)) throw std::invalid_argument("rate out of range");
  if (loops_ < 0) throw std::invalid_argument("negative loop count");
  Anchor(now, static_cast<double>(start_ns_));
  paused_position_ns_ = static_cast<double>(start_ns_);
}

bool Player::finished() const { return quit_ || (next_ == times_.size() && !MoreLoops()); }

void Player::Anchor(WallNs wall, double logical_ns) {
  anchor_wall_ = wall;
  anchor_logical_ns_ = logical_ns;
}

double Player::NextLogicalNs() const { return static_cast<double>(next_ < times_.size() ? times_[next_] : end_ns_); }

WallNs Player::DueTime(std::size_t index) const {
  const double delta = (static_cast<double>(times_.at(index)) - anchor_logical_ns_) / rate_;
  return anchor_wall_ + static_cast<WallNs>(std::ceil(delta));
}

double Player::PositionNs(WallNs now) const {
  if (paused_) return paused_position_ns_;
  const double position = anchor_logical_ns_ + static_cast<double>(now - anchor_wall_) * rate_;
  // Never past the next unpublished instant (it is published before the clock passes it) and
  // never before the last published one (inside the gap a loop waits at its end).
  const double floor = static_cast<double>(last_published_ns_ ? *last_published_ns_ : start_ns_);
  return std::clamp(position, std::min(floor, NextLogicalNs()), NextLogicalNs());
}

void Player::Publish(std::size_t index) {
  const std::uint64_t t = times_[index];
  if (last_published_ns_) logical_played_ns_ += t - *last_published_ns_;
  last_published_ns_ = t;
  paused_position_ns_ = static_cast<double>(t);
  ++published_;
  next_ = index + 1;
}

PlayerAction Player::Next(WallNs now) {
  if (quit_) return {PlayerAction::kFinished, 0, 0};
  if (next_ == times_.size()) {
    if (!MoreLoops()) return {PlayerAction::kFinished, 0, 0};
    // The next loop starts where this one ends (end_ns), with the pacing origin back at start_ns.
    const double end = static_cast<double>(end_ns_);
    if (!paused_)
      Anchor(anchor_wall_ + static_cast<WallNs>(std::ceil((end - anchor_logical_ns_) / rate_)),
             static_cast<double>(start_ns_));
    if (last_published_ns_) logical_played_ns_ += end_ns_ - *last_published_ns_;
    last_published_ns_ = start_ns_;
    paused_position_ns_ = static_cast<double>(start_ns_);
    next_ = 0;
    ++loop_;
    ++loops_completed_;
  }
  if (paused_) {
    if (steps_pending_ == 0) return {PlayerAction::kWaitForCommand, 0, 0};
    --steps_pending_;
    const std::size_t index = next_;
    Publish(index);
    if (next_ == times_.size() && !MoreLoops()) ++loops_completed_;
    return {PlayerAction::kPublish, index, 0};
  }
  const WallNs due = DueTime(next_);
  if (now < due) return {PlayerAction::kWaitUntil, 0, due};
  const std::size_t index = next_;
  Publish(index);
  if (next_ == times_.size() && !MoreLoops()) ++loops_completed_;
  return {PlayerAction::kPublish, index, 0};
}

std::string Player::Apply(const Command& c, WallNs now) {
  switch (c.kind) {
    case CommandKind::kPause:
      if (paused_) return "already paused";
      paused_position_ns_ = PositionNs(now);
      paused_ = true;
      return "paused at " + FormatSeconds(paused_position_ns_);
    case CommandKind::kResume:
      if (!paused_) return "not paused";
      paused_ = false;
      steps_pending_ = 0;
      Anchor(now, paused_position_ns_);
      return "resumed at " + FormatSeconds(paused_position_ns_) + ", rate " + FormatRate(rate_);
    case CommandKind::kStep: {
      std::string note;
      if (!paused_) {
        paused_position_ns_ = PositionNs(now);
        paused_ = true;
        note = "paused at " + FormatSeconds(paused_position_ns_) + "; ";
      }
      if (finished()) return note + "nothing left to step";
      ++steps_pending_;
      return note + "step";
    }
    case CommandKind::kFaster:
    case CommandKind::kSlower:
    case CommandKind::kSetRate: {
      double rate = c.kind == CommandKind::kFaster ? rate_ * 2 : c.kind == CommandKind::kSlower ? rate_ / 2 : c.rate;
      std::string clamped;
      if (rate > kMaxRate || rate < kMinRate) {
        rate = std::clamp(rate, kMinRate, kMaxRate);
        clamped = " (limit)";
      }
      // Re-anchor at the current position: logical time stays continuous across the change.
      if (!paused_) Anchor(now, PositionNs(now));
      rate_ = rate;
      return "rate " + FormatRate(rate_) + clamped;
    }
    case CommandKind::kQuit:
      quit_ = true;
      return "quit";
  }
  return {};
}

}  // namespace avfed::replayer
