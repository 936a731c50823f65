#include "run_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <sstream>
#include <thread>

#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/iceoryx.hpp"
#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/fedkit/realtime.hpp"
#include "avfed/fedkit/rendezvous.hpp"
#include "avfed/fedkit/security.hpp"
#include "avfed/base/random.hpp"
#include "avfed/recorder/recording_scenario.hpp"
#include "avfed/replayer/replay_scenario.hpp"
#include "processes.hpp"

namespace avfed::cli {

using fedkit::FederateSpec;
using fedkit::Scenario;
using fedkit::ScenarioError;

namespace {

std::string NewRunId() {
  // Only an identifier (a DDS partition name): it keeps concurrent runs apart and never enters
  // any computation, so it may come from the system's entropy.
  std::random_device rd;
  std::uint64_t v = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(getpid());
  return "r" + fedkit::Hex(v).substr(0, 12);
}

std::filesystem::path SelfPath() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this program's path (/proc/self/exe): " + ec.message());
  return p;
}

void AddExecutionOptions(CLI::App* cmd, RunOptions& o) {
  cmd->add_option("--executive", o.executive, "federated (processes over DDS) or inprocess (the reference)")
      ->check(CLI::IsMember({"federated", "inprocess"}))
      ->capture_default_str();
  cmd->add_option("--dds", o.dds, "DDS implementation of the federates (mixed: alternating, on the wire together)")
      ->check(CLI::IsMember({"cyclone", "fastdds", "mixed"}))
      ->capture_default_str();
  cmd->add_option("--run-id", o.run_id, "run id shared by all hosts of one run (default: a fresh one)");
  cmd->add_option("--domain", o.domain, "DDS domain id (default: [run] domain)");
  cmd->add_option("--realtime", o.realtime, "pace logical time to the wall clock by this factor (0 = batch)")
      ->capture_default_str();
  cmd->add_flag("--no-shm", o.no_shm,
                "UDP even between federates on this host (default: shared memory, [run] shared_memory)");
  cmd->add_option("--record", o.record, "record every topic to this MCAP file (adds a recorder federate)");
  cmd->add_option("--idle-poll", o.idle_poll,
                  "when idle CPUs poll instead of halting while the run lasts (default: [run] idle_poll = batch)")
      ->check(CLI::IsMember({"batch", "always", "never"}));
}

}  // namespace

