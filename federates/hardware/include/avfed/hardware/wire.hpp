// The hardware-proxy wire format (docs/hardware-proxy.md): a 28-byte little-endian header and a
// body of the IDL type's XCDR1 bytes, checked by a CRC-32. Pure byte handling: no sockets, no DDS.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace avfed::hardware {

inline constexpr std::uint8_t kMagic[4] = {'A', 'V', 'H', 'W'};
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kHeaderSize = 28;
inline constexpr std::uint32_t kMaxBody = 60000;  // fits one UDP datagram

enum class MessageKind : std::uint8_t { kHello = 1, kHelloAck = 2, kInput = 3, kOutput = 4 };

struct Message {
  MessageKind kind = MessageKind::kInput;
  std::uint16_t topic = 0;     // input index (kInput) or output index (kOutput), declaration order
  std::uint32_t sequence = 0;  // frame number from 0 (the same for every message of one frame)
  std::int64_t instant = 0;    // logical instant in base ticks
  std::vector<std::uint8_t> body;
};

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320; the value of zlib's crc32).
std::uint32_t Crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

std::vector<std::uint8_t> Encode(const Message& m);
// Parses one whole message; nullopt with `why` set when the bytes are not one (bad magic, version,
// kind, length or CRC).
std::optional<Message> Decode(const std::uint8_t* data, std::size_t size, std::string* why);

// HELLO (proxy -> device) and HELLO_ACK (device -> proxy) body: who speaks and its ports.
struct PortInfo {
  std::string topic;
  std::uint64_t type_hash = 0;
};
struct Hello {
  std::uint64_t seed = 0;
  std::int64_t tick_numerator = 1, tick_denominator = 1;  // the run's base tick in seconds
  std::int64_t period = 1;                                // the federate's period in ticks
  std::string name;                                       // the federate the device stands in for
  std::vector<PortInfo> inputs, outputs;
};
std::vector<std::uint8_t> EncodeHello(const Hello& h);
std::optional<Hello> DecodeHello(const std::vector<std::uint8_t>& body, std::string* why);

// Little-endian helpers for the body codecs.
void PutU16(std::vector<std::uint8_t>& out, std::uint16_t v);
void PutU32(std::vector<std::uint8_t>& out, std::uint32_t v);
void PutU64(std::vector<std::uint8_t>& out, std::uint64_t v);

}  // namespace avfed::hardware
