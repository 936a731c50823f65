// `avfed play`'s logic without DDS: pacing for a rate factor, start/end
// selection, loop order, step while paused, rate changes that keep the logical position
// continuous, command parsing, and the plan loaded from an MCAP file (type guard, range errors).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "avfed/mcap/writer.hpp"
#include "avfed/replayer/play_plan.hpp"
#include "avfed/replayer/playback.hpp"
#include "avfed/testfed.hpp"

namespace rp = avfed::replayer;
using rp::PlayerAction;
using rp::WallNs;

namespace {

constexpr WallNs kMs = 1'000'000;
constexpr std::uint64_t kSec = 1'000'000'000;

// Instants every 100 ms from 1 s to 2 s.
std::vector<std::uint64_t> Tenths() {
  std::vector<std::uint64_t> t;
  for (int i = 10; i <= 20; ++i) t.push_back(static_cast<std::uint64_t>(i) * kSec / 10);
  return t;
}

rp::PlayerSettings Settings(double rate, int loops = 1, bool paused = false) {
  rp::PlayerSettings s;
  s.rate = rate;
  s.start_ns = 1 * kSec;
  s.end_ns = 2 * kSec;
  s.loops = loops;
  s.paused = paused;
  return s;
}

// Drives the player with a simulated clock that jumps to every due time; returns (instant, wall).
std::vector<std::pair<std::size_t, WallNs>> RunToEnd(rp::Player& p, WallNs& now, std::size_t limit = 1000) {
  std::vector<std::pair<std::size_t, WallNs>> out;
  while (out.size() < limit) {
    const PlayerAction a = p.Next(now);
    if (a.kind == PlayerAction::kFinished) break;
    if (a.kind == PlayerAction::kWaitForCommand) break;
    if (a.kind == PlayerAction::kWaitUntil) {
      EXPECT_GT(a.until, now);
      now = a.until;
      continue;
    }
    out.emplace_back(a.instant, now);
  }
  return out;
}

rp::Command Cmd(rp::CommandKind k, double rate = 0) { return rp::Command{k, rate}; }

}  // namespace

TEST(PlaybackTest, PacesEveryInstantByTheRateFactor) {
  for (double rate : {1.0, 2.0, 0.5, 3.0}) {
    const WallNs t0 = 5'000 * kMs;
    WallNs now = t0;
    rp::Player p(Tenths(), Settings(rate), t0);
    const auto published = RunToEnd(p, now);
    ASSERT_EQ(published.size(), 11u) << rate;
    for (std::size_t i = 0; i < published.size(); ++i) {
      EXPECT_EQ(published[i].first, i);
      // t0 + (t - start) / rate, to the nanosecond (the player rounds a due time up).
      const double expected = static_cast<double>(t0) + static_cast<double>(i) * 100.0 * kMs / rate;
      EXPECT_NEAR(static_cast<double>(published[i].second), expected, 1.0) << "rate " << rate << " instant " << i;
    }
    EXPECT_TRUE(p.finished());
    EXPECT_EQ(p.instants_published(), 11u);
    EXPECT_EQ(p.loops_completed(), 1);
    EXPECT_EQ(p.logical_played_ns(), 1 * kSec);
  }
}

TEST(PlaybackTest, NothingIsPublishedBeforeItsDueTime) {
  WallNs now = 0;
  rp::Player p(Tenths(), Settings(2.0), now);
  EXPECT_EQ(p.Next(now).kind, PlayerAction::kPublish);  // the first instant is at start: due at once
  const PlayerAction wait = p.Next(now);
  ASSERT_EQ(wait.kind, PlayerAction::kWaitUntil);
  EXPECT_EQ(wait.until, 50 * kMs);
  EXPECT_EQ(p.Next(49 * kMs).kind, PlayerAction::kWaitUntil);
  const PlayerAction due = p.Next(50 * kMs);
  EXPECT_EQ(due.kind, PlayerAction::kPublish);
  EXPECT_EQ(due.instant, 1u);
  // Late: every overdue instant comes out at once, in order.
  const PlayerAction a = p.Next(400 * kMs), b = p.Next(400 * kMs);
  EXPECT_EQ(a.instant, 2u);
  EXPECT_EQ(b.instant, 3u);
}

