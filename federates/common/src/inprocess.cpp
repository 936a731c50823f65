#include <chrono>
#include <cstdio>
#include <map>

#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/realtime.hpp"

namespace avfed::fedkit {

namespace {

// The first instant after t at which one of the periods is due (end + 1 when none is left).
clock::Instant NextDue(const std::vector<std::int64_t>& periods, clock::Instant t, clock::Instant end) {
  clock::Instant next = end + 1;
  for (auto p : periods)
    if (p > 0) next = std::min(next, (t / p + 1) * p);
  return next;
}

}  // namespace

std::uint64_t CountFrames(const std::vector<std::int64_t>& periods, clock::Instant end) {
  std::uint64_t frames = 0;
  for (clock::Instant t = 0; t <= end; t = NextDue(periods, t, end)) ++frames;
  return frames;
}

long PeakRssKib() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  long kib = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
  std::fclose(f);
  return kib;
}

void PrintSummary(const RunSummary& s, const std::string& executive) {
  std::printf("executive: %s\n", executive.c_str());
  for (std::size_t i = 0; i < s.digests.size(); ++i) {
    // A federate's own peak resident set, when it reported one (a federated run's processes).
    char peak[48] = "";
    if (i < s.peak_rss_kib.size() && s.peak_rss_kib[i] > 0)
      std::snprintf(peak, sizeof peak, "  peak %.1f MiB", static_cast<double>(s.peak_rss_kib[i]) / 1024.0);
    const std::uint64_t samples = i < s.samples.size() ? s.samples[i] : 0;
    const char* vendor = i < s.vendors.size() ? s.vendors[i].c_str() : "";
    const char* dds = i < s.vendors.size() ? "  dds " : "";
    if (s.ok && samples == 0 && s.digests[i].second == 0)
      // An observer (printer, recorder): it reads, and its digest, 0, is left out of the run's.
      std::printf("  federate %-20s publishes nothing (not in the run digest)%s%s%s\n", s.digests[i].first.c_str(),
                  dds, vendor, peak);
    else
      std::printf("  federate %-20s digest %s  samples %llu%s%s%s\n", s.digests[i].first.c_str(),
                  Hex(s.digests[i].second).c_str(), static_cast<unsigned long long>(samples), dds, vendor, peak);
  }
  if (!s.ok) {
    std::printf("run failed: %s\n", s.error.c_str());
    std::fflush(stdout);
    return;
  }
  if (s.realtime.enabled) {
    const auto& rt = s.realtime;
    std::printf("release lateness: p50 %s  p99 %s  max %s  (%llu releases, scale %g)\n",
                FormatDuration(rt.lateness_p50_ns).c_str(), FormatDuration(rt.lateness_p99_ns).c_str(),
                FormatDuration(rt.lateness_max_ns).c_str(), static_cast<unsigned long long>(rt.releases), rt.scale);
    std::uint64_t total = 0;
    std::string who;
    for (const auto& f : rt.federates) {
      total += f.overruns;
      if (f.overruns > 0)
        who += (who.empty() ? ": " : ", ") + f.name + " " + std::to_string(f.overruns) +
               (f.skipped > 0 ? " (skipped " + std::to_string(f.skipped) + ")" : "");
    }
    std::printf("overruns: %llu (policy %s)%s\n", static_cast<unsigned long long>(total), rt.policy.c_str(),
                who.c_str());
    for (const auto& f : rt.federates)
      std::printf("  step time %-20s p50 %s  p99 %s  max %s  (%llu steps)\n", f.name.c_str(),
                  FormatDuration(f.step_p50_ns).c_str(), FormatDuration(f.step_p99_ns).c_str(),
                  FormatDuration(f.step_max_ns).c_str(), static_cast<unsigned long long>(f.steps));
  }
  std::printf("run digest: %s\n", Hex(s.run_digest).c_str());
  std::printf("frames: %llu\n", static_cast<unsigned long long>(s.frames));
  std::printf("wall time: %.3f s\n", s.wall_s);
  std::printf("frames per second: %.1f\n", s.wall_s > 0 ? static_cast<double>(s.frames) / s.wall_s : 0.0);
  if (s.sink_lag_windows >= 0)
    std::printf("sink lag: at most %lld of %lld windows; the others waited %.3f s for a sink\n",
                static_cast<long long>(s.sink_lag_windows), static_cast<long long>(s.sink_lag_limit_windows),
                s.sink_held_s);
  if (s.master_peak_rss_kib > 0 && !s.peak_rss_kib.empty()) {
    long worst = 0;
    std::string who;
    for (std::size_t i = 0; i < s.peak_rss_kib.size() && i < s.digests.size(); ++i)
      if (s.peak_rss_kib[i] > worst) {
        worst = s.peak_rss_kib[i];
        who = s.digests[i].first;
      }
    std::printf("peak memory: master %.1f MiB, largest federate %.1f MiB (%s)\n", s.master_peak_rss_kib / 1024.0,
                worst / 1024.0, who.c_str());
  }
  std::fflush(stdout);
}

