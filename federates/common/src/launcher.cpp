// `avfed`: the command line. `avfed run` starts the master and every federate of a scenario on
// this host as separate processes (or a subset with --only), or runs them in-process.
#include "avfed/fedkit/launcher.hpp"

#include <fnmatch.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/runner.hpp"
#include "avfed/base/random.hpp"
#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/report.hpp"
#include "avfed/mcap/tools.hpp"

namespace avfed::fedkit {

namespace {

std::string NewRunId() {
  // Only an identifier (a DDS partition name): it keeps concurrent runs apart and never enters
  // any computation, so it may come from the system's entropy.
  std::random_device rd;
  std::uint64_t v = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(getpid());
  return "r" + Hex(v).substr(0, 12);
}

std::filesystem::path SelfDir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : p.parent_path();
}

std::vector<std::string> SplitNames(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Children of this launcher, so that an interrupt takes them down too.
std::vector<pid_t> g_children;

void OnSignal(int sig) {
  for (pid_t p : g_children) kill(p, SIGTERM);
  _exit(128 + sig);
}

pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the launcher
    execv(argv[0], argv.data());
    std::fprintf(stderr, "avfed: cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

struct Child {
  std::string name;
  pid_t pid;
  int status = -1;
  bool exited = false;
};

void Reap(std::vector<Child>& children, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    bool all = true;
    for (auto& c : children) {
      if (c.exited) continue;
      int st = 0;
      const pid_t r = waitpid(c.pid, &st, WNOHANG);
      if (r == c.pid) {
        c.exited = true;
        c.status = st;
      } else {
        all = false;
      }
    }
    if (all) return;
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (auto& c : children)
    if (!c.exited) {
      std::fprintf(stderr, "avfed: federate '%s' (pid %d) did not exit; killing it\n", c.name.c_str(), c.pid);
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &c.status, 0);
      c.exited = true;
    }
}

std::string TomlString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '\\' || c == '"') o += '\\';
    o += c;
  }
  return o + "\"";
}

