#include "avfed/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <variant>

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
  const U128 ns =
      scaled > ~U128{0} / 1'000'000'000u ? ~U128{0} : scaled * 1'000'000'000u / static_cast<U128>(tick_denominator);
  if (ns > std::numeric_limits<std::uint64_t>::max())
    throw McapError("instant " + std::to_string(instant) + " is beyond the uint64 nanosecond range", 0, "time");
  return static_cast<std::uint64_t>(ns);
}

namespace {

// A sealed chunk on its way to the file.
struct ChunkJob {
  std::vector<std::uint8_t> records;  // uncompressed
  std::uint64_t start_time = 0, end_time = 0, messages = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;  // channel -> (time, offset)
};

// Records written outside chunks (Schema, Channel, Metadata).
struct RawJob {
  std::vector<std::uint8_t> bytes;
  bool is_metadata = false;
  std::string metadata_name;
};

using Job = std::variant<ChunkJob, RawJob>;

}  // namespace

struct Writer::State {
  WriterOptions options;
  std::filesystem::path path;

  // ---- caller side ----
  std::vector<Schema> schemas;    // index = id - 1
  std::vector<Channel> channels;  // index = id
  std::vector<std::uint64_t> channel_counts;
  Statistics stats;
  ChunkJob open;  // the chunk being filled
  std::uint64_t open_first_log_time = 0;
  bool closed = false;

  // ---- file side (the I/O thread's while it runs) ----
  int fd = -1;
  std::uint64_t file_offset = 0;
  Crc32 data_crc;
  ZSTD_CCtx* zstd = nullptr;
  std::vector<std::uint8_t> compressed, scratch;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  WriterTotals totals;
  std::atomic<std::uint64_t> bytes_on_disk{0};
  std::atomic<std::uint64_t> messages_on_disk{0};

  // ---- hand-over between the two ----
  std::thread io_thread;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Job> queue;
  std::vector<std::vector<std::uint8_t>> spare_buffers;  // recycled chunk buffers
  bool stopping = false;
  std::exception_ptr io_error;

  ~State() {
    StopIoThread();
    if (zstd) ZSTD_freeCCtx(zstd);
    if (fd >= 0) ::close(fd);
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw McapError("writing " + path.string() + ": " + what, bytes_on_disk.load(), "writer");
  }

  // ---------------- file side ----------------

  void Append(const std::uint8_t* data, std::size_t size, bool in_data_section) {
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
    bytes_on_disk.store(file_offset, std::memory_order_release);
  }

  void Execute(Job& job) {
    if (auto* raw = std::get_if<RawJob>(&job)) {
      if (raw->is_metadata) metadata_indexes.push_back({file_offset, raw->bytes.size(), raw->metadata_name});
      Append(raw->bytes.data(), raw->bytes.size(), true);
      return;
    }
    WriteChunk(std::get<ChunkJob>(job));
  }

