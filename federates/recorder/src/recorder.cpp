#include "avfed/recorder/recorder.hpp"
#include "avfed/fedkit/log.hpp"

#include <xxhash.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "avfed/mcap/dds_channel.hpp"
#include "avfed/mcap/writer.hpp"

namespace avfed::recorder {

using fedkit::Context;
using fedkit::Core;
using fedkit::MatchesAny;
using fedkit::StepInfo;

namespace {

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t WallNanoseconds() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

class Recorder : public Core {
 public:
  explicit Recorder(Context& ctx) : ctx_(ctx) {
    const auto& cfg = ctx.config();
    // A relative path is relative to the scenario file, so every host resolves it the same way.
    const std::filesystem::path file = cfg.Path("file");
    const auto include = cfg.Strings("include", std::vector<std::string>{"*"});
    const auto exclude = cfg.Strings("exclude", std::vector<std::string>{});
    const std::string compression = cfg.String("compression", "zstd");
    if (compression != "zstd" && compression != "none") cfg.Fail("compression", "must be \"zstd\" or \"none\"");
    const double chunk_seconds = cfg.Number("chunk_seconds", 1.0);
    if (!(chunk_seconds > 0)) cfg.Fail("chunk_seconds", "must be positive");

    mcap::WriterOptions wo;
    wo.compression = compression == "zstd" ? mcap::Compression::kZstd : mcap::Compression::kNone;
    wo.chunk_duration_ns = static_cast<std::uint64_t>(chunk_seconds * 1e9);
    wo.background_io = true;  // the step only serializes; compression and write(2) run beside it

    // Topics to record, checked before the file is created.
    std::vector<const fedkit::PublishedTopic*> chosen;
    for (const auto& t : ctx.Topics()) {
      if (!MatchesAny(include, t.topic) || MatchesAny(exclude, t.topic)) continue;
      if (!t.type) {
        // Another build's type: there is no IDL text or codec for it here.
        log::Warning("avfed-recorder", "federate '" + ctx.name() + "': topic '" + t.topic + "' of '" + t.producer +
                                           "' has type " + t.type_name +
                                           ", which no library loaded here provides (load its plugin); not recorded");
        continue;
      }
      if (const fedkit::FederateSpec* p = ctx.scenario().Find(t.producer); p && ctx.rate() < p->rate)
        // A slower recorder would see only some of the producer's samples.
        throw fedkit::ScenarioError(ctx.scenario().file + ": federate '" + ctx.name() + "': key 'rate' " +
                                    ctx.rate().ToString() + " is below the rate " + p->rate.ToString() + " of '" +
                                    t.producer + "', whose topic '" + t.topic +
                                    "' it records (a recorder must run at least as fast as every producer it records)");
      chosen.push_back(&t);
    }
    if (chosen.empty())
      log::Warning("avfed-recorder", "federate '" + ctx.name() + "': include/exclude filter matches none of the " +
                                         std::to_string(ctx.Topics().size()) + " topic(s) of the run; " + file.string() +
                                         " will hold no messages");

    file_ = file.string();
    writer_options_ = wo;
    // The schedule orders federates by layer, then name. Reading every topic puts the recorder in
    // a layer below every publisher, so it comes after all of them and renumbers none: a filtered
    // recorder must not read fewer topics, only write fewer.
    for (const auto& t : ctx.Topics()) {
      if (!t.type) continue;
      const bool recorded = std::find(chosen.begin(), chosen.end(), &t) != chosen.end();
      channels_.push_back(Channel{ctx.InRaw(t.topic, *t.type), 0, t, recorded});
      if (recorded) ++recorded_channels_;
    }
  }

