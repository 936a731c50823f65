// Wire-conformance helpers: CheckWireConformance<Plain, FastType, FastPubSubType>() fills every
// field of a generated type, encodes it with avfed's codec and checks the bytes against Cyclone's
// idlc serializer and fastddsgen's. Include after the plain, idlc and fastddsgen headers.
#pragma once
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "avfed/codec.hpp"
#include "dds/ddsi/ddsi_cdrstream.h"

namespace avfed::testing {

// Fills every leaf with a value derived from a running counter, so that a swapped or missing field
// changes the bytes.
struct Filler {
  std::uint64_t n = 1;
  template <class T>
  void operator()(const char*, T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      v = (n++ % 2) == 0;
    } else if constexpr (std::is_enum_v<T>) {
      v = static_cast<T>(n++ % 2);
    } else if constexpr (std::is_arithmetic_v<T>) {
      v = static_cast<T>(n * 37 + 11);
      ++n;
      if constexpr (std::is_floating_point_v<T>) v = static_cast<T>(v / 7.0);
    } else if constexpr (std::is_array_v<T>) {
      for (auto& e : v) (*this)("", e);
    } else if constexpr (requires { T::kBound; }) {
      std::string s = "name" + std::to_string(n++);
      v.assign(s.substr(0, T::kBound));
    } else {
      VisitFields(*this, v);
    }
  }
};

template <class Plain>
std::vector<std::uint8_t> Cyclone(const Plain& p) {
  const auto* desc = static_cast<const dds_topic_descriptor_t*>(avfed::TypeTraits<Plain>::CycloneDescriptor());
  dds_ostream_t os;
  dds_ostream_init(&os, 0, CDR_ENC_VERSION_1);
  dds_stream_write(&os, reinterpret_cast<const char*>(&p), desc->m_ops);
  // Sized at once (growing a 4-byte vector by a large insert trips GCC 12's -Warray-bounds).
  std::vector<std::uint8_t> out(4 + os.m_index);
  out[1] = 0x01;  // encapsulation: plain CDR, little-endian
  std::memcpy(out.data() + 4, os.m_buffer, os.m_index);
  dds_ostream_fini(&os);
  return out;
}

template <class Plain>
Plain CycloneRead(const std::vector<std::uint8_t>& bytes) {
  const auto* desc = static_cast<const dds_topic_descriptor_t*>(avfed::TypeTraits<Plain>::CycloneDescriptor());
  Plain p{};
  dds_istream_t is;
  dds_istream_init(&is, static_cast<uint32_t>(bytes.size() - 4), bytes.data() + 4, CDR_ENC_VERSION_1);
  dds_stream_read(&is, reinterpret_cast<char*>(&p), desc->m_ops);
  dds_istream_fini(&is);
  return p;
}

template <class FastType, class PubSub>
std::vector<std::uint8_t> FastRoundTrip(const std::vector<std::uint8_t>& bytes) {
  PubSub ps;
  eprosima::fastrtps::rtps::SerializedPayload_t in(static_cast<uint32_t>(bytes.size()));
  std::memcpy(in.data, bytes.data(), bytes.size());
  in.length = static_cast<uint32_t>(bytes.size());
  FastType obj;
  EXPECT_TRUE(ps.deserialize(&in, &obj));
  eprosima::fastrtps::rtps::SerializedPayload_t out(ps.m_typeSize);
  EXPECT_TRUE(ps.serialize(&obj, &out));
  return {out.data, out.data + out.length};
}

template <class Plain, class FastType, class PubSub>
void CheckType() {
  SCOPED_TRACE(avfed::TypeTraits<Plain>::kName);
  Plain p{};
  Filler f;
  f("", p);
  std::vector<std::uint8_t> ours;
  avfed::Encode(p, ours);
  EXPECT_LE(ours.size(), avfed::TypeTraits<Plain>::kMaxCdrSize);
  EXPECT_EQ(ours, Cyclone(p)) << "idlgen and idlc disagree";
  EXPECT_TRUE(CycloneRead<Plain>(ours) == p);
  auto fast = FastRoundTrip<FastType, PubSub>(ours);
  // fastcdr pads the stream to a multiple of 4; the payload itself must be identical.
  ASSERT_GE(fast.size(), ours.size());
  EXPECT_TRUE(std::equal(ours.begin(), ours.end(), fast.begin())) << "idlgen and fastddsgen disagree";
  EXPECT_TRUE(avfed::Decode<Plain>(ours.data(), ours.size()) == p);
  EXPECT_EQ(PubSub().getName(), std::string(avfed::TypeTraits<Plain>::kName));
}

template <class Plain, class FastType, class PubSub>
void CheckWireConformance() {
  CheckType<Plain, FastType, PubSub>();
}

}  // namespace avfed::testing
