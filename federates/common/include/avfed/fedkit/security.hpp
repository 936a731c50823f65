// DDS Security artefacts of a run (docs/security.md): where each participant's files are in the
// directory `avfed security init` writes, and a check of them that names the bad file before any
// DDS participant is made (a participant never falls back to plaintext).
#pragma once
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The identity directory of each participant, relative to the security directory.
std::string MasterIdentity();
std::string FederateIdentity(const std::string& federate);
std::string HostIdentity(const std::string& host);

// The six files of `identity` (MasterIdentity(), ...) hosted on `vendor` ("cyclone" | "fastdds"):
// every identity has one certificate per vendor, because a mixed run needs the Cyclone-hosted
// identities' GUID prefixes below the Fast DDS-hosted ones' (see AdjustedGuidPrefix). Absolute
// paths; nothing is read.
SecurityFiles SecurityFilesOf(const std::string& directory, const std::string& identity, const std::string& vendor);

// Checks every file: present, parsed, the certificate issued by the identity CA and valid now, the
// key that of the certificate, governance and permissions signed by the permissions CA, the
// certificate's subject granted in the permissions. Throws SecurityError naming the file.
void CheckSecurityFiles(const SecurityFiles& files);

// The topic-name key of a run (SecurityFiles::topic_key): 32 random bytes as 64 lowercase hex
// digits. ReadTopicKey throws SecurityError naming the file when it is missing or malformed.
std::string NewTopicKey();
std::string ReadTopicKey(const std::string& file);
// The DDS topic name of avfed topic `topic` under `key` (ReadTopicKey): "t" and the first 128 bits
// of HMAC-SHA-256(key, topic) in hex; `topic` itself when `key` is empty (no security).
std::string OpaqueTopicName(const std::string& topic, const std::string& key);

// The first six bytes of the GUID prefix both vendors give a participant under DDS Security:
// 0x80 | (SHA-256 of the certificate's DER subject) >> 1 (the spec's adjusted participant GUID).
// The participant with the lower prefix starts the handshake.
std::array<std::uint8_t, 6> AdjustedGuidPrefix(const std::string& certificate_pem_file);

// Cyclone 0.10 cannot complete a handshake that Fast DDS 2.9 starts (Fast sends its DH key as raw
// bytes, Cyclone expects ASN.1): a Cyclone-hosted identity's prefix must be below every Fast
// DDS-hosted one's. avfed's split: Cyclone below 0xC0, Fast DDS from 0xC0 up.
constexpr std::uint8_t kFastddsPrefixFloor = 0xC0;
bool PrefixFitsVendor(const std::array<std::uint8_t, 6>& prefix, const std::string& vendor);

}  // namespace avfed::fedkit
