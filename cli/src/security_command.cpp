#include "security_command.hpp"

#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <cctype>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <vector>

#include "avfed/clock/schedule.hpp"
#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/rendezvous.hpp"
#include "avfed/fedkit/security.hpp"

namespace avfed::cli {

namespace fs = std::filesystem;
using fedkit::SecurityError;

namespace {

struct Free {
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(X509_NAME* p) const { X509_NAME_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
template <class T>
using Owned = std::unique_ptr<T, Free>;

[[noreturn]] void Fail(const std::string& what) {
  const unsigned long e = ERR_get_error();
  char buf[256] = "";
  if (e) ERR_error_string_n(e, buf, sizeof buf);
  throw SecurityError("avfed security init: " + what + (e ? std::string(": ") + buf : std::string()));
}

Owned<EVP_PKEY> NewKey() {
  Owned<EVP_PKEY> key(EVP_EC_gen("P-256"));
  if (!key) Fail("cannot make an EC P-256 key");
  return key;
}

// Subjects are plain ASCII: both vendors compare the permissions' subject_name with the
// certificate's subject in RFC 2253 form, and simple values need no escaping there.
std::string Plain(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  return out;
}

Owned<X509_NAME> Name(const std::string& organization, const std::string& common_name) {
  Owned<X509_NAME> n(X509_NAME_new());
  auto add = [&](const char* field, const std::string& value) {
    if (X509_NAME_add_entry_by_txt(n.get(), field, MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(value.c_str()),
                                   -1, -1, 0) != 1)
      Fail(std::string("cannot set ") + field + " = " + value);
  };
  add("O", organization);
  add("CN", common_name);
  return n;
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext || X509_add_ext(cert, ext, -1) != 1) Fail(std::string("cannot add the extension ") + value);
  X509_EXTENSION_free(ext);
}

// A certificate for `key` under `subject`, signed by issuer/issuer_key (itself when null). Valid
// from an hour ago (hosts' clocks differ a little) for `days`. The CAs' key usage is left open:
// the signature checks of governance and permissions (PKCS7_verify's S/MIME purpose) refuse a CA
// limited to keyCertSign.
Owned<X509> Certificate(X509_NAME* subject, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key, bool ca, int days) {
  Owned<X509> cert(X509_new());
  X509_set_version(cert.get(), 2);
  unsigned char serial[8];
  if (RAND_bytes(serial, sizeof serial) != 1) Fail("no random serial number");
  serial[0] &= 0x7f;
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(days) * 86400);
  X509_set_subject_name(cert.get(), subject);
  X509_set_issuer_name(cert.get(), issuer ? X509_get_subject_name(issuer) : subject);
  X509_set_pubkey(cert.get(), key);
  X509* signer = issuer ? issuer : cert.get();
  AddExtension(cert.get(), signer, NID_basic_constraints, ca ? "critical,CA:TRUE" : "CA:FALSE");
  AddExtension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), issuer_key ? issuer_key : key, EVP_sha256()) <= 0) Fail("cannot sign a certificate");
  return cert;
}

void WriteFile(const fs::path& path, const std::string& text, bool secret = false) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("avfed security init: cannot write " + path.string());
  // Private keys are for their owner only.
  if (secret) ::chmod(path.c_str(), 0600);
}

std::string Pem(X509* cert) {
  Owned<BIO> b(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(b.get(), cert);
  char* d = nullptr;
  const long n = BIO_get_mem_data(b.get(), &d);
  return std::string(d, static_cast<std::size_t>(n));
}

std::string Pem(EVP_PKEY* key) {
  Owned<BIO> b(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) Fail("cannot write a key");
  char* d = nullptr;
  const long n = BIO_get_mem_data(b.get(), &d);
  return std::string(d, static_cast<std::size_t>(n));
}

// `openssl smime -sign -text`: a clear-signed S/MIME document (multipart/signed, text/plain part),
// the form DDS Security's governance and permissions take.
std::string Signed(const std::string& text, X509* signer, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_STREAM | PKCS7_TEXT;
  Owned<BIO> in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Owned<PKCS7> p7(PKCS7_sign(signer, key, nullptr, in.get(), flags));
  if (!p7) Fail("cannot sign a document");
  Owned<BIO> data(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), data.get(), flags) != 1) Fail("cannot write a signed document");
  char* d = nullptr;
  const long n = BIO_get_mem_data(out.get(), &d);
  return std::string(d, static_cast<std::size_t>(n));
}

std::string Rfc2253(X509_NAME* name) {
  Owned<BIO> b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), name, 0, XN_FLAG_RFC2253);
  char* d = nullptr;
  const long n = BIO_get_mem_data(b.get(), &d);
  return std::string(d, static_cast<std::size_t>(n));
}

std::string XmlText(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else
      out += c;
  }
  return out;
}