TEST(PlaybackTest, GroupsInstantsWithinStartAndEnd) {
  const std::vector<std::uint64_t> times = {0, 0, 5, 10, 10, 10, 15, 20, 25};
  const auto all = rp::GroupInstants(times, 0, 25);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all[0].count, 2u);
  EXPECT_EQ(all[2].first, 3u);
  EXPECT_EQ(all[2].count, 3u);
  const auto window = rp::GroupInstants(times, 10, 20);  // both ends inclusive
  ASSERT_EQ(window.size(), 3u);
  EXPECT_EQ(window[0].log_time_ns, 10u);
  EXPECT_EQ(window[0].first, 3u);
  EXPECT_EQ(window[2].log_time_ns, 20u);
  EXPECT_TRUE(rp::GroupInstants(times, 11, 14).empty());
  EXPECT_EQ(rp::SecondsToLogNs(0.1), 100'000'000u);
  EXPECT_EQ(rp::SecondsToLogNs(1.025), 1'025'000'000u);
  EXPECT_THROW(rp::SecondsToLogNs(-1), std::invalid_argument);
}

TEST(PlaybackTest, LoopsRepeatTheSequenceFromTheEndTime) {
  WallNs now = 0;
  auto s = Settings(1.0, 3);
  s.end_ns = 2500 * kMs;  // a loop lasts 1.5 s: 0.5 s after the last instant
  rp::Player p(Tenths(), s, now);
  const auto published = RunToEnd(p, now);
  ASSERT_EQ(published.size(), 33u);
  for (std::size_t i = 0; i < published.size(); ++i) EXPECT_EQ(published[i].first, i % 11) << i;
  EXPECT_EQ(published[11].second, 1500 * kMs);  // the second loop starts at the first loop's end
  EXPECT_EQ(published[22].second, 3000 * kMs);
  EXPECT_EQ(p.loops_completed(), 3);
  EXPECT_EQ(p.logical_played_ns(), 2 * 1500 * kMs + 1000 * kMs);

  WallNs forever_now = 0;
  rp::Player forever(Tenths(), Settings(10.0, 0), forever_now);
  const auto many = RunToEnd(forever, forever_now, 100);
  EXPECT_EQ(many.size(), 100u);  // loops = 0 never finishes by itself
  EXPECT_FALSE(forever.finished());
  forever.Apply(Cmd(rp::CommandKind::kQuit), forever_now);
  EXPECT_EQ(forever.Next(forever_now).kind, PlayerAction::kFinished);
}