  // The file is created here, not in the constructor: `avfed schedule` and the other read-only
  // commands construct cores, and must never truncate a recording.
  void Start() override {
    writer_ = std::make_unique<mcap::Writer>(file_, writer_options_);
    mcap::StringMap start;
    start["scenario_file"] = ctx_.scenario().file;
    const std::string scenario_text = ReadWhole(ctx_.scenario().file);
    start["scenario_file_hash"] = fedkit::Hex(XXH3_64bits(scenario_text.data(), scenario_text.size()));
    start["scenario_text"] = scenario_text;  // `avfed replay FILE` rebuilds the run from it
    start["scenario_hash"] = fedkit::Hex(ctx_.scenario().hash);
    start["scenario_name"] = ctx_.scenario().name;
    start["seed"] = std::to_string(ctx_.seed());
    start["duration_s"] = ctx_.scenario().duration.ToString();
    start["recorder"] = ctx_.name();
    start["recorder_rate"] = ctx_.rate().ToString();
    start["recorder_version"] = kRecorderVersion;
    std::map<std::string, std::uint16_t> schema_of;
    for (auto& c : channels_) {
      if (!c.recorded) continue;
      const fedkit::PublishedTopic& t = c.topic;
      start["vendor." + t.producer] = t.vendor;
      if (const auto* p = ctx_.scenario().Find(t.producer)) start["rate." + t.producer] = p->rate.ToString();
      auto [it, fresh] = schema_of.emplace(t.type->name, 0);
      if (fresh) it->second = writer_->AddSchema(t.type->name, "omgidl", t.type->idl);
      mcap::DdsChannelInfo info;
      info.topic = t.topic;
      info.type_name = t.type->name;
      info.type_hash = t.type->hash;
      info.qos = "reliable,keep_all,volatile";
      info.producer = t.producer;
      info.extra["vendor"] = t.vendor;
      c.channel = writer_->AddDdsChannel(it->second, info);
    }
    writer_->WriteMetadata(mcap::kRunMetadata, start);
  }

  void Step(const StepInfo& s) override {
    const std::uint64_t wall = WallNanoseconds();
    for (auto& c : channels_) {
      if (!c.recorded) continue;
      const void* sample = c.in.Get();
      if (!sample) continue;
      // Same-instant inputs repeat a slower producer's latest sample: write each stamp once.
      const msg::Stamp* h = c.in.type().header(const_cast<void*>(sample));
      if (c.last_instant && *c.last_instant == h->instant) continue;
      c.last_instant = h->instant;
      c.in.type().encode(sample, bytes_);
      writer_->WriteMessage(c.channel, h->seq, mcap::TicksToNanoseconds(h->instant, s.tick.num, s.tick.den), wall,
                            bytes_);
      ++c.count;
    }
  }

  void Finish() override {
    if (!writer_) return;
    mcap::StringMap end;
    end["run_digest"] = ctx_.run_digest();
    std::uint64_t total = 0;
    for (const auto& c : channels_) {
      if (!c.recorded) continue;
      end["messages." + c.in.topic()] = std::to_string(c.count);
      total += c.count;
    }
    end["messages"] = std::to_string(total);
    writer_->WriteMetadata(mcap::kRunEndMetadata, end);
    const mcap::WriterTotals t = writer_->Close();
    log::Info("avfed-recorder", file_ + ": " + std::to_string(t.message_count) + " messages on " +
                                    std::to_string(recorded_channels_) + " channel(s), " + std::to_string(t.chunk_count) +
                                    " chunk(s), " + std::to_string(t.file_bytes) + " bytes");
  }

 private:
  struct Channel {
    fedkit::RawInput in;
    std::uint16_t channel;
    fedkit::PublishedTopic topic;
    bool recorded;  // false: read only to keep the recorder last in the schedule (see above)
    std::optional<clock::Instant> last_instant{};
    std::uint64_t count = 0;
  };
  Context ctx_;                           // a copy: the one passed to the constructor is a temporary of the executive
  std::unique_ptr<mcap::Writer> writer_;  // created by Start
  mcap::WriterOptions writer_options_;
  std::string file_;
  std::vector<Channel> channels_;
  std::size_t recorded_channels_ = 0;
  std::vector<std::uint8_t> bytes_;
};

AVFED_REGISTER_OBSERVER(Recorder, "recorder");

}  // namespace

}  // namespace avfed::recorder
