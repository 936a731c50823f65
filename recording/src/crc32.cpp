// zlib's CRC-32 is MCAP's (the same polynomial, initial value and final XOR): zlib carries the
// state pre- and post-inverted, so Crc32 keeps zlib's running value. zlib 1.2.13 computes it
// several bytes at a time (about 2.4x a slicing-by-8 table on this machine class).
#include "avfed/mcap/crc32.hpp"

#include <zlib.h>

namespace avfed::mcap {

void Crc32::Update(const void* data, std::size_t size) {
  state_ = static_cast<std::uint32_t>(crc32_z(state_, static_cast<const Bytef*>(data), size));
}

std::uint32_t ComputeCrc32(const void* data, std::size_t size) {
  Crc32 crc;
  crc.Update(data, size);
  return crc.value();
}

}  // namespace avfed::mcap
