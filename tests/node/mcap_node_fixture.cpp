// Writes the files tests/node/mcap_check.mjs opens with the official TypeScript reader:
//   OUT/run.mcap       a complete recording (generated avfed types + a hand-encoded float/bool type)
//   OUT/run_cut.mcap   the same file cut inside its last chunks, as after a crash
//   OUT/run_recovered.mcap   avfed mcap recover of run_cut.mcap
//   OUT/csv/*.csv      avfed mcap export of run.mcap
//   OUT/expected.json  every message (topic, sequence, times, payload hex) and the counts
#include <fstream>
#include <iostream>
#include <map>

#include "avfed/clock.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"
#include "avfed/mcap/writer.hpp"
#include "avfed/stamp.hpp"

namespace {

constexpr const char* kKinematicsIdl =
    "module test { @final struct Kinematics { double position[3]; float yaw; boolean ok; octet mode; short turn; "
    "unsigned short gear; string<15> name; long long big; unsigned long long huge; }; };";

std::string Hex(const std::vector<std::uint8_t>& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (auto x : b) {
    s.push_back(d[x >> 4]);
    s.push_back(d[x & 15]);
  }
  return s;
}

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o.push_back('\\');
    o.push_back(c);
  }
  return o + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace avfed;
  // --from FILE: check a file the recorder federate wrote instead of the synthetic one.
  const bool from_recording = argc == 4 && std::string(argv[2]) == "--from";
  if (argc != 2 && !from_recording) {
    std::cerr << "usage: mcap_node_fixture OUTDIR [--from FILE.mcap]\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  const auto file = out / "run.mcap";

  struct Row {
    std::string topic;
    std::uint32_t sequence;
    std::uint64_t log_time, publish_time;
    std::vector<std::uint8_t> data;
  };
  std::vector<Row> rows;
  if (from_recording) {
    std::filesystem::copy_file(argv[3], file, std::filesystem::copy_options::overwrite_existing);
    const mcap::MappedFile recorded(file);
    std::map<std::uint16_t, std::string> topic_of;
    for (const auto& [id, ch] : mcap::ScanFile(recorded.bytes()).channels) topic_of[id] = ch.topic;
    mcap::ScanFile(recorded.bytes(), [&](const mcap::MessageView& m) {
      rows.push_back({topic_of.at(m.channel_id), m.sequence, m.log_time, m.publish_time,
                      std::vector<std::uint8_t>(m.data.begin(), m.data.end())});
    });
  } else {
    mcap::WriterOptions options;
    options.chunk_size_bytes = 8192;
    options.chunk_duration_ns = 250'000'000;
    mcap::Writer w(file, options);
    const auto stamp_ch = w.AddDdsChannel(
        w.AddSchemaFor<msg::Stamp>(),
        {"avfed/stamp", TypeTraits<msg::Stamp>::kName, TypeTraits<msg::Stamp>::kHash, "reliable", "clock", {}});
    const auto join_ch = w.AddDdsChannel(w.AddSchemaFor<msg::Join>(), {"avfed/join",
                                                                       TypeTraits<msg::Join>::kName,
                                                                       TypeTraits<msg::Join>::kHash,
                                                                       "reliable,transient_local",
                                                                       "heli",
                                                                       {}});
    const auto progress_ch = w.AddDdsChannel(
        w.AddSchemaFor<msg::Progress>(),
        {"avfed/progress", TypeTraits<msg::Progress>::kName, TypeTraits<msg::Progress>::kHash, "reliable", "heli", {}});
    const auto kin_ch = w.AddChannel(w.AddSchema("test::Kinematics", "omgidl", kKinematicsIdl), "test/kinematics",
                                     "cdr", {{"topic", "test/kinematics"}, {"type", "test::Kinematics"}});
    auto put = [&](std::uint16_t ch, const std::string& topic, std::uint32_t seq, std::uint64_t t,
                   std::vector<std::uint8_t> bytes) {
      const std::uint64_t wall = 1'765'000'000'000'000'000ull + t / 3;
      w.WriteMessage(ch, seq, t, wall, bytes);
      rows.push_back({topic, seq, t, wall, std::move(bytes)});
    };
    std::vector<std::uint8_t> bytes;
    msg::Join join{};
    join.header = {0, 3, 0};
    join.run_id.assign("run-42");
    join.federate.assign("heli, \"one\"");
    join.vendor.assign("fastdds");
    join.pid = 4242;
    join.rate_numerator = 50;
    join.rate_denominator = 1;
    join.scenario_hash = 0xFEDCBA9876543210ull;
    join.port_count = 2;
    join.ports[0].topic.assign("avfed/stamp");
    join.ports[1].topic.assign("avfed/progress");
    join.ports[1].direction = msg::PortDirection::PORT_INPUT;
    join.ports[1].timing = msg::InputTiming::INPUT_PREVIOUS_INSTANT;
    Encode(join, bytes);
    put(join_ch, "avfed/join", 0, 0, bytes);
    for (int i = 0; i < 1000; ++i) {
      const std::uint64_t t = static_cast<std::uint64_t>(i) * 10'000'000ull;  // 100 Hz
      Encode(msg::Stamp{i - 500, 1, static_cast<std::uint32_t>(i)}, bytes);
      put(stamp_ch, "avfed/stamp", static_cast<std::uint32_t>(i), t, bytes);
      if (i % 4 == 0) {
        CdrWriter k(bytes);
        const double position[3] = {0.1 * i, -1.0 / (i + 1), 6378137.0 + i * 1e-9};
        for (double x : position) k.Put(x);
        k.Put(static_cast<float>(i) * 0.3f);
        k.Put(i % 8 == 0);
        k.Put(static_cast<std::uint8_t>(i % 256));
        k.Put(static_cast<std::int16_t>(-i));
        k.Put(static_cast<std::uint16_t>(60000 + i % 5000));
        const std::string name = "k" + std::to_string(i);
        k.String(name.c_str(), 15);
        k.Put(static_cast<std::int64_t>(-9'000'000'000'000'000'000ll + i));
        k.Put(static_cast<std::uint64_t>(18'000'000'000'000'000'000ull + static_cast<std::uint64_t>(i)));
        put(kin_ch, "test/kinematics", static_cast<std::uint32_t>(i / 4), t, bytes);
      }
      if (i % 50 == 0) {
        msg::Progress p{};
        p.header = {i, 3, static_cast<std::uint32_t>(i / 50)};
        p.federate.assign("heli");
        p.kind = i == 950 ? msg::ProgressKind::PROGRESS_STOPPED : msg::ProgressKind::PROGRESS_DONE;
        p.completed = i;
        p.waiting_for = -1;
        p.digest = 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(i + 1);
        p.samples = static_cast<std::uint64_t>(i) * 3;
        p.message.assign(i == 100 ? "two\nlines, \"quoted\"" : "ok");
        Encode(p, bytes);
        put(progress_ch, "avfed/progress", static_cast<std::uint32_t>(i / 50), t, bytes);
      }
    }
    w.WriteMetadata("avfed.run", {{"scenario", "example.toml"},
                                  {"seeds", "7,11"},
                                  {"versions", "avfed 0.1.0"},
                                  {"vendors", "cyclone,fastdds"},
                                  {"digest", "0x0123456789abcdef"}});
    w.Close();
  }

  // The crash copy: cut in the middle of the data section's last third.
  const mcap::MappedFile full(file);
  const std::size_t cut = full.bytes().size() * 7 / 10;
  {
    std::ofstream o(out / "run_cut.mcap", std::ios::binary | std::ios::trunc);
    o.write(reinterpret_cast<const char*>(full.bytes().data()), static_cast<std::streamsize>(cut));
  }
  const mcap::ScanReport cut_scan = mcap::ScanFile(full.bytes().first(cut));
  mcap::Recover(full.bytes().first(cut), out / "run_recovered.mcap");
  std::filesystem::remove_all(out / "csv");
  const mcap::CsvExportResult csv = mcap::ExportCsv(full.bytes(), out / "csv");

  std::ofstream j(out / "expected.json", std::ios::trunc);
  std::map<std::string, std::uint64_t> counts;
  for (const Row& r : rows) counts[r.topic] += 1;
  j << "{\n  \"recorded\": " << (from_recording ? "true" : "false") << ",\n  \"messageCount\": " << rows.size()
    << ",\n  \"cutMessageCount\": " << cut_scan.message_count << ",\n  \"cutTruncatedAt\": " << cut_scan.truncated_at
    << ",\n  \"counts\": {";
  bool first = true;
  for (const auto& [topic, n] : counts) {
    j << (first ? "" : ", ") << JsonString(topic) << ": " << n;
    first = false;
  }
  j << "},\n  \"csv\": {";
  first = true;
  for (const auto& f : csv.files) {
    j << (first ? "" : ", ") << JsonString(f.topic) << ": " << JsonString(f.path.filename().string());
    first = false;
  }
  j << "},\n  \"messages\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    j << "    {\"topic\": " << JsonString(r.topic) << ", \"sequence\": " << r.sequence << ", \"logTime\": \""
      << r.log_time << "\", \"publishTime\": \"" << r.publish_time << "\", \"data\": \"" << Hex(r.data) << "\"}"
      << (i + 1 < rows.size() ? ",\n" : "\n");
  }
  j << "  ]\n}\n";
  std::cout << "wrote " << rows.size() << " messages to " << file << "; cut copy keeps " << cut_scan.message_count
            << "\n";
  return 0;
}
