// Scenario files (TOML). Every error names the file, the line and the key.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "avfed/clock/rational.hpp"

#include <toml++/toml.h>

namespace avfed::fedkit {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A typed, key-checked view of one TOML table. Keys a core never reads are reported as unknown
// (a misspelt sigma must not silently become the default).
class Config {
 public:
  Config(std::string file, std::string path, std::shared_ptr<const toml::table> root, const toml::table* table);

  double Number(const std::string& key, std::optional<double> fallback = std::nullopt) const;
  std::int64_t Integer(const std::string& key, std::optional<std::int64_t> fallback = std::nullopt) const;
  bool Bool(const std::string& key, std::optional<bool> fallback = std::nullopt) const;
  std::string String(const std::string& key, std::optional<std::string> fallback = std::nullopt) const;
  std::vector<double> Numbers(const std::string& key, std::optional<std::vector<double>> fallback = std::nullopt) const;
  std::vector<std::string> Strings(const std::string& key,
                                   std::optional<std::vector<std::string>> fallback = std::nullopt) const;
  std::vector<bool> Bools(const std::string& key, std::optional<std::vector<bool>> fallback = std::nullopt) const;
  // An array of arrays of numbers (a table's rows); rows may differ in length.
  std::vector<std::vector<double>> NumberRows(const std::string& key) const;
  // Numbers nested as deep as `shape` has entries, shape[d] at depth d (a table over several
  // axes), flattened with the last index fastest; a wrong length or element names its index.
  std::vector<double> NestedNumbers(const std::string& key, const std::vector<std::size_t>& shape) const;
  clock::Rational Exact(const std::string& key, std::optional<clock::Rational> fallback = std::nullopt) const;
  bool Has(const std::string& key) const;
  bool IsArray(const std::string& key) const;  // present and an array (for "a number or an array" keys)
  bool IsTable(const std::string& key) const;
  bool IsString(const std::string& key) const;  // present and a string (for "true, false or a word" keys)
  std::vector<std::string> Keys() const;                            // the table's keys, sorted (claims none)
  void Claim(const std::string& key) const { used_->insert(key); }  // read by someone else
  // The whole table, for a model's own loader that checks its keys itself (every key is claimed).
  const toml::table& Raw() const;
  // A path relative to the scenario file's directory (absolute paths pass through).
  std::string Path(const std::string& key, std::optional<std::string> fallback = std::nullopt) const;
  // `path` relative to the directory of this view's file (absolute and empty paths pass through).
  std::string Resolve(const std::string& path) const;
  Config Table(const std::string& key) const;                // an empty view when absent
  std::vector<Config> Tables(const std::string& key) const;  // array of tables

  // Throws ScenarioError for every key that exists but was never read.
  void RejectUnknownKeys() const;
  // "file:line:col: key 'a.b.c'" prefix for errors about this table or one of its keys.
  std::string Where(const std::string& key = "") const;
  // Just the "file:line:col" of a key (of the table itself when absent or empty).
  std::string Location(const std::string& key = "") const;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  const toml::node* Find(const std::string& key) const;
  // The node of `key`, marked as read; nullptr when absent and a fallback exists (absent without
  // one is an error saying what the key must be).
  const toml::node* Require(const std::string& key, bool has_fallback, const char* what) const;
  std::string file_;
  std::string path_;
  std::shared_ptr<const toml::table> root_;
  const toml::table* table_;
  std::shared_ptr<std::set<std::string>> used_;
  std::shared_ptr<std::vector<Config>> children_;
};

struct FederateSpec {
  std::string name;
  std::string kind;     // which core (registry key)
  std::string program;  // executable beside bin/avfed; empty: the one that hosts the kind
  clock::Rational rate;
  std::string host;  // [hosts] name: where `avfed run --host NAME` starts it
  std::shared_ptr<Config> config;
  // step_budget_ms: the longest one Step may compute before the step watchdog ends the run
  // (docs/time-protocol.md, "Failure handling"); a core that waits for equipment in its step adds
  // that wait (Context::AllowStepWait).
  double step_budget_s = kDefaultStepBudgetS;
  static constexpr double kDefaultStepBudgetS = 1.0;
};

// One machine of a multi-host run ([hosts.NAME] in the scenario or in its hosts file).
struct HostSpec {
  std::string name;
  std::string address;  // its DDS interface address; every host's address is a unicast peer
  std::string dds;      // "cyclone" | "fastdds" | "" (the command line's --dds)
};

// [realtime]: how a real-time run (`avfed run --realtime F`) treats time (docs/realtime.md).
enum class OverrunPolicy { kContinue, kSkip, kAbort };
struct RealtimeSettings {
  double scale = 0;  // the real-time factor when the command line gives none (0: batch)
  // A frame whose outputs are not in by the next release of their consumers: `continue` (late but
  // in order), `skip` (the federate drops its frames that are already overdue, republishing its
  // last outputs under their stamps), `abort` (stop, naming the federate and the instant).
  OverrunPolicy overrun = OverrunPolicy::kContinue;
  int priority = 0;          // SCHED_FIFO priority of the master's and federates' stepping threads (0: off)
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) in every process
};
const char* OverrunPolicyName(OverrunPolicy p);