std::string IsoTime(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// Domains 0..230: every id a scenario accepts ([run] domain or --domain), and the most Cyclone 0.10
// accepts in these documents.
const char* kDomains = "<domains><id_range><min>0</min><max>230</max></id_range></domains>";

// RTPS protection stays off: with it, Cyclone 0.10.2's initiator counts its peer's crypto tokens
// as received the moment it registers the peer, finishes and forgets the handshake 100 ms after
// sending the final message, and drops the peer's later resends of its reply; a lost final message
// then leaves that pair authenticated on one side only, for good (1 pair in about 10 mixed runs).
// Discovery, liveliness, metadata and data stay encrypted, so the wire shows no topic name and no
// sample (docs/security.md).
std::string Governance() {
  return std::string(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      )") +
         kDomains + R"(
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

// What one participant may publish and subscribe, per partition.
struct Access {
  std::map<std::string, std::set<std::string>> publish;  // partition pattern -> topics
  std::map<std::string, std::set<std::string>> subscribe;
};

// Topics by their DDS names (fedkit::OpaqueTopicName under the run's topic-name key).
std::string Rules(const char* element, const std::map<std::string, std::set<std::string>>& rules,
                  const std::string& topic_key) {
  std::string out;
  for (const auto& [partition, topics] : rules) {
    if (topics.empty()) continue;
    out += std::string("        <") + element + "><topics>";
    for (const auto& t : topics) out += "<topic>" + XmlText(fedkit::OpaqueTopicName(t, topic_key)) + "</topic>";
    out += "</topics><partitions><partition>" + XmlText(partition) + "</partition></partitions></" + element + ">\n";
  }
  return out;
}

std::string Permissions(const std::vector<std::pair<std::string, std::string>>& grants /* name, subject */,
                        const Access& access, const std::string& topic_key, int days) {
  const std::time_t now = std::time(nullptr);
  std::string out = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
)";
  for (const auto& [name, subject] : grants) {
    out += "    <grant name=\"" + XmlText(name) + "\">\n      <subject_name>" + XmlText(subject) +
           "</subject_name>\n      <validity><not_before>" + IsoTime(now - 3600) + "</not_before><not_after>" +
           IsoTime(now + static_cast<std::time_t>(days) * 86400) +
           "</not_after></validity>\n      <allow_rule>\n        " + kDomains + "\n" +
           Rules("publish", access.publish, topic_key) + Rules("subscribe", access.subscribe, topic_key) +
           "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n";
  }
  out += "  </permissions>\n</dds>\n";
  return out;
}

std::string PrefixHex(const std::array<std::uint8_t, 6>& p) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02x%02x%02x%02x%02x%02x", p[0], p[1], p[2], p[3], p[4], p[5]);
  return buf;
}

}  // namespace

