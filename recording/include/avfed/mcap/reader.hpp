// MCAP reader over an in-memory (or memory-mapped) file image.
//
// Two ways in:
//  * ScanFile: linear scan from the start, the way to read a file a crash cut short. It delivers
//    every message of every complete chunk (and of unchunked Message records) and reports where
//    the readable part ends. It validates as it goes: magic, record lengths, chunk CRCs, the
//    data-section CRC, compression, channel and schema references.
//  * ReadSummary + ReadIndexedMessages: footer → summary section → chunk indexes, the fast path
//    for complete files; messages come back in log_time order.
//
// Input is untrusted: every malformation is a McapError with the byte offset and the record
// name; nothing asserts, nothing allocates more than the limits below, nothing loops forever
// (every step consumes at least one record prefix).
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "avfed/mcap/format.hpp"

namespace avfed::mcap {

// Read-only view of a file (mmap). Move-only. Throws McapError when the file cannot be opened.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::span<const std::uint8_t> data;  // valid only during the callback
  std::uint64_t chunk_offset = 0;      // file offset of the enclosing Chunk (0 = not in a chunk)
};
using MessageCallback = std::function<void(const MessageView&)>;

struct ScanOptions {
  // true: a file that ends early (no footer, or a record cut off) is reported in
  // ScanReport::truncated. false: it is a McapError.
  bool allow_truncation = true;
  bool verify_crcs = true;
  // Largest chunk the reader decompresses (guards against absurd uncompressed_size fields).
  std::uint64_t max_chunk_uncompressed_bytes = 1ull << 30;
  // true: damage (bad CRC, bad lengths inside a record, unknown compression …) ends the scan and
  // is reported in ScanReport::corrupt/error, keeping everything read before it ("recover").
  // false: damage is a McapError. Bad leading magic is always a McapError.
  bool report_corruption = false;
};

struct ScanReport {
  Header header;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<MetadataRecord> metadata;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  std::uint64_t message_count = 0;
  std::uint64_t chunk_count = 0;
  std::uint64_t attachment_count = 0;
  std::uint64_t compressed_chunk_bytes = 0;
  std::uint64_t uncompressed_chunk_bytes = 0;
  std::uint64_t message_start_time = 0;  // 0 when there are no messages
  std::uint64_t message_end_time = 0;
  bool data_end_seen = false;
  bool footer_seen = false;  // footer + trailing magic, i.e. the file is complete
  bool truncated = false;
  std::uint64_t truncated_at = 0;  // bytes [0, truncated_at) were read; the rest is lost
  std::string truncation;          // what was cut off, e.g. "the Chunk record at byte 4242 needs …"
  bool corrupt = false;            // report_corruption only: the scan stopped at damage
  std::uint64_t corrupt_at = 0;    // McapError::offset() of that damage
  std::string error;               // McapError::what() of that damage
  std::uint64_t file_size = 0;
};

ScanReport ScanFile(std::span<const std::uint8_t> file, const MessageCallback& on_message = {},
                    const ScanOptions& options = {});

struct Summary {
  Header header;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
};

// Footer, summary CRC, summary records. Throws McapError when the file has no valid footer and
// trailing magic (a truncated file: use ScanFile) or the summary is malformed.
Summary ReadSummary(std::span<const std::uint8_t> file);
// The Metadata records the summary's MetadataIndex points at.
std::vector<MetadataRecord> ReadIndexedMetadata(std::span<const std::uint8_t> file, const Summary& summary);

struct IndexedReadOptions {
  std::uint64_t start_time = 0;                // inclusive
  std::uint64_t end_time = ~std::uint64_t{0};  // inclusive
  std::vector<std::uint16_t> channel_ids;      // empty = all
  std::uint64_t max_chunk_uncompressed_bytes = 1ull << 30;
};
// Messages in log_time order (ties: file order), through the chunk indexes.
void ReadIndexedMessages(std::span<const std::uint8_t> file, const Summary& summary, const MessageCallback& on_message,
                         const IndexedReadOptions& options = {});

// Strict validation: ScanFile without truncation tolerance, then the summary, then the summary
// against what the scan found (statistics counts, chunk indexes, channel copies). Throws the
// first McapError; returns the scan report when everything agrees.
ScanReport ValidateFile(std::span<const std::uint8_t> file);

}  // namespace avfed::mcap
