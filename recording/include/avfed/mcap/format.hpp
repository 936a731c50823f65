// MCAP container format (public specification, foxglove/mcap website/docs/spec/index.md, major
// version 0): record opcodes, the records avfed writes and reads, and the error type every
// reader and writer failure is reported with.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace avfed::mcap {

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': starts and ends every file.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
inline constexpr std::size_t kMagicSize = sizeof kMagic;
// Opcode byte + uint64 content length.
inline constexpr std::size_t kRecordPrefixSize = 9;
// Footer content: summary_start, summary_offset_start (uint64 each), summary_crc (uint32).
inline constexpr std::size_t kFooterContentSize = 20;

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// "Header", "Chunk", … or "opcode 0x42" for an opcode the spec does not define.
std::string OpcodeName(std::uint8_t opcode);

// Map<string, string> of the spec: keys unique, serialized in key order.
using StringMap = std::map<std::string, std::string>;

enum class Compression { kNone, kZstd };
std::string_view CompressionName(Compression c);  // "" or "zstd", as written in Chunk records

struct Header {
  std::string profile;
  std::string library;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;  // IDL text for "omgidl"; bytes in general
  friend bool operator==(const Schema&, const Schema&) = default;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  StringMap metadata;
  friend bool operator==(const Channel&, const Channel&) = default;
};

struct MetadataRecord {
  std::string name;
  StringMap entries;
  friend bool operator==(const MetadataRecord&, const MetadataRecord&) = default;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;  // whole record, opcode and length prefix included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
};

// Every failure reading or writing MCAP. For input errors offset() is the byte offset in the file
// (for records inside a chunk: the chunk's offset, and the message says where inside it) and
// record() names the record being read ("Chunk", "Footer", "magic", …).
class McapError : public std::runtime_error {
 public:
  McapError(const std::string& what, std::uint64_t offset, std::string record);
  std::uint64_t offset() const { return offset_; }
  const std::string& record() const { return record_; }

 private:
  std::uint64_t offset_;
  std::string record_;
};

}  // namespace avfed::mcap
