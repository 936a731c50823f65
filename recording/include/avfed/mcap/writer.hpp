// MCAP writer: chunked, indexed, optionally zstd-compressed, crash-tolerant.
//
// File layout written:
//   Magic Header
//   { Schema | Channel | Metadata | Chunk MessageIndex* }*      (data section, append-only)
//   DataEnd(data_section_crc)
//   Schema* Channel* Statistics ChunkIndex* MetadataIndex*       (summary, grouped by opcode)
//   SummaryOffset*  Footer(summary_crc)  Magic
//
// Schema and Channel records go straight to the data section when they are added (before any
// chunk holding their messages); Messages go into the open chunk. A chunk is closed when its
// uncompressed records reach chunk_size_bytes, or before a message whose log_time lies
// chunk_duration_ns or more after the chunk's first message. Each closed chunk, with its
// MessageIndex records, is written with one write(2) call, so a process killed at any point
// leaves a file whose complete chunks a stream reader recovers (see reader.hpp).
//
// Not thread-safe: one writer per thread, or serialize calls (background_io adds an internal
// I/O thread but does not make the API callable from several threads).
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "avfed/codec.hpp"
#include "avfed/mcap/dds_channel.hpp"
#include "avfed/mcap/format.hpp"

namespace avfed::mcap {

struct WriterOptions {
  // There is no DDS profile in the MCAP registry (only ros1, ros2): avfed writes an empty profile
  // rather than claiming "ros2" conformance it does not have.
  std::string profile;
  std::string library = "avfed-mcap 0.1";
  Compression compression = Compression::kZstd;
  int zstd_level = 1;  // level 3 measured 2x slower for ~4 % smaller chunks (bench/mcap_writer_bench)
  std::uint64_t chunk_size_bytes = 1u << 20;        // uncompressed records per chunk
  std::uint64_t chunk_duration_ns = 1'000'000'000;  // logical time per chunk (0 = no limit)
  bool fsync_each_chunk = false;                    // also survive a power cut, at a cost
  // true: compression and write(2) run on a writer-owned thread, so the caller only serializes
  // messages into the open chunk. At most max_queued_chunks sealed chunks (and records) wait
  // for that thread; beyond that the caller blocks. A crash then loses the open chunk plus
  // whatever is still queued (messages_pending()). I/O errors surface at the next call or Close().
  bool background_io = false;
  std::size_t max_queued_chunks = 2;
};

// What Close() wrote, for logs and tests.
struct WriterTotals {
  std::uint64_t message_count = 0;
  std::uint64_t chunk_count = 0;
  std::uint64_t uncompressed_chunk_bytes = 0;  // sum of Chunk.uncompressed_size
  std::uint64_t compressed_chunk_bytes = 0;    // sum of Chunk records' records field
  std::uint64_t file_bytes = 0;
};

class Writer {
 public:
  // Creates (truncates) the file and writes magic + Header. Throws McapError (offset 0).
  Writer(const std::filesystem::path& path, WriterOptions options = {});
  ~Writer();  // Close()s if still open; errors are swallowed, call Close() to see them
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Returns the new schema id (1, 2, …). A schema identical to an earlier one returns that id.
  std::uint16_t AddSchema(std::string_view name, std::string_view encoding, std::string_view data);
  // omgidl schema of a generated type: name TypeTraits<T>::kName, data TypeTraits<T>::kIdl.
  template <class T>
  std::uint16_t AddSchemaFor();

  // Returns the new channel id (0, 1, …). schema_id 0 = no schema.
  std::uint16_t AddChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                           const StringMap& metadata);
  // Channel with message_encoding "cdr" and DdsChannelMetadata(info).
  std::uint16_t AddDdsChannel(std::uint16_t schema_id, const DdsChannelInfo& info);

  // Appends one message to the open chunk. data is the whole serialized payload (for cdr: the
  // 4-byte encapsulation header included). Throws McapError for an unknown channel.
  void WriteMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                    std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  // Encodes a generated type to XCDR1 (avfed/codec.hpp) and writes it.
  template <class T>
  void WriteSample(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, const T& value);

  // A Metadata record (scenario, seeds, versions, vendor mix, run digest …). Closes the open chunk
  // first so the record lands after every message written so far.
  void WriteMetadata(std::string_view name, const StringMap& entries);

  // Closes the open chunk (if it holds anything) and writes it to the file.
  void FlushChunk();
  // FlushChunk, DataEnd, summary, footer, magic; closes the file. Idempotent.
  WriterTotals Close();

  bool is_open() const;
  std::uint64_t bytes_written() const;     // bytes handed to the OS so far
  std::uint64_t messages_on_disk() const;  // messages in chunks already written (survive a crash)
  std::uint64_t messages_pending()
      const;  // messages not yet written: open chunk + I/O queue (lost if the process dies now)

 private:
  struct State;
  std::unique_ptr<State> s_;
};

template <class T>
std::uint16_t Writer::AddSchemaFor() {
  return AddSchema(TypeTraits<T>::kName, "omgidl", TypeTraits<T>::kIdl);
}

template <class T>
void Writer::WriteSample(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                         std::uint64_t publish_time_ns, const T& value) {
  thread_local std::vector<std::uint8_t> bytes;
  ::avfed::Encode(value, bytes);
  WriteMessage(channel_id, sequence, log_time_ns, publish_time_ns, bytes);
}

// MCAP log time of logical instant `instant` for a base tick of tick_numerator/tick_denominator
// seconds: floor(instant * tick * 1e9), exact in 128-bit arithmetic and monotonic in instant.
// Throws McapError for a negative instant, a non-positive tick or a result beyond uint64.
std::uint64_t TicksToNanoseconds(std::int64_t instant, std::int64_t tick_numerator, std::int64_t tick_denominator);

}  // namespace avfed::mcap