enum class CallbackStepping { kNever, kShared, kAlways };
// [run] idle_poll: when `avfed run` holds a request for zero CPU wake-up latency while the run
// lasts (fedkit::IdlePollRequest): in batch runs only (the default), also when paced, or never.
enum class IdlePoll { kBatch, kAlways, kNever };
// "batch", "always", "never" (the values of [run] idle_poll and `avfed run --idle-poll`).
std::optional<IdlePoll> IdlePollNamed(const std::string& name);

struct Scenario {
  std::string file;
  std::string name;
  clock::Rational duration;
  std::uint64_t seed = 1;
  int domain = 42;
  clock::Rational lookahead{1, 4};  // seconds of logical time granted at once in batch mode
  // Seconds of logical time a sink may lag in this run: protocol::SinkLagSeconds of the highest
  // rate of an active federate and the lookahead. One definition for the master (the grants) and
  // every federate (its writers' depth), which must agree.
  double SinkLagSeconds() const;
  double join_timeout_s = 30;
  double step_timeout_s = 30;       // no federate advanced for this long: abort
  double liveness_timeout_s = 1.0;  // no heartbeat for this long: the peer is gone
  // [run] callback_stepping (docs/time-protocol.md, "Where a federate computes"): whether the
  // middleware callback that delivers a federate's last input computes and publishes the instant
  // itself, instead of waking the federate's own thread. kShared ("auto", the default): only on a
  // thread that handles no acknowledgments a write could wait for (Cyclone's shared-memory
  // delivery); kAlways (true): on any delivering thread; kNever (false).
  CallbackStepping callback_stepping = CallbackStepping::kShared;
  // [run] shared_memory (default true): same-host federates of one vendor exchange data through
  // shared memory in a loopback-only run (no [network] peers). `avfed run --no-shm` turns it off.
  bool shared_memory = true;
  IdlePoll idle_poll = IdlePoll::kBatch;  // [run] idle_poll = "batch" | "always" | "never"
  std::vector<std::string> plugins;  // [run] plugins: federate plugin files, resolved against the file's directory
  std::vector<std::string> peers;    // empty: loopback only
  std::string interface_address;     // empty: loopback
  RealtimeSettings realtime;
  // [security] directory: the artefacts `avfed security init` wrote (absolute; empty: no DDS
  // Security). Every participant of the run then authenticates, is access-controlled and encrypts.
  std::string security_directory;
  std::vector<FederateSpec> federates;
  // Multi-host runs: the hosts (from [hosts] or the file [run] hosts names) and the one that runs
  // the master. With hosts, every active federate names its host and `peers` lists every address.
  std::vector<HostSpec> hosts;
  std::string master_host;
  std::string hosts_file;  // the file the hosts came from (the scenario itself when inline)
  // Whether participants use shared memory: on, not turned off on the command line, and every
  // process on this host (several hosts need UDP; shared memory between some of them is not tried).
  // Never with DDS Security: Fast DDS 2.9.1's shared-memory transport left pairs of secured
  // participants unmatched in about a third of the runs (docs/security.md).
  bool UsesSharedMemory(bool turned_off) const {
    return shared_memory && !turned_off && peers.empty() && security_directory.empty();
  }
  std::uint64_t hash = 0;  // of the file's bytes: every process must load the same file
  std::shared_ptr<const toml::table> root;
  // Run-time settings given on the command line (`avfed run --realtime F --units us`), handed to
  // every federate process by its own command line. They never change what is computed: the
  // real-time factor paces the master and lets devices (a joystick) be read; the units change
  // what printer federates print.
  double realtime_factor = 0;  // 0: batch
  std::string print_units;     // "" (each printer's own `units`), "si" or "us"

  const FederateSpec* Find(const std::string& name) const;
  const HostSpec* FindHost(const std::string& name) const;
};

// hosts_file (avfed run --hosts): the hosts of a multi-host run from this file instead of the
// scenario's [hosts] or [run] hosts (same format: [hosts.NAME], master, [placement]).
Scenario LoadScenario(const std::string& file, const std::string& hosts_file = "");
// A TOML data file (a model's parameters, a table) read as one key-checked Config: the same reader
// and the same file:line:col errors as the scenario. The returned view owns the parsed document.
Config LoadConfigFile(const std::string& file);
// The same for TOML text already in memory (`file_name` names it in errors).
Config ParseConfigText(const std::string& text, const std::string& file_name);
Scenario ParseScenario(const std::string& text, const std::string& file_name, const std::string& hosts_file = "");

}  // namespace avfed::fedkit
