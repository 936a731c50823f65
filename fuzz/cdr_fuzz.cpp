// libFuzzer harness for CDR decoding of every IDL type avfed registers: the generated decoder
// (what the transports and the replayer use) and the recorder's IDL-driven decoder (what `avfed
// mcap export`, `echo` and the printer use), on the same bytes. The first byte picks the type.
// Oracle: both fail only with CdrError / IdlError; a payload the generated decoder accepts is
// decoded by the IDL-driven one too, to the same number of columns for every sample.
#include <cstdint>
#include <cstdio>
#include <string>
#include <cstdlib>
#include <map>
#include <memory>
#include <vector>

#include "avfed/codec.hpp"
#include "avfed/mcap/cdr_idl.hpp"
#include "avfed/type_ops.hpp"

// With AVFED_FUZZ_SEEDS=DIR, writes one encoded default sample of every type there first.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("AVFED_FUZZ_SEEDS");
  if (!dir) return 0;
  const std::vector<const avfed::TypeOps*> types = avfed::AllTypes();
  for (std::size_t k = 0; k < types.size(); ++k) {
    std::vector<std::uint8_t> sample(types[k]->size), bytes;
    types[k]->encode(sample.data(), bytes);
    bytes.insert(bytes.begin(), static_cast<std::uint8_t>(k));
    std::FILE* f = std::fopen((std::string(dir) + "/type" + std::to_string(k)).c_str(), "wb");
    if (!f) continue;
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<const avfed::TypeOps*> types = avfed::AllTypes();
  static std::map<const avfed::TypeOps*, std::unique_ptr<avfed::mcap::CdrSchema>> schemas;
  if (types.empty()) std::abort();  // the type libraries did not register
  if (size < 1) return 0;
  const avfed::TypeOps* t = types[data[0] % types.size()];
  ++data;
  --size;
  auto& schema = schemas[t];
  if (!schema) schema = std::make_unique<avfed::mcap::CdrSchema>(avfed::mcap::CdrSchema::Parse(t->idl, t->name));
  std::vector<std::uint8_t> sample(t->size);
  bool generated_ok = true;
  try {
    t->decode(data, size, sample.data());
  } catch (const avfed::CdrError&) {
    generated_ok = false;
  }
  std::vector<std::string> values;
  try {
    schema->DecodeToText(std::span<const std::uint8_t>(data, size), values);
    if (values.size() != schema->column_names().size()) std::abort();
  } catch (const avfed::CdrError&) {
    if (generated_ok) std::abort();  // the two decoders disagree on a valid payload
  } catch (const avfed::mcap::IdlError&) {
    if (generated_ok) std::abort();
  }
  return 0;
}
