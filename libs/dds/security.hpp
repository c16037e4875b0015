#pragma once
// DDS Security for a participant: which enclave of a keystore (made by deploy/keystore.sh) it
// uses, where the enclave's files are, and the participant properties that switch Fast DDS's
// builtin plugins on (PKI-DH authentication, permissions access control, AES-GCM-GMAC crypto).
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace eco::dds {

// Set to a keystore folder, every participant of the process runs secure; unset or empty, open.
inline constexpr const char* kKeystoreVariable = "ECO_DDS_KEYSTORE";

struct EnclaveFiles {
  std::string enclave;
  std::filesystem::path identity_ca;     // signs the certificates of every enclave
  std::filesystem::path certificate;     // this enclave's identity, subject CN=<enclave>
  std::filesystem::path private_key;     // of the certificate
  std::filesystem::path permissions_ca;  // signs governance and permissions
  std::filesystem::path governance;      // S/MIME-signed domain rules
  std::filesystem::path permissions;     // S/MIME-signed grant of this enclave
};

// The enclave a participant name selects: the service's name without its "eco-" prefix and
// without what follows a space or ':' (the instance), e.g. "eco-rollout-worker w1" ->
// "rollout-worker", "eco-emission-monitor:m0" -> "emission-monitor".
std::string enclave_of(const std::string& participant_name);

// The keystore named by ECO_DDS_KEYSTORE, made absolute; none when unset or empty.
std::optional<std::filesystem::path> keystore_from_environment();

// The files of `enclave` in `keystore`; throws DdsError naming the first that is missing.
EnclaveFiles enclave_files(const std::filesystem::path& keystore, const std::string& enclave);

// The dds.sec.* participant properties for these files (file:// URIs).
std::vector<std::pair<std::string, std::string>> security_properties(const EnclaveFiles& files);

}  // namespace eco::dds
