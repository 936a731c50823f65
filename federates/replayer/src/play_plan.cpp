#include "avfed/replayer/play_plan.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <map>

#include "avfed/mcap/dds_channel.hpp"
#include "avfed/replayer/channel_type.hpp"
#include "avfed/mcap/reader.hpp"

namespace avfed::replayer {

namespace {

std::string Seconds(std::uint64_t ns) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", LogNsToSeconds(ns));
  return buf;
}

std::uint64_t OptionTime(const char* option, double seconds, const std::string& range) {
  if (!(seconds >= 0) || !std::isfinite(seconds))
    throw PlayError(std::string(option) + " " + std::to_string(seconds) + ": not a time in " + range);
  return SecondsToLogNs(seconds);
}

}  // namespace

std::vector<std::uint64_t> PlayPlan::InstantTimes() const {
  std::vector<std::uint64_t> out;
  out.reserve(instants.size());
  for (const auto& i : instants) out.push_back(i.log_time_ns);
  return out;
}

PlayPlan LoadPlayPlan(const std::filesystem::path& path, const PlanOptions& options) {
  const std::string file = path.string();
  PlayPlan plan;
  try {
    const mcap::MappedFile mapped(path);
    const mcap::ScanReport report = mcap::ScanFile(mapped.bytes());
    if (report.truncated) {
      plan.cut_short = true;
      plan.cut_short_reason = report.truncation;
    }
    if (report.message_count == 0) throw PlayError(file + ": the recording holds no messages");
    plan.file_start_ns = report.message_start_time;
    plan.file_end_ns = report.message_end_time;

    // Channels: fnmatch selection, then the live type and its hash (the replayer's guard).
    std::map<std::uint16_t, std::size_t> topic_of_channel;
    std::vector<bool> pattern_used(options.topics.size(), false);
    for (const auto& [id, ch] : report.channels) {
      bool selected = false;
      for (std::size_t p = 0; p < options.topics.size(); ++p)
        if (fnmatch(options.topics[p].c_str(), ch.topic.c_str(), 0) == 0) selected = pattern_used[p] = true;
      if (!selected) continue;
      const TypeOps* live = &LiveTypeOf(ch);  // errors get the file name below
      // Two channels of one topic (several producers) share one writer when their types agree.
      // A named reference: clang 14 cannot capture a structured binding in a lambda.
      const std::string& topic = ch.topic;
      auto same =
          std::find_if(plan.topics.begin(), plan.topics.end(), [&](const PlayTopic& t) { return t.topic == topic; });
      if (same != plan.topics.end() && same->type != live)
        throw PlayError(file + ": topic '" + ch.topic + "' is recorded with two types (" + same->type->name + ", " +
                        live->name + ")");
      if (same == plan.topics.end()) {
        plan.topics.push_back({ch.topic, live, 0});
        same = plan.topics.end() - 1;
      }
      topic_of_channel[id] = static_cast<std::size_t>(same - plan.topics.begin());
    }
    for (std::size_t p = 0; p < options.topics.size(); ++p)
      if (!pattern_used[p])
        plan.warnings.push_back(file + ": --topics pattern '" + options.topics[p] + "' matches no recorded topic");
    if (plan.topics.empty()) {
      std::string recorded;
      for (const auto& [id, ch] : report.channels) recorded += (recorded.empty() ? "" : ", ") + ch.topic;
      throw PlayError(file + ": no recorded topic matches --topics (recorded: " + recorded + ")");
    }

    // The time window, checked against the whole file's range.
    const std::string range = "the recording's time range [" + Seconds(plan.file_start_ns) + ", " +
                              Seconds(plan.file_end_ns) + "] s of " + file;
    plan.start_ns = options.start_s ? OptionTime("--start", *options.start_s, range) : plan.file_start_ns;
    plan.end_ns = options.end_s ? OptionTime("--end", *options.end_s, range) : plan.file_end_ns;
    if (plan.start_ns < plan.file_start_ns || plan.start_ns > plan.file_end_ns)
      throw PlayError("--start " + Seconds(plan.start_ns) + " is outside " + range);
    if (plan.end_ns < plan.file_start_ns || plan.end_ns > plan.file_end_ns)
      throw PlayError("--end " + Seconds(plan.end_ns) + " is outside " + range);
    if (plan.start_ns >= plan.end_ns)
      throw PlayError("--start " + Seconds(plan.start_ns) + " must be before --end " + Seconds(plan.end_ns) + " (" +
                      range + ")");

    std::uint64_t message_number = 0;
    mcap::ScanFile(mapped.bytes(), [&](const mcap::MessageView& m) {
      ++message_number;
      auto it = topic_of_channel.find(m.channel_id);
      if (it == topic_of_channel.end() || m.log_time < plan.start_ns || m.log_time > plan.end_ns) return;
      const TypeOps& type = *plan.topics[it->second].type;
      PlaySample sample{m.log_time, it->second, std::vector<std::uint8_t>(type.size, 0)};
      try {
        type.decode(m.data.data(), m.data.size(), sample.plain.data());
      } catch (const std::exception& e) {
        throw PlayError(file + ": topic '" + plan.topics[it->second].topic + "', message " +
                        std::to_string(message_number) + " (log_time " + std::to_string(m.log_time) +
                        " ns) does not decode as " + type.name + ": " + e.what());
      }
      ++plan.topics[it->second].samples;
      plan.samples.push_back(std::move(sample));
    });
  } catch (const PlayError&) {
    throw;
  } catch (const std::exception& e) {
    throw PlayError(file + ": " + e.what());
  }
  // Instants in log-time order; samples of one instant keep the file's order.
  std::stable_sort(plan.samples.begin(), plan.samples.end(),
                   [](const PlaySample& a, const PlaySample& b) { return a.log_time_ns < b.log_time_ns; });
  std::vector<std::uint64_t> times;
  times.reserve(plan.samples.size());
  for (const auto& s : plan.samples) times.push_back(s.log_time_ns);
  plan.instants = GroupInstants(times, plan.start_ns, plan.end_ns);
  if (plan.instants.empty())
    throw PlayError(file + ": the selected topics have no sample in [" + Seconds(plan.start_ns) + ", " +
                    Seconds(plan.end_ns) + "] s");
  return plan;
}

}  // namespace avfed::replayer
