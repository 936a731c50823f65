#include "avfed/fedkit/scenario.hpp"
#include "avfed/fedkit/protocol.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <xxhash.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

namespace avfed::fedkit {

namespace {

std::string Loc(const std::string& file, const toml::source_region& r) {
  if (!r.begin) return file;
  return file + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

// TOML text parsed, a syntax error named by file:line:col.
std::shared_ptr<const toml::table> ParseToml(const std::string& text, const std::string& file) {
  try {
    return std::make_shared<const toml::table>(toml::parse(text, file));
  } catch (const toml::parse_error& e) {
    throw ScenarioError(Loc(file, e.source()) + ": " + std::string(e.description()));
  }
}

std::string ReadWholeFile(const std::string& file, const char* what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file + ": cannot open the " + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

Config::Config(std::string file, std::string path, std::shared_ptr<const toml::table> root, const toml::table* table)
    : file_(std::move(file)),
      path_(std::move(path)),
      root_(std::move(root)),
      table_(table),
      used_(std::make_shared<std::set<std::string>>()),
      children_(std::make_shared<std::vector<Config>>()) {}

std::string Config::Location(const std::string& key) const {
  const toml::node* n = key.empty() ? table_ : Find(key);
  return n ? Loc(file_, n->source()) : (table_ ? Loc(file_, table_->source()) : file_);
}

std::string Config::Where(const std::string& key) const {
  const std::string full = path_.empty() ? key : (key.empty() ? path_ : path_ + "." + key);
  return Location(key) + ": key '" + full + "'";
}

void Config::Fail(const std::string& key, const std::string& what) const {
  throw ScenarioError(Where(key) + ": " + what);
}

const toml::node* Config::Find(const std::string& key) const {
  if (!table_) return nullptr;
  return table_->get(key);
}

bool Config::Has(const std::string& key) const { return Find(key) != nullptr; }

bool Config::IsString(const std::string& key) const {
  const toml::node* n = Find(key);
  return n && n->is_string();
}

bool Config::IsArray(const std::string& key) const {
  const toml::node* n = Find(key);
  return n && n->is_array();
}

bool Config::IsTable(const std::string& key) const {
  const toml::node* n = Find(key);
  return n && n->is_table();
}

std::vector<std::string> Config::Keys() const {
  std::vector<std::string> out;
  if (table_)
    for (const auto& [k, v] : *table_) out.emplace_back(k.str());
  return out;
}

const toml::node* Config::Require(const std::string& key, bool has_fallback, const char* what) const {
  used_->insert(key);
  const toml::node* n = Find(key);
  if (!n && !has_fallback) Fail(key, std::string("is required (") + what + ")");
  return n;
}

namespace {

// The elements of the array at `n`, each converted by `element` (which gives nullopt for a wrong
// element type): the shared body of the array getters.
template <class T, class Element>
std::vector<T> ArrayOf(const Config& c, const toml::node* n, const std::string& key, const char* what,
                       Element element) {
  const toml::array* a = n->as_array();
  if (!a) c.Fail(key, std::string("must be an array of ") + what);
  std::vector<T> out;
  for (const auto& e : *a) {
    std::optional<T> v = element(e);
    if (!v) c.Fail(key, std::string("must contain only ") + what);
    out.push_back(*v);
  }
  return out;
}

}  // namespace

double Config::Number(const std::string& key, std::optional<double> fallback) const {
  const toml::node* n = Require(key, fallback.has_value(), "a number");
  if (!n) return *fallback;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) return *v;
  Fail(key, "must be a number");
}

std::int64_t Config::Integer(const std::string& key, std::optional<std::int64_t> fallback) const {
  const toml::node* n = Require(key, fallback.has_value(), "an integer");
  if (!n) return *fallback;
  if (n->is_integer()) return *n->value<std::int64_t>();
  Fail(key, "must be an integer");
}

bool Config::Bool(const std::string& key, std::optional<bool> fallback) const {
  const toml::node* n = Require(key, fallback.has_value(), "true or false");
  if (!n) return *fallback;
  if (n->is_boolean()) return *n->value<bool>();
  Fail(key, "must be true or false");
}

std::string Config::String(const std::string& key, std::optional<std::string> fallback) const {
  const toml::node* n = Require(key, fallback.has_value(), "a string");
  if (!n) return *fallback;
  if (n->is_string()) return *n->value<std::string>();
  Fail(key, "must be a string");
}

std::vector<double> Config::Numbers(const std::string& key, std::optional<std::vector<double>> fallback) const {
  const toml::node* n = Require(key, fallback.has_value(), "an array of numbers");
  if (!n) return *fallback;
  return ArrayOf<double>(*this, n, key, "numbers", [](const toml::node& e) { return e.value<double>(); });
}

std::vector<std::string> Config::Strings(const std::string& key,
                                         std::optional<std::vector<std::string>> fallback) const {
  const toml::node* n = Require(key, fallback.has_value(), "an array of strings");
  if (!n) return *fallback;
  return ArrayOf<std::string>(*this, n, key, "strings", [](const toml::node& e) { return e.value<std::string>(); });
}

std::vector<bool> Config::Bools(const std::string& key, std::optional<std::vector<bool>> fallback) const {
  const toml::node* n = Require(key, fallback.has_value(), "an array of true or false");
  if (!n) return *fallback;
  return ArrayOf<bool>(*this, n, key, "true or false",
                       [](const toml::node& e) { return e.is_boolean() ? e.value<bool>() : std::nullopt; });
}

std::vector<std::vector<double>> Config::NumberRows(const std::string& key) const {
  used_->insert(key);
  const toml::node* n = Find(key);
  if (!n) Fail(key, "is required (an array of arrays of numbers)");
  const toml::array* a = n->as_array();
  if (!a) Fail(key, "must be an array of arrays of numbers");
  std::vector<std::vector<double>> rows;
  for (const auto& r : *a) {
    const toml::array* ra = r.as_array();
    if (!ra) Fail(key, "must be an array of arrays of numbers");
    std::vector<double> row;
    for (const auto& e : *ra) {
      if (!(e.is_floating_point() || e.is_integer())) Fail(key, "must contain only numbers");
      row.push_back(*e.value<double>());
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

clock::Rational Config::Exact(const std::string& key, std::optional<clock::Rational> fallback) const {
  const toml::node* n = Require(key, fallback.has_value(), "a number such as 32, 0.1 or \"1/3\"");
  if (!n) return *fallback;
  try {
    if (n->is_integer()) return clock::Rational::Make(*n->value<std::int64_t>(), 1);
    if (n->is_floating_point()) return clock::Rational::FromDouble(*n->value<double>());
    if (n->is_string()) return clock::Rational::Parse(*n->value<std::string>());
  } catch (const std::exception& e) {
    Fail(key, std::string("is not an exact number: ") + e.what());
  }
  Fail(key, "must be a number such as 32, 0.1 or \"1/3\"");
}

std::vector<double> Config::NestedNumbers(const std::string& key, const std::vector<std::size_t>& shape) const {
  const toml::node* n = Require(key, false, "nested arrays of numbers");
  std::vector<double> out;
  // Depth-first over the nesting; `at` is the index path so far, for the message.
  auto walk = [&](auto& self, const toml::node& node, std::size_t depth, const std::string& at) -> void {
    if (depth == shape.size()) {
      auto v = node.value<double>();
      if (!v || !(node.is_floating_point() || node.is_integer())) Fail(key, at + ": must be a number");
      out.push_back(*v);
      return;
    }
    const toml::array* a = node.as_array();
    if (!a)
      Fail(key, (at.empty() ? std::string() : at + ": ") + "must be an array nested " +
                    std::to_string(shape.size() - depth) + " deep");
    if (a->size() != shape[depth])
      Fail(key, (at.empty() ? std::string() : at + ": ") + std::to_string(a->size()) + " entries where axis " +
                    std::to_string(depth + 1) + " has " + std::to_string(shape[depth]) + " points");
    for (std::size_t i = 0; i < a->size(); ++i) self(self, *a->get(i), depth + 1, at + "[" + std::to_string(i) + "]");
  };
  walk(walk, *n, 0, "");
  return out;
}

const toml::table& Config::Raw() const {
  static const toml::table empty;
  if (!table_) return empty;
  for (const auto& [k, v] : *table_) used_->insert(std::string(k.str()));
  return *table_;
}

std::string Config::Path(const std::string& key, std::optional<std::string> fallback) const {
  return Resolve(String(key, std::move(fallback)));
}

std::string Config::Resolve(const std::string& p) const {
  if (p.empty() || p.front() == '/') return p;
  const auto slash = file_.rfind('/');
  return slash == std::string::npos ? p : file_.substr(0, slash + 1) + p;
}

Config Config::Table(const std::string& key) const {
  used_->insert(key);
  const toml::node* n = Find(key);
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  if (n && !n->is_table()) Fail(key, "must be a table");
  Config c(file_, child_path, root_, n ? n->as_table() : nullptr);
  children_->push_back(c);
  return c;
}

std::vector<Config> Config::Tables(const std::string& key) const {
  used_->insert(key);
  const toml::node* n = Find(key);
  std::vector<Config> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) Fail(key, "must be an array of tables ([[" + key + "]])");
  int i = 0;
  for (const auto& e : *a) {
    if (!e.is_table()) Fail(key, "must contain only tables");
    Config c(file_, (path_.empty() ? key : path_ + "." + key) + "[" + std::to_string(i++) + "]", root_, e.as_table());
    children_->push_back(c);
    out.push_back(c);
  }
  return out;
}

void Config::RejectUnknownKeys() const {
  if (table_) {
    for (const auto& [k, v] : *table_) {
      const std::string key(k.str());
      if (!used_->count(key)) Fail(key, "is not a known setting here (misspelt?)");
    }
  }
  for (const auto& c : *children_) c.RejectUnknownKeys();
}

const FederateSpec* Scenario::Find(const std::string& n) const {
  for (const auto& f : federates)
    if (f.name == n) return &f;
  return nullptr;
}

double Scenario::SinkLagSeconds() const {
  double fastest = 0;
  for (const auto& f : federates) fastest = std::max(fastest, f.rate.ToDouble());
  return protocol::SinkLagSeconds(fastest, lookahead.ToDouble());
}

namespace {

// [hosts.NAME] { address, dds } and the master's host, inline ([run] master_host) or in the file
// [run] hosts names (its own [hosts.NAME], `master`, and [placement] FEDERATE = "HOST" overriding the
// federates' `host`). With hosts, the unicast peers are every host's address.
std::string ResolveIPv4(const std::string& name, const Config& where) {
  in_addr numeric{};
  if (inet_pton(AF_INET, name.c_str(), &numeric) == 1) return name;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(name.c_str(), nullptr, &hints, &found);
  if (rc != 0 || !found) where.Fail("address", "cannot resolve '" + name + "': " + gai_strerror(rc));
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
  freeaddrinfo(found);
  return text;
}

void ReadHosts(Scenario& s, const Config& top, const Config& run, const std::string& hosts_override) {
  const bool inline_hosts = top.Has("hosts");
  if (run.Has("hosts") && inline_hosts) run.Fail("hosts", "give the hosts either in [hosts] or in a hosts file, not both");
  run.Claim("hosts");
  if (!hosts_override.empty() && inline_hosts)
    top.Fail("hosts", "--hosts " + hosts_override + " replaces the hosts: remove [hosts] from the scenario");
  std::optional<Config> file_view;
  Config hosts = top.Table("hosts");
  std::string master;
  std::map<std::string, std::string> placement;
  if (run.Has("hosts") || !hosts_override.empty()) {
    s.hosts_file = hosts_override.empty() ? run.Path("hosts") : hosts_override;
    try {
      file_view = LoadConfigFile(s.hosts_file);
    } catch (const ScenarioError& e) {
      run.Fail("hosts", e.what());
    }
    hosts = file_view->Table("hosts");
    if (!file_view->Has("hosts")) file_view->Fail("hosts", "a hosts file needs [hosts.NAME] tables");
    master = file_view->String("master");
    const Config place = file_view->Table("placement");
    for (const auto& fed : place.Keys()) {
      if (!s.Find(fed)) place.Fail(fed, "no federate '" + fed + "' in the scenario " + s.file);
      placement[fed] = place.String(fed);
    }
  } else if (inline_hosts) {
    s.hosts_file = s.file;
    master = run.String("master_host");
  } else {
    return;
  }
  const Config& where = file_view ? *file_view : top;
  for (const auto& name : hosts.Keys()) {
    if (!hosts.IsTable(name)) hosts.Fail(name, "must be a table { address = \"...\" }");
    const Config h = hosts.Table(name);
    HostSpec spec{name, h.String("address"), h.String("dds", "")};
    if (spec.address.empty()) h.Fail("address", "must not be empty");
    if (!spec.dds.empty() && spec.dds != "cyclone" && spec.dds != "fastdds")
      h.Fail("dds", "must be \"cyclone\" or \"fastdds\"");
    // A DNS name (a container's service name) is resolved once, here, so that every process of the
    // run and both vendors (Fast DDS locators take only numeric addresses) see the same address.
    spec.address = ResolveIPv4(spec.address, h);
    s.hosts.push_back(spec);
    if (std::find(s.peers.begin(), s.peers.end(), spec.address) == s.peers.end()) s.peers.push_back(spec.address);
  }
  if (s.hosts.empty()) where.Fail("hosts", "names no host");
  if (!s.FindHost(master))
    (file_view ? *file_view : run).Fail(file_view ? "master" : "master_host", "names no host of [hosts]: '" + master + "'");
  s.master_host = master;
  for (auto& f : s.federates) {
    if (auto p = placement.find(f.name); p != placement.end()) f.host = p->second;
    if (f.rate.IsZero()) continue;
    if (f.host.empty())
      throw ScenarioError(s.file + ": key 'federates." + f.name + ".host': every federate needs a host of [hosts] (" +
                          s.hosts_file + ")");
    if (!s.FindHost(f.host))
      throw ScenarioError(s.file + ": key 'federates." + f.name + ".host': no host '" + f.host + "' in [hosts] (" +
                          s.hosts_file + ")");
  }
  if (file_view) file_view->RejectUnknownKeys();
}

}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& file, const std::string& hosts_file) {
  Scenario s;
  s.file = file;
  s.hash = XXH3_64bits(text.data(), text.size());
  const auto root = ParseToml(text, file);
  s.root = root;
  Config top(file, "", root, root.get());
  const Config run = top.Table("run");
  if (!top.Has("run")) top.Fail("run", "a scenario needs a [run] table");
  s.name = run.String("name", "unnamed");
  s.duration = run.Exact("duration");
  if (s.duration.num < 0) run.Fail("duration", "must not be negative");
  s.seed = static_cast<std::uint64_t>(run.Integer("seed", 1));
  s.domain = static_cast<int>(run.Integer("domain", 42));
  if (s.domain < 0 || s.domain > 230) run.Fail("domain", "must be a DDS domain id from 0 to 230");
  s.lookahead = run.Exact("lookahead", clock::Rational{1, 4});
  if (s.lookahead.num <= 0) run.Fail("lookahead", "must be positive");
  for (auto [key, value, fallback] :
       {std::tuple{"join_timeout", &s.join_timeout_s, 30.0}, std::tuple{"step_timeout", &s.step_timeout_s, 30.0},
        std::tuple{"liveness_timeout", &s.liveness_timeout_s, 1.0}}) {
    *value = run.Number(key, fallback);
    if (*value <= 0) run.Fail(key, "must be positive");
  }
  if (run.IsString("callback_stepping")) {
    if (run.String("callback_stepping") != "auto") run.Fail("callback_stepping", "must be true, false or \"auto\"");
    s.callback_stepping = CallbackStepping::kShared;
  } else if (run.Has("callback_stepping")) {
    s.callback_stepping = run.Bool("callback_stepping") ? CallbackStepping::kAlways : CallbackStepping::kNever;
  }
  s.shared_memory = run.Bool("shared_memory", true);
  if (run.Has("idle_poll")) {
    const auto v = IdlePollNamed(run.String("idle_poll"));
    if (!v) run.Fail("idle_poll", "must be \"batch\", \"always\" or \"never\"");
    s.idle_poll = *v;
  }
  for (const auto& plugin : run.Strings("plugins", std::vector<std::string>{})) {
    if (plugin.empty()) run.Fail("plugins", "must not contain an empty path");
    s.plugins.push_back(run.Resolve(plugin));
  }

  const Config net = top.Table("network");
  net.Claim("peers");
  if (net.Has("peers")) {
    const toml::array* a = root->at_path("network.peers").as_array();
    if (!a) net.Fail("peers", "must be an array of addresses");
    for (const auto& e : *a) {
      if (!e.is_string()) net.Fail("peers", "must contain only address strings");
      s.peers.push_back(*e.value<std::string>());
    }
  }
  s.interface_address = net.String("interface", "");

  const Config rt = top.Table("realtime");
  s.realtime.scale = rt.Number("scale", 0.0);
  if (s.realtime.scale < 0) rt.Fail("scale", "must not be negative (0 = batch)");
  const std::string overrun = rt.String("overrun", "continue");
  if (overrun == "continue")
    s.realtime.overrun = OverrunPolicy::kContinue;
  else if (overrun == "skip")
    s.realtime.overrun = OverrunPolicy::kSkip;
  else if (overrun == "abort")
    s.realtime.overrun = OverrunPolicy::kAbort;
  else
    rt.Fail("overrun", "must be \"continue\", \"skip\" or \"abort\", not \"" + overrun + "\"");
  const std::int64_t priority = rt.Integer("priority", 0);
  if (priority < 0 || priority > 99) rt.Fail("priority", "must be a SCHED_FIFO priority from 1 to 99, or 0 (off)");
  s.realtime.priority = static_cast<int>(priority);
  s.realtime.lock_memory = rt.Bool("lock_memory", false);

  const Config sec = top.Table("security");
  if (top.Has("security")) {
    if (!top.IsTable("security")) top.Fail("security", "must be a table [security] with directory = \"...\"");
    const std::string dir = sec.String("directory");
    if (dir.empty()) sec.Fail("directory", "must name the directory `avfed security init` wrote");
    s.security_directory = std::filesystem::absolute(sec.Resolve(dir)).lexically_normal().string();
    // The paths go into Cyclone's configuration list (comma-separated, XML) and file:// URIs.
    if (s.security_directory.find_first_of(",<>&\"'") != std::string::npos)
      sec.Fail("directory", "must not contain any of , < > & \" '");
  }

  const Config feds = top.Table("federates");
  const toml::table* ft = root->get_as<toml::table>("federates");
  if (!ft || ft->empty()) top.Fail("federates", "a scenario needs at least one [federates.NAME] table");
  for (const auto& [k, v] : *ft) {
    const std::string name(k.str());
    if (!v.is_table()) feds.Fail(name, "must be a table [federates." + name + "]");
    const Config f = feds.Table(name);
    FederateSpec spec;
    spec.name = name;
    if (name.size() > 63) f.Fail("", "federate names are at most 63 characters");
    spec.kind = f.String("kind");
    spec.program = f.String("program", "");
    spec.rate = f.Exact("rate");
    if (spec.rate.num < 0) f.Fail("rate", "must not be negative (0 turns the federate off)");
    spec.host = f.String("host", "");
    const double budget_ms = f.Number("step_budget_ms", FederateSpec::kDefaultStepBudgetS * 1e3);
    // Up to a day: a budget is a bound on a step, and the watchdog still has to fire for a hung one.
    if (!(budget_ms > 0 && budget_ms <= 86'400'000))
      f.Fail("step_budget_ms", "must be a positive number of milliseconds, at most 86400000 (a day)");
    spec.step_budget_s = budget_ms / 1e3;
    // The config table belongs to the core, which checks its keys when it is constructed.
    f.Claim("config");
    const toml::node* cfg = v.as_table()->get("config");
    if (cfg && !cfg->is_table()) f.Fail("config", "must be a table");
    spec.config =
        std::make_shared<Config>(file, "federates." + name + ".config", root, cfg ? cfg->as_table() : nullptr);
    s.federates.push_back(std::move(spec));
  }
  if (!s.peers.empty() && (top.Has("hosts") || run.Has("hosts")))
    net.Fail("peers", "with [hosts] the peers are the hosts' addresses: remove [network] peers");
  ReadHosts(s, top, run, hosts_file);
  top.RejectUnknownKeys();
  return s;
}

const HostSpec* Scenario::FindHost(const std::string& host) const {
  for (const auto& h : hosts)
    if (h.name == host) return &h;
  return nullptr;
}

std::optional<IdlePoll> IdlePollNamed(const std::string& name) {
  if (name == "batch") return IdlePoll::kBatch;
  if (name == "always") return IdlePoll::kAlways;
  if (name == "never") return IdlePoll::kNever;
  return std::nullopt;
}

const char* OverrunPolicyName(OverrunPolicy p) {
  switch (p) {
    case OverrunPolicy::kContinue:
      return "continue";
    case OverrunPolicy::kSkip:
      return "skip";
    case OverrunPolicy::kAbort:
      return "abort";
  }
  return "?";
}

Scenario LoadScenario(const std::string& file, const std::string& hosts_file) {
  return ParseScenario(ReadWholeFile(file, "scenario file"), file, hosts_file);
}

Config LoadConfigFile(const std::string& file) { return ParseConfigText(ReadWholeFile(file, "file"), file); }

Config ParseConfigText(const std::string& text, const std::string& file) {
  const auto root = ParseToml(text, file);
  return Config(file, "", root, root.get());
}

}  // namespace avfed::fedkit
