// Generic CDR decoding driven by an MCAP "omgidl" schema: parses the IDL text stored in the file
// and walks the type, so a recording can be exported without the generated C++ types (and
// from any producer whose IDL fits the subset below).
//
// IDL subset: modules; structs (@final / @appendable, single inheritance); enums; integer
// consts; typedefs; primitives (boolean octet char short long "long long" and their unsigned
// forms, int8..uint64, float double); string and string<N>; fixed arrays (multi-dimensional).
// Annotations on members (@key, @id …) are ignored; @mutable, @optional, sequences, unions,
// maps and wide strings are refused with an IdlError, because a fixed column list cannot hold
// them.
//
// Payloads: 4-byte RTPS encapsulation header, then CDR_LE / CDR_BE (XCDR1) or PLAIN_CDR2 LE/BE
// (XCDR2, 8-byte primitives aligned to 4).
#pragma once
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace avfed::mcap {

class IdlError : public std::runtime_error {
 public:
  IdlError(const std::string& what, int line, int column);
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  int line_, column_;
};

enum class CdrLeafKind : std::uint8_t {
  kBool,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
  kChar,
  kString,
  kEnum
};

struct CdrLeaf {
  CdrLeafKind kind = CdrLeafKind::kInt32;
  std::uint32_t string_bound = 0;  // kString: 0 = unbounded
  std::uint32_t enum_count = 0;    // kEnum: number of enumerators
};

class CdrSchema {
 public:
  // Parses idl_text and flattens root_type ("avfed::msg::Stamp" style scoped name; a leading
  // "::" is allowed). Throws IdlError.
  static CdrSchema Parse(std::string_view idl_text, std::string_view root_type);

  // One name per leaf value, in CDR order: header.instant, ports[0].topic, m[1][2] …
  const std::vector<std::string>& column_names() const { return names_; }
  const std::vector<CdrLeaf>& leaves() const { return leaves_; }

  // Decodes one payload (encapsulation header included) to one text per column: integers in
  // decimal, float/double in shortest round-trip form, booleans 0/1, enums as their integer
  // value, strings and chars as their text. Throws avfed::CdrError (with the byte offset).
  void DecodeToText(std::span<const std::uint8_t> payload, std::vector<std::string>& out) const;

 private:
  std::vector<std::string> names_;
  std::vector<CdrLeaf> leaves_;
};

}  // namespace avfed::mcap
