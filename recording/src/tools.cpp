#include "avfed/mcap/tools.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "avfed/codec.hpp"
#include "avfed/mcap/cdr_idl.hpp"
#include "avfed/mcap/reader.hpp"

namespace avfed::mcap {

namespace {

void FillChannels(InfoReport& info, const std::map<std::uint16_t, Schema>& schemas,
                  const std::map<std::uint16_t, Channel>& channels,
                  const std::map<std::uint16_t, std::uint64_t>& counts) {
  for (const auto& [id, s] : schemas) info.schemas.push_back(s);
  for (const auto& [id, c] : channels) {
    ChannelInfo ci;
    ci.channel_id = id;
    ci.topic = c.topic;
    ci.message_encoding = c.message_encoding;
    ci.metadata = c.metadata;
    if (auto s = schemas.find(c.schema_id); s != schemas.end()) {
      ci.schema_name = s->second.name;
      ci.schema_encoding = s->second.encoding;
    }
    if (auto n = counts.find(id); n != counts.end()) ci.message_count = n->second;
    info.channels.push_back(std::move(ci));
  }
}

std::string Seconds(std::uint64_t ns) {
  std::string frac = std::to_string(ns % 1'000'000'000ull);
  frac.insert(0, 9 - frac.size(), '0');
  return std::to_string(ns / 1'000'000'000ull) + "." + frac;
}

std::string SafeFileStem(const std::string& topic) {
  std::string s;
  for (char c : topic) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    s.push_back(ok ? c : '_');
  }
  while (!s.empty() && (s.front() == '_' || s.front() == '.')) s.erase(s.begin());
  return s;
}

std::string Hex(std::span<const std::uint8_t> bytes) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  s.reserve(bytes.size() * 2);
  for (std::uint8_t b : bytes) {
    s.push_back(digits[b >> 4]);
    s.push_back(digits[b & 15]);
  }
  return s;
}

}  // namespace

InfoReport Info(std::span<const std::uint8_t> file) {
  InfoReport info;
  info.file_size = file.size();
  try {
    const Summary summary = ReadSummary(file);
    if (summary.statistics) {
      const Statistics& st = *summary.statistics;
      info.from_summary = true;
      info.complete = true;
      info.readable_bytes = file.size();
      info.header = summary.header;
      info.message_count = st.message_count;
      info.chunk_count = st.chunk_count;
      info.message_start_time = st.message_start_time;
      info.message_end_time = st.message_end_time;
      for (const ChunkIndex& c : summary.chunk_indexes) {
        info.compressed_chunk_bytes += c.compressed_size;
        info.uncompressed_chunk_bytes += c.uncompressed_size;
      }
      info.metadata = ReadIndexedMetadata(file, summary);
      FillChannels(info, summary.schemas, summary.channels, st.channel_message_counts);
      return info;
    }
  } catch (const McapError&) {
    // No usable summary (truncated, never closed, or damaged): fall back to the linear scan.
  }
  ScanOptions options;
  options.report_corruption = true;
  ScanReport scan;
  try {
    scan = ScanFile(file, {}, options);
  } catch (const McapError& e) {
    info.corrupt = true;
    info.error = e.what();
    return info;
  }
  info.header = scan.header;
  info.message_count = scan.message_count;
  info.chunk_count = scan.chunk_count;
  info.compressed_chunk_bytes = scan.compressed_chunk_bytes;
  info.uncompressed_chunk_bytes = scan.uncompressed_chunk_bytes;
  info.message_start_time = scan.message_start_time;
  info.message_end_time = scan.message_end_time;
  info.metadata = scan.metadata;
  info.complete = scan.footer_seen && !scan.corrupt;
  info.cut_short = scan.truncated;
  info.readable_bytes = scan.truncated ? scan.truncated_at : scan.corrupt ? scan.corrupt_at : file.size();
  info.cut_short_reason = scan.truncation;
  info.corrupt = scan.corrupt;
  info.error = scan.error;
  FillChannels(info, scan.schemas, scan.channels, scan.channel_message_counts);
  return info;
}

InfoReport InfoFile(const std::filesystem::path& path) {
  const MappedFile mapped(path);
  return Info(mapped.bytes());
}

std::string FormatInfo(const InfoReport& info) {
  std::ostringstream o;
  o << "size:        " << info.file_size << " bytes\n";
  o << "profile:     \"" << info.header.profile << "\"\n";
  o << "library:     " << info.header.library << "\n";
  if (info.corrupt)
    o << "status:      DAMAGED: " << info.error << " (readable up to byte " << info.readable_bytes << ")\n";
  else if (info.cut_short)
    o << "status:      CUT SHORT at byte " << info.readable_bytes << " of " << info.file_size
      << " (every complete chunk is readable): " << info.cut_short_reason << "\n";
  else if (info.complete)
    o << "status:      complete" << (info.from_summary ? " (summary)" : " (scanned)") << "\n";
  o << "messages:    " << info.message_count << "\n";
  if (info.message_count > 0) {
    o << "start:       " << Seconds(info.message_start_time) << " s\n";
    o << "end:         " << Seconds(info.message_end_time) << " s\n";
    o << "duration:    " << Seconds(info.message_end_time - info.message_start_time) << " s\n";
  }
  o << "chunks:      " << info.chunk_count;
  if (info.uncompressed_chunk_bytes > 0) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.2f",
                  static_cast<double>(info.uncompressed_chunk_bytes) /
                      static_cast<double>(std::max<std::uint64_t>(1, info.compressed_chunk_bytes)));
    o << " (" << info.uncompressed_chunk_bytes << " bytes uncompressed, " << info.compressed_chunk_bytes
      << " stored, ratio " << ratio << ")";
  }
  o << "\n";
  o << "schemas:     " << info.schemas.size() << "\n";
  for (const Schema& s : info.schemas)
    o << "  " << s.id << "  " << s.name << "  [" << s.encoding << ", " << s.data.size() << " bytes]\n";
  o << "channels:    " << info.channels.size() << "\n";
  for (const ChannelInfo& c : info.channels) {
    o << "  " << c.channel_id << "  " << c.topic << "  " << c.message_count << " msgs  " << c.schema_name << " ["
      << c.message_encoding << "]";
    for (const char* key : {"type_hash", "producer", "qos"})
      if (auto it = c.metadata.find(key); it != c.metadata.end() && !it->second.empty())
        o << "  " << key << "=" << it->second;
    o << "\n";
  }
  o << "metadata:    " << info.metadata.size() << "\n";
  for (const MetadataRecord& m : info.metadata) {
    o << "  " << m.name << "\n";
    for (const auto& [k, v] : m.entries) o << "    " << k << ": " << v << "\n";
  }
  return o.str();
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q.push_back('"');
    q.push_back(c);
  }
  q.push_back('"');
  return q;
}