// `--record FILE`: the scenario plus a recorder federate at the highest active rate (so it sees
// every sample), written beside FILE. The master and every federate load this one file: they
// check each other's scenario hash. Returns the derived file's path.
std::string DeriveRecordingScenario(const std::string& scenario_file, const std::string& record_file) {
  const Scenario sc = LoadScenario(scenario_file);
  clock::Rational fastest{0, 1};
  for (const auto& f : sc.federates)
    if (!f.rate.IsZero() && fastest < f.rate) fastest = f.rate;
  if (fastest.IsZero()) throw ScenarioError(sc.file + ": --record: the scenario has no active federate to record");
  std::string name = "recorder";
  for (int k = 2; sc.Find(name); ++k) name = "recorder_" + std::to_string(k);
  const auto out = std::filesystem::absolute(record_file);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  std::ifstream in(scenario_file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string derived = out.string() + ".scenario.toml";
  std::ofstream o(derived, std::ios::binary | std::ios::trunc);
  o << text.str() << "\n\n# Added by `avfed run " << scenario_file << " --record " << record_file << "`.\n[federates."
    << name << "]\nkind = \"recorder\"\nrate = " << TomlString(fastest.ToString()) << "\nconfig = { file = "
    << TomlString(out.string()) << " }\n";
  if (!o) throw std::runtime_error("--record: cannot write " + derived);
  return derived;
}

// `avfed replay FILE --federates a,b`: the recorded scenario (metadata avfed.run scenario_text)
// with those federates turned into replayers of FILE under their own names and rates, and the
// recorder left out, written beside FILE. Returns the derived file's path.
// `topics` (fnmatch patterns) adds the producers of the matching recorded topics; a producer
// must then be matched whole, since a replayer stands in for all of a federate's outputs.
std::string DeriveReplayScenario(const Registry& registry, const std::string& record_file,
                                 std::vector<std::string> names, const std::vector<std::string>& topics = {}) {
  const auto file = std::filesystem::absolute(record_file);
  const mcap::MappedFile mapped(file);
  const mcap::ScanReport scan = mcap::ScanFile(mapped.bytes());
  if (!topics.empty()) {
    std::map<std::string, std::vector<std::pair<std::string, bool>>> by_producer;  // topic, matched
    std::set<std::string> patterns_used;
    for (const auto& [id, ch] : scan.channels) {
      auto p = ch.metadata.find("producer");
      if (p == ch.metadata.end()) continue;
      bool matched = false;
      for (const auto& pattern : topics)
        if (fnmatch(pattern.c_str(), ch.topic.c_str(), 0) == 0) {
          matched = true;
          patterns_used.insert(pattern);
        }
      by_producer[p->second].emplace_back(ch.topic, matched);
    }
    for (const auto& pattern : topics)
      if (!patterns_used.count(pattern))
        std::fprintf(stderr, "avfed replay: warning: --topics pattern '%s' matches no recorded topic of %s\n", pattern.c_str(),
                     file.string().c_str());
    for (const auto& [producer, list] : by_producer) {
      std::string matched, unmatched;
      for (const auto& [topic, m] : list) {
        std::string& into = m ? matched : unmatched;
        into += (into.empty() ? "'" : ", '") + topic + "'";
      }
      if (matched.empty()) continue;
      if (!unmatched.empty())
        throw ScenarioError(file.string() + ": --topics matches " + matched + " of federate '" + producer +
                            "' but not its " + unmatched + ": a replayer stands in for a whole federate (match them too, or use --federates)");
      if (std::find(names.begin(), names.end(), producer) == names.end()) names.push_back(producer);
    }
    if (names.empty()) throw ScenarioError(file.string() + ": --topics matches no recorded topic: nothing to replay");
  }
  const mcap::StringMap* run = nullptr;
  for (const auto& m : scan.metadata)
    if (m.name == "avfed.run" && m.entries.count("scenario_text")) run = &m.entries;
  if (!run) throw std::runtime_error(file.string() + ": no 'avfed.run' metadata with the scenario text (not written by avfed-recorder 0.1 or later)");
  toml::table root;
  try {
    root = toml::parse(run->at("scenario_text"), file.string() + " (recorded scenario)");
  } catch (const toml::parse_error& e) {
    throw ScenarioError(file.string() + ": recorded scenario: " + std::string(e.description()));
  }
  toml::table* feds = root["federates"].as_table();
  if (!feds) throw ScenarioError(file.string() + ": recorded scenario has no [federates]");
  if (auto it = run->find("recorder"); it != run->end()) feds->erase(it->second);
  // The recorded run may have had --seed: replay under the seed it actually ran with.
  if (auto it = run->find("seed"); it != run->end())
    if (toml::table* r = root["run"].as_table()) r->insert_or_assign("seed", static_cast<std::int64_t>(std::stoull(it->second)));
  const Scenario original = ParseScenario(run->at("scenario_text"), file.string() + " (recorded scenario)");
  for (const auto& name : names) {
    toml::table* f = (*feds)[name].as_table();
    const FederateSpec* spec = original.Find(name);
    if (!f || !spec) throw ScenarioError(file.string() + ": --federates names '" + name + "', which is not a federate of the recorded scenario");
    // The original's same-instant inputs keep the replayer in the original's schedule layer, so
    // it gets the original index and the executive stamps the recorded headers.
    toml::array inputs;
    for (const auto& in : FederateInstance(original, *spec, registry).Declaration().inputs)
      if (in.timing == clock::Timing::kSameInstant) inputs.push_back(in.topic);
    f->insert_or_assign("kind", "replay");
    f->insert_or_assign("program", "avfed-replayer");
    toml::table config{{"file", file.string()}};
    if (!inputs.empty()) config.insert("inputs", inputs);
    // The original's own settings stay readable (the estimator reads its navigator's error model).
    if (const toml::table* c = (*f)["config"].as_table()) config.insert("original", *c);
    f->insert_or_assign("config", config);
  }
  const std::string derived = file.string() + ".replay.toml";
  std::ofstream o(derived, std::ios::binary | std::ios::trunc);
  o << "# Written by `avfed replay " << record_file << "`: the recorded scenario, replaying some federates.\n" << root << "\n";
  if (!o) throw std::runtime_error("replay: cannot write " + derived);
  return derived;
}

int RunCommand(const Registry& registry, RunOptions o) {
  if (!o.record.empty()) o.scenario = DeriveRecordingScenario(o.scenario, o.record);
  Scenario sc = LoadScenario(o.scenario);
  sc.print_units = o.units;
  sc.realtime_factor = o.realtime;
  if (o.seed) sc.seed = *o.seed;
  if (o.domain) sc.domain = *o.domain;
  if (o.executive == "inprocess") {
    if (!o.only.empty()) throw std::runtime_error("--only needs the federated executive");
    const RunSummary s = RunInProcess(sc, registry);
    PrintSummary(s, "inprocess");
    return s.ok ? 0 : 1;
  }
  if (o.executive != "federated") throw std::runtime_error("--executive must be federated or inprocess");
  const auto only = SplitNames(o.only);
  for (const auto& n : only)
    if (!sc.Find(n)) throw ScenarioError(sc.file + ": --only names '" + n + "', which is not in [federates]");
  if (o.master_only && o.no_master) throw std::runtime_error("--master-only and --no-master exclude each other");
  if ((!only.empty() || o.no_master || o.master_only) && o.run_id.empty())
    throw std::runtime_error("--only starts part of a run: give every host the same --run-id");
  {
    // Rates alone decide the base tick: reject an unrepresentable rate before starting anything.
    std::vector<clock::DeclaredRate> rates;
    for (const auto& f : sc.federates) rates.push_back({f.name, f.rate});
    try {
      (void)clock::TickBase::Choose(rates, sc.duration);
    } catch (const std::exception& e) {
      throw ScenarioError(sc.file + ": " + e.what());
    }
  }
  const std::string run_id = o.run_id.empty() ? NewRunId() : o.run_id;
  const auto bin = SelfDir();

  std::vector<const FederateSpec*> to_start;
  for (const auto& f : sc.federates)
    if (!o.master_only && !f.rate.IsZero() && (only.empty() || std::find(only.begin(), only.end(), f.name) != only.end()))
      to_start.push_back(&f);
  // Vendor per federate: mixed alternates in scenario order so both vendors talk on the wire.
  auto vendor_of = [&](std::size_t k) {
    if (o.dds == "mixed") return std::string(k % 2 ? "fastdds" : "cyclone");
    return o.dds;
  };
  std::vector<std::size_t> order(to_start.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  // Test-only start-order and start-delay perturbation, from the project's counter-based streams.
  const base::RandomStream perturb(o.shuffle_seed, "launcher", "start_order");
  std::uint64_t draw = 0;
  if (o.shuffle)
    for (std::size_t k = order.size(); k > 1; --k)  // Fisher-Yates
      std::swap(order[k - 1], order[static_cast<std::size_t>(perturb.Uniform(draw++) * static_cast<double>(k))]);

  std::vector<Child> children;
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  for (std::size_t k : order) {
    const FederateSpec& f = *to_start[k];
    std::filesystem::path prog = f.program.empty() ? registry.ProgramFor(f.kind) : f.program;
    if (prog.is_relative()) prog = bin / prog;
    if (!std::filesystem::exists(prog))
      throw ScenarioError(sc.file + ": federate '" + f.name + "': program " + prog.string() + " not found");
    std::vector<std::string> args = {prog.string(), "--scenario", sc.file, "--name", f.name, "--run-id", run_id,
                                     "--dds", vendor_of(k), "--domain", std::to_string(sc.domain),
                                     "--seed", std::to_string(sc.seed)};
    if (!o.interface_address.empty()) args.insert(args.end(), {"--interface", o.interface_address});
    if (o.realtime > 0) args.insert(args.end(), {"--realtime", std::to_string(o.realtime)});
    if (!o.units.empty()) args.insert(args.end(), {"--units", o.units});
    if (o.max_start_delay_s > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(o.max_start_delay_s * perturb.Uniform(draw++)));
    children.push_back({f.name, Spawn(args)});
    g_children.push_back(children.back().pid);
  }
  int rc = 0;
  if (o.no_master) {
    Reap(children, 1e9);
  } else {
    MasterOptions mo;
    mo.run_id = run_id;
    mo.vendor = o.dds == "fastdds" ? "fastdds" : "cyclone";
    mo.realtime_factor = o.realtime;
    mo.verbose = o.verbose;
    mo.interface_address = o.interface_address;
    mo.external_failure = [&children]() -> std::string {
      for (auto& c : children) {
        if (c.exited) continue;
        int st = 0;
        if (waitpid(c.pid, &st, WNOHANG) == c.pid) {
          c.exited = true;
          c.status = st;
          if (!(WIFEXITED(st) && WEXITSTATUS(st) == 0))
            return "federate '" + c.name + "' (pid " + std::to_string(c.pid) + ") exited with status " +
                   std::to_string(WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st)) + " before the run started";
        }
      }
      return "";
    };
    const RunSummary s = RunMaster(sc, mo, [&](const RunSummary& summary) {
      std::printf("run id: %s\ndds: %s\n", run_id.c_str(), o.dds.c_str());
      PrintSummary(summary, "federated");
    });
    rc = s.ok ? 0 : 1;
    Reap(children, s.ok ? 10.0 : 3.0);
  }
  for (const auto& c : children) {
    const bool clean = WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0;
    if (!clean) {
      if (rc == 0) std::fprintf(stderr, "avfed: federate '%s' exited with status %d\n", c.name.c_str(), c.status);
      rc = rc ? rc : 1;
    }
  }
  return rc;
}

// Exit codes of the recording tools (as avfed-mcap): 3 = usable, but the file was cut short.
constexpr int kExitCutShort = 3;

int McapInfoCommand(const std::string& file) {
  const mcap::InfoReport report = mcap::InfoFile(file);
  std::printf("%s", mcap::FormatInfo(report).c_str());
  std::fflush(stdout);
  if (report.corrupt) return 1;
  return report.cut_short ? kExitCutShort : 0;
}

int ExportCommand(const std::string& file, const std::string& dir, const std::vector<std::string>& topics) {
  const mcap::MappedFile mapped(file);
  mcap::CsvExportOptions options;
  options.topics = topics;
  const mcap::CsvExportResult result = mcap::ExportCsv(mapped.bytes(), dir, options);
  for (const auto& f : result.files)
    std::printf("%s: %llu rows, %zu columns%s\n", f.path.string().c_str(), static_cast<unsigned long long>(f.rows),
                f.columns, f.decoded ? "" : " (payload hex: no omgidl/cdr schema)");
  for (const auto& t : topics) {
    bool found = false;
    for (const auto& f : result.files) found = found || f.topic == t;
    if (!found) std::fprintf(stderr, "avfed: warning: %s: topic filter '%s' matches no channel\n", file.c_str(), t.c_str());
  }
  if (result.cut_short) {
    std::fprintf(stderr, "avfed: warning: %s was cut short at byte %llu: %s\n", file.c_str(),
                 static_cast<unsigned long long>(result.readable_bytes), result.cut_short_reason.c_str());
    return kExitCutShort;
  }
  return 0;
}

int ReportCommand(const std::string& file, const std::string& out) {
  const mcap::MappedFile mapped(file);
  mcap::ReportOptions options;
  options.title = "avfed recording " + std::filesystem::path(file).filename().string();
  const mcap::ReportResult r = mcap::HtmlReport(mapped.bytes(), options);
  std::ofstream o(out, std::ios::binary | std::ios::trunc);
  o << r.html;
  if (!o) throw std::runtime_error("report: cannot write " + out);
  std::printf("%s: %zu topic(s), %zu plot(s)%s\n", out.c_str(), r.topics, r.plots, r.cut_short ? ", input cut short" : "");
  return r.cut_short ? kExitCutShort : 0;
}

}  // namespace

