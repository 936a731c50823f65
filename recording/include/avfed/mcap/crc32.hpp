// CRC-32 as MCAP uses it (ISO-HDLC / zlib: reflected polynomial 0xEDB88320, initial value and final
// XOR 0xFFFFFFFF). Crc32(b"123456789") == 0xCBF43926.
#pragma once
#include <cstddef>
#include <cstdint>

namespace avfed::mcap {

// Incremental form: feed pieces in order, then take value(). Computed by zlib's crc32_z.
class Crc32 {
 public:
  void Update(const void* data, std::size_t size);
  std::uint32_t value() const { return state_; }

 private:
  std::uint32_t state_ = 0;  // zlib's running CRC (the value so far; 0 for no bytes)
};

std::uint32_t ComputeCrc32(const void* data, std::size_t size);

}  // namespace avfed::mcap
