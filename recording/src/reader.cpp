#include "avfed/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

#include "avfed/mcap/crc32.hpp"
#include "bytes.hpp"

namespace avfed::mcap {

using detail::FieldReader;
using detail::LoadLe;

// ---------------------------------------------------------------------------------------------
// MappedFile

MappedFile::MappedFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw McapError("cannot open " + path.string() + ": " + std::strerror(errno), 0, "file");
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw McapError("cannot stat " + path.string() + ": " + std::strerror(e), 0, "file");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw McapError(path.string() + " is not a regular file", 0, "file");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) {
      const int e = errno;
      ::close(fd);
      throw McapError("cannot map " + path.string() + ": " + std::strerror(e), 0, "file");
    }
    data_ = static_cast<const std::uint8_t*>(p);
  }
  ::close(fd);
}

MappedFile::~MappedFile() {
  if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

MappedFile::MappedFile(MappedFile&& other) noexcept : data_(other.data_), size_(other.size_) {
  other.data_ = nullptr;
  other.size_ = 0;
}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
  if (this != &other) {
    if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
    data_ = other.data_;
    size_ = other.size_;
    other.data_ = nullptr;
    other.size_ = 0;
  }
  return *this;
}

namespace {

std::string Hex32(std::uint32_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  for (int i = 7; i >= 0; --i) s.push_back(digits[(v >> (4 * i)) & 0xF]);
  return s;
}

std::string RecordAt(std::uint8_t op, std::uint64_t offset) {
  return OpcodeName(op) + " record at byte " + std::to_string(offset);
}

bool IsMagicPrefix(const std::uint8_t* p, std::size_t n) {
  return std::memcmp(p, kMagic, std::min(n, kMagicSize)) == 0;
}

// ---- record parsers (content only; the FieldReader knows where it is) ----

Header ParseHeader(FieldReader& r) {
  Header h;
  h.profile = r.String("profile");
  h.library = r.String("library");
  return h;
}

Schema ParseSchema(FieldReader& r) {
  Schema s;
  s.id = r.U16("id");
  s.name = r.String("name");
  s.encoding = r.String("encoding");
  std::uint64_t n = 0;
  const std::uint8_t* p = r.Bytes32("data", n);
  s.data.assign(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n));
  return s;
}

Channel ParseChannel(FieldReader& r) {
  Channel c;
  c.id = r.U16("id");
  c.schema_id = r.U16("schema_id");
  c.topic = r.String("topic");
  c.message_encoding = r.String("message_encoding");
  c.metadata = r.Map("metadata");
  return c;
}

MetadataRecord ParseMetadata(FieldReader& r) {
  MetadataRecord m;
  m.name = r.String("name");
  m.entries = r.Map("metadata");
  return m;
}

std::map<std::uint16_t, std::uint64_t> ParseU16U64Map(FieldReader& r, const char* field) {
  FieldReader inner = r.SubArray(field);
  std::map<std::uint16_t, std::uint64_t> m;
  while (!inner.AtEnd()) {
    const std::uint16_t k = inner.U16(field);
    m[k] = inner.U64(field);
  }
  return m;
}

Statistics ParseStatistics(FieldReader& r) {
  Statistics s;
  s.message_count = r.U64("message_count");
  s.schema_count = r.U16("schema_count");
  s.channel_count = r.U32("channel_count");
  s.attachment_count = r.U32("attachment_count");
  s.metadata_count = r.U32("metadata_count");
  s.chunk_count = r.U32("chunk_count");
  s.message_start_time = r.U64("message_start_time");
  s.message_end_time = r.U64("message_end_time");
  s.channel_message_counts = ParseU16U64Map(r, "channel_message_counts");
  return s;
}

ChunkIndex ParseChunkIndex(FieldReader& r) {
  ChunkIndex c;
  c.message_start_time = r.U64("message_start_time");
  c.message_end_time = r.U64("message_end_time");
  c.chunk_start_offset = r.U64("chunk_start_offset");
  c.chunk_length = r.U64("chunk_length");
  c.message_index_offsets = ParseU16U64Map(r, "message_index_offsets");
  c.message_index_length = r.U64("message_index_length");
  c.compression = r.String("compression");
  c.compressed_size = r.U64("compressed_size");
  c.uncompressed_size = r.U64("uncompressed_size");
  return c;
}

MetadataIndex ParseMetadataIndex(FieldReader& r) {
  MetadataIndex m;
  m.offset = r.U64("offset");
  m.length = r.U64("length");
  m.name = r.String("name");
  return m;
}

