// The hardware-proxy wire format: the CRC is zlib's, messages round-trip, every corruption is
// refused, and the serial stream resynchronises after garbage.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cstring>

#include "avfed/fedkit/realtime.hpp"
#include "avfed/hardware/link.hpp"
#include "avfed/hardware/wire.hpp"

namespace avfed::hardware {
namespace {

TEST(Wire, Crc32IsZlibs) {
  const std::string s = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()), 0xCBF43926u);  // the check value
}

TEST(Wire, HeaderLayoutAndRoundTrip) {
  const Message m{MessageKind::kOutput, 2, 0x01020304, -5, {9, 8, 7}};
  const auto bytes = Encode(m);
  ASSERT_EQ(bytes.size(), kHeaderSize + 3);
  EXPECT_EQ(std::memcmp(bytes.data(), "AVHW", 4), 0);
  EXPECT_EQ(bytes[4], 1);
  EXPECT_EQ(bytes[5], 4);
  EXPECT_EQ(bytes[6], 2);
  EXPECT_EQ(bytes[8], 0x04);
  EXPECT_EQ(bytes[12], 0xFB);  // -5, little-endian two's complement
  EXPECT_EQ(bytes[20], 3);
  std::string why;
  const auto back = Decode(bytes.data(), bytes.size(), &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->kind, m.kind);
  EXPECT_EQ(back->topic, 2);
  EXPECT_EQ(back->sequence, 0x01020304u);
  EXPECT_EQ(back->instant, -5);
  EXPECT_EQ(back->body, m.body);
}

TEST(Wire, EveryFlippedByteIsRefused) {
  const auto bytes = Encode(Message{MessageKind::kInput, 0, 7, 70, std::vector<std::uint8_t>(20, 0x33)});
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    auto bad = bytes;
    bad[i] ^= 0x01;
    std::string why;
    EXPECT_FALSE(Decode(bad.data(), bad.size(), &why)) << "byte " << i;
    EXPECT_FALSE(why.empty());
  }
  std::string why;
  EXPECT_FALSE(Decode(bytes.data(), bytes.size() - 1, &why));
}

TEST(Wire, HelloRoundTripAndTruncation) {
  Hello h;
  h.seed = 42;
  h.tick_numerator = 1;
  h.tick_denominator = 160;
  h.period = 5;
  h.name = "control";
  h.inputs = {{"guidance", 0x1111}, {"imu_attitude", 0x2222}};
  h.outputs = {{"control_sticks", 0x3333}};
  const auto body = EncodeHello(h);
  std::string why;
  const auto back = DecodeHello(body, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->name, "control");
  ASSERT_EQ(back->inputs.size(), 2u);
  EXPECT_EQ(back->inputs[1].topic, "imu_attitude");
  EXPECT_EQ(back->outputs[0].type_hash, 0x3333u);
  for (std::size_t n = 0; n < body.size(); ++n)
    EXPECT_FALSE(DecodeHello(std::vector<std::uint8_t>(body.begin(), body.begin() + static_cast<long>(n)), &why)) << n;
}

TEST(SerialLink, CutsMessagesFromAStreamAndResynchronises) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  auto slave = OpenSerial(ptsname(master), 115200);
  auto a = Encode(Message{MessageKind::kOutput, 0, 1, 10, {1, 2, 3}});
  auto b = Encode(Message{MessageKind::kOutput, 0, 2, 20, std::vector<std::uint8_t>(100, 5)});
  std::vector<std::uint8_t> stream = {'x', 'A', 'V'};  // garbage, a false start of a magic
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), {0, 0, 'A', 'V', 'H', 'W', 1});  // a truncated header
  stream.insert(stream.end(), b.begin(), b.end());
  ASSERT_EQ(write(master, stream.data(), stream.size()), static_cast<ssize_t>(stream.size()));
  std::vector<std::uint8_t> m;
  const std::int64_t deadline = fedkit::MonotonicNs() + 1'000'000'000;
  ASSERT_TRUE(slave->Receive(m, deadline));
  EXPECT_EQ(m, a);
  // The truncated header's magic is followed by b's bytes: the reader may hand over one garbled
  // candidate first, but must then find b.
  bool found_b = false;
  for (int k = 0; k < 3 && !found_b && slave->Receive(m, deadline); ++k) found_b = m == b;
  EXPECT_TRUE(found_b);
  close(master);
}

}  // namespace
}  // namespace avfed::hardware
