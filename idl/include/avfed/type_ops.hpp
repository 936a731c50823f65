// Type-erased operations on a generated message type, so the transport and the executives can
// move samples of any IDL type without templates and without vendor headers.
#pragma once
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <vector>

#include "avfed/codec.hpp"
#include "avfed/stamp.hpp"

namespace avfed {

struct TypeOps {
  const char* name;  // IDL scoped name, e.g. "avfed::Join": the DDS type name for both vendors
  std::uint64_t hash;
  const char* idl;
  std::size_t size;          // sizeof the plain struct
  std::size_t max_cdr_size;  // including the 4-byte encapsulation header
  const void* (*cyclone_descriptor)();
  void (*encode)(const void* sample, std::vector<std::uint8_t>& out);
  void (*decode)(const std::uint8_t* data, std::size_t size, void* sample);
  msg::Stamp* (*header)(void* sample);
  // Enumerators arrive unchecked (decode, and Cyclone's own deserializer): the receiver checks
  // them (RawEnumOpsOf).
  bool raw_enums = false;
};

template <class T>
const TypeOps& OpsOf() {
  static_assert(std::is_trivially_copyable_v<T>, "generated messages are trivially copyable");
  static const TypeOps ops{
      TypeTraits<T>::kName,
      TypeTraits<T>::kHash,
      TypeTraits<T>::kIdl,
      sizeof(T),
      TypeTraits<T>::kMaxCdrSize,
      &TypeTraits<T>::CycloneDescriptor,
      [](const void* s, std::vector<std::uint8_t>& out) { Encode(*static_cast<const T*>(s), out); },
      [](const std::uint8_t* d, std::size_t n, void* s) { *static_cast<T*>(s) = Decode<T>(d, n); },
      [](void* s) { return &static_cast<T*>(s)->header; },
      false,
  };
  return ops;
}

// OpsOf<T>, but an enumerator outside its enum reaches the reader as its raw value on both
// vendors, for messages whose receiver checks every field itself and names the sender of a bad one
// (the clock protocol: wire_checks). Every endpoint of a topic in one process uses the same ops.
template <class T>
const TypeOps& RawEnumOpsOf() {
  static const TypeOps ops = [] {
    TypeOps o = OpsOf<T>();
    o.decode = [](const std::uint8_t* d, std::size_t n, void* s) { *static_cast<T*>(s) = Decode<T>(d, n, false); };
    o.raw_enums = true;
    return o;
  }();
  return ops;
}

// Every sample type (a generated struct whose first member is the Stamp header) loaded into this
// process, in registration order: each generated type library registers its types when it is
// loaded, whether linked into an executable or loaded with a federate plugin. The recorder,
// replayer and tools resolve recorded and announced types here.
std::vector<const TypeOps*> AllTypes();
// The type of that scoped name, or nullptr. Two libraries that register one name with different
// hashes (built from different IDL) make this throw, naming both.
const TypeOps* FindType(std::string_view name);
void RegisterType(const TypeOps& type);

// Registers types at static initialisation (generated code: one per generated type library).
struct TypeRegistrar {
  TypeRegistrar(std::initializer_list<const TypeOps*> types) {
    for (const TypeOps* t : types) RegisterType(*t);
  }
};

}  // namespace avfed

namespace avfed::fedkit {
using avfed::OpsOf;
using avfed::TypeOps;
}  // namespace avfed::fedkit