std::vector<std::string> SplitNames(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

void AddRunCommand(CLI::App& app, RunOptions& o) {
  auto* run = app.add_subcommand("run", "run a scenario (master + federates on this host, or in-process)");
  run->add_option("scenario", o.scenario, "scenario TOML file")->required();
  AddExecutionOptions(run, o);
  run->add_option("--host", o.host,
                  "this machine's name in [hosts]: start its federates (and the master if it is the master's "
                  "host), DDS on its address, the run id from the master");
  run->add_option("--hosts", o.hosts, "hosts file ([hosts.NAME], master, [placement]) instead of the scenario's");
  run->add_option("--only", o.only, "comma-separated federates to start here (the rest run elsewhere)");
  run->add_flag("--no-master", o.no_master, "start federates only; the master runs on another host");
  run->add_flag("--master-only", o.master_only, "start only the master; every federate runs elsewhere");
  run->add_option("--seed", o.seed, "run seed (default: [run] seed)");
  run->add_option("--interface", o.interface_address, "this host's address for DDS traffic (default: loopback)");
  run->add_option("--units", o.units, "printout units of printer federates: si or us (feet, degrees)")
      ->check(CLI::IsMember({"si", "us"}));
  run->add_flag("-v,--verbose", o.verbose, "print joins and the schedule");
  // Test-only perturbations of the start (hidden from --help).
  run->add_flag("--shuffle", o.shuffle, "start federates in a shuffled order")->group("");
  run->add_option("--shuffle-seed", o.shuffle_seed, "seed of the start-order shuffle and delays")->group("");
  run->add_option("--max-start-delay", o.max_start_delay_s, "random delay before each federate start, seconds")
      ->group("");
}

void AddReplayCommand(CLI::App& app, ReplayOptions& o) {
  auto* replay =
      app.add_subcommand("replay", "rerun a recorded scenario with some federates replayed from the recording");
  replay->add_option("FILE", o.file, "MCAP file written by --record")->required();
  auto* feds =
      replay->add_option("--federates", o.federates, "comma-separated federates to replay (the others run live)");
  auto* tops =
      replay
          ->add_option(
              "--topics", o.topics,
              "replay the federates that published these topics (fnmatch patterns, comma-separated or repeated)")
          ->delimiter(',')
          ->allow_extra_args(false);
  replay->callback([feds, tops] {
    if (feds->count() == 0 && tops->count() == 0) throw CLI::RequiredError("--federates or --topics");
  });
  AddExecutionOptions(replay, o.run);
}

int ReplayCommand(ReplayOptions o) {
  // The original kinds must be known: the replayers take the originals' places in the schedule.
  o.run.scenario = replayer::WriteReplayScenario(fedkit::Registry::Global(), o.file, SplitNames(o.federates), o.topics);
  return RunCommand(o.run);
}

int RunCommand(RunOptions o) {
  if (!o.record.empty()) o.scenario = recorder::WriteRecordingScenario(o.scenario, o.record);
  Scenario sc = fedkit::LoadScenario(o.scenario, o.hosts);
  fedkit::LoadPlugins(sc.plugins);
  sc.print_units = o.units;
  if (o.realtime <= 0) o.realtime = sc.realtime.scale;  // [realtime] scale unless the command line says
  sc.realtime_factor = o.realtime;
  if (o.seed >= 0) sc.seed = static_cast<std::uint64_t>(o.seed);
  if (o.domain >= 0) sc.domain = o.domain;
  const fedkit::Registry& registry = fedkit::Registry::Global();
  if (o.executive == "inprocess") {
    if (!o.only.empty() || o.no_master || o.master_only)
      throw std::runtime_error("--only, --no-master and --master-only need the federated executive");
    const fedkit::RunSummary s = fedkit::RunInProcess(sc, registry);
    fedkit::PrintSummary(s, "inprocess");
    return s.ok ? 0 : 1;
  }
  bool announce = false;
  if (!o.host.empty()) {
    // Everything per-host comes from [hosts]: which federates, the master or not, the address,
    // the vendor, and the run id (announced by the master's host, awaited by the others).
    if (sc.hosts.empty()) throw ScenarioError(sc.file + ": --host needs [hosts] in the scenario (or [run] hosts = FILE)");
    const fedkit::HostSpec* h = sc.FindHost(o.host);
    if (!h) {
      std::string names;
      for (const auto& x : sc.hosts) names += (names.empty() ? "" : ", ") + x.name;
      throw ScenarioError(sc.hosts_file + ": --host '" + o.host + "' is not in [hosts] (" + names + ")");
    }
    if (!o.only.empty() || o.no_master || o.master_only || !o.interface_address.empty() || !o.run_id.empty())
      throw std::runtime_error("--host takes --only, --no-master, --master-only, --interface and --run-id from [hosts]: "
                               "give none of them");
    for (const auto& f : sc.federates)
      if (f.host == o.host && !f.rate.IsZero()) o.only += (o.only.empty() ? "" : ",") + f.name;
    const bool master_here = sc.master_host == o.host;
    if (o.only.empty() && !master_here)
      throw ScenarioError(sc.hosts_file + ": host '" + o.host + "' runs neither a federate nor the master");
    o.master_only = master_here && o.only.empty();
    o.no_master = !master_here;
    o.interface_address = h->address;
    if (!h->dds.empty()) o.dds = h->dds;
    if (master_here) {
      o.run_id = NewRunId();
      announce = true;
    } else {
      fedkit::ParticipantConfig pc;
      pc.vendor = o.dds == "fastdds" ? "fastdds" : "cyclone";
      pc.domain = sc.domain;
      pc.peers = sc.peers;
      pc.interface_address = h->address;
      if (!sc.security_directory.empty()) {
        pc.security = fedkit::SecurityFilesOf(sc.security_directory, fedkit::HostIdentity(o.host), pc.vendor);
        fedkit::CheckSecurityFiles(pc.security);
      }
      o.run_id = fedkit::AwaitRunId(sc, pc, o.host, sc.join_timeout_s);
      log::Info("avfed", "host '" + o.host + "': joining run " + o.run_id + " of the master on host '" +
                             sc.master_host + "'");
    }
  }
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
  const auto self = SelfPath();

  std::vector<const FederateSpec*> to_start;
  for (const auto& f : sc.federates)
    if (!o.master_only && !f.rate.IsZero() &&
        (only.empty() || std::find(only.begin(), only.end(), f.name) != only.end()))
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

  if (!sc.security_directory.empty()) {
    // Every artefact this host's participants will use, checked before any process starts: a bad
    // or missing file ends the run at once, naming it (each process checks its own again).
    if (!o.no_master)
      fedkit::CheckSecurityFiles(fedkit::SecurityFilesOf(sc.security_directory, fedkit::MasterIdentity(),
                                                         o.dds == "fastdds" ? "fastdds" : "cyclone"));
    for (std::size_t k = 0; k < to_start.size(); ++k)
      fedkit::CheckSecurityFiles(
          fedkit::SecurityFilesOf(sc.security_directory, fedkit::FederateIdentity(to_start[k]->name), vendor_of(k)));
  }

  // Cyclone's shared memory needs this host's RouDi (iceoryx): started unless one answers, and
  // stopped when the last run that uses it ends.
  std::unique_ptr<fedkit::iceoryx::RoudiLease> roudi;
  if (o.dds != "fastdds" && sc.UsesSharedMemory(o.no_shm) && !to_start.empty())
    roudi = fedkit::iceoryx::RoudiLease::Acquire();

  // Idle CPUs poll rather than halt while the run lasts, so that a federate woken on one runs at
  // once: held from before the first federate starts until after the last has been reaped.
  if (const auto named = fedkit::IdlePollNamed(o.idle_poll)) sc.idle_poll = *named;  // CLI11 checked the name
  std::unique_ptr<fedkit::IdlePollRequest> idle_poll;
  std::string idle_state = "the kernel's default ([run] idle_poll)";
  if (sc.idle_poll == fedkit::IdlePoll::kAlways || (sc.idle_poll == fedkit::IdlePoll::kBatch && o.realtime <= 0)) {
    std::string why;
    idle_poll = fedkit::IdlePollRequest::Acquire(why);
    idle_state = idle_poll ? "polling while the run lasts (/dev/cpu_dma_latency 0)" : "the kernel's default (" + why + ")";
  }

  ChildProcesses children;
  for (std::size_t k : order) {
    const FederateSpec& f = *to_start[k];
    // A federate runs as `avfed federate` (any kind of the loaded plugins) unless the scenario
    // names a program of its own (beside bin/avfed, or an absolute path) with the same options.
    std::vector<std::string> args;
    if (f.program.empty()) {
      args = {self.string(), "federate"};
    } else {
      std::filesystem::path prog = f.program;
      if (prog.is_relative()) prog = self.parent_path() / prog;
      if (!std::filesystem::exists(prog))
        throw ScenarioError(sc.file + ": federate '" + f.name + "': program " + prog.string() + " not found");
      args = {prog.string()};
    }
    args.insert(args.end(), {"--scenario", sc.file, "--name", f.name, "--run-id", run_id, "--dds", vendor_of(k),
                             "--domain", std::to_string(sc.domain), "--seed", std::to_string(sc.seed)});
    if (!o.interface_address.empty()) args.insert(args.end(), {"--interface", o.interface_address});
    if (!o.hosts.empty()) args.insert(args.end(), {"--hosts", std::filesystem::absolute(o.hosts).string()});
    if (o.realtime > 0) args.insert(args.end(), {"--realtime", std::to_string(o.realtime)});
    if (!o.units.empty()) args.insert(args.end(), {"--units", o.units});
    if (o.no_shm) args.push_back("--no-shm");
    args.insert(args.end(), {"--log-level", log::LevelName(log::GetLevel())});
    if (o.max_start_delay_s > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(o.max_start_delay_s * perturb.Uniform(draw++)));
    children.Start(f.name, args);
  }
  int rc = 0;
  if (o.no_master) {
    // The federates end by themselves: each waits for the master at most its join and liveness
    // timeouts, and ends with the run.
    children.ReapAll(1e9);
  } else {
    fedkit::MasterOptions mo;
    mo.run_id = run_id;
    mo.vendor = o.dds == "fastdds" ? "fastdds" : "cyclone";
    mo.realtime_factor = o.realtime;
    mo.interface_address = o.interface_address;
    mo.announce = announce;
    mo.no_shared_memory = o.no_shm;
    mo.status_line = o.realtime > 0 && isatty(STDOUT_FILENO);
    mo.external_failure = [&children] { return children.PollFailure(); };
    const fedkit::RunSummary s = fedkit::RunMaster(sc, mo, [&](const fedkit::RunSummary& summary) {
      std::printf("run id: %s\ndds: %s\ncpu idle: %s\n", run_id.c_str(), o.dds.c_str(), idle_state.c_str());
      fedkit::PrintSummary(summary, "federated");
    });
    rc = s.ok ? 0 : 1;
    children.ReapAll(s.ok ? 10.0 : 3.0);
  }
  for (const auto& failure : children.Failures()) {
    if (rc == 0) log::Error("avfed", failure);
    rc = 1;
  }
  // A Fast DDS federate that was killed leaves its shared-memory segment behind: reclaim it.
  if (rc != 0 && o.dds != "cyclone" && sc.UsesSharedMemory(o.no_shm)) fedkit::ReclaimFastddsSharedMemory();
  return rc;
}

}  // namespace avfed::cli
