// libFuzzer harness for the MCAP reader, the summary/indexed path, info, and the IDL-driven CDR
// decoder on every schema and payload found. Oracle: only McapError / IdlError / CdrError may
// escape the library, and every McapError names a byte offset inside the input.
//   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DAVFED_MCAP_FUZZ=ON
//   cmake --build build-fuzz --target mcap_reader_fuzz && build-fuzz/bin/mcap_reader_fuzz -max_total_time=60 CORPUS
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>

#include "avfed/codec.hpp"
#include "avfed/mcap/cdr_idl.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"

namespace {

void CheckOffset(const avfed::mcap::McapError& e, std::size_t size) {
  if (e.offset() > size) std::abort();  // an error must point inside the input
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace avfed::mcap;
  const std::span<const std::uint8_t> file(data, size);
  ScanOptions options;
  options.max_chunk_uncompressed_bytes = 16u << 20;
  options.report_corruption = true;
  try {
    std::map<std::uint16_t, std::unique_ptr<CdrSchema>> decoders;
    ScanReport layout = ScanFile(file, {}, options);
    for (const auto& [id, channel] : layout.channels) {
      auto s = layout.schemas.find(channel.schema_id);
      if (s == layout.schemas.end() || s->second.encoding != "omgidl") continue;
      try {
        decoders[id] = std::make_unique<CdrSchema>(CdrSchema::Parse(s->second.data, s->second.name));
      } catch (const IdlError&) {
      }
    }
    std::vector<std::string> values;
    ScanFile(
        file,
        [&](const MessageView& m) {
          auto d = decoders.find(m.channel_id);
          if (d == decoders.end()) return;
          try {
            d->second->DecodeToText(m.data, values);
          } catch (const avfed::CdrError& e) {
            if (e.offset() > m.data.size()) std::abort();
          }
        },
        options);
  } catch (const McapError& e) {
    CheckOffset(e, size);
  }
  try {
    const Summary s = ReadSummary(file);
    IndexedReadOptions indexed;
    indexed.max_chunk_uncompressed_bytes = 16u << 20;
    ReadIndexedMessages(
        file, s, [](const MessageView&) {}, indexed);
    ReadIndexedMetadata(file, s);
  } catch (const McapError& e) {
    CheckOffset(e, size);
  }
  try {
    ValidateFile(file);
  } catch (const McapError& e) {
    CheckOffset(e, size);
  }
  const InfoReport info = Info(file);  // never throws for in-memory input
  (void)FormatInfo(info);
  return 0;
}