int AvfedMain(const Registry& registry, int argc, char** argv, const std::vector<ExternalCommand>& external) {
  CLI::App app{"avfed: co-simulation federation of the NASA TM X-3491 avionics loop over DDS"};
  app.require_subcommand(1);
  RunOptions ro;
  std::int64_t seed = -1;
  int domain = -1;
  auto* run = app.add_subcommand("run", "run a scenario (master + federates on this host, or in-process)");
  run->add_option("scenario", ro.scenario, "scenario TOML file")->required();
  run->add_option("--executive", ro.executive, "federated (processes over DDS) or inprocess (reference)")
      ->check(CLI::IsMember({"federated", "inprocess"}));
  run->add_option("--dds", ro.dds, "DDS implementation of the federates")->check(CLI::IsMember({"cyclone", "fastdds", "mixed"}));
  run->add_option("--only", ro.only, "comma-separated federates to start here (the rest run elsewhere)");
  run->add_flag("--no-master", ro.no_master, "start federates only; the master runs on another host");
  run->add_flag("--master-only", ro.master_only, "start only the master; every federate runs elsewhere");
  run->add_option("--run-id", ro.run_id, "run id shared by all hosts of one run (default: a fresh one)");
  run->add_option("--seed", seed, "run seed (overrides [run] seed)");
  run->add_option("--domain", domain, "DDS domain id (overrides [run] domain)");
  run->add_option("--realtime", ro.realtime, "pace logical time to the wall clock by this factor (0 = batch)");
  run->add_flag("--shuffle", ro.shuffle, "start federates in a shuffled order (testing)");
  run->add_option("--shuffle-seed", ro.shuffle_seed, "seed of the start-order shuffle and delays");
  run->add_option("--max-start-delay", ro.max_start_delay_s, "random delay before each federate start, seconds (testing)");
  run->add_flag("-v,--verbose", ro.verbose, "print joins and the schedule");
  run->add_option("--interface", ro.interface_address, "this host's address for DDS traffic (default: loopback)");
  run->add_option("--units", ro.units, "printout units: si (default) or us (feet, degrees)")->check(CLI::IsMember({"si", "us"}));
  run->add_option("--record", ro.record, "record every topic to this MCAP file (adds a recorder federate)");

  RunOptions replay_ro;
  std::string replay_file, replay_names;
  auto* replay = app.add_subcommand("replay", "rerun a recorded scenario with some federates replayed from the recording");
  replay->add_option("FILE", replay_file, "MCAP file written by --record")->required();
  std::vector<std::string> replay_topics;
  auto* replay_feds = replay->add_option("--federates", replay_names, "comma-separated federates to replay (the others run live)");
  auto* replay_tops =
      replay->add_option("--topics", replay_topics, "replay the federates that published these topics (fnmatch patterns, comma-separated or repeated)")
          ->delimiter(',')
          ->allow_extra_args(false);
  replay->callback([replay_feds, replay_tops] {
    if (replay_feds->count() == 0 && replay_tops->count() == 0) throw CLI::RequiredError("--federates or --topics");
  });
  replay->add_option("--executive", replay_ro.executive, "federated or inprocess")->check(CLI::IsMember({"federated", "inprocess"}));
  replay->add_option("--dds", replay_ro.dds, "DDS implementation")->check(CLI::IsMember({"cyclone", "fastdds", "mixed"}));
  replay->add_option("--run-id", replay_ro.run_id, "run id");
  replay->add_option("--domain", domain, "DDS domain id");
  replay->add_option("--realtime", replay_ro.realtime, "pace logical time to the wall clock by this factor (0 = batch)");
  replay->add_option("--record", replay_ro.record, "record the replayed run too");

  std::string mcap_file, csv_dir, report_out;
  std::vector<std::string> csv_topics;
  auto* mcap_cmd = app.add_subcommand("mcap", "inspect MCAP recordings");
  mcap_cmd->require_subcommand(1);
  auto* mcap_info = mcap_cmd->add_subcommand("info", "topics, counts, time range, metadata; exit 3 if cut short, 1 damaged");
  mcap_info->add_option("FILE", mcap_file, "MCAP file")->required();
  auto* exp = app.add_subcommand("export", "export an MCAP recording to CSV (one file per topic); exit 3 if cut short");
  exp->add_option("FILE", mcap_file, "MCAP file")->required();
  exp->add_option("--csv", csv_dir, "output directory")->required();
  exp->add_option("--topic", csv_topics, "only these topics (repeatable)");
  auto* rep = app.add_subcommand("report", "self-contained HTML page with SVG plots of a recording");
  rep->add_option("FILE", mcap_file, "MCAP file")->required();
  rep->add_option("-o,--output", report_out, "HTML file to write")->required();

  std::string schedule_file;
  auto* sched = app.add_subcommand("schedule", "print the derived schedule of a scenario (in-process declarations)");
  sched->add_option("scenario", schedule_file)->required();

  std::string fed_kind;
  auto* fed = app.add_subcommand("federate", "run one federate core of this binary (any registered kind)");
  fed->allow_extras();
  std::vector<CLI::App*> external_apps;
  for (const auto& c : external) {
    auto* sub = app.add_subcommand(c.name, c.description);
    sub->prefix_command();  // every argument (--help too) goes to the command's own parser
    sub->set_help_flag();
    external_apps.push_back(sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (seed >= 0) ro.seed = static_cast<std::uint64_t>(seed);
    if (domain >= 0) ro.domain = domain;
    if (*run) return RunCommand(registry, ro);
    if (*replay) {
      replay_ro.scenario = DeriveReplayScenario(registry, replay_file, SplitNames(replay_names), replay_topics);
      if (domain >= 0) replay_ro.domain = domain;
      return RunCommand(registry, replay_ro);
    }
    if (*mcap_cmd) return McapInfoCommand(mcap_file);
    if (*exp) return ExportCommand(mcap_file, csv_dir, csv_topics);
    if (*rep) return ReportCommand(mcap_file, report_out);
    if (*sched) {
      Scenario sc = LoadScenario(schedule_file);
      std::vector<std::unique_ptr<FederateInstance>> keep;
      std::vector<clock::FederateDecl> decls;
      for (const auto& f : sc.federates) {
        keep.push_back(std::make_unique<FederateInstance>(sc, f, registry));
        decls.push_back(keep.back()->Declaration());
      }
      std::printf("%s", clock::Schedule::Derive(decls, sc.duration).Describe().c_str());
      return 0;
    }
    // A subcommand that parses its own arguments: argv[0] is `self`, then what CLI11 left.
    auto forward = [](CLI::App& sub, std::string self, const std::function<int(int, char**)>& main) {
      std::vector<std::string> rest = sub.remaining();
      std::vector<char*> args = {self.data()};
      for (auto& r : rest) args.push_back(r.data());
      return main(static_cast<int>(args.size()), args.data());
    };
    if (*fed) return forward(*fed, argv[0], [&](int n, char** a) { return FederateMain(registry, n, a); });
    for (std::size_t i = 0; i < external.size(); ++i)
      if (*external_apps[i]) return forward(*external_apps[i], "avfed " + external[i].name, external[i].main);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "avfed: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace avfed::fedkit
