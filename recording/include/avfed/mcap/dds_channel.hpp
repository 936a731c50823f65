// How avfed labels DDS topics in MCAP (the MCAP well-known-encodings registry has no convention for
// DDS; this one follows its "ros2idl" profile as closely as DDS allows):
// channel message_encoding "cdr", schema encoding "omgidl" with name = scoped IDL type name and
// data = TypeTraits<T>::kIdl, channel metadata keys
//   topic      the DDS topic name
//   type       scoped IDL type name (avfed::Stamp)
//   type_hash  avfed type hash, "0x" + 16 lower-case hex digits (TypeTraits<T>::kHash)
//   qos        free text, e.g. "reliable,keep_last(1),volatile"
//   producer   the producing federate(s)
// plus any extra keys the recorder adds.
//
// The recorder's metadata records (what `avfed replay` rebuilds a run from):
//   avfed.run      scenario_file, scenario_file_hash, scenario_text, scenario_hash, scenario_name,
//                  seed, duration_s, recorder, recorder_rate, recorder_version, vendor.<federate>,
//                  rate.<federate>
//   avfed.run.end  run_digest, messages, messages.<topic>
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "avfed/mcap/format.hpp"

namespace avfed::mcap {

inline constexpr const char* kRunMetadata = "avfed.run";
inline constexpr const char* kRunEndMetadata = "avfed.run.end";

struct DdsChannelInfo {
  std::string topic;
  std::string type_name;
  std::uint64_t type_hash = 0;
  std::string qos;
  std::string producer;
  StringMap extra;  // further keys, merged in (the five above win)
};

StringMap DdsChannelMetadata(const DdsChannelInfo& info);
std::string FormatTypeHash(std::uint64_t hash);                     // "0x00ab…" (16 hex digits)
std::optional<std::uint64_t> ParseTypeHash(std::string_view text);  // inverse; nullopt if malformed

// The replayer's guard: throws McapError (record "Channel") unless the channel records
// `type_name` with `live_hash`, naming the topic, the type and both hashes.
void RequireChannelType(const Channel& channel, std::string_view type_name, std::uint64_t live_hash);

}  // namespace avfed::mcap
