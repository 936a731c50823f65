// Crash-cut and damaged files: truncation at many cut points, corrupt records, random mutations.
#include <gtest/gtest.h>

#include <iostream>

#include "avfed/base/random.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"
#include "avfed/mcap/writer.hpp"
#include "mcap_test_support.hpp"

namespace avfed::mcap {
namespace {

struct TopRecord {
  std::uint64_t offset;
  std::uint8_t opcode;
  std::uint64_t length;
};

std::uint64_t Le(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void PutLe(std::uint8_t* p, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Top-level records of a well-formed file (test oracle, independent of the reader).
std::vector<TopRecord> TopRecords(const std::vector<std::uint8_t>& f) {
  std::vector<TopRecord> out;
  std::uint64_t pos = 8;
  while (pos + 9 <= f.size() - 8) {
    const TopRecord r{pos, f[pos], Le(&f[pos + 1], 8)};
    out.push_back(r);
    pos += 9 + r.length;
  }
  return out;
}

const TopRecord& First(const std::vector<TopRecord>& rs, Opcode op) {
  for (const auto& r : rs)
    if (r.opcode == static_cast<std::uint8_t>(op)) return r;
  throw std::runtime_error("no such record");
}

std::vector<std::uint8_t> MakeFile(Compression c, std::uint64_t chunk_size, int messages, const std::string& name) {
  const auto path = test::TempPath(name);
  WriterOptions options;
  options.compression = c;
  options.chunk_size_bytes = chunk_size;
  options.chunk_duration_ns = 0;
  {
    Writer w(path, options);
    test::WriteSyntheticRun(w, 3, messages);
    w.WriteMetadata("avfed.run", {{"digest", "0xfeed"}});
  }
  return test::ReadAll(path);
}

class Truncation : public ::testing::TestWithParam<Compression> {};

TEST_P(Truncation, EveryCutPointYieldsExactlyTheCompleteChunks) {
  const std::vector<std::uint8_t> full = MakeFile(GetParam(), 4096, 300, "truncation.mcap");
  const Summary summary = ReadSummary(full);
  ASSERT_GE(summary.chunk_indexes.size(), 3u);
  std::map<std::uint64_t, std::uint64_t> chunk_end;  // chunk offset -> end of its record
  for (const ChunkIndex& c : summary.chunk_indexes)
    chunk_end[c.chunk_start_offset] = c.chunk_start_offset + c.chunk_length;
  std::vector<std::uint64_t> message_chunk;  // per message in file order: its chunk's end
  ScanFile(full, [&](const MessageView& m) { message_chunk.push_back(chunk_end.at(m.chunk_offset)); });
  ASSERT_EQ(message_chunk.size(), 300u);

  std::vector<std::uint64_t> cuts;
  for (std::uint64_t n = 0; n < full.size(); n += 13) cuts.push_back(n);
  for (const auto& [start, end] : chunk_end)
    for (std::int64_t d = -2; d <= 2; ++d)
      cuts.push_back(static_cast<std::uint64_t>(static_cast<std::int64_t>(end) + d));
  for (std::uint64_t k = 1; k <= 40; ++k) cuts.push_back(full.size() - k);  // footer and magic

  std::size_t checked = 0;
  for (std::uint64_t n : cuts) {
    if (n >= full.size()) continue;
    const std::span<const std::uint8_t> cut(full.data(), n);
    std::uint64_t expected = 0;
    for (std::uint64_t end : message_chunk) expected += end <= n ? 1 : 0;
    std::uint64_t got = 0;
    ScanReport r;
    ASSERT_NO_THROW(r = ScanFile(cut, [&](const MessageView&) { ++got; })) << "cut at " << n;
    EXPECT_EQ(got, expected) << "cut at " << n;
    EXPECT_EQ(r.message_count, expected) << "cut at " << n;
    EXPECT_TRUE(r.truncated) << "cut at " << n;
    EXPECT_FALSE(r.footer_seen);
    EXPECT_LE(r.truncated_at, n);
    EXPECT_FALSE(r.truncation.empty());
    EXPECT_THROW(ReadSummary(cut), McapError) << "cut at " << n;
    ScanOptions strict;
    strict.allow_truncation = false;
    EXPECT_THROW(ScanFile(cut, {}, strict), McapError) << "cut at " << n;
    const InfoReport info = Info(cut);
    EXPECT_TRUE(info.cut_short) << "cut at " << n;
    EXPECT_FALSE(info.complete);
    EXPECT_EQ(info.message_count, expected);
    ++checked;
  }
  EXPECT_GT(checked, 500u);
  std::cout << "[ info     ] " << checked << " cut points in a " << full.size() << "-byte file of "
            << summary.chunk_indexes.size() << " chunks: every one returned exactly its complete chunks\n";
}

INSTANTIATE_TEST_SUITE_P(Recording, Truncation, ::testing::Values(Compression::kZstd, Compression::kNone));

TEST(Damage, BadMagicIsRefusedAtByteZero) {
  std::vector<std::uint8_t> f = MakeFile(Compression::kZstd, 4096, 50, "magic.mcap");
  f[1] = 'X';
  try {
    ScanFile(f);
    FAIL() << "bad magic accepted";
  } catch (const McapError& e) {
    EXPECT_EQ(e.offset(), 0u);
    EXPECT_EQ(e.record(), "magic");
  }
  EXPECT_THROW(ReadSummary(f), McapError);
  const std::string text = "name,value\n1,2\n";
  const std::vector<std::uint8_t> csv(text.begin(), text.end());
  EXPECT_THROW(ScanFile(csv), McapError);
  const InfoReport info = Info(csv);
  EXPECT_TRUE(info.corrupt);
  EXPECT_NE(info.error.find("not an MCAP file"), std::string::npos);
}

TEST(Damage, FlippedChunkByteIsACrcMismatchAtTheChunk) {
  std::vector<std::uint8_t> f = MakeFile(Compression::kNone, 4096, 200, "crc.mcap");
  const auto records = TopRecords(f);
  const TopRecord& chunk = First(records, Opcode::kChunk);
  f[chunk.offset + 9 + chunk.length - 10] ^= 0x40;  // inside the last message's payload
  try {
    ScanFile(f);
    FAIL() << "CRC mismatch not detected";
  } catch (const McapError& e) {
    EXPECT_EQ(e.offset(), chunk.offset);
    EXPECT_EQ(e.record(), "Chunk");
    EXPECT_NE(std::string(e.what()).find("CRC mismatch"), std::string::npos) << e.what();
  }
  const Summary s = ReadSummary(f);  // the summary itself is intact
  EXPECT_THROW(ReadIndexedMessages(f, s, [](const MessageView&) {}), McapError);
  const InfoReport info = Info(f);  // summary path: counts, no chunk decoding
  EXPECT_TRUE(info.complete);
}

TEST(Damage, FlippedStoredCrcAndSummaryCrc) {
  std::vector<std::uint8_t> f = MakeFile(Compression::kZstd, 4096, 200, "crc2.mcap");
  const auto records = TopRecords(f);
  const TopRecord& chunk = First(records, Opcode::kChunk);
  std::vector<std::uint8_t> g = f;
  g[chunk.offset + 9 + 24] ^= 0x01;  // uncompressed_crc field
  EXPECT_THROW(ScanFile(g), McapError);
  ScanOptions lenient;
  lenient.verify_crcs = false;
  EXPECT_NO_THROW(ScanFile(g, {}, lenient));

  g = f;
  const TopRecord& stats = First(records, Opcode::kStatistics);
  g[stats.offset + 9] ^= 0x01;  // message_count
  try {
    ReadSummary(g);
    FAIL() << "summary CRC mismatch not detected";
  } catch (const McapError& e) {
    EXPECT_EQ(e.record(), "Footer");
    EXPECT_NE(std::string(e.what()).find("summary CRC"), std::string::npos);
  }

  g = f;
  const TopRecord& channel = First(records, Opcode::kChannel);
  g[channel.offset + 9 + 2 + 2 + 4 + 1] ^= 0x20;  // a letter of the topic: only the data CRC sees it
  try {
    ScanFile(g);
    FAIL() << "data section CRC mismatch not detected";
  } catch (const McapError& e) {
    EXPECT_EQ(e.record(), "DataEnd");
    EXPECT_NE(std::string(e.what()).find("data section CRC"), std::string::npos);
  }
  EXPECT_THROW(ValidateFile(g), McapError);
}

TEST(Damage, AbsurdLengthsNameTheRecordAndOffset) {
  const std::vector<std::uint8_t> f = MakeFile(Compression::kZstd, 4096, 200, "lengths.mcap");
  const auto records = TopRecords(f);
  const TopRecord& chunk = First(records, Opcode::kChunk);
  const TopRecord& channel = First(records, Opcode::kChannel);

  std::vector<std::uint8_t> g = f;  // record length of 2^62 in a closed file: damage, not truncation
  PutLe(&g[chunk.offset + 1], 1ull << 62, 8);
  try {
    ScanFile(g);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_EQ(e.offset(), chunk.offset);
    EXPECT_EQ(e.record(), "Chunk");
  }

  g = f;  // topic string length 0xFFFFFFFF inside a Channel record
  PutLe(&g[channel.offset + 9 + 4], 0xFFFFFFFFull, 4);
  try {
    ScanFile(g);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_EQ(e.offset(), channel.offset);
    EXPECT_EQ(e.record(), "Channel");
    EXPECT_NE(std::string(e.what()).find("topic"), std::string::npos) << e.what();
  }

  g = f;  // uncompressed_size of 2^50
  PutLe(&g[chunk.offset + 9 + 16], 1ull << 50, 8);
  try {
    ScanFile(g);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_EQ(e.offset(), chunk.offset);
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
  }

  g = f;  // unknown compression name
  ASSERT_EQ(std::string(g.begin() + static_cast<long>(chunk.offset + 9 + 32),
                        g.begin() + static_cast<long>(chunk.offset + 9 + 36)),
            "zstd");
  g[chunk.offset + 9 + 35] = 'x';
  try {
    ScanFile(g);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_EQ(e.offset(), chunk.offset);
    EXPECT_NE(std::string(e.what()).find("unknown compression 'zstx'"), std::string::npos) << e.what();
  }

  g = f;  // opcode 0
  g[channel.offset] = 0;
  try {
    ScanFile(g);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_EQ(e.offset(), channel.offset);
  }

  g = f;  // a ChunkIndex pointing past the data section
  const TopRecord& ci = First(records, Opcode::kChunkIndex);
  PutLe(&g[ci.offset + 9 + 16], f.size() * 2, 8);
  EXPECT_THROW(ReadSummary(g), McapError);  // summary CRC or bounds: either is an error
}

TEST(Damage, ValidateFileChecksEveryMessageIndexEntry) {
  std::vector<std::uint8_t> f = MakeFile(Compression::kZstd, 4096, 200, "msgindex.mcap");
  EXPECT_NO_THROW(ValidateFile(f));
  const auto records = TopRecords(f);
  const TopRecord& index = First(records, Opcode::kMessageIndex);
  const TopRecord& data_end = First(records, Opcode::kDataEnd);
  PutLe(&f[data_end.offset + 9], 0, 4);  // data CRC "not available", so the index check is what fires
  EXPECT_NO_THROW(ValidateFile(f));
  f[index.offset + 9 + 2 + 4 + 8] ^= 0x01;  // first entry's message offset
  EXPECT_NO_THROW(ScanFile(f));             // a linear scan does not use the index
  try {
    ValidateFile(f);
    FAIL() << "bad MessageIndex entry accepted";
  } catch (const McapError& e) {
    EXPECT_EQ(e.record(), "MessageIndex");
    EXPECT_EQ(e.offset(), index.offset);
  }
}

TEST(Damage, CorruptionReportModeKeepsWhatCameBefore) {
  std::vector<std::uint8_t> f = MakeFile(Compression::kNone, 2048, 300, "recover.mcap");
  const Summary s = ReadSummary(f);
  ASSERT_GE(s.chunk_indexes.size(), 4u);
  const ChunkIndex& third = s.chunk_indexes[2];
  f[third.chunk_start_offset + third.chunk_length - 5] ^= 0xFF;
  ScanOptions options;
  options.report_corruption = true;
  std::uint64_t got = 0;
  const ScanReport r = ScanFile(
      f, [&](const MessageView&) { ++got; }, options);
  EXPECT_TRUE(r.corrupt);
  EXPECT_EQ(r.corrupt_at, third.chunk_start_offset);
  EXPECT_GT(got, 0u);
  EXPECT_EQ(got, r.message_count);
  const InfoReport info = Info(f);
  EXPECT_TRUE(info.complete);  // the summary is intact; `check` is what finds chunk damage
}

// Random damage never crashes or hangs: every outcome is success or McapError.
TEST(Damage, RandomMutationsGiveResultsOrMcapErrors) {
  const std::vector<std::uint8_t> base = MakeFile(Compression::kZstd, 1024, 120, "mutate.mcap");
  const std::vector<std::uint8_t> plain = MakeFile(Compression::kNone, 1024, 120, "mutate_plain.mcap");
  const avfed::base::RandomStream stream(20261212, "mcap_damage", "mutations");
  std::uint64_t draw = 0;
  auto rng = [&] { return stream.Bits(draw++); };
  int errors = 0, successes = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<std::uint8_t> f = (trial % 2) ? base : plain;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % f.size();
      switch (rng() % 4) {
        case 0:
          f[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
          break;
        case 1:
          f[at] = static_cast<std::uint8_t>(rng());
          break;
        case 2:
          f.resize(at);
          break;
        case 3:
          if (at + 8 <= f.size()) PutLe(&f[at], rng() >> (rng() % 64), 8);
          break;
      }
      if (f.empty()) break;
    }
    try {
      ScanFile(f, [](const MessageView&) {});
      ++successes;
    } catch (const McapError&) {
      ++errors;
    }
    try {
      const Summary s = ReadSummary(f);
      ReadIndexedMessages(f, s, [](const MessageView&) {});
      ReadIndexedMetadata(f, s);
    } catch (const McapError&) {
    }
    try {
      ValidateFile(f);
    } catch (const McapError&) {
    }
    EXPECT_NO_THROW(Info(f));
  }
  EXPECT_GT(errors, 100);
  EXPECT_GT(successes, 100);
}

}  // namespace
}  // namespace avfed::mcap
