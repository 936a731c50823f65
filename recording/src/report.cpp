#include "avfed/mcap/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "avfed/mcap/cdr_idl.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"

namespace avfed::mcap {

namespace {

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

bool IsNumeric(CdrLeafKind k) { return k != CdrLeafKind::kString && k != CdrLeafKind::kChar; }

std::string GroupOf(const std::string& column) {
  const auto cut = column.find_first_of(".[");
  return cut == std::string::npos ? column : column.substr(0, cut);
}

struct Series {
  std::string name;
  std::size_t column = 0;
  std::vector<std::pair<double, double>> points;  // (t s, value)
};

struct TopicPlots {
  std::string topic;
  std::string type;
  std::unique_ptr<CdrSchema> schema;
  std::uint64_t count = 0, seen = 0, stride = 1;
  std::map<std::string, std::vector<Series>> groups;  // plotted groups only
  std::string skipped;                                // why some fields are not plotted
  std::vector<std::string> last_text;
};

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};

std::string Svg(const std::string& title, const std::vector<Series>& lines) {
  constexpr double W = 720, H = 240, L = 70, R = 10, T = 22, B = 30;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : lines)
    for (auto [x, y] : s.points) {
      if (!std::isfinite(y)) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  if (!(x0 <= x1)) return "";
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y0 -= 0.5, y1 += 0.5;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return T + (y1 - y) / (y1 - y0) * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << ' ' << H << "\">\n<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"#fafafa\" stroke=\"#999\"/>\n<text x=\"" << L << "\" y=\"15\" font-size=\"13\">" << Escape(title)
    << "</text>\n";
  o << "<text x=\"" << L - 4 << "\" y=\"" << T + 10 << "\" font-size=\"10\" text-anchor=\"end\">" << Num(y1)
    << "</text>\n";
  o << "<text x=\"" << L - 4 << "\" y=\"" << H - B << "\" font-size=\"10\" text-anchor=\"end\">" << Num(y0)
    << "</text>\n";
  o << "<text x=\"" << L << "\" y=\"" << H - B + 14 << "\" font-size=\"10\">" << Num(x0) << " s</text>\n";
  o << "<text x=\"" << W - R << "\" y=\"" << H - B + 14 << "\" font-size=\"10\" text-anchor=\"end\">" << Num(x1)
    << " s</text>\n";
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const char* color = kColors[k % 8];
    o << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.2\" points=\"";
    for (auto [x, y] : lines[k].points)
      if (std::isfinite(y)) o << Num(px(x)) << ',' << Num(py(y)) << ' ';
    o << "\"/>\n<text x=\"" << L + 8 + 110 * static_cast<double>(k) << "\" y=\"" << H - 4
      << "\" font-size=\"11\" fill=\"" << color << "\">" << Escape(lines[k].name) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace

ReportResult HtmlReport(std::span<const std::uint8_t> file, const ReportOptions& options) {
  ReportResult result;
  const InfoReport info = Info(file);
  if (info.corrupt && info.channels.empty()) throw McapError("not a readable MCAP file: " + info.error, 0, "File");
  result.cut_short = info.cut_short;

  ScanReport channels_only = ScanFile(file, {}, ScanOptions{.allow_truncation = true, .report_corruption = true});
  std::map<std::uint16_t, std::unique_ptr<TopicPlots>> topics;
  std::size_t plot_budget = options.max_plots;
  for (const auto& [id, ch] : channels_only.channels) {
    auto tp = std::make_unique<TopicPlots>();
    tp->topic = ch.topic;
    auto cnt = channels_only.channel_message_counts.find(id);
    tp->count = cnt == channels_only.channel_message_counts.end() ? 0 : cnt->second;
    tp->stride = std::max<std::uint64_t>(1, (tp->count + options.max_points - 1) / options.max_points);
    auto sc = channels_only.schemas.find(ch.schema_id);
    if (sc == channels_only.schemas.end() || sc->second.encoding != "omgidl" || ch.message_encoding != "cdr") {
      tp->skipped = "no omgidl/cdr schema: not plotted";
    } else {
      tp->type = sc->second.name;
      try {
        tp->schema = std::make_unique<CdrSchema>(CdrSchema::Parse(sc->second.data, sc->second.name));
        const auto& names = tp->schema->column_names();
        const auto& leaves = tp->schema->leaves();
        std::size_t dropped_plots = 0, dropped_lines = 0;
        for (std::size_t c = 0; c < names.size(); ++c) {
          if (!IsNumeric(leaves[c].kind) || GroupOf(names[c]) == "header") continue;
          const std::string g = GroupOf(names[c]);
          auto it = tp->groups.find(g);
          if (it == tp->groups.end()) {
            if (tp->groups.size() >= options.max_plots_per_topic || plot_budget == 0) {
              ++dropped_plots;
              continue;
            }
            --plot_budget;
            it = tp->groups.emplace(g, std::vector<Series>{}).first;
          }
          if (it->second.size() >= options.max_lines_per_plot) {
            ++dropped_lines;
            continue;
          }
          it->second.push_back({names[c], c, {}});
        }
        if (dropped_plots || dropped_lines)
          tp->skipped = std::to_string(dropped_plots) + " field group(s) and " + std::to_string(dropped_lines) +
                        " field(s) beyond the plot caps are not plotted";
      } catch (const std::exception& e) {
        tp->schema.reset();
        tp->skipped = std::string("schema not decodable: ") + e.what();
      }
    }
    topics[id] = std::move(tp);
  }

  ScanFile(
      file,
      [&](const MessageView& m) {
        auto it = topics.find(m.channel_id);
        if (it == topics.end() || !it->second->schema) return;
        TopicPlots& tp = *it->second;
        const std::uint64_t k = tp.seen++;
        if (k % tp.stride != 0 && tp.seen != tp.count) return;  // keep every stride-th and the last
        try {
          tp.schema->DecodeToText(m.data, tp.last_text);
        } catch (const std::exception&) {
          return;
        }
        const double t = static_cast<double>(m.log_time) * 1e-9;
        for (auto& [g, lines] : tp.groups)
          for (auto& s : lines) s.points.emplace_back(t, std::strtod(tp.last_text[s.column].c_str(), nullptr));
      },
      ScanOptions{.allow_truncation = true, .report_corruption = true});

  std::ostringstream h;
  const std::string title = options.title.empty() ? "avfed recording" : options.title;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << Escape(title)
    << "</title>\n<style>body{font-family:sans-serif;margin:2em}pre{background:#f4f4f4;padding:1em}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px "
       "8px;font-size:13px}</style></head><body>\n";
  h << "<h1>" << Escape(title) << "</h1>\n";
  if (info.cut_short)
    h << "<p><b>This file was cut short</b> (readable to byte " << info.readable_bytes
      << "): " << Escape(info.cut_short_reason) << "</p>\n";
  h << "<h2>Summary</h2>\n<pre>" << Escape(FormatInfo(info)) << "</pre>\n";
  for (const auto& m : info.metadata) {
    h << "<h2>Metadata " << Escape(m.name) << "</h2>\n<table>\n";
    for (const auto& [k, v] : m.entries) h << "<tr><td>" << Escape(k) << "</td><td>" << Escape(v) << "</td></tr>\n";
    h << "</table>\n";
  }
  for (const auto& [id, tp] : topics) {
    ++result.topics;
    h << "<h2>Topic " << Escape(tp->topic) << "</h2>\n<p>" << Escape(tp->type) << ", " << tp->count << " messages"
      << (tp->stride > 1 ? ", every " + std::to_string(tp->stride) + "th plotted" : std::string()) << "</p>\n";
    if (!tp->skipped.empty()) h << "<p><i>" << Escape(tp->skipped) << "</i></p>\n";
    for (const auto& [g, lines] : tp->groups) {
      const std::string svg = Svg(tp->topic + ": " + g, lines);
      if (svg.empty()) continue;
      h << svg;
      ++result.plots;
    }
  }
  h << "</body></html>\n";
  result.html = h.str();
  return result;
}

}  // namespace avfed::mcap
