#include "avfed/mcap/format.hpp"

namespace avfed::mcap {

std::string OpcodeName(std::uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kHeader:
      return "Header";
    case Opcode::kFooter:
      return "Footer";
    case Opcode::kSchema:
      return "Schema";
    case Opcode::kChannel:
      return "Channel";
    case Opcode::kMessage:
      return "Message";
    case Opcode::kChunk:
      return "Chunk";
    case Opcode::kMessageIndex:
      return "MessageIndex";
    case Opcode::kChunkIndex:
      return "ChunkIndex";
    case Opcode::kAttachment:
      return "Attachment";
    case Opcode::kAttachmentIndex:
      return "AttachmentIndex";
    case Opcode::kStatistics:
      return "Statistics";
    case Opcode::kMetadata:
      return "Metadata";
    case Opcode::kMetadataIndex:
      return "MetadataIndex";
    case Opcode::kSummaryOffset:
      return "SummaryOffset";
    case Opcode::kDataEnd:
      return "DataEnd";
  }
  static const char* digits = "0123456789abcdef";
  return std::string("opcode 0x") + digits[opcode >> 4] + digits[opcode & 15];
}

std::string_view CompressionName(Compression c) { return c == Compression::kZstd ? "zstd" : ""; }

McapError::McapError(const std::string& what, std::uint64_t offset, std::string record)
    : std::runtime_error("MCAP error at byte " + std::to_string(offset) + " (" + record + "): " + what),
      offset_(offset),
      record_(std::move(record)) {}

}  // namespace avfed::mcap
