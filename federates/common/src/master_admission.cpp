#include "master_admission.hpp"

#include <cstdio>

#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/log.hpp"
#include "wire_checks.hpp"

namespace avfed::fedkit {

Admission::Admission(const Scenario& scenario, const MasterOptions& options) : sc_(scenario), opt_(options) {
  for (const auto& f : sc_.federates)
    if (!f.rate.IsZero()) members_[f.name].spec = &f;
}

bool Admission::AllJoined() const {
  for (const auto& [n, m] : members_)
    if (!m.joined) return false;
  return true;
}

std::string Admission::Missing(bool Member::*flag) const {
  std::string s;
  for (const auto& [n, m] : members_)
    if (!(m.*flag)) s += (s.empty() ? "'" : ", '") + n + "'";
  return s;
}

void Admission::HandleJoin(const msg::Join& j) {
  if (!wire::Terminated(j.run_id) || j.run_id.view() != opt_.run_id) return;
  const std::string name = wire::Printable(j.federate);
  const std::string sender = "pid " + std::to_string(j.pid) + " on " + wire::Printable(j.host);
  if (const std::string problem = wire::JoinProblem(j); !problem.empty())
    Reject(name, j, "malformed Join from federate '" + name + "' (" + sender + "): " + problem);
  auto it = members_.find(name);
  if (it == members_.end()) {
    const FederateSpec* spec = sc_.Find(name);
    Reject(name, j,
           spec ? "federate '" + name + "' has rate 0 (off) in " + sc_.file
                : "unknown federate '" + name + "' (" + sender + ") is not in " + sc_.file);
  }
  Member& m = it->second;
  if (m.joined || m.awaiting_topics || m.declaring) {
    if (m.join.pid != j.pid || m.join.host != j.host)
      Reject(name, j,
             "federate '" + name + "' joined twice: pid " + std::to_string(m.join.pid) + " on " +
                 wire::Printable(m.join.host) + " and " + sender);
    if (m.joined || j.awaiting_topics) return;  // the same join, delivered again
  }
  if (j.protocol_version != protocol::kVersion)
    Reject(name, j,
           "federate '" + name + "' speaks clock protocol " + std::to_string(j.protocol_version) + ", master " +
               std::to_string(protocol::kVersion));
  const std::uint64_t expected_hash = protocol::ScenarioFingerprint(sc_.hash, sc_.seed);
  if (j.scenario_hash != expected_hash)
    Reject(name, j,
           "federate '" + name + "' loaded a different scenario file or seed than the master (" + sc_.file + ")");
  if (clock::Rational::Make(j.rate_numerator, j.rate_denominator) != m.spec->rate)
    Reject(name, j,
           "federate '" + name + "' declares rate " + std::to_string(j.rate_numerator) + "/" +
               std::to_string(j.rate_denominator) + " but the scenario says " + m.spec->rate.ToString());
  if (scheduled_) Reject(name, j, "federate '" + name + "' joined after the run was scheduled");
  if (m.awaiting_topics && !j.observer)
    Reject(name, j,
           "federate '" + name + "' asked for the topic catalog as an observer, then joined as a non-observer");
  if (m.awaiting_topics && !catalogs_sent_)
    Reject(name, j, "observer '" + name + "' declared its ports before the master sent it the topic catalog");
  if (m.declaring && (j.port_total != static_cast<std::int32_t>(m.ports.size()) || j.observer != m.observer))
    Reject(name, j,
           "federate '" + name + "' changed its declaration between joins (" + std::to_string(m.ports.size()) +
               " ports, then " + std::to_string(j.port_total) + ")");
  m.last_seen = std::chrono::steady_clock::now();
  if (j.awaiting_topics) {
    m.join = j;
    m.observer = true;
    m.awaiting_topics = true;
  } else {
    if (!m.declaring) {
      m.join = j;
      m.observer = j.observer;
      m.awaiting_topics = false;
      m.declaring = true;
      m.ports.assign(static_cast<std::size_t>(j.port_total), msg::PortDecl{});
      m.declared.assign(m.ports.size(), false);
    }
    for (int k = 0; k < j.port_count; ++k) {
      const auto at = static_cast<std::size_t>(j.first_port + k);
      if (m.declared[at]) continue;  // a part delivered again
      m.ports[at] = j.ports[k];
      m.declared[at] = true;
      ++m.declared_count;
    }
    m.joined = m.declared_count == m.ports.size();
    if (!m.joined) return;
  }
  log::Debug("avfed master", "'" + name + "' " + (j.awaiting_topics ? "asks for the topic catalog" : "joined") + " (" +
                                 wire::Printable(j.vendor) + ", " + sender + ")");
}

std::vector<msg::CatalogEntry> Admission::Catalog() const {
  std::vector<msg::CatalogEntry> entries;
  for (const auto& [name, m] : members_) {
    if (m.observer) continue;
    for (const auto& p : m.ports) {
      if (p.direction != msg::PortDirection::PORT_OUTPUT) continue;
      msg::CatalogEntry e{};
      e.topic = p.topic;
      e.type_name = p.type_name;
      e.type_hash = p.type_hash;
      e.producer.assign(name);
      e.vendor = m.join.vendor;
      entries.push_back(e);
    }
  }
  return entries;
}

void Admission::SendCatalogsWhenComplete() {
  if (catalogs_sent_) return;
  for (const auto& [n, m] : members_)
    if (!m.joined && !m.awaiting_topics) return;
  const std::vector<msg::CatalogEntry> entries = Catalog();
  const int total = static_cast<int>(entries.size());
  if (total > wire::kMaxCatalogTopics)
    throw MasterError("the run publishes " + std::to_string(total) +
                      " topics, more than an observer's catalog holds (" + std::to_string(wire::kMaxCatalogTopics) +
                      ")");
  for (const auto& [name, m] : members_) {
    if (!m.awaiting_topics) continue;
    int first = 0;
    do {
      msg::TopicCatalog c{};
      c.run_id.assign(opt_.run_id);
      c.target.assign(name);
      c.target_pid = m.join.pid;
      c.target_host = m.join.host;
      c.total_count = total;
      c.first = first;
      c.entry_count = std::min(wire::kMaxCatalogEntries, total - first);
      for (int k = 0; k < c.entry_count; ++k) c.entries[k] = entries[static_cast<std::size_t>(first + k)];
      topics_->Write(&c);
      first += c.entry_count;
    } while (first < total);
  }
  catalogs_sent_ = true;
}

void Admission::Reject(const std::string& name, const msg::Join& j, const std::string& why) {
  msg::Control c{};
  c.run_id.assign(opt_.run_id);
  c.kind = msg::ControlKind::CONTROL_REJECT;
  c.target.assign(name.substr(0, 63));
  c.target_pid = j.pid;
  c.target_host.assign(j.host.view());
  c.message.assign(why.substr(0, 255));
  control_->Write(&c);
  throw MasterError(why);
}

}  // namespace avfed::fedkit
