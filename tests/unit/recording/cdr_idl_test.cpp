// The IDL-driven generic decoder against the generated codec: same field names, same values.
#include <gtest/gtest.h>

#include <charconv>
#include <type_traits>

#include "avfed/base/random.hpp"
#include "avfed/clock.hpp"
#include "avfed/mcap/cdr_idl.hpp"
#include "avfed/stamp.hpp"

namespace avfed::mcap {
namespace {

template <class T>
concept Bounded = requires {
  T::kBound;
};

// Flattens a generated struct through VisitFields, with the decoder's naming and text rules.
struct Flatten {
  std::vector<std::string> names, values;
  std::string prefix;

  template <class T>
  void operator()(const char* name, const T& member) {
    const std::string saved = prefix;
    prefix = prefix.empty() ? name : prefix + "." + name;
    Value(member);
    prefix = saved;
  }
  template <class T>
  void Value(const T& v) {
    if constexpr (std::is_array_v<T>) {
      const std::string saved = prefix;
      for (std::size_t i = 0; i < std::extent_v<T>; ++i) {
        prefix = saved + "[" + std::to_string(i) + "]";
        Value(v[i]);
      }
      prefix = saved;
    } else if constexpr (std::is_same_v<T, bool>) {
      Leaf(v ? "1" : "0");
    } else if constexpr (std::is_enum_v<T>) {
      Leaf(std::to_string(static_cast<std::int32_t>(v)));
    } else if constexpr (std::is_arithmetic_v<T>) {
      char buf[64];
      const auto r = std::to_chars(buf, buf + sizeof buf, v);
      Leaf(std::string(buf, r.ptr));
    } else if constexpr (Bounded<T>) {
      Leaf(v.str());
    } else {
      VisitFields(*this, v);
    }
  }
  void Leaf(std::string text) {
    names.push_back(prefix);
    values.push_back(std::move(text));
  }
};

template <class T>
void ExpectDecoderAgreesWithCodec(const T& value) {
  std::vector<std::uint8_t> bytes;
  Encode(value, bytes);
  const CdrSchema schema = CdrSchema::Parse(TypeTraits<T>::kIdl, TypeTraits<T>::kName);
  Flatten expected;
  VisitFields(expected, value);
  EXPECT_EQ(schema.column_names(), expected.names) << TypeTraits<T>::kName;
  std::vector<std::string> decoded;
  schema.DecodeToText(bytes, decoded);
  EXPECT_EQ(decoded, expected.values) << TypeTraits<T>::kName;
  // Every shorter payload is an error with an offset, never a crash.
  for (std::size_t n = 0; n < bytes.size(); n += 3) {
    std::vector<std::string> out;
    EXPECT_THROW(schema.DecodeToText({bytes.data(), n}, out), CdrError) << n;
  }
}

// One column per leaf field, counted from the generated visitor (not by hand: the IDL changes).
struct LeafCounter {
  std::size_t n = 0;
  template <class T>
  void operator()(const char*, const T& v) {
    if constexpr (std::is_array_v<T>) {
      for (const auto& e : v) (*this)("", e);
    } else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || requires { T::kBound; }) {
      ++n;
    } else {
      VisitFields(*this, v);
    }
  }
};

TEST(CdrIdl, GeneratedTypesDecodeToTheirOwnValues) {
  const avfed::base::RandomStream stream(7, "cdr_idl", "mutations");
  std::uint64_t draw = 0;
  auto rng = [&] { return stream.Bits(draw++); };
  msg::Stamp stamp{-123456789012345ll, 7, 42};
  ExpectDecoderAgreesWithCodec(stamp);

  msg::Join join{};
  join.header = stamp;
  join.run_id.assign("run-1");
  join.federate.assign("heli, \"main\"");
  join.vendor.assign("cyclone");
  join.pid = -5;
  join.rate_numerator = 50;
  join.rate_denominator = 1;
  join.scenario_hash = rng();
  join.port_count = 3;
  for (int i = 0; i < 32; ++i) {
    join.ports[i].topic.assign("/t" + std::to_string(i));
    join.ports[i].type_hash = rng();
    join.ports[i].direction = static_cast<msg::PortDirection>(i % 2);
  }
  ExpectDecoderAgreesWithCodec(join);

  msg::Progress progress{};
  progress.header = stamp;
  progress.kind = msg::ProgressKind::PROGRESS_STOPPED;
  progress.completed = 99;
  progress.digest = ~0ull;
  progress.message.assign("");
  ExpectDecoderAgreesWithCodec(progress);

  msg::Control control{};
  control.horizon = 1ll << 40;
  control.message.assign(std::string(255, 'm'));
  ExpectDecoderAgreesWithCodec(control);
  LeafCounter leaves;
  VisitFields(leaves, control);
  EXPECT_EQ(CdrSchema::Parse(TypeTraits<msg::Control>::kIdl, "avfed::Control").column_names().size(), leaves.n);
}

TEST(CdrIdl, SubsetFeaturesAndEncodings) {
  const char* idl = R"(
    // comment
    #include "ignored.idl"
    module m { const long N = 2; typedef double Vec[N + 0 * 0];  };
  )";
  EXPECT_THROW(CdrSchema::Parse(idl, "m::Vec"), IdlError);  // expressions are not in the subset

