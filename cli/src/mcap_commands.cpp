#include "mcap_commands.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/report.hpp"
#include "avfed/mcap/tools.hpp"

namespace avfed::cli {

namespace {

struct McapArgs {
  std::string file, csv_dir, output;
  std::vector<std::string> topics;
};

int Info(const McapArgs& a) {
  const mcap::InfoReport report = mcap::InfoFile(a.file);
  std::printf("%s", mcap::FormatInfo(report).c_str());
  std::fflush(stdout);
  if (report.corrupt) return 1;
  return report.cut_short ? mcap::kExitCutShort : 0;
}

int Check(const McapArgs& a) {
  const mcap::MappedFile mapped(a.file);
  const mcap::ScanReport scan = mcap::ValidateFile(mapped.bytes());
  std::printf("%s: valid MCAP, %llu messages in %llu chunks, %zu channels\n", a.file.c_str(),
              static_cast<unsigned long long>(scan.message_count), static_cast<unsigned long long>(scan.chunk_count),
              scan.channels.size());
  return 0;
}

int Recover(const McapArgs& a) {
  const mcap::MappedFile mapped(a.file);
  const mcap::RecoverResult r = mcap::Recover(mapped.bytes(), a.output);
  std::printf("%s: %llu messages, %llu metadata records\n", a.output.c_str(),
              static_cast<unsigned long long>(r.messages), static_cast<unsigned long long>(r.metadata_records));
  if (r.lossy) {
    std::fprintf(stderr, "avfed mcap recover: warning: %s is readable only to byte %llu: %s\n", a.file.c_str(),
                 static_cast<unsigned long long>(r.readable_bytes), r.reason.c_str());
    return mcap::kExitCutShort;
  }
  return 0;
}

int Export(const McapArgs& a) {
  const mcap::MappedFile mapped(a.file);
  mcap::CsvExportOptions options;
  options.topics = a.topics;
  const mcap::CsvExportResult result = mcap::ExportCsv(mapped.bytes(), a.csv_dir, options);
  for (const auto& f : result.files)
    std::printf("%s: %llu rows, %zu columns%s\n", f.path.string().c_str(), static_cast<unsigned long long>(f.rows),
                f.columns, f.decoded ? "" : " (payload hex: no omgidl/cdr schema)");
  for (const auto& t : a.topics) {
    bool found = false;
    for (const auto& f : result.files) found = found || f.topic == t;
    if (!found)
      std::fprintf(stderr, "avfed mcap export: warning: %s: topic filter '%s' matches no channel\n", a.file.c_str(),
                   t.c_str());
  }
  if (result.cut_short) {
    std::fprintf(stderr, "avfed mcap export: warning: %s was cut short at byte %llu: %s\n", a.file.c_str(),
                 static_cast<unsigned long long>(result.readable_bytes), result.cut_short_reason.c_str());
    return mcap::kExitCutShort;
  }
  return 0;
}

int Report(const McapArgs& a) {
  const mcap::MappedFile mapped(a.file);
  mcap::ReportOptions options;
  options.title = "avfed recording " + std::filesystem::path(a.file).filename().string();
  const mcap::ReportResult r = mcap::HtmlReport(mapped.bytes(), options);
  std::ofstream o(a.output, std::ios::binary | std::ios::trunc);
  o << r.html;
  if (!o) throw std::runtime_error("avfed mcap report: cannot write " + a.output);
  std::printf("%s: %zu topic(s), %zu plot(s)%s\n", a.output.c_str(), r.topics, r.plots,
              r.cut_short ? ", input cut short" : "");
  return r.cut_short ? mcap::kExitCutShort : 0;
}

}  // namespace

std::function<int()> AddMcapCommands(CLI::App& app, CLI::App*& group) {
  auto args = std::make_shared<McapArgs>();
  group = app.add_subcommand("mcap",
                             "inspect, validate, repair and export MCAP recordings (exit 3: cut short, 1: damaged)");
  group->require_subcommand(1);
  auto* info =
      group->add_subcommand("info", "topics, counts, schemas, time range, metadata; says if the file was cut short");
  info->add_option("FILE", args->file, "MCAP file")->required();
  auto* check = group->add_subcommand("check", "strict validation of every record, CRC and index");
  check->add_option("FILE", args->file, "MCAP file")->required();
  auto* recover = group->add_subcommand(
      "recover", "rewrite every readable message of a cut-short or damaged file into a complete one");
  recover->add_option("FILE", args->file, "MCAP file")->required();
  recover->add_option("-o,--output", args->output, "output MCAP file")->required();
  auto* exp = group->add_subcommand("export", "export every topic to CSV, one file per topic (flattened field names)");
  exp->add_option("FILE", args->file, "MCAP file")->required();
  exp->add_option("--csv", args->csv_dir, "output directory")->required();
  exp->add_option("--topic", args->topics, "only these topics (repeatable)");
  auto* report = group->add_subcommand("report", "self-contained HTML page with SVG plots of a recording");
  report->add_option("FILE", args->file, "MCAP file")->required();
  report->add_option("-o,--output", args->output, "HTML file to write")->required();
  return [=] {
    if (*info) return Info(*args);
    if (*check) return Check(*args);
    if (*recover) return Recover(*args);
    if (*exp) return Export(*args);
    return Report(*args);
  };
}

}  // namespace avfed::cli
