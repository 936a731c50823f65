#include "avfed/mcap/dds_channel.hpp"

#include <charconv>

namespace avfed::mcap {

std::string FormatTypeHash(std::uint64_t hash) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  for (int i = 15; i >= 0; --i) s.push_back(digits[(hash >> (4 * i)) & 0xF]);
  return s;
}

std::optional<std::uint64_t> ParseTypeHash(std::string_view text) {
  if (text.size() < 3 || text.size() > 18 || text[0] != '0' || (text[1] != 'x' && text[1] != 'X')) return std::nullopt;
  std::uint64_t v = 0;
  const auto [p, ec] = std::from_chars(text.data() + 2, text.data() + text.size(), v, 16);
  if (ec != std::errc() || p != text.data() + text.size()) return std::nullopt;
  return v;
}

StringMap DdsChannelMetadata(const DdsChannelInfo& info) {
  StringMap m = info.extra;
  m["topic"] = info.topic;
  m["type"] = info.type_name;
  m["type_hash"] = FormatTypeHash(info.type_hash);
  m["qos"] = info.qos;
  m["producer"] = info.producer;
  return m;
}

void RequireChannelType(const Channel& channel, std::string_view type_name, std::uint64_t live_hash) {
  auto get = [&](const char* key) -> std::string {
    auto it = channel.metadata.find(key);
    return it == channel.metadata.end() ? std::string() : it->second;
  };
  const std::string recorded_type = get("type");
  const std::string recorded_hash_text = get("type_hash");
  const std::optional<std::uint64_t> recorded_hash = ParseTypeHash(recorded_hash_text);
  if (recorded_type == type_name && recorded_hash && *recorded_hash == live_hash) return;
  throw McapError("topic '" + channel.topic + "' was recorded as type '" + recorded_type + "' with hash " +
                      (recorded_hash_text.empty() ? std::string("(none)") : recorded_hash_text) +
                      ", but the live IDL has '" + std::string(type_name) + "' with hash " + FormatTypeHash(live_hash),
                  0, "Channel");
}

}  // namespace avfed::mcap
