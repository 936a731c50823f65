#include "avfed/clock/schedule.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace avfed::clock {

namespace {

std::string CycleText(const std::vector<std::string>& cycle) {
  std::string s;
  for (const auto& n : cycle) s += "'" + n + "' -> ";
  return s + "'" + cycle.front() + "'";
}

}  // namespace

Schedule Schedule::Derive(std::vector<FederateDecl> decls, const Rational& duration) {
  Schedule s;
  std::set<std::string> names;
  std::vector<DeclaredRate> rates;
  for (const auto& d : decls) {
    if (d.name.empty()) throw std::invalid_argument("a federate has an empty name");
    if (!names.insert(d.name).second) throw std::invalid_argument("federate '" + d.name + "' is declared twice");
    rates.push_back({d.name, d.rate});
  }
  if (duration.num < 0) throw std::invalid_argument("run duration " + duration.ToString() + " s is negative");
  s.ticks_ = TickBase::Choose(rates, duration);
  try {
    s.end_ = s.ticks_.TicksFor(duration);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("run duration: ") + e.what());
  }

  // Only active federates take part; an off federate's topics have no producer.
  std::vector<FederateDecl> active;
  for (auto& d : decls)
    if (!d.rate.IsZero()) active.push_back(std::move(d));
  std::sort(active.begin(), active.end(), [](const auto& a, const auto& b) { return a.name < b.name; });

  std::map<std::string, int> producer_of;  // topic -> index into active
  for (int i = 0; i < static_cast<int>(active.size()); ++i)
    for (const auto& topic : active[i].outputs) {
      auto [it, fresh] = producer_of.emplace(topic, i);
      if (!fresh)
        throw std::invalid_argument("topic '" + topic + "' is published by both '" + active[it->second].name +
                                    "' and '" + active[i].name + "'; every topic has one producer");
    }

  // Same-instant edges producer -> consumer; longest-path layering, cycle detection by DFS.
  const int n = static_cast<int>(active.size());
  std::vector<std::vector<int>> preds(n);
  for (int c = 0; c < n; ++c)
    for (const auto& in : active[c].inputs) {
      auto it = producer_of.find(in.topic);
      if (it == producer_of.end() || in.timing != Timing::kSameInstant) continue;
      if (it->second == c)
        throw std::invalid_argument("same-instant cycle: '" + active[c].name + "' reads its own output '" + in.topic +
                                    "' in the same instant (declare the input as previous-instant)");
      preds[c].push_back(it->second);
    }
  std::vector<int> layer(n, -1), state(n, 0);  // 0 new, 1 on stack, 2 done
  std::vector<int> stack;
  std::function<int(int)> visit = [&](int v) -> int {
    if (state[v] == 2) return layer[v];
    if (state[v] == 1) {
      auto from = std::find(stack.begin(), stack.end(), v);
      std::vector<std::string> cycle;
      for (auto it = from; it != stack.end(); ++it) cycle.push_back(active[*it].name);
      std::reverse(cycle.begin(), cycle.end());  // print in data-flow order
      throw std::invalid_argument("same-instant cycle between federates " + CycleText(cycle) +
                                  "; make one of these inputs previous-instant (feedback)");
    }
    state[v] = 1;
    stack.push_back(v);
    int l = 0;
    for (int p : preds[v]) l = std::max(l, visit(p) + 1);
    stack.pop_back();
    state[v] = 2;
    return layer[v] = l;
  };
  for (int v = 0; v < n; ++v) visit(v);

  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return layer[a] < layer[b]; });
  std::vector<int> index_of(n);
  for (int i = 0; i < n; ++i) index_of[order[i]] = i;

  for (int i = 0; i < n; ++i) {
    const auto& d = active[order[i]];
    ScheduledFederate f;
    f.name = d.name;
    f.index = i;
    f.layer = layer[order[i]];
    try {
      f.period = s.ticks_.PeriodTicks(d.rate);
    } catch (const std::exception& e) {
      throw std::invalid_argument("federate '" + d.name + "': " + e.what());
    }
    f.outputs = d.outputs;
    for (const auto& in : d.inputs) {
      ScheduledFederate::Input x{in.topic, in.timing, -1, 0};
      if (auto it = producer_of.find(in.topic); it != producer_of.end()) {
        x.producer = index_of[it->second];
        x.producer_period = s.ticks_.PeriodTicks(active[it->second].rate);
      }
      f.inputs.push_back(x);
    }
    s.layers_ = std::max(s.layers_, f.layer + 1);
    s.feds_.push_back(std::move(f));
  }
  return s;
}

const ScheduledFederate* Schedule::Find(const std::string& name) const {
  for (const auto& f : feds_)
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<std::vector<int>> Schedule::Due(Instant t) const {
  std::vector<std::vector<int>> out(layers_);
  for (const auto& f : feds_)
    if (f.period > 0 && t % f.period == 0) out[f.layer].push_back(f.index);
  std::erase_if(out, [](const auto& v) { return v.empty(); });
  return out;
}

std::optional<Instant> Schedule::SourceInstant(Instant t, std::int64_t producer_period, Timing timing) {
  if (producer_period <= 0) return std::nullopt;
  const Instant latest = timing == Timing::kSameInstant ? t : t - 1;
  if (latest < 0) return std::nullopt;
  return latest - latest % producer_period;
}

bool Schedule::Decimates(std::int64_t producer_period, std::int64_t reader_period) {
  return producer_period > 0 && reader_period > 2 * producer_period;
}

bool Schedule::DecimatedStreamCarries(Instant s, std::int64_t producer_period, std::int64_t reader_period) {
  if (s < 0) return true;
  auto first_multiple_from = [&](Instant from) { return (from + reader_period - 1) / reader_period * reader_period; };
  // Same instant: a reader instant in [s, s + P) reads s; previous instant: one in (s, s + P].
  return first_multiple_from(s) < s + producer_period || first_multiple_from(s + 1) <= s + producer_period;
}

std::vector<DecimatedStream> Schedule::DecimatedStreams() const {
  std::map<std::pair<std::string, std::int64_t>, DecimatedStream> streams;
  for (const auto& f : feds_)
    for (const auto& in : f.inputs) {
      if (in.producer < 0 || !Decimates(in.producer_period, f.period)) continue;
      auto& d = streams[{in.topic, f.period}];
      d = {in.topic, in.producer, in.producer_period, f.period, d.readers + 1};
    }
  std::vector<DecimatedStream> out;
  for (auto& [key, d] : streams) out.push_back(std::move(d));
  return out;
}

std::string Schedule::Describe() const {
  std::ostringstream o;
  o << "base tick " << ticks_.tick().ToString() << " s, " << end_ + 1 << " ticks (0.." << end_ << "), " << layers_
    << " layer(s)\n";
  for (const auto& f : feds_) {
    o << "  [" << f.index << "] layer " << f.layer << "  " << f.name << "  every " << f.period << " ticks ("
      << ticks_.Seconds(f.period) << " s)";
    for (const auto& in : f.inputs)
      if (in.timing == Timing::kPreviousInstant && in.producer >= 0)
        o << "  feedback<-" << feds_[in.producer].name << ":" << in.topic;
    o << "\n";
  }
  for (const auto& d : DecimatedStreams())
    o << "  decimated copy of '" << d.topic << "' (every " << d.producer_period << " ticks) for " << d.readers
      << " reader(s) every " << d.reader_period << " ticks\n";
  return o.str();
}

}  // namespace avfed::clock
