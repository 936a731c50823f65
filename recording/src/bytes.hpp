// Little-endian serialization of MCAP fields (private to avfed_mcap).
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <string_view>
#include <vector>

#include "avfed/mcap/format.hpp"

namespace avfed::mcap::detail {

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void U8(std::uint8_t v) { out_.push_back(v); }
  void U16(std::uint16_t v) { Little(v, 2); }
  void U32(std::uint32_t v) { Little(v, 4); }
  void U64(std::uint64_t v) { Little(v, 8); }
  void Raw(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    out_.insert(out_.end(), p, p + size);
  }
  void String(std::string_view s) {
    U32(static_cast<std::uint32_t>(s.size()));
    Raw(s.data(), s.size());
  }
  void Map(const StringMap& m) {
    const std::size_t at = BeginLength32();
    for (const auto& [k, v] : m) {
      String(k);
      String(v);
    }
    EndLength32(at);
  }
  // A uint32 byte-length prefix whose value is known only after the content is written.
  std::size_t BeginLength32() {
    const std::size_t at = out_.size();
    U32(0);
    return at;
  }
  void EndLength32(std::size_t at) { Patch32(at, static_cast<std::uint32_t>(out_.size() - at - 4)); }
  // Record framing: opcode + uint64 length patched by EndRecord.
  std::size_t BeginRecord(Opcode op) {
    U8(static_cast<std::uint8_t>(op));
    const std::size_t at = out_.size();
    U64(0);
    return at;
  }
  void EndRecord(std::size_t at) {
    const std::uint64_t len = out_.size() - at - 8;
    for (int i = 0; i < 8; ++i) out_[at + i] = static_cast<std::uint8_t>(len >> (8 * i));
  }
  std::size_t size() const { return out_.size(); }

 private:
  void Little(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void Patch32(std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  std::vector<std::uint8_t>& out_;
};

inline std::uint64_t LoadLe(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Bounded reader over one record's content. Every overrun throws McapError naming the record,
// its offset in the file, the field and where inside the record it failed.
class FieldReader {
 public:
  // `where` describes the record's location ("at byte 1234" or "in the Chunk at byte 88, offset
  // 12 of its records"); error_offset is the file offset reported by McapError::offset().
  FieldReader(const std::uint8_t* data, std::uint64_t size, std::string record, std::uint64_t error_offset,
              std::string context = {})
      : data_(data),
        size_(size),
        record_(std::move(record)),
        error_offset_(error_offset),
        context_(std::move(context)) {}

  std::uint8_t U8(const char* field) { return static_cast<std::uint8_t>(Fixed(1, field)); }
  std::uint16_t U16(const char* field) { return static_cast<std::uint16_t>(Fixed(2, field)); }
  std::uint32_t U32(const char* field) { return static_cast<std::uint32_t>(Fixed(4, field)); }
  std::uint64_t U64(const char* field) { return Fixed(8, field); }
  std::string String(const char* field) {
    const std::uint64_t n = U32(field);
    Need(n, field, "string of");
    std::string s(reinterpret_cast<const char*>(data_ + pos_), static_cast<std::size_t>(n));
    pos_ += n;
    return s;
  }
  // uint32-length-prefixed bytes (Schema.data) or uint64-prefixed (Chunk.records).
  const std::uint8_t* Bytes32(const char* field, std::uint64_t& n) {
    n = U32(field);
    return Take(n, field);
  }
  const std::uint8_t* Bytes64(const char* field, std::uint64_t& n) {
    n = U64(field);
    return Take(n, field);
  }
  const std::uint8_t* Take(std::uint64_t n, const char* field) {
    Need(n, field, "bytes");
    const std::uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  StringMap Map(const char* field) {
    FieldReader inner = SubArray(field);
    StringMap m;
    while (!inner.AtEnd()) {
      std::string k = inner.String(field);
      m[std::move(k)] = inner.String(field);
    }
    return m;
  }
  // The body of an Array/Map field (uint32 byte length), as its own bounded reader.
  FieldReader SubArray(const char* field) {
    const std::uint64_t n = U32(field);
    Need(n, field, "array of");
    FieldReader inner(data_ + pos_, n, record_, error_offset_, context_);
    inner.base_ = base_ + pos_;
    pos_ += n;
    return inner;
  }
  bool AtEnd() const { return pos_ >= size_; }
  std::uint64_t remaining() const { return size_ - pos_; }
  std::uint64_t position() const { return base_ + pos_; }
  [[noreturn]] void Fail(const std::string& what) const {
    throw McapError(context_ + what + " (offset " + std::to_string(base_ + pos_) + " of the record content)",
                    error_offset_, record_);
  }

 private:
  std::uint64_t Fixed(int n, const char* field) {
    Need(static_cast<std::uint64_t>(n), field, "field of");
    const std::uint64_t v = LoadLe(data_ + pos_, n);
    pos_ += static_cast<std::uint64_t>(n);
    return v;
  }
  void Need(std::uint64_t n, const char* field, const char* kind) {
    if (n > size_ - pos_)
      Fail(std::string("field '") + field + "': " + kind + " " + std::to_string(n) + " bytes overruns the " +
           std::to_string(size_ - pos_) + " bytes left");
  }
  const std::uint8_t* data_;
  std::uint64_t size_;
  std::uint64_t pos_ = 0;
  std::uint64_t base_ = 0;  // offset of data_[0] within the record content (for messages)
  std::string record_;
  std::uint64_t error_offset_;
  std::string context_;
};

}  // namespace avfed::mcap::detail
