// What the replayer and `avfed play` both need of a recorded avfed channel: its metadata, and the
// live IDL type it must be decoded with.
#pragma once
#include <stdexcept>
#include <string>

#include "avfed/mcap/dds_channel.hpp"
#include "avfed/mcap/format.hpp"
#include "avfed/type_ops.hpp"

namespace avfed::replayer {

// A channel metadata value ("" when absent).
inline std::string ChannelMeta(const mcap::Channel& c, const std::string& key) {
  auto it = c.metadata.find(key);
  return it == c.metadata.end() ? std::string() : it->second;
}

// The type of this build the channel was recorded with (its 'type' metadata), refused with the
// topic and type name when absent or unknown, and with both hashes when the IDL differs.
inline const TypeOps& LiveTypeOf(const mcap::Channel& ch) {
  const std::string type_name = ChannelMeta(ch, "type");
  if (type_name.empty())
    throw std::runtime_error("channel '" + ch.topic + "' has no avfed 'type' metadata (not recorded by avfed?)");
  const TypeOps* live = FindType(type_name);
  if (!live)
    throw std::runtime_error("channel '" + ch.topic + "' has type '" + type_name +
                             "', which this program was not built with");
  mcap::RequireChannelType(ch, live->name, live->hash);
  return *live;
}

}  // namespace avfed::replayer