  void WriteChunk(ChunkJob& chunk) {
    const std::uint32_t crc = ComputeCrc32(chunk.records.data(), chunk.records.size());
    const std::uint8_t* body = chunk.records.data();
    std::size_t body_size = chunk.records.size();
    if (options.compression == Compression::kZstd) {
      if (!zstd) zstd = ZSTD_createCCtx();
      if (!zstd) Fail("ZSTD_createCCtx failed");
      compressed.resize(ZSTD_compressBound(chunk.records.size()));
      const std::size_t n = ZSTD_compressCCtx(zstd, compressed.data(), compressed.size(), chunk.records.data(),
                                              chunk.records.size(), options.zstd_level);
      if (ZSTD_isError(n)) Fail(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      body = compressed.data();
      body_size = n;
    }
    const std::string compression(CompressionName(options.compression));

    scratch.clear();
    ByteWriter w(scratch);
    ChunkIndex index;
    index.message_start_time = chunk.start_time;
    index.message_end_time = chunk.end_time;
    index.chunk_start_offset = file_offset;
    index.compression = compression;
    index.compressed_size = body_size;
    index.uncompressed_size = chunk.records.size();
    {
      const auto at = w.BeginRecord(Opcode::kChunk);
      w.U64(chunk.start_time);
      w.U64(chunk.end_time);
      w.U64(chunk.records.size());
      w.U32(crc);
      w.String(compression);
      w.U64(body_size);
      w.Raw(body, body_size);
      w.EndRecord(at);
    }
    index.chunk_length = w.size();
    for (const auto& [channel, entries] : chunk.index) {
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
    // One write(2) per chunk and its indexes: a killed process leaves whole chunks or a torn last one.
    Append(scratch.data(), scratch.size(), true);
    if (options.fsync_each_chunk && ::fsync(fd) != 0) Fail(std::string("fsync failed: ") + std::strerror(errno));

    totals.chunk_count += 1;
    totals.uncompressed_chunk_bytes += chunk.records.size();
    totals.compressed_chunk_bytes += body_size;
    chunk_indexes.push_back(std::move(index));
    messages_on_disk.fetch_add(chunk.messages, std::memory_order_release);
  }

  void IoLoop() {
    std::unique_lock lock(mutex);
    while (true) {
      changed.wait(lock, [&] { return stopping || !queue.empty(); });
      if (queue.empty()) return;  // stopping and drained
      Job job = std::move(queue.front());
      lock.unlock();
      try {
        if (!io_error) Execute(job);
      } catch (...) {
        lock.lock();
        io_error = std::current_exception();
        lock.unlock();
      }
      lock.lock();
      queue.pop_front();
      if (auto* chunk = std::get_if<ChunkJob>(&job)) {
        chunk->records.clear();
        spare_buffers.push_back(std::move(chunk->records));
      }
      changed.notify_all();
    }
  }

  void StopIoThread() {
    if (!io_thread.joinable()) return;
    {
      std::lock_guard lock(mutex);
      stopping = true;
    }
    changed.notify_all();
    io_thread.join();
  }

  // ---------------- caller side ----------------

  void Submit(Job job) {
    if (!io_thread.joinable()) {
      Execute(job);
      if (auto* chunk = std::get_if<ChunkJob>(&job)) {
        chunk->records.clear();
        spare_buffers.push_back(std::move(chunk->records));
      }
      return;
    }
    std::unique_lock lock(mutex);
    if (io_error) std::rethrow_exception(io_error);
    changed.wait(lock, [&] { return queue.size() < options.max_queued_chunks || io_error; });
    if (io_error) std::rethrow_exception(io_error);
    queue.push_back(std::move(job));
    lock.unlock();
    changed.notify_all();
  }

  std::vector<std::uint8_t> SpareBuffer() {
    std::lock_guard lock(mutex);
    if (spare_buffers.empty()) return {};
    std::vector<std::uint8_t> b = std::move(spare_buffers.back());
    spare_buffers.pop_back();
    return b;
  }

  void SealChunk() {
    if (open.messages == 0) return;
    ChunkJob sealed = std::move(open);
    open = ChunkJob{};
    open.records = SpareBuffer();
    Submit(std::move(sealed));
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
};

Writer::Writer(const std::filesystem::path& path, WriterOptions options) : s_(std::make_unique<State>()) {
  s_->options = std::move(options);
  s_->path = path;
  if (s_->options.zstd_level < ZSTD_minCLevel() || s_->options.zstd_level > ZSTD_maxCLevel())
    s_->Fail("zstd level " + std::to_string(s_->options.zstd_level) + " outside " + std::to_string(ZSTD_minCLevel()) +
             ".." + std::to_string(ZSTD_maxCLevel()));
  if (s_->options.max_queued_chunks == 0) s_->options.max_queued_chunks = 1;
  s_->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (s_->fd < 0) s_->Fail(std::string("cannot create the file: ") + std::strerror(errno));
  std::vector<std::uint8_t> head(kMagic, kMagic + kMagicSize);
  ByteWriter w(head);
  const auto at = w.BeginRecord(Opcode::kHeader);
  w.String(s_->options.profile);
  w.String(s_->options.library);
  w.EndRecord(at);
  s_->Append(head.data(), head.size(), true);
  if (s_->options.background_io) s_->io_thread = std::thread([state = s_.get()] { state->IoLoop(); });
}

Writer::~Writer() {
  try {
    Close();
  } catch (...) {  // a destructor must not throw; Close() reports errors to callers who ask
  }
}

bool Writer::is_open() const { return !s_->closed; }
std::uint64_t Writer::bytes_written() const { return s_->bytes_on_disk.load(std::memory_order_acquire); }
std::uint64_t Writer::messages_on_disk() const { return s_->messages_on_disk.load(std::memory_order_acquire); }
std::uint64_t Writer::messages_pending() const { return s_->stats.message_count - messages_on_disk(); }

std::uint16_t Writer::AddSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  State& s = *s_;
  if (s.closed) s.Fail("AddSchema after Close");
  for (const Schema& schema : s.schemas)
    if (schema.name == name && schema.encoding == encoding && schema.data == data) return schema.id;
  if (s.schemas.size() >= std::numeric_limits<std::uint16_t>::max() - 1) s.Fail("too many schemas");
  Schema schema{static_cast<std::uint16_t>(s.schemas.size() + 1), std::string(name), std::string(encoding),
                std::string(data)};
  RawJob job;
  ByteWriter w(job.bytes);
  State::SerializeSchema(w, schema);
  s.Submit(std::move(job));
  s.schemas.push_back(std::move(schema));
  return s.schemas.back().id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                 const StringMap& metadata) {
  State& s = *s_;
  if (s.closed) s.Fail("AddChannel after Close");
  if (schema_id > s.schemas.size())
    s.Fail("channel '" + std::string(topic) + "' refers to unknown schema id " + std::to_string(schema_id));
  if (s.channels.size() > std::numeric_limits<std::uint16_t>::max()) s.Fail("too many channels");
  Channel channel{static_cast<std::uint16_t>(s.channels.size()), schema_id, std::string(topic),
                  std::string(message_encoding), metadata};
  RawJob job;
  ByteWriter w(job.bytes);
  State::SerializeChannel(w, channel);
  s.Submit(std::move(job));
  s.channels.push_back(std::move(channel));
  s.channel_counts.push_back(0);
  return s.channels.back().id;
}

std::uint16_t Writer::AddDdsChannel(std::uint16_t schema_id, const DdsChannelInfo& info) {
  return AddChannel(schema_id, info.topic, "cdr", DdsChannelMetadata(info));
}

void Writer::WriteMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                          std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  State& s = *s_;
  if (s.closed) s.Fail("WriteMessage after Close");
  if (channel_id >= s.channels.size()) s.Fail("message on unknown channel id " + std::to_string(channel_id));
  if (s.open.messages > 0 && s.options.chunk_duration_ns > 0 &&
      log_time_ns >= s.open_first_log_time + s.options.chunk_duration_ns)
    s.SealChunk();

  ChunkJob& c = s.open;
  const std::uint64_t offset = c.records.size();
  ByteWriter w(c.records);
  const auto at = w.BeginRecord(Opcode::kMessage);
  w.U16(channel_id);
  w.U32(sequence);
  w.U64(log_time_ns);
  w.U64(publish_time_ns);
  w.Raw(data.data(), data.size());
  w.EndRecord(at);
  c.index[channel_id].emplace_back(log_time_ns, offset);

  if (c.messages == 0) {
    s.open_first_log_time = log_time_ns;
    c.start_time = c.end_time = log_time_ns;
  }
  c.start_time = std::min(c.start_time, log_time_ns);
  c.end_time = std::max(c.end_time, log_time_ns);
  c.messages += 1;
  if (s.stats.message_count == 0) s.stats.message_start_time = s.stats.message_end_time = log_time_ns;
  s.stats.message_start_time = std::min(s.stats.message_start_time, log_time_ns);
  s.stats.message_end_time = std::max(s.stats.message_end_time, log_time_ns);
  s.stats.message_count += 1;
  s.channel_counts[channel_id] += 1;

  if (c.records.size() >= s.options.chunk_size_bytes) s.SealChunk();
}

void Writer::WriteMetadata(std::string_view name, const StringMap& entries) {
  State& s = *s_;
  if (s.closed) s.Fail("WriteMetadata after Close");
  s.SealChunk();
  RawJob job;
  job.is_metadata = true;
  job.metadata_name = std::string(name);
  ByteWriter w(job.bytes);
  const auto at = w.BeginRecord(Opcode::kMetadata);
  w.String(name);
  w.Map(entries);
  w.EndRecord(at);
  s.Submit(std::move(job));
}

void Writer::FlushChunk() {
  if (!s_->closed) s_->SealChunk();
}

WriterTotals Writer::Close() {
  State& s = *s_;
  if (s.closed) return s.totals;
  s.closed = true;
  s.SealChunk();
  s.StopIoThread();  // drains the queue; from here on this thread owns the file side
  if (s.io_error) std::rethrow_exception(s.io_error);

  // DataEnd: its CRC covers every byte before the DataEnd record.
  std::vector<std::uint8_t> bytes;
  {
    ByteWriter w(bytes);
    const auto at = w.BeginRecord(Opcode::kDataEnd);
    w.U32(s.data_crc.value());
    w.EndRecord(at);
  }
  s.Append(bytes.data(), bytes.size(), false);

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
  s.Append(bytes.data(), bytes.size(), false);

  if (::fsync(s.fd) != 0 && errno != EINVAL) s.Fail(std::string("fsync failed: ") + std::strerror(errno));
  const int fd = s.fd;
  s.fd = -1;
  if (::close(fd) != 0) s.Fail(std::string("close failed: ") + std::strerror(errno));
  s.totals.message_count = s.stats.message_count;
  s.totals.file_bytes = s.file_offset;
  return s.totals;
}

}  // namespace avfed::mcap