  const char* idl2 = R"(
    module geo { const long N = 3; typedef double Vec3[N];
      /* block */ @appendable struct Base { @key octet id; };
      struct Pose : Base { Vec3 position; float yaw; boolean ok; int16 q[2][2]; string name; char c; };
    };)";
  const CdrSchema s = CdrSchema::Parse(idl2, "::geo::Pose");
  const std::vector<std::string> names = {"id",      "position[0]", "position[1]", "position[2]", "yaw",  "ok",
                                          "q[0][0]", "q[0][1]",     "q[1][0]",     "q[1][1]",     "name", "c"};
  EXPECT_EQ(s.column_names(), names);

  // Hand-built little-endian XCDR1: id@0, pad to 8, three doubles, float, bool, int16 x4, string, char.
  auto put = [](std::vector<std::uint8_t>& b, const void* p, std::size_t n, bool big) {
    const auto* q = static_cast<const std::uint8_t*>(p);
    for (std::size_t i = 0; i < n; ++i) b.push_back(big ? q[n - 1 - i] : q[i]);
  };
  auto build = [&](bool big, bool xcdr2) {
    std::vector<std::uint8_t> b = {0x00, static_cast<std::uint8_t>(big ? (xcdr2 ? 6 : 0) : (xcdr2 ? 7 : 1)), 0, 0};
    auto align = [&](std::size_t a) {
      while ((b.size() - 4) % a) b.push_back(0);
    };
    b.push_back(9);
    const double d[3] = {1.5, -0.1, 1e300};
    for (double x : d) {
      align(xcdr2 ? 4 : 8);
      put(b, &x, 8, big);
    }
    const float yaw = 0.1f;
    align(4);
    put(b, &yaw, 4, big);
    b.push_back(1);
    for (std::int16_t q : {std::int16_t{-1}, std::int16_t{2}, std::int16_t{300}, std::int16_t{-32768}}) {
      align(2);
      put(b, &q, 2, big);
    }
    align(4);
    const std::uint32_t len = 4;
    put(b, &len, 4, big);
    for (char c : std::string("abc")) b.push_back(static_cast<std::uint8_t>(c));
    b.push_back(0);
    b.push_back('Z');
    return b;
  };
  const std::vector<std::string> want = {"9",  "1.5", "-0.1", "1e+300", "0.1", "1",
                                         "-1", "2",   "300",  "-32768", "abc", "Z"};
  for (bool big : {false, true})
    for (bool xcdr2 : {false, true}) {
      std::vector<std::string> out;
      s.DecodeToText(build(big, xcdr2), out);
      EXPECT_EQ(out, want) << "big=" << big << " xcdr2=" << xcdr2;
    }
  std::vector<std::uint8_t> bad = build(false, false);
  bad[1] = 0x09;  // D_CDR2: not supported
  std::vector<std::string> out;
  EXPECT_THROW(s.DecodeToText(bad, out), CdrError);
}

TEST(CdrIdl, RefusalsNameTheLine) {
  const auto line_of = [](const char* idl, const char* root) {
    try {
      CdrSchema::Parse(idl, root);
    } catch (const IdlError& e) {
      return e.line();
    }
    return -1;
  };
  EXPECT_EQ(line_of("module a {\n struct S { sequence<long> v; };\n};", "a::S"), 2);
  EXPECT_EQ(line_of("module a {\n\n @mutable struct S { long v; };\n};", "a::S"), 3);
  EXPECT_EQ(line_of("module a { struct S { Unknown v; }; };", "a::S"), 1);
  EXPECT_EQ(line_of("module a { struct S { long v; }; };", "a::T"), 0);  // root not defined
  EXPECT_EQ(line_of("module a { struct S { long v[0]; }; };", "a::S"), 1);
  EXPECT_EQ(line_of("module a { struct S { long v; ", "a::S"), 1);
  EXPECT_EQ(line_of("module a { union U switch (long) { case 1: long x; }; };", "a::U"), 1);
  EXPECT_EQ(line_of("struct S { long v[65536]; long w[2]; };", "S"), 0);  // too many columns
  // Fuzz-style garbage never escapes as anything but IdlError.
  const avfed::base::RandomStream stream(3, "cdr_idl", "mutations");
  std::uint64_t draw = 0;
  auto rng = [&] { return stream.Bits(draw++); };
  const std::string alphabet = "module struct enum {}[]<>;:,@()0123 abc long string typedef const = \n";
  for (int i = 0; i < 2000; ++i) {
    std::string text;
    for (int k = 0; k < 60; ++k) text += alphabet[rng() % alphabet.size()];
    try {
      CdrSchema::Parse(text, "abc");
    } catch (const IdlError&) {
    }
  }
}

}  // namespace
}  // namespace avfed::mcap
