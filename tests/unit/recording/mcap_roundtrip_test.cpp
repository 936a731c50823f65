// Writer → reader round trips: linear scan, indexed read, validation, compression, chunking.
#include <gtest/gtest.h>

#include "avfed/mcap/crc32.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/writer.hpp"
#include "mcap_test_support.hpp"

namespace avfed::mcap {
namespace {

using test::ExpectedMessage;

class RemoveScratchDirectory : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(test::TempDir(), ignored);
  }
};
const auto* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new RemoveScratchDirectory);

std::vector<ExpectedMessage> Collect(std::span<const std::uint8_t> file, ScanReport* report = nullptr,
                                     const ScanOptions& options = {}) {
  std::vector<ExpectedMessage> got;
  ScanReport r = ScanFile(
      file,
      [&](const MessageView& m) {
        got.push_back({m.channel_id, m.sequence, m.log_time, m.publish_time, {m.data.begin(), m.data.end()}});
      },
      options);
  if (report) *report = r;
  return got;
}

TEST(Crc32, StandardCheckValue) {
  EXPECT_EQ(ComputeCrc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(ComputeCrc32("", 0), 0u);
  Crc32 pieces;  // incremental == one shot
  const std::string text = "The quick brown fox jumps over the lazy dog";
  pieces.Update(text.data(), 5);
  pieces.Update(text.data() + 5, text.size() - 5);
  EXPECT_EQ(pieces.value(), 0x414FA339u);
  EXPECT_EQ(ComputeCrc32(text.data(), text.size()), 0x414FA339u);
}

struct RoundTripCase {
  Compression compression;
  std::uint64_t chunk_size;
  std::uint64_t chunk_duration_ns;
  bool background_io = false;
};

class RoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(RoundTrip, EveryMessageComesBackEqualThroughScanAndIndex) {
  const auto path = test::TempPath("roundtrip.mcap");
  WriterOptions options;
  options.compression = GetParam().compression;
  options.chunk_size_bytes = GetParam().chunk_size;
  options.chunk_duration_ns = GetParam().chunk_duration_ns;
  options.background_io = GetParam().background_io;
  std::vector<ExpectedMessage> written;
  WriterTotals totals;
  {
    Writer w(path, options);
    written = test::WriteSyntheticRun(w, 5, 3000);
    w.WriteMetadata("avfed.run", {{"scenario", "example.toml"}, {"digest", "0x1234"}});
    totals = w.Close();
  }
  EXPECT_EQ(totals.message_count, written.size());
  const MappedFile file(path);
  ASSERT_EQ(totals.file_bytes, file.bytes().size());

  ScanReport report;
  EXPECT_EQ(Collect(file.bytes(), &report), written);
  EXPECT_TRUE(report.footer_seen);
  EXPECT_TRUE(report.data_end_seen);
  EXPECT_FALSE(report.truncated);
  EXPECT_EQ(report.chunk_count, totals.chunk_count);
  EXPECT_EQ(report.channels.size(), 5u);
  EXPECT_EQ(report.channels.at(3).metadata.at("index"), "3");
  ASSERT_EQ(report.metadata.size(), 1u);
  EXPECT_EQ(report.metadata[0].entries.at("digest"), "0x1234");
  EXPECT_EQ(report.header.profile, "");

  const Summary summary = ReadSummary(file.bytes());
  ASSERT_TRUE(summary.statistics);
  EXPECT_EQ(summary.statistics->message_count, written.size());
  EXPECT_EQ(summary.statistics->channel_message_counts.at(0), 600u);
  EXPECT_EQ(summary.chunk_indexes.size(), totals.chunk_count);
  EXPECT_EQ(summary.statistics->message_start_time, written.front().log_time);
  EXPECT_EQ(summary.statistics->message_end_time, written.back().log_time);
  for (const ChunkIndex& c : summary.chunk_indexes) {
    EXPECT_EQ(c.compression, std::string(CompressionName(GetParam().compression)));
    EXPECT_LE(c.message_end_time - c.message_start_time,
              GetParam().chunk_duration_ns ? GetParam().chunk_duration_ns : ~0ull);
  }
  std::vector<ExpectedMessage> indexed;
  ReadIndexedMessages(file.bytes(), summary, [&](const MessageView& m) {
    indexed.push_back({m.channel_id, m.sequence, m.log_time, m.publish_time, {m.data.begin(), m.data.end()}});
  });
  EXPECT_EQ(indexed, written);
  const auto metadata = ReadIndexedMetadata(file.bytes(), summary);
  ASSERT_EQ(metadata.size(), 1u);
  EXPECT_EQ(metadata[0].name, "avfed.run");

  EXPECT_NO_THROW(ValidateFile(file.bytes()));
}

INSTANTIATE_TEST_SUITE_P(Recording, RoundTrip,
                         ::testing::Values(RoundTripCase{Compression::kZstd, 1u << 20, 1'000'000'000},
                                           RoundTripCase{Compression::kNone, 1u << 20, 1'000'000'000},
                                           RoundTripCase{Compression::kZstd, 4096, 0},
                                           RoundTripCase{Compression::kNone, 512, 0},
                                           RoundTripCase{Compression::kZstd, 1u << 30, 250'000'000},
                                           RoundTripCase{Compression::kZstd, 1024, 0, true},
                                           RoundTripCase{Compression::kNone, 300, 0, true}));

TEST(Chunking, SizeLimitBoundsEveryChunk) {
  const auto path = test::TempPath("chunk_size.mcap");
  WriterOptions options;
  options.compression = Compression::kNone;
  options.chunk_size_bytes = 2048;
  options.chunk_duration_ns = 0;
  Writer w(path, options);
  test::WriteSyntheticRun(w, 3, 2000);
  const WriterTotals totals = w.Close();
  const MappedFile file(path);
  const Summary s = ReadSummary(file.bytes());
  ASSERT_GT(s.chunk_indexes.size(), 10u);
  for (std::size_t i = 0; i < s.chunk_indexes.size(); ++i) {
    // A chunk closes once it reaches the limit: it exceeds it by at most one message record.
    EXPECT_LT(s.chunk_indexes[i].uncompressed_size, 2048u + 200u);
    if (i + 1 < s.chunk_indexes.size()) {
      EXPECT_GE(s.chunk_indexes[i].uncompressed_size, 2048u);
    }
  }
  EXPECT_EQ(totals.chunk_count, s.chunk_indexes.size());
}

TEST(Chunking, DurationLimitSplitsByLogicalTime) {
  const auto path = test::TempPath("chunk_time.mcap");
  WriterOptions options;
  options.chunk_size_bytes = 1u << 30;
  options.chunk_duration_ns = 1'000'000'000;  // messages are 10 ms apart: 100 per chunk
  Writer w(path, options);
  test::WriteSyntheticRun(w, 4, 1000);  // 10 s
  w.Close();
  const MappedFile file(path);
  const Summary s = ReadSummary(file.bytes());
  ASSERT_EQ(s.chunk_indexes.size(), 10u);
  for (const ChunkIndex& c : s.chunk_indexes) {
    EXPECT_LT(c.message_end_time - c.message_start_time, 1'000'000'000u);
    EXPECT_EQ(c.message_index_offsets.size(), 4u);
  }
}

TEST(Compression, ZstdShrinksRepetitivePayloadsAndNoneStoresThemVerbatim) {
  auto write = [](Compression c) {
    const auto path = test::TempPath(c == Compression::kZstd ? "zstd.mcap" : "none.mcap");
    WriterOptions options;
    options.compression = c;
    Writer w(path, options);
    const auto ch = w.AddChannel(0, "/flat", "cdr", {});
    std::vector<std::uint8_t> payload(200, 0);
    for (std::uint32_t i = 0; i < 5000; ++i) {
      payload[4] = static_cast<std::uint8_t>(i);
      w.WriteMessage(ch, i, i * 1000ull, i, payload);
    }
    return w.Close();
  };
  const WriterTotals z = write(Compression::kZstd);
  const WriterTotals n = write(Compression::kNone);
  EXPECT_EQ(n.compressed_chunk_bytes, n.uncompressed_chunk_bytes);
  EXPECT_EQ(z.uncompressed_chunk_bytes, n.uncompressed_chunk_bytes);
  EXPECT_LT(z.compressed_chunk_bytes * 10, z.uncompressed_chunk_bytes);
}

TEST(Writer, EmptyFileIsValidAndSchemasAreDeduplicated) {
  const auto path = test::TempPath("empty.mcap");
  {
    Writer w(path);
    const auto a = w.AddSchema("x::A", "omgidl", "module x { struct A { long v; }; };");
    EXPECT_EQ(a, 1);
    EXPECT_EQ(w.AddSchema("x::A", "omgidl", "module x { struct A { long v; }; };"), a);
    EXPECT_EQ(w.AddDdsChannel(a, {"/a", "x::A", 0xABCDull, "reliable", "fed", {}}), 0);
    EXPECT_THROW(w.WriteMessage(7, 0, 0, 0, {}), McapError);
    EXPECT_THROW(w.AddChannel(9, "/b", "cdr", {}), McapError);
  }
  const MappedFile file(path);
  const ScanReport r = ValidateFile(file.bytes());
  EXPECT_EQ(r.message_count, 0u);
  EXPECT_EQ(r.channels.at(0).metadata.at("type_hash"), "0x000000000000abcd");
  EXPECT_EQ(r.channels.at(0).metadata.at("type"), "x::A");
  EXPECT_EQ(r.channels.at(0).message_encoding, "cdr");
}

TEST(Writer, TicksToNanosecondsIsExactAndRefusesTheImpossible) {
  EXPECT_EQ(TicksToNanoseconds(0, 1, 50), 0u);
  EXPECT_EQ(TicksToNanoseconds(3, 1, 50), 60'000'000u);
  EXPECT_EQ(TicksToNanoseconds(1, 1, 3), 333'333'333u);  // floor
  EXPECT_EQ(TicksToNanoseconds(3, 1, 3), 1'000'000'000u);
  EXPECT_EQ(TicksToNanoseconds(std::int64_t{1} << 40, 1, 1000), (std::uint64_t{1} << 40) * 1'000'000u);
  EXPECT_THROW(TicksToNanoseconds(-1, 1, 50), McapError);
  EXPECT_THROW(TicksToNanoseconds(1, 0, 50), McapError);
  EXPECT_THROW(TicksToNanoseconds(std::int64_t{1} << 62, std::int64_t{1} << 62, 1), McapError);
}

TEST(Writer, OutOfOrderLogTimesKeepTheIndexedReadSorted) {
  const auto path = test::TempPath("unordered.mcap");
  WriterOptions options;
  options.chunk_size_bytes = 300;
  options.chunk_duration_ns = 0;
  {
    Writer w(path, options);
    const auto ch = w.AddChannel(0, "/u", "cdr", {});
    const std::uint64_t times[] = {50, 10, 40, 20, 30, 5, 60, 15};
    for (std::uint32_t i = 0; i < 8; ++i) w.WriteMessage(ch, i, times[i], times[i], std::vector<std::uint8_t>(64, 1));
  }
  const MappedFile file(path);
  const Summary s = ReadSummary(file.bytes());
  std::vector<std::uint64_t> order;
  ReadIndexedMessages(file.bytes(), s, [&](const MessageView& m) { order.push_back(m.log_time); });
  EXPECT_TRUE(std::is_sorted(order.begin(), order.end()));
  EXPECT_EQ(order.size(), 8u);
  IndexedReadOptions window;
  window.start_time = 15;
  window.end_time = 40;
  order.clear();
  ReadIndexedMessages(
      file.bytes(), s, [&](const MessageView& m) { order.push_back(m.log_time); }, window);
  EXPECT_EQ(order, (std::vector<std::uint64_t>{15, 20, 30, 40}));
}

}  // namespace
}  // namespace avfed::mcap