int SecurityInitCommand(const SecurityInitOptions& o) {
  const fedkit::Scenario sc = fedkit::LoadScenario(o.scenario);
  fedkit::LoadPlugins(sc.plugins);
  if (o.days <= 0) throw std::runtime_error("avfed security init: --days must be positive");
  const fs::path dir = fs::absolute(o.output);
  if (fs::exists(dir / "identity_ca.pem") && !o.force)
    throw std::runtime_error("avfed security init: " + dir.string() +
                             " already holds artefacts (identity_ca.pem): give --force to replace them");

  // Who publishes and subscribes what: the cores' own declarations, as the schedule sees them.
  const fedkit::Registry& registry = fedkit::Registry::Global();
  namespace p = fedkit::protocol;
  const std::string run_partition = p::Partition("*");
  std::map<std::string, Access> identities;  // identity directory -> access
  std::set<std::string> all_topics;
  const auto instances = fedkit::ConstructFederates(sc, registry);
  for (const auto& inst : instances) {
    Access& a = identities[fedkit::FederateIdentity(inst->name())];
    for (const auto& out : inst->ports().outputs()) {
      a.publish[run_partition].insert(out->topic);
      all_topics.insert(out->topic);
    }
    for (const auto& in : inst->ports().inputs()) a.subscribe[run_partition].insert(in->topic);
    // The clock protocol as a federate speaks it (protocol_client.cpp).
    a.publish[run_partition].insert({p::kJoinTopic, p::kProgressTopic});
    a.subscribe[run_partition].insert({p::kControlTopic, p::kMasterBeatTopic});
    if (registry.IsObserver(inst->spec().kind)) a.subscribe[run_partition].insert(p::kTopicsTopic);
  }
  // The decimated copies that the master's plan will have producers publish for slower readers
  // (clock::Schedule::DecimatedStreams, from the same scenario).
  {
    std::vector<clock::FederateDecl> decls;
    for (const auto& inst : instances) decls.push_back(inst->Declaration());
    clock::Schedule schedule;
    try {
      schedule = clock::Schedule::Derive(decls, sc.duration);
    } catch (const std::exception& e) {
      throw std::runtime_error(sc.file + ": " + e.what());
    }
    for (const auto& f : schedule.federates())
      for (const auto& in : f.inputs)
        if (in.producer >= 0 && clock::Schedule::Decimates(in.producer_period, f.period)) {
          const std::string copy = p::DecimatedTopic(in.topic, f.period);
          identities[fedkit::FederateIdentity(f.name)].subscribe[run_partition].insert(copy);
          identities[fedkit::FederateIdentity(schedule.federates()[static_cast<std::size_t>(in.producer)].name)]
              .publish[run_partition]
              .insert(copy);
        }
  }
  // `avfed run --record` adds an observer named "recorder" that reads every topic.
  if (!sc.Find("recorder")) {
    Access& a = identities[fedkit::FederateIdentity("recorder")];
    a.subscribe[run_partition] = all_topics;
    a.publish[run_partition].insert({p::kJoinTopic, p::kProgressTopic});
    a.subscribe[run_partition].insert({p::kControlTopic, p::kMasterBeatTopic, p::kTopicsTopic});
  }
  {
    Access& a = identities[fedkit::MasterIdentity()];
    a.publish[run_partition] = {p::kControlTopic, p::kTopicsTopic, p::kMasterBeatTopic};
    a.subscribe[run_partition] = {p::kJoinTopic, p::kProgressTopic};
    if (!sc.hosts.empty()) a.publish[fedkit::kRendezvousPartition] = {fedkit::kRunOfferTopic};
  }
  for (const auto& h : sc.hosts)
    if (h.name != sc.master_host)
      identities[fedkit::HostIdentity(h.name)].subscribe[fedkit::kRendezvousPartition] = {fedkit::kRunOfferTopic};
  for (const auto& [id, access] : identities)
    if (id.find("/..") != std::string::npos || id.find('/', id.find('/') + 1) != std::string::npos)
      throw std::runtime_error("avfed security init: '" + id + "' cannot be a directory name");

  const std::string org = "avfed " + Plain(sc.name);
  auto identity_ca_key = NewKey();
  auto identity_ca =
      Certificate(Name(org, "avfed identity CA").get(), identity_ca_key.get(), nullptr, nullptr, true, o.days);
  auto permissions_ca_key = NewKey();
  auto permissions_ca =
      Certificate(Name(org, "avfed permissions CA").get(), permissions_ca_key.get(), nullptr, nullptr, true, o.days);
  WriteFile(dir / "identity_ca.pem", Pem(identity_ca.get()));
  WriteFile(dir / "permissions_ca.pem", Pem(permissions_ca.get()));
  // The CA keys issue more identities; a run needs none of them (keep them off the run hosts).
  WriteFile(dir / "ca" / "identity_ca_key.pem", Pem(identity_ca_key.get()), true);
  WriteFile(dir / "ca" / "permissions_ca_key.pem", Pem(permissions_ca_key.get()), true);
  WriteFile(dir / "governance.p7s", Signed(Governance(), permissions_ca.get(), permissions_ca_key.get()));
  // The topic-name key: every participant of the run needs it, no one else should have it.
  const std::string topic_key = fedkit::NewTopicKey();
  WriteFile(dir / "topic_key", topic_key + "\n", true);

  std::string listing;
  for (const auto& [id, access] : identities) {
    std::vector<std::pair<std::string, std::string>> grants;
    for (const std::string vendor : {"cyclone", "fastdds"}) {
      // The subject decides the GUID prefix: try suffixes until it falls in the vendor's half
      // (half of all subjects do), so that every Cyclone-hosted participant starts the handshake
      // with every Fast DDS-hosted one.
      auto key = NewKey();
      const fs::path cert_file = dir / id / (vendor + "_cert.pem");
      for (int attempt = 0;; ++attempt) {
        if (attempt == 64) throw std::logic_error("avfed security init: no subject fits the vendor rule for " + id);
        const std::string cn = Plain(id) + "." + vendor + (attempt ? "." + std::to_string(attempt) : std::string());
        auto name = Name(org, cn);
        auto cert = Certificate(name.get(), key.get(), identity_ca.get(), identity_ca_key.get(), false, o.days);
        WriteFile(cert_file, Pem(cert.get()));
        const auto prefix = fedkit::AdjustedGuidPrefix(cert_file.string());
        if (!fedkit::PrefixFitsVendor(prefix, vendor)) continue;
        grants.emplace_back(Plain(id) + "." + vendor, Rfc2253(name.get()));
        listing +=
            "  " + id + " (" + vendor + "): " + grants.back().second + ", GUID prefix " + PrefixHex(prefix) + "\n";
        break;
      }
      WriteFile(dir / id / (vendor + "_key.pem"), Pem(key.get()), true);
    }
    WriteFile(dir / id / "permissions.p7s",
              Signed(Permissions(grants, access, topic_key, o.days), permissions_ca.get(), permissions_ca_key.get()));
  }
  // What was written must pass the run's own check, for every identity and vendor.
  for (const auto& [id, access] : identities)
    for (const std::string vendor : {"cyclone", "fastdds"})
      fedkit::CheckSecurityFiles(fedkit::SecurityFilesOf(dir.string(), id, vendor));
  std::printf("DDS Security artefacts for %s in %s (valid %d days):\n%s", sc.file.c_str(), dir.c_str(), o.days,
              listing.c_str());
  std::printf("turn them on with [security] directory = \"%s\"\n", dir.c_str());
  return 0;
}

}  // namespace avfed::cli
