#include "avfed/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

#include "avfed/mcap/crc32.hpp"
#include "bytes.hpp"

namespace avfed::mcap {

using detail::ByteWriter;

std::uint64_t TicksToNanoseconds(std::int64_t instant, std::int64_t tick_numerator, std::int64_t tick_denominator) {
  if (instant < 0 || tick_numerator <= 0 || tick_denominator <= 0)
    throw McapError("cannot convert instant " + std::to_string(instant) + " with tick " +
                        std::to_string(tick_numerator) + "/" + std::to_string(tick_denominator) + " s to ns",
                    0, "time");
  __extension__ typedef unsigned __int128 U128;
  const U128 scaled = static_cast<U128>(instant) * static_cast<U128>(tick_numerator);
  const U128 ns = scaled > ~U128{0} / 1'000'000'000u
                      ? ~U128{0}
                      : scaled * 1'000'000'000u / static_cast<U128>(tick_denominator);
  if (ns > std::numeric_limits<std::uint64_t>::max())
    throw McapError("instant " + std::to_string(instant) + " is beyond the uint64 nanosecond range", 0, "time");
  return static_cast<std::uint64_t>(ns);
}

struct Writer::State {
  WriterOptions options;
  std::filesystem::path path;
  int fd = -1;
  std::uint64_t file_offset = 0;  // bytes written so far
  Crc32 data_crc;                 // over every byte of the data section so far

  std::vector<Schema> schemas;    // index = id - 1
  std::vector<Channel> channels;  // index = id
  std::vector<std::uint64_t> channel_counts;

  // Open chunk.
  std::vector<std::uint8_t> chunk_records;
  std::uint64_t chunk_start_time = 0;
  std::uint64_t chunk_end_time = 0;
  std::uint64_t chunk_first_log_time = 0;
  std::uint64_t chunk_messages = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index;  // channel -> (time, offset)

  std::vector<std::uint8_t> compressed;
  std::vector<std::uint8_t> scratch;  // one chunk record + its message indexes
  ZSTD_CCtx* zstd = nullptr;

  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  Statistics stats;
  WriterTotals totals;

  ~State() {
    if (zstd) ZSTD_freeCCtx(zstd);
    if (fd >= 0) ::close(fd);
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw McapError("writing " + path.string() + ": " + what, file_offset, "writer");
  }

  void Append(const std::uint8_t* data, std::size_t size, bool in_data_section) {
    if (fd < 0) Fail("the file is closed");
    if (in_data_section) data_crc.Update(data, size);
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd, data + done, size - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        Fail(std::string("write failed: ") + std::strerror(errno));
      }
      done += static_cast<std::size_t>(n);
    }
    file_offset += size;
  }
  void Append(const std::vector<std::uint8_t>& bytes, bool in_data_section = true) {
    Append(bytes.data(), bytes.size(), in_data_section);
  }

  static void SerializeSchema(ByteWriter& w, const Schema& s) {
    const auto at = w.BeginRecord(Opcode::kSchema);
    w.U16(s.id);
    w.String(s.name);
    w.String(s.encoding);
    w.String(s.data);  // uint32-length-prefixed bytes: same wire form as a string
    w.EndRecord(at);
  }
  static void SerializeChannel(ByteWriter& w, const Channel& c) {
    const auto at = w.BeginRecord(Opcode::kChannel);
    w.U16(c.id);
    w.U16(c.schema_id);
    w.String(c.topic);
    w.String(c.message_encoding);
    w.Map(c.metadata);
    w.EndRecord(at);
  }

  void CloseChunk() {
    if (chunk_records.empty()) return;
    const std::uint32_t crc = ComputeCrc32(chunk_records.data(), chunk_records.size());
    const std::uint8_t* body = chunk_records.data();
    std::size_t body_size = chunk_records.size();
    if (options.compression == Compression::kZstd) {
      if (!zstd) zstd = ZSTD_createCCtx();
      if (!zstd) Fail("ZSTD_createCCtx failed");
      compressed.resize(ZSTD_compressBound(chunk_records.size()));
      const std::size_t n = ZSTD_compressCCtx(zstd, compressed.data(), compressed.size(), chunk_records.data(),
                                              chunk_records.size(), options.zstd_level);
      if (ZSTD_isError(n)) Fail(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      body = compressed.data();
      body_size = n;
    }
    const std::string compression(CompressionName(options.compression));

    scratch.clear();
    ByteWriter w(scratch);
    ChunkIndex index;
    index.message_start_time = chunk_start_time;
    index.message_end_time = chunk_end_time;
    index.chunk_start_offset = file_offset;
    index.compression = compression;
    index.compressed_size = body_size;
    index.uncompressed_size = chunk_records.size();
    {
      const auto at = w.BeginRecord(Opcode::kChunk);
      w.U64(chunk_start_time);
      w.U64(chunk_end_time);
      w.U64(chunk_records.size());
      w.U32(crc);
      w.String(compression);
      w.U64(body_size);
      w.Raw(body, body_size);
      w.EndRecord(at);
    }
    index.chunk_length = w.size();
    for (const auto& [channel, entries] : chunk_index) {
      index.message_index_offsets[channel] = file_offset + w.size();
      const auto at = w.BeginRecord(Opcode::kMessageIndex);
      w.U16(channel);
      w.U32(static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [time, offset] : entries) {
        w.U64(time);
        w.U64(offset);
      }
      w.EndRecord(at);
    }
    index.message_index_length = w.size() - index.chunk_length;
    Append(scratch);
    if (options.fsync_each_chunk && ::fsync(fd) != 0) Fail(std::string("fsync failed: ") + std::strerror(errno));

    totals.chunk_count += 1;
    totals.uncompressed_chunk_bytes += chunk_records.size();
    totals.compressed_chunk_bytes += body_size;
    chunk_indexes.push_back(std::move(index));
    chunk_records.clear();
    chunk_index.clear();
    chunk_messages = 0;
  }
};

