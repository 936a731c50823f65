// info and CSV export on recordings of generated avfed types, and `avfed mcap` on the command line.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "avfed/clock.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"
#include "avfed/mcap/writer.hpp"
#include "avfed/stamp.hpp"
#include "mcap_test_support.hpp"

namespace avfed::mcap {
namespace {

std::vector<std::string> Lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::filesystem::path WriteTypedRun(const std::string& name, int instants, bool close = true) {
  const auto path = test::TempPath(name);
  WriterOptions options;
  options.chunk_duration_ns = 100'000'000;  // 0.1 s of logical time per chunk
  auto w = std::make_unique<Writer>(path, options);
  const auto stamp_schema = w->AddSchemaFor<msg::Stamp>();
  const auto progress_schema = w->AddSchemaFor<msg::Progress>();
  const auto stamps = w->AddDdsChannel(
      stamp_schema,
      {"avfed/stamp", TypeTraits<msg::Stamp>::kName, TypeTraits<msg::Stamp>::kHash, "reliable", "clock", {}});
  const auto progress = w->AddDdsChannel(
      progress_schema,
      {"avfed/progress", TypeTraits<msg::Progress>::kName, TypeTraits<msg::Progress>::kHash, "reliable", "heli", {}});
  w->AddDdsChannel(stamp_schema,
                   {"avfed/silent", TypeTraits<msg::Stamp>::kName, TypeTraits<msg::Stamp>::kHash, "", "", {}});
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < instants; ++i) {
    const std::uint64_t t = static_cast<std::uint64_t>(i) * 20'000'000ull;  // 50 Hz
    msg::Stamp s{i, 1, static_cast<std::uint32_t>(i)};
    Encode(s, bytes);
    w->WriteMessage(stamps, s.seq, t, 1'700'000'000'000'000'000ull + t, bytes);
    if (i % 5 == 0) {
      msg::Progress p{};
      p.header = s;
      p.federate.assign("heli");
      p.kind = msg::ProgressKind::PROGRESS_DONE;
      p.completed = i;
      p.digest = 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(i + 1);
      p.message.assign(i == 10 ? "line1\nline2, \"quoted\"" : "ok");
      Encode(p, bytes);
      w->WriteMessage(progress, static_cast<std::uint32_t>(i / 5), t, t, bytes);
    }
  }
  w->WriteMetadata(
      "avfed.run",
      {{"scenario", "example.toml"}, {"seeds", "1,2,3"}, {"digest", "0xabcdef"}, {"vendors", "cyclone,fastdds"}});
  if (close) {
    w->Close();
  } else {
    w->FlushChunk();
    w.release();  // simulate a crash: no summary, no footer (leaks the writer on purpose)
  }
  return path;
}

TEST(Tools, InfoOfACompleteFileUsesTheSummary) {
  const auto path = WriteTypedRun("info.mcap", 500);
  const InfoReport info = InfoFile(path);
  EXPECT_TRUE(info.complete);
  EXPECT_TRUE(info.from_summary);
  EXPECT_FALSE(info.cut_short);
  EXPECT_EQ(info.message_count, 600u);
  ASSERT_EQ(info.channels.size(), 3u);
  EXPECT_EQ(info.channels[0].topic, "avfed/stamp");
  EXPECT_EQ(info.channels[0].message_count, 500u);
  EXPECT_EQ(info.channels[1].message_count, 100u);
  EXPECT_EQ(info.channels[2].message_count, 0u);
  EXPECT_EQ(info.channels[1].schema_name, "avfed::Progress");
  EXPECT_EQ(info.channels[1].metadata.at("producer"), "heli");
  EXPECT_EQ(info.message_end_time, 499ull * 20'000'000ull);
  ASSERT_EQ(info.metadata.size(), 1u);
  EXPECT_EQ(info.metadata[0].entries.at("digest"), "0xabcdef");
  EXPECT_EQ(info.chunk_count, 100u);  // 10 s at 0.1 s per chunk
  const std::string text = FormatInfo(info);
  EXPECT_NE(text.find("digest: 0xabcdef"), std::string::npos) << text;
  EXPECT_NE(text.find("status:      complete"), std::string::npos) << text;
}

TEST(Tools, InfoOfACrashedFileSaysCutShort) {
  const auto path = WriteTypedRun("crashed.mcap", 500, false);
  auto bytes = test::ReadAll(path);
  bytes.resize(bytes.size() * 2 / 3);  // and the file was cut inside a chunk
  const InfoReport info = Info(bytes);
  EXPECT_TRUE(info.cut_short);
  EXPECT_FALSE(info.complete);
  EXPECT_FALSE(info.from_summary);
  EXPECT_GT(info.message_count, 300u);
  EXPECT_LT(info.message_count, 450u);
  EXPECT_NE(FormatInfo(info).find("CUT SHORT"), std::string::npos);
}

TEST(Tools, CsvExportFlattensFieldsAndQuotesText) {
  const auto path = WriteTypedRun("export.mcap", 100);
  const auto dir = test::TempPath("csv");
  std::filesystem::remove_all(dir);
  const MappedFile file(path);
  const CsvExportResult r = ExportCsv(file.bytes(), dir);
  ASSERT_EQ(r.files.size(), 3u);
  EXPECT_FALSE(r.cut_short);
  const auto stamp = Lines(dir / "avfed_stamp.csv");
  ASSERT_EQ(stamp.size(), 101u);
  EXPECT_EQ(stamp[0], "log_time_ns,publish_time_ns,sequence,instant,producer,seq");
  EXPECT_EQ(stamp[3], "40000000,1700000000040000000,2,2,1,2");
  const auto progress = Lines(dir / "avfed_progress.csv");
  EXPECT_EQ(progress[0],
            "log_time_ns,publish_time_ns,sequence,header.instant,header.producer,header.seq,run_id,federate,kind,"
            "completed,waiting_for,digest,samples,peak_rss_kib,step_ns,skipped,message");
  EXPECT_EQ(progress[1], "0,0,0,0,1,0,,heli,0,0,0,11400714819323198485,0,0,0,0,ok");
  EXPECT_EQ(progress[3], "200000000,200000000,2,10,1,10,,heli,0,10,0," + std::to_string(0x9E3779B97F4A7C15ull * 11) +
                             ",0,0,0,0,\"line1");
  EXPECT_EQ(progress[4], "line2, \"\"quoted\"\"\"");
  EXPECT_EQ(Lines(dir / "avfed_silent.csv").size(), 1u);  // header only

  CsvExportOptions only;
  only.topics = {"avfed/progress"};
  const auto dir2 = test::TempPath("csv2");
  std::filesystem::remove_all(dir2);
  EXPECT_EQ(ExportCsv(file.bytes(), dir2, only).files.size(), 1u);
}

TEST(Tools, CsvExportOfACrashedFileExportsTheCompleteChunks) {
  const auto path = WriteTypedRun("export_crashed.mcap", 300, false);
  auto bytes = test::ReadAll(path);
  bytes.resize(bytes.size() - 50);
  const auto dir = test::TempPath("csv_crashed");
  std::filesystem::remove_all(dir);
  const CsvExportResult r = ExportCsv(bytes, dir);
  EXPECT_TRUE(r.cut_short);
  EXPECT_GT(r.files.at(0).rows, 250u);
  EXPECT_EQ(Lines(r.files.at(0).path).size(), r.files.at(0).rows + 1);
}

TEST(Tools, PayloadNotMatchingItsSchemaIsAnErrorNamingTopicAndOffset) {
  const auto path = test::TempPath("mismatch.mcap");
  {
    Writer w(path);
    const auto schema = w.AddSchemaFor<msg::Progress>();
    const auto ch = w.AddChannel(schema, "avfed/progress", "cdr", {});
    std::vector<std::uint8_t> bytes;
    Encode(msg::Stamp{1, 2, 3}, bytes);  // a Stamp on a Progress channel
    w.WriteMessage(ch, 0, 0, 0, bytes);
  }
  const MappedFile file(path);
  const auto dir = test::TempPath("csv_bad");
  try {
    ExportCsv(file.bytes(), dir);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("avfed/progress"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at byte"), std::string::npos) << e.what();
  }
}

TEST(Tools, RecoverRewritesTheReadablePartAsACompleteFile) {
  const auto crashed = WriteTypedRun("recover_in.mcap", 400, false);
  auto bytes = test::ReadAll(crashed);
  bytes.resize(bytes.size() * 3 / 4);
  std::vector<std::pair<std::uint64_t, std::vector<std::uint8_t>>> before, after;
  const ScanReport in = ScanFile(bytes, [&](const MessageView& m) {
    before.emplace_back(m.log_time, std::vector<std::uint8_t>(m.data.begin(), m.data.end()));
  });
  ASSERT_TRUE(in.truncated);
  const auto out = test::TempPath("recover_out.mcap");
  const RecoverResult r = Recover(bytes, out);
  EXPECT_TRUE(r.lossy);
  EXPECT_EQ(r.messages, in.message_count);
  EXPECT_EQ(r.readable_bytes, in.truncated_at);
  const MappedFile recovered(out);
  const ScanReport valid = ValidateFile(recovered.bytes());  // complete, indexed, every CRC right
  EXPECT_EQ(valid.message_count, in.message_count);
  EXPECT_EQ(valid.channels.size(), in.channels.size());
  ScanFile(recovered.bytes(), [&](const MessageView& m) {
    after.emplace_back(m.log_time, std::vector<std::uint8_t>(m.data.begin(), m.data.end()));
  });
  EXPECT_EQ(after, before);
  const InfoReport info = Info(recovered.bytes());
  EXPECT_TRUE(info.complete);
  EXPECT_FALSE(info.cut_short);

  const auto complete = WriteTypedRun("recover_complete.mcap", 100);
  const MappedFile whole(complete);
  const RecoverResult same = Recover(whole.bytes(), test::TempPath("recover_same.mcap"));
  EXPECT_FALSE(same.lossy);
  EXPECT_EQ(same.messages, 120u);
  EXPECT_EQ(same.metadata_records, 1u);
  const std::vector<std::uint8_t> not_mcap = {'h', 'e', 'l', 'l', 'o', '!', '!', '!', '!'};
  EXPECT_THROW(Recover(not_mcap, test::TempPath("recover_none.mcap")), McapError);
}

TEST(DdsChannel, TypeHashRoundTripsAndTheReplayerGuardNamesBothHashes) {
  EXPECT_EQ(FormatTypeHash(0xfb327a5342a8c4e3ull), "0xfb327a5342a8c4e3");
  EXPECT_EQ(ParseTypeHash("0xfb327a5342a8c4e3"), 0xfb327a5342a8c4e3ull);
  EXPECT_EQ(ParseTypeHash("0x"), std::nullopt);
  EXPECT_EQ(ParseTypeHash("fb32"), std::nullopt);
  EXPECT_EQ(ParseTypeHash("0x1g"), std::nullopt);
  EXPECT_EQ(ParseTypeHash("0x11112222333344445"), std::nullopt);
  Channel c;
  c.topic = "avfed/stamp";
  c.metadata = DdsChannelMetadata({"avfed/stamp", "avfed::Stamp", 0x1111ull, "reliable", "clock", {{"qos", "x"}}});
  EXPECT_EQ(c.metadata.at("qos"), "reliable");  // the standard keys win over extras
  EXPECT_NO_THROW(RequireChannelType(c, "avfed::Stamp", 0x1111ull));
  try {
    RequireChannelType(c, "avfed::Stamp", 0x2222ull);
    FAIL();
  } catch (const McapError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("avfed::Stamp"), std::string::npos) << what;
    EXPECT_NE(what.find("0x0000000000001111"), std::string::npos) << what;
    EXPECT_NE(what.find("0x0000000000002222"), std::string::npos) << what;
  }
  EXPECT_THROW(RequireChannelType(c, "avfed::Other", 0x1111ull), McapError);
}

TEST(Tools, CommandLineExitCodes) {
  const char* bin = std::getenv("AVFED_BIN_DIR");
  if (!bin) GTEST_SKIP() << "AVFED_BIN_DIR not set (run through ctest)";
  const std::string exe = std::string(bin) + "/avfed mcap";
  const auto good = WriteTypedRun("cli.mcap", 50);
  const auto crashed = WriteTypedRun("cli_crashed.mcap", 50, false);
  const auto garbage = test::TempPath("cli_garbage.mcap");
  test::WriteAll(garbage, {'n', 'o', 't', ' ', 'm', 'c', 'a', 'p', '!', '!'});
  auto run = [](const std::string& cmd) {
    const int status = std::system((cmd + " > /dev/null 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run(exe + " info " + good.string()), 0);
  EXPECT_EQ(run(exe + " info"), 2) << "a usage error";
  EXPECT_EQ(run(exe + " info " + test::TempPath("cli_absent.mcap").string()), 1);
  EXPECT_EQ(run(exe + " check " + good.string()), 0);
  EXPECT_EQ(run(exe + " info " + crashed.string()), 3);
  EXPECT_EQ(run(exe + " check " + crashed.string()), 1);
  EXPECT_EQ(run(exe + " info " + garbage.string()), 1);
  EXPECT_EQ(run(exe + " export " + good.string() + " --csv " + test::TempPath("cli_csv").string()), 0);
  EXPECT_EQ(run(exe + " export " + crashed.string() + " --csv " + test::TempPath("cli_csv2").string()), 3);
  EXPECT_TRUE(std::filesystem::exists(test::TempPath("cli_csv") / "avfed_progress.csv"));
  const auto recovered = test::TempPath("cli_recovered.mcap");
  EXPECT_EQ(run(exe + " recover " + crashed.string() + " -o " + recovered.string()), 3);
  EXPECT_EQ(run(exe + " check " + recovered.string()), 0);
  EXPECT_EQ(run(exe + " recover " + good.string() + " -o " + test::TempPath("cli_same.mcap").string()), 0);
  EXPECT_EQ(run(exe + " recover " + garbage.string() + " -o " + test::TempPath("cli_none.mcap").string()), 1);
}

}  // namespace
}  // namespace avfed::mcap