MessageView ParseMessage(FieldReader& r) {
  MessageView m;
  m.channel_id = r.U16("channel_id");
  m.sequence = r.U32("sequence");
  m.log_time = r.U64("log_time");
  m.publish_time = r.U64("publish_time");
  const std::uint64_t n = r.remaining();
  m.data = {r.Take(n, "data"), static_cast<std::size_t>(n)};
  return m;
}

// Schemas and channels may repeat (chunks, summary); repeats must be identical.
void AddSchema(std::map<std::uint16_t, Schema>& schemas, Schema s, const FieldReader& r) {
  if (s.id == 0) return;  // invalid id: readers ignore it (spec)
  auto [it, inserted] = schemas.try_emplace(s.id, s);
  if (!inserted && !(it->second == s)) r.Fail("Schema id " + std::to_string(s.id) + " redefined differently");
}

void AddChannel(std::map<std::uint16_t, Channel>& channels, const std::map<std::uint16_t, Schema>& schemas, Channel c,
                const FieldReader& r) {
  if (c.schema_id != 0 && !schemas.count(c.schema_id))
    r.Fail("Channel '" + c.topic + "' refers to schema id " + std::to_string(c.schema_id) +
           ", which no earlier Schema record defines");
  auto [it, inserted] = channels.try_emplace(c.id, c);
  if (!inserted && !(it->second == c)) r.Fail("Channel id " + std::to_string(c.id) + " redefined differently");
}

// Decompresses and checks one Chunk record; returns its uncompressed records (in `buffer` or in
// the file itself).
struct ChunkBody {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t compressed_size = 0;
  std::span<const std::uint8_t> records;
};

ChunkBody OpenChunk(FieldReader& r, std::vector<std::uint8_t>& buffer, std::uint64_t max_uncompressed,
                    bool verify_crc) {
  ChunkBody body;
  body.message_start_time = r.U64("message_start_time");
  body.message_end_time = r.U64("message_end_time");
  const std::uint64_t uncompressed_size = r.U64("uncompressed_size");
  const std::uint32_t crc = r.U32("uncompressed_crc");
  const std::string compression = r.String("compression");
  std::uint64_t compressed_size = 0;
  const std::uint8_t* compressed = r.Bytes64("records", compressed_size);
  body.compressed_size = compressed_size;
  if (uncompressed_size > max_uncompressed)
    r.Fail("uncompressed_size " + std::to_string(uncompressed_size) + " exceeds the reader's limit of " +
           std::to_string(max_uncompressed) + " bytes");
  if (compression.empty()) {
    if (compressed_size != uncompressed_size)
      r.Fail("uncompressed chunk holds " + std::to_string(compressed_size) + " bytes but uncompressed_size says " +
             std::to_string(uncompressed_size));
    body.records = {compressed, static_cast<std::size_t>(compressed_size)};
  } else if (compression == "zstd") {
    const unsigned long long declared = ZSTD_getFrameContentSize(compressed, compressed_size);
    if (declared == ZSTD_CONTENTSIZE_ERROR) r.Fail("records are not a zstd frame");
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != uncompressed_size)
      r.Fail("zstd frame holds " + std::to_string(declared) + " bytes but uncompressed_size says " +
             std::to_string(uncompressed_size));
    struct DctxFree {
      void operator()(ZSTD_DCtx* d) const { ZSTD_freeDCtx(d); }
    };
    thread_local std::unique_ptr<ZSTD_DCtx, DctxFree> dctx(ZSTD_createDCtx());
    if (!dctx) r.Fail("ZSTD_createDCtx failed");
    ZSTD_DCtx_reset(dctx.get(), ZSTD_reset_session_only);
    // Streaming, with an output buffer that grows only as output appears: a lying
    // uncompressed_size costs no memory beyond what the frame really produces.
    const auto target = static_cast<std::size_t>(uncompressed_size);
    std::size_t capacity = std::min<std::size_t>(target, std::max<std::size_t>(1u << 16, compressed_size * 4));
    buffer.resize(capacity);
    ZSTD_inBuffer in{compressed, static_cast<std::size_t>(compressed_size), 0};
    ZSTD_outBuffer out{buffer.data(), capacity, 0};
    while (true) {
      const std::size_t in_before = in.pos, out_before = out.pos;
      const std::size_t ret = ZSTD_decompressStream(dctx.get(), &out, &in);
      if (ZSTD_isError(ret)) r.Fail(std::string("zstd decompression failed: ") + ZSTD_getErrorName(ret));
      if (ret == 0 && in.pos == in.size) break;  // last frame complete, input consumed
      if (out.pos == out.size) {
        if (capacity == target)
          r.Fail("zstd data expands beyond uncompressed_size " + std::to_string(uncompressed_size));
        capacity = std::min(target, capacity * 2);
        buffer.resize(capacity);
        out.dst = buffer.data();
        out.size = capacity;
      } else if (in.pos == in.size || (in.pos == in_before && out.pos == out_before)) {
        r.Fail("zstd frame is incomplete");
      }
    }
    if (out.pos != target)
      r.Fail("zstd produced " + std::to_string(out.pos) + " bytes but uncompressed_size says " +
             std::to_string(uncompressed_size));
    body.records = {buffer.data(), buffer.size()};
  } else {
    r.Fail("unknown compression '" + compression + "' (this reader supports \"\" and \"zstd\")");
  }
  if (verify_crc && crc != 0) {
    const std::uint32_t actual = ComputeCrc32(body.records.data(), body.records.size());
    if (actual != crc) r.Fail("CRC mismatch: uncompressed_crc " + Hex32(crc) + ", records hash to " + Hex32(actual));
  }
  return body;
}