std::vector<std::unique_ptr<FederateInstance>> ConstructFederates(const Scenario& scenario, const Registry& registry) {
  std::vector<std::unique_ptr<FederateInstance>> instances;
  std::vector<PublishedTopic> topics;
  for (const auto& spec : scenario.federates) {
    if (spec.rate.IsZero() || registry.IsObserver(spec.kind)) continue;
    instances.push_back(std::make_unique<FederateInstance>(scenario, spec, registry));
    for (const auto& o : instances.back()->ports().outputs())
      topics.push_back({o->topic, o->type, o->type->name, o->type->hash, spec.name, "inprocess"});
  }
  // Observers last: they see every topic the others publish.
  for (const auto& spec : scenario.federates) {
    if (spec.rate.IsZero() || !registry.IsObserver(spec.kind)) continue;
    instances.push_back(std::make_unique<FederateInstance>(scenario, spec, registry, topics));
  }
  return instances;
}

RunSummary RunInProcess(const Scenario& scenario, const Registry& registry) {
  RunSummary summary;
  std::vector<std::unique_ptr<FederateInstance>> instances = ConstructFederates(scenario, registry);
  std::vector<clock::FederateDecl> decls;
  for (const auto& inst : instances) decls.push_back(inst->Declaration());
  const auto schedule = clock::Schedule::Derive(decls, scenario.duration);
  summary.schedule = schedule.Describe();
  std::vector<FederateInstance*> by_index(schedule.federates().size());
  for (auto& inst : instances) by_index[schedule.Find(inst->name())->index] = inst.get();

  // The latest two samples of every topic are all any consumer can be scheduled to read: the
  // producer's sample of this instant, or the one before it (previous-instant inputs).
  struct Kept {
    clock::Instant instant;
    std::vector<std::uint8_t> plain;
  };
  std::map<std::string, std::vector<Kept>> store;
  std::vector<std::int64_t> periods;
  for (const auto& f : schedule.federates()) periods.push_back(f.period);

  for (auto* inst : by_index) inst->Start();
  const auto start = std::chrono::steady_clock::now();
  clock::Instant t = 0;
  const clock::Instant end = schedule.end_instant();
  while (t <= end) {
    ++summary.frames;
    for (const auto& layer : schedule.Due(t)) {
      for (int idx : layer) {
        const auto& sf = schedule.federates()[idx];
        FederateInstance& inst = *by_index[idx];
        auto& ins = inst.ports().inputs();
        for (std::size_t k = 0; k < ins.size(); ++k) {
          const auto& plan = sf.inputs[k];
          ins[k]->current = nullptr;
          const auto src = clock::Schedule::SourceInstant(t, plan.producer_period, plan.timing);
          if (!src) continue;
          auto it = store.find(plan.topic);
          if (it != store.end())
            for (const auto& kept : it->second)
              if (kept.instant == *src) ins[k]->current = kept.plain.data();
          if (!ins[k]->current)
            throw std::logic_error("in-process executive: no sample of '" + plan.topic + "' at instant " +
                                   std::to_string(*src) + " for '" + sf.name + "'");
        }
        inst.Step(t, schedule.ticks(), sf.period, [&](OutputSlot& slot, const std::vector<std::uint8_t>&) {
          auto& kept = store[slot.topic];
          kept.push_back({t, slot.staged});
          if (kept.size() > 2) kept.erase(kept.begin());
        });
      }
    }
    t = NextDue(periods, t, end);
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (auto* inst : by_index) {
    summary.digests.emplace_back(inst->name(), inst->digest());
    summary.samples.push_back(inst->samples());
  }
  summary.run_digest = RunDigest(summary.digests);
  for (auto* inst : by_index) {
    inst->SetRunDigest(Hex(summary.run_digest));
    inst->Finish();
  }
  summary.ok = true;
  summary.master_peak_rss_kib = PeakRssKib();
  return summary;
}

}  // namespace avfed::fedkit
