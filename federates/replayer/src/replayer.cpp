#include "avfed/replayer/replayer.hpp"
#include "avfed/fedkit/log.hpp"

#include <cstdio>
#include <filesystem>
#include <map>

#include "avfed/mcap/dds_channel.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/replayer/channel_type.hpp"

namespace avfed::replayer {

using fedkit::Context;
using fedkit::Core;
using fedkit::StepInfo;

namespace {

class Replayer : public Core {
 public:
  explicit Replayer(Context& ctx) : name_(ctx.name()) {
    const auto& cfg = ctx.config();
    cfg.Claim("original");  // the replaced federate's own config, kept for those who read it
    const std::filesystem::path file = cfg.Path("file");  // relative to the scenario file
    file_ = file.string();
    const std::string producer = cfg.String("producer", ctx.name());
    const auto topics = cfg.Strings("topics", std::vector<std::string>{"*"});
    const std::string where = "federate '" + name_ + "': replay file " + file_ + ": ";

    mcap::ScanReport report;
    std::map<std::uint16_t, Track*> by_channel;
    try {
      const mcap::MappedFile mapped(file);
      report = mcap::ScanFile(mapped.bytes());
      for (const auto& [id, ch] : report.channels) {
        if (ChannelMeta(ch, "producer") != producer || !fedkit::MatchesAny(topics, ch.topic)) continue;
        tracks_.push_back(std::make_unique<Track>(Track{ctx.OutRaw(ch.topic, LiveTypeOf(ch)), {}}));
        by_channel[id] = tracks_.back().get();
      }
      // Same-instant inputs the original read: declared (and ignored) only so that the schedule
      // puts the replayer in the original's layer, hence at the original's index.
      for (const std::string& topic : cfg.Strings("inputs", std::vector<std::string>{})) {
        const TypeOps* type = nullptr;
        for (const auto& [id, ch] : report.channels)
          if (ch.topic == topic) type = FindType(ChannelMeta(ch, "type"));
        if (!type)
          throw std::runtime_error("key 'inputs': topic '" + topic +
                                   "' is not recorded with a type this program was built with");
        layer_inputs_.push_back(ctx.InRaw(topic, *type));
      }
      if (tracks_.empty())
        throw std::runtime_error("no channel with producer '" + producer +
                                 "' matches topics filter (channels: " + std::to_string(report.channels.size()) + ")");
      for (const auto& m : report.metadata) {
        auto it = m.entries.find("rate." + producer);
        if (m.name == mcap::kRunMetadata && it != m.entries.end() && clock::Rational::Parse(it->second) != ctx.rate())
          throw fedkit::ScenarioError(ctx.scenario().file + ": federate '" + name_ + "': key 'rate' " +
                                      ctx.rate().ToString() + " differs from the recorded rate " + it->second +
                                      " of '" + producer + "' (" + file_ + ")");
      }
      std::vector<std::uint8_t> plain;
      mcap::ScanFile(mapped.bytes(), [&](const mcap::MessageView& m) {
        auto it = by_channel.find(m.channel_id);
        if (it == by_channel.end()) return;
        const TypeOps& type = it->second->out.type();
        plain.assign(type.size, 0);
        type.decode(m.data.data(), m.data.size(), plain.data());
        it->second->samples[type.header(plain.data())->instant] = plain;
      });
    } catch (const fedkit::ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error(where + e.what());
    }
    if (report.truncated)
      log::Warning("avfed-replayer",
                   where + "the file was cut short (" + report.truncation + "); it replays to its last complete chunk");
  }

  void Step(const StepInfo& s) override {
    for (auto& t : tracks_) {
      auto it = t->samples.find(s.instant);
      if (it == t->samples.end())
        throw std::runtime_error("federate '" + name_ + "': replay file " + file_ + " has no sample of topic '" +
                                 t->out.topic() + "' at instant " + std::to_string(s.instant) +
                                 " (t = " + std::to_string(s.time_s) + " s)");
      t->out.Write(it->second.data());
    }
  }

 private:
  struct Track {
    fedkit::RawOutput out;
    std::map<clock::Instant, std::vector<std::uint8_t>> samples;  // plain structs by header instant
  };
  std::string name_;
  std::string file_;
  std::vector<std::unique_ptr<Track>> tracks_;
  std::vector<fedkit::RawInput> layer_inputs_;
};

AVFED_REGISTER_FEDERATE(Replayer, "replay");

}  // namespace

}  // namespace avfed::replayer