// Calls handle(opcode, reader) for every record of a chunk's uncompressed records.
template <class Handler>
void ForEachChunkRecord(std::span<const std::uint8_t> records, std::uint64_t chunk_offset, Handler&& handle) {
  std::uint64_t pos = 0;
  const std::uint64_t n = records.size();
  const std::string where = "in the Chunk at byte " + std::to_string(chunk_offset) + ", ";
  while (pos < n) {
    if (n - pos < kRecordPrefixSize)
      throw McapError(where + "records end inside a record prefix at offset " + std::to_string(pos), chunk_offset,
                      "Chunk");
    const std::uint8_t op = records[pos];
    const std::uint64_t len = LoadLe(records.data() + pos + 1, 8);
    if (op == 0) throw McapError(where + "invalid opcode 0x00 at offset " + std::to_string(pos), chunk_offset, "Chunk");
    if (len > n - pos - kRecordPrefixSize)
      throw McapError(where + OpcodeName(op) + " record at offset " + std::to_string(pos) + " declares " +
                          std::to_string(len) + " bytes, only " + std::to_string(n - pos - kRecordPrefixSize) +
                          " remain in the chunk",
                      chunk_offset, OpcodeName(op));
    FieldReader r(records.data() + pos + kRecordPrefixSize, len, OpcodeName(op), chunk_offset,
                  where + OpcodeName(op) + " record at offset " + std::to_string(pos) + ": ");
    handle(op, r);
    pos += kRecordPrefixSize + len;
  }
}

void CheckMessageChannel(const MessageView& m, const std::map<std::uint16_t, Channel>& channels, const FieldReader& r) {
  if (!channels.count(m.channel_id))
    r.Fail("Message on channel id " + std::to_string(m.channel_id) + ", which no earlier Channel record defines");
}