Writer::Writer(const std::filesystem::path& path, WriterOptions options) : s_(std::make_unique<State>()) {
  s_->options = std::move(options);
  s_->path = path;
  if (s_->options.zstd_level < ZSTD_minCLevel() || s_->options.zstd_level > ZSTD_maxCLevel())
    s_->Fail("zstd level " + std::to_string(s_->options.zstd_level) + " outside " +
             std::to_string(ZSTD_minCLevel()) + ".." + std::to_string(ZSTD_maxCLevel()));
  s_->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (s_->fd < 0) s_->Fail(std::string("cannot create the file: ") + std::strerror(errno));
  std::vector<std::uint8_t> head(kMagic, kMagic + kMagicSize);
  ByteWriter w(head);
  const auto at = w.BeginRecord(Opcode::kHeader);
  w.String(s_->options.profile);
  w.String(s_->options.library);
  w.EndRecord(at);
  s_->Append(head);
}

Writer::~Writer() {
  try {
    Close();
  } catch (...) {  // a destructor must not throw; Close() reports errors to callers who ask
  }
}

bool Writer::is_open() const { return s_->fd >= 0; }
std::uint64_t Writer::bytes_written() const { return s_->file_offset; }
std::uint64_t Writer::messages_on_disk() const { return s_->stats.message_count - s_->chunk_messages; }
std::uint64_t Writer::messages_pending() const { return s_->chunk_messages; }

std::uint16_t Writer::AddSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  for (const Schema& s : s_->schemas)
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  if (s_->schemas.size() >= std::numeric_limits<std::uint16_t>::max() - 1) s_->Fail("too many schemas");
  Schema schema{static_cast<std::uint16_t>(s_->schemas.size() + 1), std::string(name), std::string(encoding),
                std::string(data)};
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  State::SerializeSchema(w, schema);
  s_->Append(bytes);
  s_->schemas.push_back(std::move(schema));
  return s_->schemas.back().id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                 const StringMap& metadata) {
  if (schema_id > s_->schemas.size())
    s_->Fail("channel '" + std::string(topic) + "' refers to unknown schema id " + std::to_string(schema_id));
  if (s_->channels.size() > std::numeric_limits<std::uint16_t>::max()) s_->Fail("too many channels");
  Channel channel{static_cast<std::uint16_t>(s_->channels.size()), schema_id, std::string(topic),
                  std::string(message_encoding), metadata};
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  State::SerializeChannel(w, channel);
  s_->Append(bytes);
  s_->channels.push_back(std::move(channel));
  s_->channel_counts.push_back(0);
  return s_->channels.back().id;
}

std::uint16_t Writer::AddDdsChannel(std::uint16_t schema_id, const DdsChannelInfo& info) {
  return AddChannel(schema_id, info.topic, "cdr", DdsChannelMetadata(info));
}

void Writer::WriteMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                          std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  State& s = *s_;
  if (s.fd < 0) s.Fail("WriteMessage after Close");
  if (channel_id >= s.channels.size()) s.Fail("message on unknown channel id " + std::to_string(channel_id));
  if (s.chunk_messages > 0 && s.options.chunk_duration_ns > 0 &&
      log_time_ns >= s.chunk_first_log_time + s.options.chunk_duration_ns)
    s.CloseChunk();

  const std::uint64_t offset = s.chunk_records.size();
  ByteWriter w(s.chunk_records);
  const auto at = w.BeginRecord(Opcode::kMessage);
  w.U16(channel_id);
  w.U32(sequence);
  w.U64(log_time_ns);
  w.U64(publish_time_ns);
  w.Raw(data.data(), data.size());
  w.EndRecord(at);
  s.chunk_index[channel_id].emplace_back(log_time_ns, offset);

  if (s.chunk_messages == 0) {
    s.chunk_first_log_time = log_time_ns;
    s.chunk_start_time = s.chunk_end_time = log_time_ns;
  }
  s.chunk_start_time = std::min(s.chunk_start_time, log_time_ns);
  s.chunk_end_time = std::max(s.chunk_end_time, log_time_ns);
  s.chunk_messages += 1;
  if (s.stats.message_count == 0) {
    s.stats.message_start_time = s.stats.message_end_time = log_time_ns;
  }
  s.stats.message_start_time = std::min(s.stats.message_start_time, log_time_ns);
  s.stats.message_end_time = std::max(s.stats.message_end_time, log_time_ns);
  s.stats.message_count += 1;
  s.channel_counts[channel_id] += 1;

  if (s.chunk_records.size() >= s.options.chunk_size_bytes) s.CloseChunk();
}

