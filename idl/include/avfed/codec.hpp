// XCDR1 little-endian codec for avfed's plain message structs (OMG DDS-XTypes 1.3 §7.4.3.4,
// "plain CDR": every primitive aligned to its own size, measured from the start of the body after
// the 4-byte encapsulation header). This is the byte stream Cyclone DDS 0.10 and Fast DDS 2.9 put
// on the wire for @final types; tests/unit/idl checks it against both vendors'
// generated serializers.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace avfed {

// The C layout of an IDL string<N>: N characters and a terminating NUL (as idlc lays it out).
template <std::size_t N>
struct BoundedString {
  char data[N + 1]{};
  static constexpr std::size_t kBound = N;
  std::string_view view() const { return {data, ::strnlen(data, N)}; }
  std::string str() const { return std::string(view()); }
  // Throws when the text does not fit: a silently cut name would match the wrong federate.
  void assign(std::string_view s) {
    if (s.size() > N)
      throw std::length_error("'" + std::string(s) + "' is longer than the IDL bound " + std::to_string(N));
    std::memset(data, 0, sizeof data);
    std::memcpy(data, s.data(), s.size());
  }
  friend bool operator==(const BoundedString& a, const BoundedString& b) { return a.view() == b.view(); }
};

template <class T>
struct TypeTraits;  // specialised by the generated headers: kName, kHash, kMaxCdrSize, kIdl

// Thrown for any malformed CDR: names the field and the byte offset (oracle for fuzzing).
class CdrError : public std::runtime_error {
 public:
  CdrError(const std::string& what, std::size_t offset)
      : std::runtime_error(what + " at byte " + std::to_string(offset)), offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

class CdrWriter {
 public:
  explicit CdrWriter(std::vector<std::uint8_t>& out) : out_(out) {
    out_.assign(4, 0);
    out_[1] = 0x01;  // encapsulation CDR_LE (00 01), options 00 00
  }
  template <class T>
  void Put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    Align(sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  void Put(bool v) { out_.push_back(v ? 1 : 0); }
  void String(const char* s, std::size_t bound) {
    const std::uint32_t len = static_cast<std::uint32_t>(::strnlen(s, bound));
    Put<std::uint32_t>(len + 1);
    out_.insert(out_.end(), s, s + len);
    out_.push_back(0);
  }

 private:
  void Align(std::size_t a) {
    const std::size_t body = out_.size() - 4;
    out_.resize(out_.size() + ((a - body % a) % a), 0);
  }
  std::vector<std::uint8_t>& out_;
};

class CdrReader {
 public:
  // check_enums = false: an enumerator outside its enum passes as the raw value, for a receiver
  // that checks it itself (the clock protocol's messages: an error naming the sender, not a drop).
  CdrReader(const std::uint8_t* data, std::size_t size, bool check_enums = true)
      : data_(data), size_(size), check_enums_(check_enums) {
    if (size_ < 4) throw CdrError("CDR payload shorter than its 4-byte encapsulation header", 0);
    if (data_[0] != 0x00 || data_[1] != 0x01)
      throw CdrError("unsupported encapsulation (want CDR_LE 00 01, got " + Hex(data_[0]) + " " + Hex(data_[1]) + ")",
                     0);
    pos_ = 4;
  }
  template <class T>
  void Get(T& v, const char* field) {
    static_assert(std::is_arithmetic_v<T>);
    Align(sizeof(T));
    Need(sizeof(T), field);
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
  }
  void Get(bool& v, const char* field) {
    Need(1, field);
    if (data_[pos_] > 1) throw CdrError(std::string("field '") + field + "': boolean is not 0 or 1", pos_);
    v = data_[pos_++] != 0;
  }
  template <class E>
  void Enum(E& v, std::int32_t count, const char* field) {
    std::int32_t raw = 0;
    const std::size_t at = pos_;
    Get(raw, field);
    if (check_enums_ && (raw < 0 || raw >= count))
      throw CdrError(std::string("field '") + field + "': enumerator " + std::to_string(raw) + " out of range", at);
    v = static_cast<E>(raw);
  }
  void String(char* dst, std::size_t bound, const char* field) {
    std::uint32_t len = 0;
    const std::size_t at = pos_;
    Get(len, field);
    if (len == 0 || len > bound + 1)
      throw CdrError(std::string("field '") + field + "': string length " + std::to_string(len) + " outside 1.." +
                         std::to_string(bound + 1),
                     at);
    Need(len, field);
    if (data_[pos_ + len - 1] != 0)
      throw CdrError(std::string("field '") + field + "': string not NUL-terminated", pos_);
    std::memset(dst, 0, bound + 1);
    std::memcpy(dst, data_ + pos_, len - 1);
    pos_ += len;
  }
  std::size_t position() const { return pos_; }

 private:
  static std::string Hex(std::uint8_t b) {
    const char* d = "0123456789abcdef";
    return {d[b >> 4], d[b & 15]};
  }
  void Align(std::size_t a) {
    const std::size_t body = pos_ - 4;
    pos_ += (a - body % a) % a;
  }
  void Need(std::size_t n, const char* field) {
    if (pos_ > size_ || size_ - pos_ < n)
      throw CdrError(std::string("CDR payload ends inside field '") + field + "'", pos_);
  }
  const std::uint8_t* data_;
  std::size_t size_;
  bool check_enums_;
  std::size_t pos_ = 0;
};

// Encodes a generated message to XCDR1 (header included).
template <class T>
void Encode(const T& value, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  Serialize(w, value);
}

template <class T>
T Decode(const std::uint8_t* data, std::size_t size, bool check_enums = true) {
  CdrReader r(data, size, check_enums);
  T value{};
  Deserialize(r, value);
  return value;
}

}  // namespace avfed
