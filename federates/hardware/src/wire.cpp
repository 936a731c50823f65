#include "avfed/hardware/wire.hpp"

#include <array>
#include <cstring>

namespace avfed::hardware {

namespace {

std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

std::uint64_t GetLe(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void PutLe(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// Reads a HELLO body field by field; every read checks the bounds.
struct Reader {
  const std::vector<std::uint8_t>& b;
  std::size_t at = 0;
  bool ok = true;
  std::uint64_t Le(int bytes) {
    if (!ok || at + static_cast<std::size_t>(bytes) > b.size()) {
      ok = false;
      return 0;
    }
    const std::uint64_t v = GetLe(b.data() + at, bytes);
    at += static_cast<std::size_t>(bytes);
    return v;
  }
  std::string Text() {
    const auto n = static_cast<std::size_t>(Le(1));
    if (!ok || at + n > b.size()) {
      ok = false;
      return "";
    }
    std::string s(reinterpret_cast<const char*>(b.data() + at), n);
    at += n;
    return s;
  }
};

}  // namespace

std::uint32_t Crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  static const auto table = MakeCrcTable();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void PutU16(std::vector<std::uint8_t>& out, std::uint16_t v) { PutLe(out, v, 2); }
void PutU32(std::vector<std::uint8_t>& out, std::uint32_t v) { PutLe(out, v, 4); }
void PutU64(std::vector<std::uint8_t>& out, std::uint64_t v) { PutLe(out, v, 8); }

std::vector<std::uint8_t> Encode(const Message& m) {
  std::vector<std::uint8_t> out(kMagic, kMagic + 4);
  out.reserve(kHeaderSize + m.body.size());
  out.push_back(kVersion);
  out.push_back(static_cast<std::uint8_t>(m.kind));
  PutU16(out, m.topic);
  PutU32(out, m.sequence);
  PutU64(out, static_cast<std::uint64_t>(m.instant));
  PutU32(out, static_cast<std::uint32_t>(m.body.size()));
  std::uint32_t crc = Crc32(out.data(), out.size());
  crc = Crc32(m.body.data(), m.body.size(), crc);
  PutU32(out, crc);
  out.insert(out.end(), m.body.begin(), m.body.end());
  return out;
}

std::optional<Message> Decode(const std::uint8_t* data, std::size_t size, std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return std::nullopt;
  };
  if (size < kHeaderSize) return fail("short message (" + std::to_string(size) + " bytes)");
  if (std::memcmp(data, kMagic, 4) != 0) return fail("bad magic");
  if (data[4] != kVersion) return fail("version " + std::to_string(data[4]) + " (expected 1)");
  const std::uint8_t kind = data[5];
  if (kind < 1 || kind > 4) return fail("unknown message kind " + std::to_string(kind));
  const auto length = static_cast<std::uint32_t>(GetLe(data + 20, 4));
  if (length > kMaxBody || kHeaderSize + length != size)
    return fail("length " + std::to_string(length) + " does not match the " + std::to_string(size) + "-byte message");
  std::uint32_t crc = Crc32(data, 24);
  crc = Crc32(data + kHeaderSize, length, crc);
  if (crc != static_cast<std::uint32_t>(GetLe(data + 24, 4))) return fail("CRC mismatch");
  Message m;
  m.kind = static_cast<MessageKind>(kind);
  m.topic = static_cast<std::uint16_t>(GetLe(data + 6, 2));
  m.sequence = static_cast<std::uint32_t>(GetLe(data + 8, 4));
  m.instant = static_cast<std::int64_t>(GetLe(data + 12, 8));
  m.body.assign(data + kHeaderSize, data + size);
  return m;
}

std::vector<std::uint8_t> EncodeHello(const Hello& h) {
  std::vector<std::uint8_t> out;
  PutU64(out, h.seed);
  PutU64(out, static_cast<std::uint64_t>(h.tick_numerator));
  PutU64(out, static_cast<std::uint64_t>(h.tick_denominator));
  PutU64(out, static_cast<std::uint64_t>(h.period));
  auto text = [&](const std::string& s) {
    const std::size_t n = std::min<std::size_t>(s.size(), 255);
    out.push_back(static_cast<std::uint8_t>(n));
    out.insert(out.end(), s.begin(), s.begin() + static_cast<std::ptrdiff_t>(n));
  };
  text(h.name);
  PutU16(out, static_cast<std::uint16_t>(h.inputs.size()));
  PutU16(out, static_cast<std::uint16_t>(h.outputs.size()));
  for (const auto* list : {&h.inputs, &h.outputs})
    for (const auto& p : *list) {
      PutU64(out, p.type_hash);
      text(p.topic);
    }
  return out;
}

std::optional<Hello> DecodeHello(const std::vector<std::uint8_t>& body, std::string* why) {
  Reader r{body};
  Hello h;
  h.seed = r.Le(8);
  h.tick_numerator = static_cast<std::int64_t>(r.Le(8));
  h.tick_denominator = static_cast<std::int64_t>(r.Le(8));
  h.period = static_cast<std::int64_t>(r.Le(8));
  h.name = r.Text();
  const auto n_in = r.Le(2), n_out = r.Le(2);
  for (std::uint64_t k = 0; r.ok && k < n_in + n_out; ++k) {
    PortInfo p;
    p.type_hash = r.Le(8);
    p.topic = r.Text();
    (k < n_in ? h.inputs : h.outputs).push_back(p);
  }
  if (!r.ok || r.at != body.size()) {
    if (why) *why = "malformed HELLO body (" + std::to_string(body.size()) + " bytes)";
    return std::nullopt;
  }
  if (h.tick_numerator <= 0 || h.tick_denominator <= 0 || h.period <= 0) {
    if (why) *why = "HELLO with a non-positive tick or period";
    return std::nullopt;
  }
  return h;
}

}  // namespace avfed::hardware
