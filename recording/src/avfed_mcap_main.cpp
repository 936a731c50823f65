// avfed-mcap: inspect and export avfed MCAP recordings.
//   avfed-mcap info FILE                 exit 0 complete, 3 cut short (readable to its last chunk), 1 damaged
//   avfed-mcap check FILE                strict validation (every CRC, summary against data); exit 0 or 1
//   avfed-mcap export FILE --csv DIR [--topic T]...   one CSV per topic; exit 0, 3 if the input was cut short
//   avfed-mcap recover FILE -o OUT       rewrite what is readable as a complete file; exit 0 nothing lost,
//                                        3 lossy (cut short or damaged), 1 nothing recoverable
#include <CLI/CLI.hpp>

#include <iostream>

#include "avfed/mcap/cdr_idl.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"

namespace {
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitCutShort = 3;  // like `mcap recover`: usable, but data was lost
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Inspect and export avfed MCAP recordings"};
  app.require_subcommand(1);
  std::string file;
  std::string csv_dir;
  std::vector<std::string> topics;

  auto* info = app.add_subcommand("info", "Topics, counts, schemas, time range, metadata; says if the file was cut short");
  info->add_option("FILE", file, "MCAP file")->required();
  auto* check = app.add_subcommand("check", "Strict validation of every record, CRC and index");
  check->add_option("FILE", file, "MCAP file")->required();
  auto* exp = app.add_subcommand("export", "Export every topic to CSV (flattened field names)");
  exp->add_option("FILE", file, "MCAP file")->required();
  exp->add_option("--csv", csv_dir, "Output directory (one CSV per topic)")->required();
  exp->add_option("--topic", topics, "Only these topics (repeatable)");
  std::string recover_out;
  auto* rec = app.add_subcommand("recover", "Rewrite every readable message of a cut-short or damaged file into a complete one");
  rec->add_option("FILE", file, "MCAP file")->required();
  rec->add_option("-o,--output", recover_out, "Output MCAP file")->required();
  CLI11_PARSE(app, argc, argv);

  try {
    if (*info) {
      const avfed::mcap::InfoReport report = avfed::mcap::InfoFile(file);
      std::cout << avfed::mcap::FormatInfo(report);
      if (report.corrupt) return kExitFailed;
      return report.cut_short ? kExitCutShort : kExitOk;
    }
    if (*check) {
      const avfed::mcap::MappedFile mapped(file);
      const avfed::mcap::ScanReport scan = avfed::mcap::ValidateFile(mapped.bytes());
      std::cout << file << ": valid MCAP, " << scan.message_count << " messages in " << scan.chunk_count
                << " chunks, " << scan.channels.size() << " channels\n";
      return kExitOk;
    }
    if (*exp) {
      const avfed::mcap::MappedFile mapped(file);
      avfed::mcap::CsvExportOptions options;
      options.topics = topics;
      const avfed::mcap::CsvExportResult result = avfed::mcap::ExportCsv(mapped.bytes(), csv_dir, options);
      for (const auto& f : result.files)
        std::cout << f.path.string() << ": " << f.rows << " rows, " << f.columns << " columns"
                  << (f.decoded ? "" : " (payload hex: no omgidl/cdr schema)") << "\n";
      for (const std::string& t : topics) {
        bool found = false;
        for (const auto& f : result.files) found = found || f.topic == t;
        if (!found) std::cerr << "warning: topic filter '" << t << "' matches no channel\n";
      }
      if (result.cut_short) {
        std::cerr << "warning: " << file << " was cut short at byte " << result.readable_bytes << ": "
                  << result.cut_short_reason << "\n";
        return kExitCutShort;
      }
      return kExitOk;
    }
    if (*rec) {
      const avfed::mcap::MappedFile mapped(file);
      const avfed::mcap::RecoverResult r = avfed::mcap::Recover(mapped.bytes(), recover_out);
      std::cout << recover_out << ": " << r.messages << " messages, " << r.metadata_records << " metadata records\n";
      if (r.lossy) {
        std::cerr << "warning: input readable only to byte " << r.readable_bytes << ": " << r.reason << "\n";
        return kExitCutShort;
      }
      return kExitOk;
    }
  } catch (const std::exception& e) {
    std::cerr << "avfed-mcap: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitFailed;
}
