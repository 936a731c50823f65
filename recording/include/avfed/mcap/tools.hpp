// `avfed mcap info|check|recover|export|report` as library functions.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "avfed/mcap/format.hpp"
#include "avfed/mcap/writer.hpp"

namespace avfed::mcap {

// Exit status of the recording tools for a file that is usable but was cut short (data lost), as
// `mcap recover` does; 1 is a damaged or unreadable file.
inline constexpr int kExitCutShort = 3;

struct ChannelInfo {
  std::uint16_t channel_id = 0;
  std::string topic;
  std::string message_encoding;
  std::string schema_name;  // "" when the channel has no schema
  std::string schema_encoding;
  std::uint64_t message_count = 0;
  StringMap metadata;
};

struct InfoReport {
  std::uint64_t file_size = 0;
  Header header;
  std::vector<ChannelInfo> channels;  // by channel id
  std::vector<Schema> schemas;        // by schema id
  std::vector<MetadataRecord> metadata;
  std::uint64_t message_count = 0;
  std::uint64_t chunk_count = 0;
  std::uint64_t compressed_chunk_bytes = 0;
  std::uint64_t uncompressed_chunk_bytes = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  bool from_summary = false;  // true: read through the footer/summary; false: linear scan
  bool complete = false;      // footer and trailing magic present
  bool cut_short = false;     // the file ends early (crash): readable up to truncated_at
  std::uint64_t readable_bytes = 0;
  std::string cut_short_reason;
  bool corrupt = false;  // the scan stopped at damage
  std::string error;
};

// Never throws for damaged input (bad magic, truncation and corruption are in the report);
// throws McapError only when the file cannot be opened.
InfoReport Info(std::span<const std::uint8_t> file);
InfoReport InfoFile(const std::filesystem::path& path);
// Human-readable listing (what `avfed-mcap info` prints).
std::string FormatInfo(const InfoReport& info);

struct CsvExportOptions {
  std::vector<std::string> topics;  // empty: every topic
};

struct CsvFileWritten {
  std::string topic;
  std::uint16_t channel_id = 0;
  std::filesystem::path path;
  std::uint64_t rows = 0;
  std::size_t columns = 0;
  bool decoded = true;  // false: no omgidl/cdr schema, rows hold the payload in hex
};

struct CsvExportResult {
  std::vector<CsvFileWritten> files;
  bool cut_short = false;  // the input ends early; every complete chunk was exported
  std::uint64_t readable_bytes = 0;
  std::string cut_short_reason;
};

// One CSV per channel in out_dir (created): <topic with '/' and other unsafe characters as '_'>.csv
// (suffixed _<channel id> when two channels would share a name). Columns: log_time_ns,
// publish_time_ns, sequence, then the flattened fields of the schema (header.instant,
// position[0], …) decoded by CdrSchema from the file's own omgidl text. Rows in file order.
// Reads truncated files to their last complete chunk. Throws McapError for damaged input, an
// IdlError/McapError naming the topic for a schema it cannot decode, and McapError naming the
// topic, message and byte offset for a payload that does not match its schema.
CsvExportResult ExportCsv(std::span<const std::uint8_t> file, const std::filesystem::path& out_dir,
                          const CsvExportOptions& options = {});

struct RecoverResult {
  std::uint64_t messages = 0;  // written to the output
  std::uint64_t metadata_records = 0;
  bool lossy = false;  // the input was cut short or damaged: data beyond readable_bytes is lost
  std::uint64_t readable_bytes = 0;
  std::string reason;  // why it was lossy
};

// Rewrites everything readable in `file` (every message of every complete chunk, every schema,
// channel and metadata record) into a new, complete, indexed file at `out`, like `mcap
// recover`. Schema and channel ids are renumbered densely; metadata records move after the
// messages. Throws McapError when the input is not MCAP at all.
RecoverResult Recover(std::span<const std::uint8_t> file, const std::filesystem::path& out,
                      const WriterOptions& options = {});

// RFC 4180 field quoting (exposed for tests).
std::string CsvField(const std::string& text);

}  // namespace avfed::mcap