void CountMessage(ScanReport& rep, const MessageView& m) {
  if (rep.message_count == 0) rep.message_start_time = rep.message_end_time = m.log_time;
  rep.message_start_time = std::min(rep.message_start_time, m.log_time);
  rep.message_end_time = std::max(rep.message_end_time, m.log_time);
  rep.message_count += 1;
  rep.channel_message_counts[m.channel_id] += 1;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Linear scan

namespace {
void ScanInto(ScanReport& rep, std::span<const std::uint8_t> file, const MessageCallback& on_message,
              const ScanOptions& options);
}

ScanReport ScanFile(std::span<const std::uint8_t> file, const MessageCallback& on_message, const ScanOptions& options) {
  ScanReport rep;
  if (!options.report_corruption) {
    ScanInto(rep, file, on_message, options);
    return rep;
  }
  try {
    ScanInto(rep, file, on_message, options);
  } catch (const McapError& e) {
    if (e.record() == "magic" && e.offset() == 0) throw;  // not an MCAP file at all
    rep.corrupt = true;
    rep.corrupt_at = e.offset();
    rep.error = e.what();
  }
  return rep;
}

namespace {
void ScanInto(ScanReport& rep, std::span<const std::uint8_t> file, const MessageCallback& on_message,
              const ScanOptions& options) {
  const std::uint8_t* data = file.data();
  const std::uint64_t n = file.size();
  rep.file_size = n;
  // A file that ends with the magic was closed: nothing can be "cut off", every overrun is damage.
  const bool closed = n >= 2 * kMagicSize && std::memcmp(data + n - kMagicSize, kMagic, kMagicSize) == 0;
  auto stop = [&](std::uint64_t at, const std::string& why, const std::string& record) {
    if (!options.allow_truncation || closed) throw McapError(why, at, record);
    rep.truncated = true;
    rep.truncated_at = at;
    rep.truncation = why;
  };

  if (n < kMagicSize) {
    if (n == 0 || IsMagicPrefix(data, n)) {
      stop(0, "file ends inside the leading magic (" + std::to_string(n) + " of 8 bytes)", "magic");
      return;
    }
  }
  if (n < kMagicSize || std::memcmp(data, kMagic, kMagicSize) != 0)
    throw McapError("not an MCAP file: the first bytes are not the MCAP magic 89 4d 43 41 50 30 0d 0a", 0, "magic");

  Crc32 data_crc;
  data_crc.Update(data, kMagicSize);
  std::uint64_t pos = kMagicSize;
  bool in_summary = false;
  std::vector<std::uint8_t> chunk_buffer;

  for (bool first = true;; first = false) {
    if (pos == n) {
      stop(pos, "file ends after the record before byte " + std::to_string(pos) + " without a Footer", "Footer");
      return;
    }
    if (n - pos < kRecordPrefixSize) {
      stop(pos, "file ends inside the prefix of the record at byte " + std::to_string(pos), "record");
      return;
    }
    const std::uint8_t op = data[pos];
    const std::uint64_t len = LoadLe(data + pos + 1, 8);
    if (op == 0) throw McapError("invalid opcode 0x00", pos, "record");
    if (len > n - pos - kRecordPrefixSize) {
      stop(pos,
           RecordAt(op, pos) + " declares " + std::to_string(len) + " content bytes, only " +
               std::to_string(n - pos - kRecordPrefixSize) + " remain in the file",
           OpcodeName(op));
      return;
    }
    if (first && op != static_cast<std::uint8_t>(Opcode::kHeader))
      throw McapError("the first record is " + OpcodeName(op) + ", not Header", pos, OpcodeName(op));
    const std::uint8_t* content = data + pos + kRecordPrefixSize;
    FieldReader r(content, len, OpcodeName(op), pos, RecordAt(op, pos) + ": ");
    const std::uint64_t record_end = pos + kRecordPrefixSize + len;

    switch (static_cast<Opcode>(op)) {
      case Opcode::kHeader:
        if (!first) r.Fail("a second Header record");
        rep.header = ParseHeader(r);
        break;
      case Opcode::kSchema:
        AddSchema(rep.schemas, ParseSchema(r), r);
        break;
      case Opcode::kChannel:
        AddChannel(rep.channels, rep.schemas, ParseChannel(r), r);
        break;
      case Opcode::kMessage: {
        if (in_summary) r.Fail("Message record in the summary section");
        const MessageView m = ParseMessage(r);
        CheckMessageChannel(m, rep.channels, r);
        CountMessage(rep, m);
        if (on_message) on_message(m);
        break;
      }
      case Opcode::kChunk: {
        if (in_summary) r.Fail("Chunk record in the summary section");
        const ChunkBody body = OpenChunk(r, chunk_buffer, options.max_chunk_uncompressed_bytes, options.verify_crcs);
        // Messages are delivered only once the whole chunk has parsed: a damaged chunk yields none.
        struct Pending {
          MessageView view;
        };
        std::vector<Pending> pending;
        ForEachChunkRecord(body.records, pos, [&](std::uint8_t inner_op, FieldReader& ir) {
          switch (static_cast<Opcode>(inner_op)) {
            case Opcode::kSchema:
              AddSchema(rep.schemas, ParseSchema(ir), ir);
              break;
            case Opcode::kChannel:
              AddChannel(rep.channels, rep.schemas, ParseChannel(ir), ir);
              break;
            case Opcode::kMessage: {
              MessageView m = ParseMessage(ir);
              CheckMessageChannel(m, rep.channels, ir);
              m.chunk_offset = pos;
              pending.push_back({m});
              break;
            }
            default:
              break;  // other records inside chunks: skipped (forward compatibility)
          }
        });
        for (const Pending& p : pending) {
          CountMessage(rep, p.view);
          if (on_message) on_message(p.view);
        }
        rep.chunk_count += 1;
        rep.compressed_chunk_bytes += body.compressed_size;
        rep.uncompressed_chunk_bytes += body.records.size();
        break;
      }
      case Opcode::kMetadata:
        if (in_summary) r.Fail("Metadata record in the summary section");
        rep.metadata.push_back(ParseMetadata(r));
        break;
      case Opcode::kAttachment:
        if (in_summary) r.Fail("Attachment record in the summary section");
        rep.attachment_count += 1;
        break;
      case Opcode::kDataEnd: {
        if (in_summary) r.Fail("a second DataEnd record");
        const std::uint32_t stored = r.U32("data_section_crc");
        if (options.verify_crcs && stored != 0 && stored != data_crc.value())
          r.Fail("data section CRC mismatch: DataEnd says " + Hex32(stored) + ", bytes 0.." + std::to_string(pos) +
                 " hash to " + Hex32(data_crc.value()));
        rep.data_end_seen = true;
        in_summary = true;
        break;
      }
      case Opcode::kFooter: {
        if (len != kFooterContentSize) r.Fail("Footer content is " + std::to_string(len) + " bytes, not 20");
        const std::uint64_t left = n - record_end;
        if (left < kMagicSize) {
          if (!IsMagicPrefix(data + record_end, static_cast<std::size_t>(left)))
            throw McapError("bytes after the Footer are not the trailing magic", record_end, "magic");
          stop(record_end, "file ends inside the trailing magic", "magic");
          return;
        }
        if (std::memcmp(data + record_end, kMagic, kMagicSize) != 0)
          throw McapError("bytes after the Footer are not the trailing magic", record_end, "magic");
        if (left > kMagicSize)
          throw McapError(std::to_string(left - kMagicSize) + " bytes after the trailing magic",
                          record_end + kMagicSize, "magic");
        rep.footer_seen = true;
        return;
      }
      case Opcode::kStatistics:
      case Opcode::kChunkIndex:
      case Opcode::kAttachmentIndex:
      case Opcode::kMetadataIndex:
      case Opcode::kSummaryOffset:
        in_summary = true;  // a summary without a DataEnd record: tolerated
        break;
      case Opcode::kMessageIndex:
      default:
        break;  // MessageIndex, private and future records: skipped
    }
    if (!in_summary) data_crc.Update(data + pos, static_cast<std::size_t>(record_end - pos));
    pos = record_end;
  }
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Summary and indexed reading

Summary ReadSummary(std::span<const std::uint8_t> file) {
  const std::uint8_t* data = file.data();
  const std::uint64_t n = file.size();
  constexpr std::uint64_t kFooterRecordSize = kRecordPrefixSize + kFooterContentSize;
  if (n < kMagicSize || std::memcmp(data, kMagic, kMagicSize) != 0)
    throw McapError("not an MCAP file: the first bytes are not the MCAP magic", 0, "magic");
  if (n < 2 * kMagicSize + kRecordPrefixSize + kFooterRecordSize)
    throw McapError("file of " + std::to_string(n) + " bytes is too short to hold a Header and a Footer", 0, "Footer");
  if (std::memcmp(data + n - kMagicSize, kMagic, kMagicSize) != 0)
    throw McapError("no trailing magic: the file is truncated or was never closed", n - kMagicSize, "magic");
  const std::uint64_t footer_at = n - kMagicSize - kFooterRecordSize;
  if (data[footer_at] != static_cast<std::uint8_t>(Opcode::kFooter) ||
      LoadLe(data + footer_at + 1, 8) != kFooterContentSize)
    throw McapError("no Footer record before the trailing magic", footer_at, "Footer");
  FieldReader fr(data + footer_at + kRecordPrefixSize, kFooterContentSize, "Footer", footer_at,
                 RecordAt(2, footer_at) + ": ");
  Summary s;
  s.summary_start = fr.U64("summary_start");
  s.summary_offset_start = fr.U64("summary_offset_start");
  const std::uint32_t crc = fr.U32("summary_crc");

  // Header.
  const std::uint64_t header_at = kMagicSize;
  if (data[header_at] != static_cast<std::uint8_t>(Opcode::kHeader))
    throw McapError("the first record is " + OpcodeName(data[header_at]) + ", not Header", header_at, "Header");
  const std::uint64_t header_len = LoadLe(data + header_at + 1, 8);
  if (header_len > footer_at - header_at - kRecordPrefixSize)
    throw McapError("Header length " + std::to_string(header_len) + " overruns the file", header_at, "Header");
  FieldReader hr(data + header_at + kRecordPrefixSize, header_len, "Header", header_at, RecordAt(1, header_at) + ": ");
  s.header = ParseHeader(hr);

  if (s.summary_start == 0) return s;  // no summary section
  const std::uint64_t data_floor = header_at + kRecordPrefixSize + header_len;
  if (s.summary_start < data_floor || s.summary_start > footer_at)
    fr.Fail("summary_start " + std::to_string(s.summary_start) + " outside the file's records (" +
            std::to_string(data_floor) + ".." + std::to_string(footer_at) + ")");
  if (s.summary_offset_start != 0 && (s.summary_offset_start < s.summary_start || s.summary_offset_start > footer_at))
    fr.Fail("summary_offset_start " + std::to_string(s.summary_offset_start) + " outside the summary (" +
            std::to_string(s.summary_start) + ".." + std::to_string(footer_at) + ")");
  if (crc != 0) {
    const std::uint32_t actual = ComputeCrc32(
        data + s.summary_start, static_cast<std::size_t>(footer_at + kRecordPrefixSize + 16 - s.summary_start));
    if (actual != crc)
      fr.Fail("summary CRC mismatch: Footer says " + Hex32(crc) + ", summary hashes to " + Hex32(actual));
  }
  const std::uint64_t end = s.summary_offset_start != 0 ? s.summary_offset_start : footer_at;
  std::uint64_t pos = s.summary_start;
  while (pos < end) {
    if (end - pos < kRecordPrefixSize)
      throw McapError("summary ends inside the prefix of the record at byte " + std::to_string(pos), pos, "record");
    const std::uint8_t op = data[pos];
    const std::uint64_t len = LoadLe(data + pos + 1, 8);
    if (op == 0) throw McapError("invalid opcode 0x00 in the summary", pos, "record");
    if (len > end - pos - kRecordPrefixSize)
      throw McapError(RecordAt(op, pos) + " declares " + std::to_string(len) + " bytes, only " +
                          std::to_string(end - pos - kRecordPrefixSize) + " remain in the summary",
                      pos, OpcodeName(op));
    FieldReader r(data + pos + kRecordPrefixSize, len, OpcodeName(op), pos, RecordAt(op, pos) + ": ");
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema:
        AddSchema(s.schemas, ParseSchema(r), r);
        break;
      case Opcode::kChannel:
        AddChannel(s.channels, s.schemas, ParseChannel(r), r);
        break;
      case Opcode::kStatistics:
        if (s.statistics) r.Fail("a second Statistics record");
        s.statistics = ParseStatistics(r);
        break;
      case Opcode::kChunkIndex: {
        ChunkIndex c = ParseChunkIndex(r);
        if (c.chunk_start_offset < data_floor || c.chunk_length < kRecordPrefixSize ||
            c.chunk_start_offset > s.summary_start || c.chunk_length > s.summary_start - c.chunk_start_offset)
          r.Fail("chunk at byte " + std::to_string(c.chunk_start_offset) + " of " + std::to_string(c.chunk_length) +
                 " bytes lies outside the data section");
        s.chunk_indexes.push_back(std::move(c));
        break;
      }
      case Opcode::kMetadataIndex: {
        MetadataIndex m = ParseMetadataIndex(r);
        if (m.offset < data_floor || m.length < kRecordPrefixSize || m.offset > s.summary_start ||
            m.length > s.summary_start - m.offset)
          r.Fail("metadata at byte " + std::to_string(m.offset) + " of " + std::to_string(m.length) +
                 " bytes lies outside the data section");
        s.metadata_indexes.push_back(std::move(m));
        break;
      }
      default:
        break;  // AttachmentIndex, private and future records
    }
    pos += kRecordPrefixSize + len;
  }
  return s;
}

std::vector<MetadataRecord> ReadIndexedMetadata(std::span<const std::uint8_t> file, const Summary& summary) {
  std::vector<MetadataRecord> out;
  for (const MetadataIndex& m : summary.metadata_indexes) {
    if (m.offset > file.size() || m.length > file.size() - m.offset || m.length < kRecordPrefixSize)
      throw McapError("MetadataIndex points outside the file", m.offset, "MetadataIndex");
    const std::uint8_t* p = file.data() + m.offset;
    if (p[0] != static_cast<std::uint8_t>(Opcode::kMetadata) || LoadLe(p + 1, 8) != m.length - kRecordPrefixSize)
      throw McapError("MetadataIndex '" + m.name + "' does not point at a Metadata record of " +
                          std::to_string(m.length) + " bytes",
                      m.offset, "Metadata");
    FieldReader r(p + kRecordPrefixSize, m.length - kRecordPrefixSize, "Metadata", m.offset,
                  RecordAt(p[0], m.offset) + ": ");
    out.push_back(ParseMetadata(r));
  }
  return out;
}

void ReadIndexedMessages(std::span<const std::uint8_t> file, const Summary& summary, const MessageCallback& on_message,
                         const IndexedReadOptions& options) {
  std::vector<const ChunkIndex*> chunks;
  for (const ChunkIndex& c : summary.chunk_indexes)
    if (c.message_end_time >= options.start_time && c.message_start_time <= options.end_time) chunks.push_back(&c);
  std::stable_sort(chunks.begin(), chunks.end(), [](const ChunkIndex* a, const ChunkIndex* b) {
    return a->message_start_time < b->message_start_time;
  });
  auto wanted = [&](std::uint16_t channel) {
    return options.channel_ids.empty() ||
           std::find(options.channel_ids.begin(), options.channel_ids.end(), channel) != options.channel_ids.end();
  };
  // Chunks whose time ranges overlap are decoded together and their messages merged.
  std::size_t i = 0;
  while (i < chunks.size()) {
    std::size_t j = i + 1;
    std::uint64_t group_end = chunks[i]->message_end_time;
    while (j < chunks.size() && chunks[j]->message_start_time <= group_end) {
      group_end = std::max(group_end, chunks[j]->message_end_time);
      ++j;
    }
    std::vector<std::vector<std::uint8_t>> buffers(j - i);
    std::vector<MessageView> messages;
    for (std::size_t k = i; k < j; ++k) {
      const ChunkIndex& c = *chunks[k];
      const std::uint8_t* p = file.data() + c.chunk_start_offset;  // bounds checked by ReadSummary
      if (p[0] != static_cast<std::uint8_t>(Opcode::kChunk) || LoadLe(p + 1, 8) != c.chunk_length - kRecordPrefixSize)
        throw McapError("ChunkIndex does not point at a Chunk record of " + std::to_string(c.chunk_length) + " bytes",
                        c.chunk_start_offset, "Chunk");
      FieldReader r(p + kRecordPrefixSize, c.chunk_length - kRecordPrefixSize, "Chunk", c.chunk_start_offset,
                    RecordAt(p[0], c.chunk_start_offset) + ": ");
      const ChunkBody body = OpenChunk(r, buffers[k - i], options.max_chunk_uncompressed_bytes, true);
      ForEachChunkRecord(body.records, c.chunk_start_offset, [&](std::uint8_t op, FieldReader& ir) {
        if (op != static_cast<std::uint8_t>(Opcode::kMessage)) return;
        MessageView m = ParseMessage(ir);
        if (!summary.channels.count(m.channel_id))
          ir.Fail("Message on channel id " + std::to_string(m.channel_id) + ", which the summary does not list");
        if (m.log_time < options.start_time || m.log_time > options.end_time || !wanted(m.channel_id)) return;
        m.chunk_offset = c.chunk_start_offset;
        messages.push_back(m);
      });
    }
    std::stable_sort(messages.begin(), messages.end(),
                     [](const MessageView& a, const MessageView& b) { return a.log_time < b.log_time; });
    for (const MessageView& m : messages) on_message(m);
    i = j;
  }
}

ScanReport ValidateFile(std::span<const std::uint8_t> file) {
  ScanOptions strict;
  strict.allow_truncation = false;
  ScanReport scan = ScanFile(file, {}, strict);
  const Summary summary = ReadSummary(file);
  auto fail = [&](const std::string& what, const char* record) {
    throw McapError("summary disagrees with the data section: " + what, summary.summary_start, record);
  };
  if (summary.summary_start == 0) return scan;
  for (const auto& [id, schema] : scan.schemas)
    if (!summary.schemas.count(id) || !(summary.schemas.at(id) == schema))
      fail("Schema id " + std::to_string(id) + " missing or different", "Schema");
  for (const auto& [id, channel] : scan.channels)
    if (!summary.channels.count(id) || !(summary.channels.at(id) == channel))
      fail("Channel id " + std::to_string(id) + " missing or different", "Channel");
  if (!summary.chunk_indexes.empty() && summary.chunk_indexes.size() != scan.chunk_count)
    fail(std::to_string(summary.chunk_indexes.size()) + " ChunkIndex records for " + std::to_string(scan.chunk_count) +
             " chunks",
         "ChunkIndex");
  // Every chunk against its index: times, sizes, and each MessageIndex entry pointing at a
  // Message of that channel and log time.
  std::vector<std::uint8_t> buffer;
  for (const ChunkIndex& c : summary.chunk_indexes) {
    const std::uint8_t* p = file.data() + c.chunk_start_offset;
    if (p[0] != static_cast<std::uint8_t>(Opcode::kChunk) || LoadLe(p + 1, 8) != c.chunk_length - kRecordPrefixSize)
      throw McapError("ChunkIndex does not point at a Chunk record of " + std::to_string(c.chunk_length) + " bytes",
                      c.chunk_start_offset, "ChunkIndex");
    FieldReader r(p + kRecordPrefixSize, c.chunk_length - kRecordPrefixSize, "Chunk", c.chunk_start_offset,
                  RecordAt(p[0], c.chunk_start_offset) + ": ");
    const ChunkBody body = OpenChunk(r, buffer, ScanOptions{}.max_chunk_uncompressed_bytes, true);
    if (body.records.size() != c.uncompressed_size || body.compressed_size != c.compressed_size ||
        body.message_start_time != c.message_start_time || body.message_end_time != c.message_end_time)
      throw McapError("ChunkIndex sizes or times differ from the Chunk record", c.chunk_start_offset, "ChunkIndex");
    std::map<std::uint64_t, std::pair<std::uint16_t, std::uint64_t>> messages;  // offset -> channel, log time
    std::map<std::uint16_t, std::uint64_t> per_channel;
    std::uint64_t offset = 0;
    ForEachChunkRecord(body.records, c.chunk_start_offset, [&](std::uint8_t op, FieldReader& ir) {
      const std::uint64_t record_size = kRecordPrefixSize + ir.remaining();
      if (op == static_cast<std::uint8_t>(Opcode::kMessage)) {
        const MessageView m = ParseMessage(ir);
        messages[offset] = {m.channel_id, m.log_time};
        per_channel[m.channel_id] += 1;
      }
      offset += record_size;
    });
    const std::uint64_t index_floor = c.chunk_start_offset + c.chunk_length;
    const std::uint64_t index_end = index_floor + c.message_index_length;
    if (!c.message_index_offsets.empty() && c.message_index_offsets.size() != per_channel.size())
      throw McapError(std::to_string(c.message_index_offsets.size()) + " MessageIndex records for " +
                          std::to_string(per_channel.size()) + " channels in the chunk",
                      c.chunk_start_offset, "ChunkIndex");
    for (const auto& [channel, at] : c.message_index_offsets) {
      if (at < index_floor || at + kRecordPrefixSize > index_end || index_end > summary.summary_start ||
          file[at] != static_cast<std::uint8_t>(Opcode::kMessageIndex))
        throw McapError("ChunkIndex points at no MessageIndex record for channel " + std::to_string(channel), at,
                        "MessageIndex");
      const std::uint64_t len = LoadLe(file.data() + at + 1, 8);
      if (len > index_end - at - kRecordPrefixSize)
        throw McapError("MessageIndex overruns the chunk's index area", at, "MessageIndex");
      FieldReader ir(file.data() + at + kRecordPrefixSize, len, "MessageIndex", at, RecordAt(7, at) + ": ");
      if (ir.U16("channel_id") != channel) ir.Fail("channel_id differs from the ChunkIndex entry");
      FieldReader entries = ir.SubArray("records");
      std::uint64_t count = 0;
      while (!entries.AtEnd()) {
        const std::uint64_t time = entries.U64("records");
        const std::uint64_t message_offset = entries.U64("records");
        auto it = messages.find(message_offset);
        if (it == messages.end() || it->second.first != channel || it->second.second != time)
          entries.Fail("entry (" + std::to_string(time) + ", " + std::to_string(message_offset) +
                       ") is not a Message of this channel and log time");
        ++count;
      }
      if (count != per_channel[channel])
        ir.Fail(std::to_string(count) + " entries for " + std::to_string(per_channel[channel]) + " messages");
    }
  }
  if (summary.statistics) {
    const Statistics& st = *summary.statistics;
    if (st.message_count != scan.message_count)
      fail("Statistics message_count " + std::to_string(st.message_count) + ", file holds " +
               std::to_string(scan.message_count),
           "Statistics");
    if (st.chunk_count != scan.chunk_count) fail("Statistics chunk_count differs", "Statistics");
    if (st.metadata_count != scan.metadata.size()) fail("Statistics metadata_count differs", "Statistics");
    if (st.message_count > 0 &&
        (st.message_start_time != scan.message_start_time || st.message_end_time != scan.message_end_time))
      fail("Statistics time range differs", "Statistics");
    if (!st.channel_message_counts.empty()) {
      for (const auto& [id, count] : scan.channel_message_counts) {
        auto it = st.channel_message_counts.find(id);
        if (it == st.channel_message_counts.end() || it->second != count)
          fail("Statistics count for channel " + std::to_string(id) + " differs", "Statistics");
      }
    }
  }
  return scan;
}

}  // namespace avfed::mcap