CsvExportResult ExportCsv(std::span<const std::uint8_t> file, const std::filesystem::path& out_dir,
                          const CsvExportOptions& options) {
  std::filesystem::create_directories(out_dir);
  struct Sink {
    std::unique_ptr<std::ofstream> out;
    std::unique_ptr<CdrSchema> schema;  // null: hex payload
    std::size_t result_index = 0;
    std::vector<std::string> values;
    std::string line;
  };
  std::map<std::uint16_t, Sink> sinks;
  std::set<std::uint16_t> skipped;
  std::set<std::string> used_stems;
  CsvExportResult result;
  const std::set<std::string> wanted(options.topics.begin(), options.topics.end());

  // First pass over the cheap parts: a scan without a callback gives every channel and schema
  // of the readable part (chunk decompression is repeated, which export can afford).
  ScanReport layout = ScanFile(file, {}, {});
  std::uint64_t message_number = 0;

  auto open_sink = [&](std::uint16_t id) -> Sink* {
    const Channel& channel = layout.channels.at(id);
    if (!wanted.empty() && !wanted.count(channel.topic)) return nullptr;
    Sink sink;
    std::string stem = SafeFileStem(channel.topic);
    if (stem.empty()) stem = "channel";
    if (used_stems.count(stem)) stem += "_" + std::to_string(id);
    used_stems.insert(stem);
    CsvFileWritten written;
    written.topic = channel.topic;
    written.channel_id = id;
    written.path = out_dir / (stem + ".csv");
    std::vector<std::string> columns;
    auto schema_it = layout.schemas.find(channel.schema_id);
    if (schema_it != layout.schemas.end() && schema_it->second.encoding == "omgidl" &&
        channel.message_encoding == "cdr") {
      try {
        sink.schema = std::make_unique<CdrSchema>(CdrSchema::Parse(schema_it->second.data, schema_it->second.name));
      } catch (const IdlError& e) {
        throw McapError(
            "topic '" + channel.topic + "': cannot decode schema '" + schema_it->second.name + "': " + e.what(), 0,
            "Schema");
      }
      columns = sink.schema->column_names();
    } else {
      written.decoded = false;
      columns = {"payload_hex"};
    }
    written.columns = columns.size();
    sink.out = std::make_unique<std::ofstream>(written.path, std::ios::binary | std::ios::trunc);
    if (!*sink.out) throw McapError("cannot create " + written.path.string(), 0, "export");
    std::string header = "log_time_ns,publish_time_ns,sequence";
    for (const std::string& c : columns) header += "," + CsvField(c);
    *sink.out << header << '\n';
    sink.result_index = result.files.size();
    result.files.push_back(std::move(written));
    return &sinks.emplace(id, std::move(sink)).first->second;
  };

  ScanFile(file, [&](const MessageView& m) {
    ++message_number;
    if (skipped.count(m.channel_id)) return;
    auto it = sinks.find(m.channel_id);
    Sink* sink = it != sinks.end() ? &it->second : open_sink(m.channel_id);
    if (!sink) {
      skipped.insert(m.channel_id);
      return;
    }
    std::string& line = sink->line;
    line = std::to_string(m.log_time) + "," + std::to_string(m.publish_time) + "," + std::to_string(m.sequence);
    if (sink->schema) {
      try {
        sink->schema->DecodeToText(m.data, sink->values);
      } catch (const CdrError& e) {
        throw McapError("topic '" + layout.channels.at(m.channel_id).topic + "', message " +
                            std::to_string(message_number) + " (log_time " + std::to_string(m.log_time) +
                            "): " + e.what() + " of the payload",
                        m.chunk_offset, "Message");
      }
      for (const std::string& v : sink->values) {
        line.push_back(',');
        line += CsvField(v);
      }
    } else {
      line += "," + Hex(m.data);
    }
    line.push_back('\n');
    sink->out->write(line.data(), static_cast<std::streamsize>(line.size()));
    result.files[sink->result_index].rows += 1;
  });
  for (const auto& [id, channel] : layout.channels)  // channels without messages: header-only files
    if (!sinks.count(id) && !skipped.count(id)) open_sink(id);
  for (auto& [id, sink] : sinks) {
    sink.out->flush();
    if (!*sink.out)
      throw McapError("writing " + result.files[sink.result_index].path.string() + " failed", 0, "export");
  }
  result.cut_short = layout.truncated;
  result.readable_bytes = layout.truncated ? layout.truncated_at : file.size();
  result.cut_short_reason = layout.truncation;
  return result;
}

