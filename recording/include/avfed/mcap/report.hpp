// `avfed report`: a self-contained HTML page (inline SVG, no scripts, no external resources) with
// the file summary, the metadata records and line plots of every numeric field of every topic.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace avfed::mcap {

struct ReportOptions {
  std::string title;             // default: "avfed recording"
  std::size_t max_points = 600;  // per line (evenly strided; the last sample is always kept)
  std::size_t max_lines_per_plot = 6;
  std::size_t max_plots_per_topic = 8;
  std::size_t max_plots = 60;  // over the whole page
};

struct ReportResult {
  std::string html;
  std::size_t plots = 0;
  std::size_t topics = 0;
  bool cut_short = false;
};

// Generic per topic/field: fields are grouped by their first name component (position,
// velocity, ports[0] …); header.* is left out. Reads cut-short files to their last complete
// chunk. Throws McapError for input that is not MCAP.
ReportResult HtmlReport(std::span<const std::uint8_t> file, const ReportOptions& options = {});

}  // namespace avfed::mcap
