// Samples of some topics of a recording, decoded and keyed by their instant:
//   std::map<std::int64_t, avfed::msg::GuidanceCommand> guidance;
//   ReadRecorded(file, Into("guidance", guidance), Into("helicopter", truth));
#pragma once
#include <cstdint>
#include <map>
#include <string>

#include "avfed/mcap/reader.hpp"
#include "avfed/type_ops.hpp"

namespace avfed::testing {

template <class T>
struct TopicSamples {
  std::string topic;
  std::map<std::int64_t, T>* samples;
};

template <class T>
TopicSamples<T> Into(std::string topic, std::map<std::int64_t, T>& samples) {
  return {std::move(topic), &samples};
}

template <class... T>
void ReadRecorded(const std::string& file, TopicSamples<T>... into) {
  const mcap::MappedFile mapped(file);
  const auto report = mcap::ScanFile(mapped.bytes());
  mcap::ScanFile(mapped.bytes(), [&](const mcap::MessageView& m) {
    const std::string& topic = report.channels.at(m.channel_id).topic;
    auto decode = [&](auto& sink) {
      if (topic != sink.topic) return;
      typename std::decay_t<decltype(*sink.samples)>::mapped_type v{};
      OpsOf<decltype(v)>().decode(m.data.data(), m.data.size(), &v);
      (*sink.samples)[v.header.instant] = v;
    };
    (decode(into), ...);
  });
}

}  // namespace avfed::testing
