// Shared helpers for the recording tests: temporary files and a synthetic multi-channel run.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "avfed/mcap/writer.hpp"

namespace avfed::mcap::test {

// Per-process scratch directory, removed when the test program ends (mcap_roundtrip_test.cpp).
inline std::filesystem::path TempDir() {
  return std::filesystem::temp_directory_path() / ("avfed_mcap_test_" + std::to_string(::getpid()));
}

inline std::filesystem::path TempPath(const std::string& name) {
  const auto dir = TempDir();
  std::filesystem::create_directories(dir);
  return dir / name;
}

inline std::vector<std::uint8_t> ReadAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void WriteAll(const std::filesystem::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

struct ExpectedMessage {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::uint64_t publish_time;
  std::vector<std::uint8_t> data;
  friend bool operator==(const ExpectedMessage&, const ExpectedMessage&) = default;
};

// Deterministic payload of varying length (opaque bytes: the container does not care).
inline std::vector<std::uint8_t> Payload(std::uint32_t channel, std::uint32_t seq) {
  std::vector<std::uint8_t> p(4 + (seq * 7 + channel * 13) % 90);
  std::uint32_t x = channel * 2654435761u ^ (seq + 1) * 40503u;
  for (auto& b : p) {
    x = x * 1664525u + 1013904223u;
    b = static_cast<std::uint8_t>(x >> 24);
  }
  return p;
}

// `count` messages round-robin on `channels` opaque channels, 10 ms of logical time apart.
inline std::vector<ExpectedMessage> WriteSyntheticRun(Writer& w, int channels, int count) {
  const std::uint16_t schema = w.AddSchema("test::Blob", "omgidl", "module test { struct Blob { octet b; }; };");
  std::vector<std::uint16_t> ids;
  for (int c = 0; c < channels; ++c)
    ids.push_back(w.AddChannel(schema, "/test/topic" + std::to_string(c), "application/octet-stream",
                               {{"index", std::to_string(c)}}));
  std::vector<ExpectedMessage> out;
  std::vector<std::uint32_t> seq(channels, 0);
  for (int i = 0; i < count; ++i) {
    const int c = i % channels;
    ExpectedMessage m{ids[c], seq[c], 1'000'000'000ull + 10'000'000ull * static_cast<std::uint64_t>(i),
                      1'700'000'000'000'000'000ull + static_cast<std::uint64_t>(i), Payload(c, seq[c])};
    ++seq[c];
    w.WriteMessage(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace avfed::mcap::test
