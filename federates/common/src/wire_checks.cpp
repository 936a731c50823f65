#include "wire_checks.hpp"

namespace avfed::fedkit::wire {

namespace {

std::string CountProblem(const char* field, std::int64_t n, std::int64_t max) {
  if (n >= 0 && n <= max) return "";
  return std::string(field) + " " + std::to_string(n) + " is outside 0.." + std::to_string(max);
}

// first .. first + count - 1 of total (count already checked against the array bound).
std::string PartProblem(std::int64_t total, std::int64_t first, std::int64_t count) {
  if (auto p = CountProblem("port_total", total, kMaxDeclaredPorts); !p.empty()) return p;
  if (first < 0 || first + count > total)
    return "ports " + std::to_string(first) + ".." + std::to_string(first + count - 1) + " lie outside the " +
           std::to_string(total) + " ports of the declaration";
  return "";
}

}  // namespace

std::string JoinProblem(const msg::Join& j) {
  if (auto p = FieldProblem(j); !p.empty()) return p;
  if (auto p = CountProblem("port_count", j.port_count, kMaxPorts); !p.empty()) return p;
  if (auto p = PartProblem(j.port_total, j.first_port, j.port_count); !p.empty()) return p;
  if (j.rate_numerator <= 0 || j.rate_denominator <= 0)
    return "rate " + std::to_string(j.rate_numerator) + "/" + std::to_string(j.rate_denominator) +
           " is not a positive fraction";
  if (j.federate.view().empty()) return "empty federate name";
  if (j.awaiting_topics && (!j.observer || j.port_total != 0))
    return "awaiting_topics is set on a join that is not an observer's first";
  for (int k = 0; k < j.port_count; ++k)
    if (j.ports[k].topic.view().empty() || j.ports[k].type_name.view().empty())
      return "ports[" + std::to_string(k) + "] has an empty topic or type name";
  return "";
}

std::string ControlProblem(const msg::Control& c) {
  if (auto p = FieldProblem(c); !p.empty()) return p;
  if (auto p = CountProblem("port_count", c.port_count, kMaxPorts); !p.empty()) return p;
  if (auto p = PartProblem(c.port_total, c.first_port, c.port_count); !p.empty()) return p;
  switch (c.kind) {
    case msg::ControlKind::CONTROL_ACCEPT:
      if (c.tick_numerator <= 0 || c.tick_denominator <= 0)
        return "tick " + std::to_string(c.tick_numerator) + "/" + std::to_string(c.tick_denominator) +
               " is not a positive fraction";
      if (c.period <= 0) return "period " + std::to_string(c.period) + " is not positive";
      if (c.end_instant < 0) return "end_instant " + std::to_string(c.end_instant) + " is negative";
      for (int k = 0; k < c.port_count; ++k) {
        const auto& p = c.ports[k];
        const std::string at = "ports[" + std::to_string(k) + "]";
        if (p.topic.view().empty()) return at + " has an empty topic";
        if (p.producer_period < 0) return at + " producer_period " + std::to_string(p.producer_period) + " is negative";
        if (p.peer_count < 0) return at + " peer_count " + std::to_string(p.peer_count) + " is negative";
        if (p.stream_period < 0) return at + " stream_period " + std::to_string(p.stream_period) + " is negative";
        if (p.iceoryx_tap && p.direction != msg::PortDirection::PORT_INPUT) return at + " is an output with iceoryx_tap set";
      }
      return "";
    case msg::ControlKind::CONTROL_GRANT:
      if (c.horizon < 0) return "grant horizon " + std::to_string(c.horizon) + " is negative";
      return "";
    default:
      return "";
  }
}

std::string ProgressProblem(const msg::Progress& p) {
  if (auto s = FieldProblem(p); !s.empty()) return s;
  if (p.completed < -1) return "completed instant " + std::to_string(p.completed) + " is below -1";
  if (p.waiting_for < -1) return "waiting_for instant " + std::to_string(p.waiting_for) + " is below -1";
  if (p.peak_rss_kib < 0) return "peak_rss_kib " + std::to_string(p.peak_rss_kib) + " is negative";
  return "";
}

std::string CatalogProblem(const msg::TopicCatalog& c) {
  if (auto p = FieldProblem(c); !p.empty()) return p;
  if (auto p = CountProblem("total_count", c.total_count, kMaxCatalogTopics); !p.empty()) return p;
  if (auto p = CountProblem("entry_count", c.entry_count, kMaxCatalogEntries); !p.empty()) return p;
  if (c.first < 0 || c.first + c.entry_count > c.total_count)
    return "entries " + std::to_string(c.first) + ".." + std::to_string(c.first + c.entry_count - 1) +
           " lie outside the " + std::to_string(c.total_count) + " topics of the catalog";
  for (int k = 0; k < c.entry_count; ++k) {
    const auto& e = c.entries[k];
    if (e.topic.view().empty() || e.type_name.view().empty() || e.producer.view().empty())
      return "entries[" + std::to_string(k) + "] has an empty topic, type name or producer";
  }
  return "";
}

}  // namespace avfed::fedkit::wire