TEST(PlaybackTest, StepWhilePausedPublishesExactlyOneInstant) {
  WallNs now = 0;
  rp::Player p(Tenths(), Settings(1.0, 1, /*paused=*/true), now);
  EXPECT_TRUE(p.paused());
  EXPECT_EQ(p.Next(10'000 * kMs).kind, PlayerAction::kWaitForCommand);  // paused: time does not matter
  for (std::size_t i = 0; i < 3; ++i) {
    p.Apply(Cmd(rp::CommandKind::kStep), now);
    const PlayerAction a = p.Next(now);
    ASSERT_EQ(a.kind, PlayerAction::kPublish);
    EXPECT_EQ(a.instant, i);
    EXPECT_EQ(p.Next(now + 5'000 * kMs).kind, PlayerAction::kWaitForCommand);
  }
  EXPECT_EQ(p.instants_published(), 3u);
  EXPECT_DOUBLE_EQ(p.PositionNs(now), 1200.0 * kMs);
  // Resume: the next instant (1.3 s) is due 100 ms later at rate 1.
  now = 20'000 * kMs;
  p.Apply(Cmd(rp::CommandKind::kResume), now);
  const PlayerAction wait = p.Next(now);
  ASSERT_EQ(wait.kind, PlayerAction::kWaitUntil);
  EXPECT_EQ(wait.until, now + 100 * kMs);
  // A step while playing pauses first; stepping past the end finishes.
  p.Apply(Cmd(rp::CommandKind::kStep), now);
  EXPECT_TRUE(p.paused());
  EXPECT_EQ(p.Next(now).instant, 3u);
  for (int i = 0; i < 20; ++i) p.Apply(Cmd(rp::CommandKind::kStep), now);
  std::size_t more = 0;
  while (p.Next(now).kind == PlayerAction::kPublish) ++more;
  EXPECT_EQ(more, 7u);
  EXPECT_TRUE(p.finished());
}

TEST(PlaybackTest, PauseFreezesTheLogicalPosition) {
  WallNs now = 0;
  rp::Player p(Tenths(), Settings(1.0), now);
  RunToEnd(p, now, 2);  // 1.0 and 1.1 published, now = 100 ms
  now = 130 * kMs;
  p.Apply(Cmd(rp::CommandKind::kPause), now);
  EXPECT_DOUBLE_EQ(p.PositionNs(now + 999 * kMs), 1130.0 * kMs);
  EXPECT_EQ(p.Next(now + 999 * kMs).kind, PlayerAction::kWaitForCommand);
  now = 5'000 * kMs;
  p.Apply(Cmd(rp::CommandKind::kResume), now);
  const PlayerAction wait = p.Next(now);
  ASSERT_EQ(wait.kind, PlayerAction::kWaitUntil);
  EXPECT_EQ(wait.until, now + 70 * kMs);  // the 30 ms played before the pause are not played again
  EXPECT_NE(p.Apply(Cmd(rp::CommandKind::kResume), now).find("not paused"), std::string::npos);
}

TEST(PlaybackTest, RateChangeMidPlayKeepsTheLogicalPositionContinuous) {
  WallNs now = 0;
  rp::Player p(Tenths(), Settings(1.0), now);
  RunToEnd(p, now, 3);  // 1.0, 1.1, 1.2 published; now = 200 ms
  now = 250 * kMs;      // logical 1.25 s
  EXPECT_DOUBLE_EQ(p.PositionNs(now), 1250.0 * kMs);
  p.Apply(Cmd(rp::CommandKind::kSetRate, 4.0), now);
  EXPECT_DOUBLE_EQ(p.PositionNs(now), 1250.0 * kMs);  // no jump
  const PlayerAction wait = p.Next(now);
  ASSERT_EQ(wait.kind, PlayerAction::kWaitUntil);
  EXPECT_EQ(wait.until, now + 50 * kMs / 4);  // the remaining 50 ms of logical time at rate 4
  now = wait.until;
  EXPECT_EQ(p.Next(now).instant, 3u);
  EXPECT_EQ(p.Next(now).until, now + 25 * kMs);
  p.Apply(Cmd(rp::CommandKind::kSlower), now);  // 2
  EXPECT_EQ(p.Next(now).until, now + 50 * kMs);
  p.Apply(Cmd(rp::CommandKind::kFaster), now);
  p.Apply(Cmd(rp::CommandKind::kFaster), now);  // 8
  EXPECT_DOUBLE_EQ(p.rate(), 8.0);
  EXPECT_EQ(p.Next(now).until, now + 12'500'000);
  for (int i = 0; i < 40; ++i) p.Apply(Cmd(rp::CommandKind::kFaster), now);
  EXPECT_DOUBLE_EQ(p.rate(), rp::kMaxRate);  // clamped, never infinite
  const auto rest = RunToEnd(p, now);
  EXPECT_EQ(rest.size(), 7u);
  EXPECT_EQ(p.instants_published(), 11u);
}

TEST(PlaybackTest, ParsesCommandsAndRejectsBadOnes) {
  const auto kind = [](std::string_view line) { return rp::ParseCommand(line).command.value().kind; };
  EXPECT_EQ(kind("p"), rp::CommandKind::kPause);
  EXPECT_EQ(kind("  pause\r"), rp::CommandKind::kPause);
  EXPECT_EQ(kind("r"), rp::CommandKind::kResume);
  EXPECT_EQ(kind("resume"), rp::CommandKind::kResume);
  EXPECT_EQ(kind("s"), rp::CommandKind::kStep);
  EXPECT_EQ(kind("step"), rp::CommandKind::kStep);
  EXPECT_EQ(kind("+"), rp::CommandKind::kFaster);
  EXPECT_EQ(kind("-"), rp::CommandKind::kSlower);
  EXPECT_EQ(kind("q"), rp::CommandKind::kQuit);
  EXPECT_EQ(kind("quit"), rp::CommandKind::kQuit);
  const auto rate = rp::ParseCommand("rate 2.5");
  ASSERT_TRUE(rate.command);
  EXPECT_EQ(rate.command->kind, rp::CommandKind::kSetRate);
  EXPECT_DOUBLE_EQ(rate.command->rate, 2.5);

  const auto blank = rp::ParseCommand("   ");
  EXPECT_FALSE(blank.command);
  EXPECT_TRUE(blank.error.empty());
  for (const char* bad : {"x", "play", "rate", "rate fast", "rate 2x", "rate 0", "rate -1", "rate nan", "rate inf",
                          "rate 1e9", "p now", "s 3"}) {
    const auto r = rp::ParseCommand(bad);
    EXPECT_FALSE(r.command) << bad;
    EXPECT_FALSE(r.error.empty()) << bad;
  }
  EXPECT_NE(rp::ParseCommand("x").error.find("unknown command 'x'"), std::string::npos);
  EXPECT_NE(rp::ParseCommand("rate 0").error.find("outside"), std::string::npos);
}

TEST(PlaybackTest, SplitsStdinIntoLines) {
  rp::LineSplitter lines;
  lines.Feed("s\nst");
  EXPECT_EQ(lines.NextLine().value(), "s");
  EXPECT_FALSE(lines.NextLine());
  lines.Feed("ep\n\nq");
  EXPECT_EQ(lines.NextLine().value(), "step");
  EXPECT_EQ(lines.NextLine().value(), "");
  EXPECT_FALSE(lines.NextLine());
  lines.Finish();  // end of input: the unterminated last line counts
  EXPECT_EQ(lines.NextLine().value(), "q");
  EXPECT_FALSE(lines.NextLine());
}

namespace {

namespace mcap = avfed::mcap;
using avfed::msg::test::OscillatorState;
using avfed::msg::test::Scalar;

std::string TempFile(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("avfed-playback-" + std::to_string(getpid()) + "-" + name))
      .string();
}

// oscillator at 10/s over [0, 2] s, noise at 4/s, with the avfed channel metadata.
std::string WriteRecording(const std::string& name, std::uint64_t noise_hash = avfed::TypeTraits<Scalar>::kHash) {
  const std::string path = TempFile(name);
  mcap::Writer w(path);
  const auto osc_schema = w.AddSchemaFor<OscillatorState>();
  const auto scalar_schema = w.AddSchemaFor<Scalar>();
  const auto osc = w.AddDdsChannel(osc_schema, {"oscillator",
                                                avfed::TypeTraits<OscillatorState>::kName,
                                                avfed::TypeTraits<OscillatorState>::kHash,
                                                "",
                                                "oscillator",
                                                {}});
  const auto noise =
      w.AddDdsChannel(scalar_schema, {"noise", avfed::TypeTraits<Scalar>::kName, noise_hash, "", "noise", {}});
  for (int i = 0; i <= 20; ++i) {
    const std::uint64_t t = static_cast<std::uint64_t>(i) * kSec / 10;
    OscillatorState s{};
    s.header.instant = i;
    s.header.seq = static_cast<std::uint32_t>(i);
    s.position = 0.5 * i;
    w.WriteSample(osc, static_cast<std::uint32_t>(i), t, 0, s);
    if (i % 5 == 0) {  // the noise sample of an instant comes after the oscillator's in the file
      Scalar n{};
      n.header.instant = i;
      n.value = -i;
      w.WriteSample(noise, static_cast<std::uint32_t>(i / 5), t, 0, n);
    }
  }
  w.Close();
  return path;
}

}  // namespace

TEST(PlayPlanTest, SelectsTopicsAndTheTimeWindow) {
  const std::string file = WriteRecording("plan.mcap");
  rp::PlanOptions o;
  o.start_s = 0.5;
  o.end_s = 1.5;
  const rp::PlayPlan plan = rp::LoadPlayPlan(file, o);
  EXPECT_FALSE(plan.cut_short);
  EXPECT_TRUE(plan.warnings.empty());
  ASSERT_EQ(plan.topics.size(), 2u);
  ASSERT_EQ(plan.instants.size(), 11u);  // 0.5 .. 1.5 inclusive
  EXPECT_EQ(plan.instants.front().log_time_ns, kSec / 2);
  EXPECT_EQ(plan.instants.back().log_time_ns, 3 * kSec / 2);
  EXPECT_EQ(plan.instants[0].count, 2u);  // 0.5 s: oscillator and noise, in the file's order
  EXPECT_EQ(plan.topics[plan.samples[plan.instants[0].first].topic].topic, "oscillator");
  EXPECT_EQ(plan.topics[plan.samples[plan.instants[0].first + 1].topic].topic, "noise");
  EXPECT_EQ(plan.instants[1].count, 1u);
  // The decoded struct is the recorded sample.
  OscillatorState s{};
  std::memcpy(&s, plan.samples[plan.instants[3].first].plain.data(), sizeof s);
  EXPECT_EQ(s.header.instant, 8);
  EXPECT_DOUBLE_EQ(s.position, 4.0);

  rp::PlanOptions only_noise;
  only_noise.topics = {"no*", "nothing_*"};
  const rp::PlayPlan noise = rp::LoadPlayPlan(file, only_noise);
  ASSERT_EQ(noise.topics.size(), 1u);
  EXPECT_EQ(noise.instants.size(), 5u);
  ASSERT_EQ(noise.warnings.size(), 1u);
  EXPECT_NE(noise.warnings[0].find("'nothing_*' matches no recorded topic"), std::string::npos);
  std::filesystem::remove(file);
}

TEST(PlayPlanTest, RefusesBadRangesTopicsTypesAndFiles) {
  const std::string file = WriteRecording("bad.mcap");
  const auto error = [&](const rp::PlanOptions& o, const std::string& f = "") {
    try {
      rp::LoadPlayPlan(f.empty() ? file : f, o);
    } catch (const rp::PlayError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  rp::PlanOptions late;
  late.start_s = 2.5;
  EXPECT_NE(error(late).find("--start 2.5 is outside the recording's time range [0, 2] s of " + file),
            std::string::npos)
      << error(late);
  rp::PlanOptions beyond;
  beyond.end_s = 9;
  EXPECT_NE(error(beyond).find("--end 9 is outside"), std::string::npos) << error(beyond);
  rp::PlanOptions reversed;
  reversed.start_s = 1.5;
  reversed.end_s = 1.0;
  EXPECT_NE(error(reversed).find("--start 1.5 must be before --end 1"), std::string::npos) << error(reversed);
  rp::PlanOptions gap;  // noise has nothing in (0.5, 1.0)
  gap.topics = {"noise"};
  gap.start_s = 0.6;
  gap.end_s = 0.9;
  EXPECT_NE(error(gap).find("no sample in [0.6, 0.9] s"), std::string::npos) << error(gap);
  rp::PlanOptions none;
  none.topics = {"absent"};
  EXPECT_NE(error(none).find("no recorded topic matches --topics (recorded: oscillator, noise)"), std::string::npos)
      << error(none);

  const std::string wrong_hash = WriteRecording("hash.mcap", 0x1234);
  const std::string hash_error = error({}, wrong_hash);
  EXPECT_NE(hash_error.find("avfed::test::Scalar"), std::string::npos) << hash_error;
  EXPECT_NE(hash_error.find("0x0000000000001234"), std::string::npos) << hash_error;
  EXPECT_NE(hash_error.find(mcap::FormatTypeHash(avfed::TypeTraits<Scalar>::kHash)), std::string::npos) << hash_error;

  const std::string text = TempFile("not.mcap");
  std::ofstream(text) << "not an mcap file at all\n";
  EXPECT_NE(error({}, text).find(text), std::string::npos);
  EXPECT_NE(error({}, TempFile("missing.mcap")), "no error");

  // Cut short: the last complete chunk is the end.
  const auto size = std::filesystem::file_size(file);
  const std::string cut = TempFile("cut.mcap");
  std::filesystem::copy_file(file, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, size - 40);
  const rp::PlayPlan cut_plan = rp::LoadPlayPlan(cut, {});
  EXPECT_TRUE(cut_plan.cut_short);
  EXPECT_EQ(cut_plan.instants.size(), 21u);  // one chunk, before the summary: everything is readable
  for (const auto& f : {file, wrong_hash, text, cut}) std::filesystem::remove(f);
}
