#include "avfed/fedkit/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/sha.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

namespace avfed::fedkit {

namespace {

struct Free {
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
template <class T>
using Owned = std::unique_ptr<T, Free>;

// The last OpenSSL error as text (and the queue cleared), for messages about a file.
std::string OpenSslError() {
  std::string text;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    text = buf;  // the first error queued is the root cause; keep the last, the most specific
  }
  return text.empty() ? "unknown OpenSSL error" : text;
}

Owned<BIO> Open(const std::string& file, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw SecurityError("DDS Security: " + std::string(what) + " " + file + " does not exist");
  Owned<BIO> bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) throw SecurityError("DDS Security: " + std::string(what) + " " + file + " cannot be read");
  return bio;
}

Owned<X509> ReadCertificate(const std::string& file, const char* what) {
  auto bio = Open(file, what);
  Owned<X509> cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert)
    throw SecurityError("DDS Security: " + std::string(what) + " " + file +
                        " is not a PEM certificate: " + OpenSslError());
  return cert;
}

Owned<X509_STORE> StoreOf(X509* ca) {
  Owned<X509_STORE> store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) throw SecurityError("DDS Security: " + OpenSslError());
  return store;
}

// The signed document's text, after its signature was checked against the permissions CA.
std::string VerifiedDocument(const std::string& file, const char* what, X509_STORE* permissions_ca) {
  auto bio = Open(file, what);
  BIO* content = nullptr;
  Owned<PKCS7> p7(SMIME_read_PKCS7(bio.get(), &content));
  Owned<BIO> content_owner(content);
  if (!p7)
    throw SecurityError("DDS Security: " + std::string(what) + " " + file +
                        " is not an S/MIME signed document: " + OpenSslError());
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, permissions_ca, content, out.get(), PKCS7_TEXT) != 1)
    throw SecurityError("DDS Security: " + std::string(what) + " " + file +
                        ": its signature does not verify against the permissions CA: " + OpenSslError());
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string Rfc2253(X509_NAME* name) {
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

}  // namespace

std::string MasterIdentity() { return "master"; }
std::string FederateIdentity(const std::string& federate) { return "federates/" + federate; }
std::string HostIdentity(const std::string& host) { return "hosts/" + host; }

SecurityFiles SecurityFilesOf(const std::string& directory, const std::string& identity, const std::string& vendor) {
  const std::filesystem::path dir = std::filesystem::absolute(directory);
  const std::filesystem::path own = dir / identity;
  SecurityFiles f;
  f.identity_ca = (dir / "identity_ca.pem").string();
  f.permissions_ca = (dir / "permissions_ca.pem").string();
  f.governance = (dir / "governance.p7s").string();
  f.identity_certificate = (own / (vendor + "_cert.pem")).string();
  f.private_key = (own / (vendor + "_key.pem")).string();
  f.permissions = (own / "permissions.p7s").string();
  f.topic_key = (dir / "topic_key").string();
  return f;
}

namespace {
std::string LowerHex(const unsigned char* bytes, std::size_t n) {
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += {hex[bytes[i] >> 4], hex[bytes[i] & 15]};
  return s;
}
}  // namespace

std::string NewTopicKey() {
  unsigned char bytes[32];
  if (RAND_bytes(bytes, sizeof bytes) != 1) throw SecurityError("DDS Security: no random topic-name key: " + OpenSslError());
  return LowerHex(bytes, sizeof bytes);
}

std::string ReadTopicKey(const std::string& file) {
  if (!std::filesystem::exists(file)) throw SecurityError("DDS Security: topic-name key " + file + " does not exist");
  std::ifstream in(file);
  if (!in) throw SecurityError("DDS Security: topic-name key " + file + " cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  std::string key = text.str();
  while (!key.empty() && (key.back() == '\n' || key.back() == '\r')) key.pop_back();
  if (key.size() != 64 || key.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw SecurityError("DDS Security: topic-name key " + file + " is not 64 lowercase hex digits");
  return key;
}

std::string OpaqueTopicName(const std::string& topic, const std::string& key) {
  if (key.empty()) return topic;
  unsigned char mac[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (!HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
            reinterpret_cast<const unsigned char*>(topic.data()), topic.size(), mac, &length))
    throw SecurityError("DDS Security: HMAC-SHA-256 failed: " + OpenSslError());
  return "t" + LowerHex(mac, 16);
}

void CheckSecurityFiles(const SecurityFiles& f) {
  ERR_clear_error();
  (void)ReadTopicKey(f.topic_key);
  const auto identity_ca = ReadCertificate(f.identity_ca, "identity CA");
  const auto cert = ReadCertificate(f.identity_certificate, "identity certificate");
  {
    const auto store = StoreOf(identity_ca.get());
    Owned<X509_STORE_CTX> ctx(X509_STORE_CTX_new());
    if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1)
      throw SecurityError("DDS Security: " + OpenSslError());
    if (X509_verify_cert(ctx.get()) != 1)
      throw SecurityError("DDS Security: identity certificate " + f.identity_certificate +
                          " does not verify against the identity CA " + f.identity_ca + ": " +
                          X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
  }
  {
    auto bio = Open(f.private_key, "private key");
    Owned<EVP_PKEY> key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key)
      throw SecurityError("DDS Security: private key " + f.private_key +
                          " is not an unencrypted PEM key: " + OpenSslError());
    if (X509_check_private_key(cert.get(), key.get()) != 1)
      throw SecurityError("DDS Security: private key " + f.private_key + " is not the key of the certificate " +
                          f.identity_certificate);
  }
  const auto permissions_ca = ReadCertificate(f.permissions_ca, "permissions CA");
  const auto store = StoreOf(permissions_ca.get());
  const std::string governance = VerifiedDocument(f.governance, "governance", store.get());
  if (governance.find("<domain_access_rules>") == std::string::npos)
    throw SecurityError("DDS Security: governance " + f.governance + " has no <domain_access_rules>");
  const std::string permissions = VerifiedDocument(f.permissions, "permissions", store.get());
  const std::string subject = Rfc2253(X509_get_subject_name(cert.get()));
  if (permissions.find("<subject_name>" + subject + "</subject_name>") == std::string::npos)
    throw SecurityError("DDS Security: permissions " + f.permissions + " grant nothing to the subject '" + subject +
                        "' of " + f.identity_certificate);
}

std::array<std::uint8_t, 6> AdjustedGuidPrefix(const std::string& certificate_pem_file) {
  const auto cert = ReadCertificate(certificate_pem_file, "identity certificate");
  unsigned char* der = nullptr;
  const int n = i2d_X509_NAME(X509_get_subject_name(cert.get()), &der);
  if (n <= 0) throw SecurityError("DDS Security: " + certificate_pem_file + ": cannot encode its subject");
  unsigned char sha[SHA256_DIGEST_LENGTH];
  SHA256(der, static_cast<std::size_t>(n), sha);
  OPENSSL_free(der);
  // The spec's bit layout: a leading 1 bit, then the digest's first 47 bits.
  std::array<std::uint8_t, 6> prefix{};
  std::uint8_t high_bit = 0x80;
  for (int i = 0; i < 6; ++i) {
    prefix[i] = static_cast<std::uint8_t>(high_bit | (sha[i] >> 1));
    high_bit = static_cast<std::uint8_t>(sha[i] << 7);
  }
  return prefix;
}

bool PrefixFitsVendor(const std::array<std::uint8_t, 6>& prefix, const std::string& vendor) {
  return vendor == "fastdds" ? prefix[0] >= kFastddsPrefixFloor : prefix[0] < kFastddsPrefixFloor;
}

}  // namespace avfed::fedkit