RecoverResult Recover(std::span<const std::uint8_t> file, const std::filesystem::path& out,
                      const WriterOptions& options) {
  ScanOptions scan_options;
  scan_options.report_corruption = true;
  const ScanReport layout = ScanFile(file, {}, scan_options);
  RecoverResult result;
  result.lossy = layout.truncated || layout.corrupt;
  result.readable_bytes = layout.truncated ? layout.truncated_at : layout.corrupt ? layout.corrupt_at : file.size();
  result.reason = layout.corrupt ? layout.error : layout.truncation;

  WriterOptions writer_options = options;
  writer_options.profile = layout.header.profile;
  Writer w(out, writer_options);
  std::map<std::uint16_t, std::uint16_t> schema_ids, channel_ids;
  for (const auto& [id, s] : layout.schemas) schema_ids[id] = w.AddSchema(s.name, s.encoding, s.data);
  for (const auto& [id, c] : layout.channels) {
    const std::uint16_t schema = c.schema_id == 0 ? 0 : schema_ids.at(c.schema_id);
    channel_ids[id] = w.AddChannel(schema, c.topic, c.message_encoding, c.metadata);
  }
  // The second scan stops where the first did (same input, same options): same messages.
  ScanFile(
      file,
      [&](const MessageView& m) {
        w.WriteMessage(channel_ids.at(m.channel_id), m.sequence, m.log_time, m.publish_time, m.data);
        ++result.messages;
      },
      scan_options);
  for (const MetadataRecord& m : layout.metadata) {
    w.WriteMetadata(m.name, m.entries);
    ++result.metadata_records;
  }
  w.Close();
  return result;
}

}  // namespace avfed::mcap