void Writer::WriteMetadata(std::string_view name, const StringMap& entries) {
  State& s = *s_;
  if (s.fd < 0) s.Fail("WriteMetadata after Close");
  s.CloseChunk();
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  const auto at = w.BeginRecord(Opcode::kMetadata);
  w.String(name);
  w.Map(entries);
  w.EndRecord(at);
  s.metadata_indexes.push_back({s.file_offset, bytes.size(), std::string(name)});
  s.Append(bytes);
}

void Writer::FlushChunk() {
  if (s_->fd >= 0) s_->CloseChunk();
}

WriterTotals Writer::Close() {
  State& s = *s_;
  if (s.fd < 0) return s.totals;
  s.CloseChunk();

  // DataEnd: its CRC covers every byte before the DataEnd record.
  std::vector<std::uint8_t> bytes;
  {
    ByteWriter w(bytes);
    const auto at = w.BeginRecord(Opcode::kDataEnd);
    w.U32(s.data_crc.value());
    w.EndRecord(at);
  }
  s.Append(bytes, false);

  // Summary section, grouped by opcode, then one SummaryOffset per group.
  const std::uint64_t summary_start = s.file_offset;
  bytes.clear();
  ByteWriter w(bytes);
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& body) {
    const std::size_t before = bytes.size();
    body();
    if (bytes.size() > before) groups.push_back({op, summary_start + before, bytes.size() - before});
  };
  group(Opcode::kSchema, [&] {
    for (const Schema& schema : s.schemas) State::SerializeSchema(w, schema);
  });
  group(Opcode::kChannel, [&] {
    for (const Channel& channel : s.channels) State::SerializeChannel(w, channel);
  });
  group(Opcode::kStatistics, [&] {
    const auto at = w.BeginRecord(Opcode::kStatistics);
    w.U64(s.stats.message_count);
    w.U16(static_cast<std::uint16_t>(s.schemas.size()));
    w.U32(static_cast<std::uint32_t>(s.channels.size()));
    w.U32(0);  // attachments
    w.U32(static_cast<std::uint32_t>(s.metadata_indexes.size()));
    w.U32(static_cast<std::uint32_t>(s.chunk_indexes.size()));
    w.U64(s.stats.message_start_time);
    w.U64(s.stats.message_end_time);
    const auto map_at = w.BeginLength32();
    for (std::size_t c = 0; c < s.channels.size(); ++c) {
      w.U16(static_cast<std::uint16_t>(c));
      w.U64(s.channel_counts[c]);
    }
    w.EndLength32(map_at);
    w.EndRecord(at);
  });
  group(Opcode::kChunkIndex, [&] {
    for (const ChunkIndex& c : s.chunk_indexes) {
      const auto at = w.BeginRecord(Opcode::kChunkIndex);
      w.U64(c.message_start_time);
      w.U64(c.message_end_time);
      w.U64(c.chunk_start_offset);
      w.U64(c.chunk_length);
      const auto map_at = w.BeginLength32();
      for (const auto& [channel, offset] : c.message_index_offsets) {
        w.U16(channel);
        w.U64(offset);
      }
      w.EndLength32(map_at);
      w.U64(c.message_index_length);
      w.String(c.compression);
      w.U64(c.compressed_size);
      w.U64(c.uncompressed_size);
      w.EndRecord(at);
    }
  });
  group(Opcode::kMetadataIndex, [&] {
    for (const MetadataIndex& m : s.metadata_indexes) {
      const auto at = w.BeginRecord(Opcode::kMetadataIndex);
      w.U64(m.offset);
      w.U64(m.length);
      w.String(m.name);
      w.EndRecord(at);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + bytes.size();
  for (const Group& g : groups) {
    const auto at = w.BeginRecord(Opcode::kSummaryOffset);
    w.U8(static_cast<std::uint8_t>(g.op));
    w.U64(g.start);
    w.U64(g.length);
    w.EndRecord(at);
  }
  // Footer: summary_crc covers the summary and summary-offset sections and the footer up to and
  // including summary_offset_start.
  w.U8(static_cast<std::uint8_t>(Opcode::kFooter));
  w.U64(kFooterContentSize);
  w.U64(summary_start);
  w.U64(summary_offset_start);
  w.U32(ComputeCrc32(bytes.data(), bytes.size()));
  w.Raw(kMagic, kMagicSize);
  s.Append(bytes, false);

  if (::fsync(s.fd) != 0 && errno != EINVAL) s.Fail(std::string("fsync failed: ") + std::strerror(errno));
  const int fd = s.fd;
  s.fd = -1;
  if (::close(fd) != 0) s.Fail(std::string("close failed: ") + std::strerror(errno));
  s.totals.message_count = s.stats.message_count;
  s.totals.file_bytes = s.file_offset;
  return s.totals;
}

}  // namespace avfed::mcap
