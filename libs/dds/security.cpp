#include "dds/security.hpp"

#include <cstdlib>

#include "dds/error.hpp"

namespace eco::dds {

std::string enclave_of(const std::string& participant_name) {
  std::string name = participant_name.substr(0, participant_name.find_first_of(" :"));
  const std::string prefix = "eco-";
  if (name.starts_with(prefix)) name.erase(0, prefix.size());
  return name;
}

std::optional<std::filesystem::path> keystore_from_environment() {
  const char* value = std::getenv(kKeystoreVariable);
  if (value == nullptr || *value == '\0') return std::nullopt;
  return std::filesystem::absolute(value);
}

EnclaveFiles enclave_files(const std::filesystem::path& keystore, const std::string& enclave) {
  const std::string where = std::string(kKeystoreVariable) + "=" + keystore.string();
  if (!std::filesystem::is_directory(keystore)) {
    throw DdsError("DDS keystore " + keystore.string() + " is not a folder (" + where +
                   "; create it with deploy/keystore.sh create DIR)");
  }
  const std::filesystem::path dir = keystore / "enclaves" / enclave;
  if (enclave.empty() || !std::filesystem::is_directory(dir)) {
    throw DdsError("DDS keystore " + keystore.string() + " has no enclave '" + enclave +
                   "' (no folder " + dir.string() + ")");
  }
  EnclaveFiles f{enclave,
                 dir / "identity_ca.cert.pem",
                 dir / "cert.pem",
                 dir / "key.pem",
                 dir / "permissions_ca.cert.pem",
                 dir / "governance.p7s",
                 dir / "permissions.p7s"};
  for (const auto* p : {&f.identity_ca, &f.certificate, &f.private_key, &f.permissions_ca,
                        &f.governance, &f.permissions}) {
    // exists() follows the keystore's links, so a dangling one counts as missing.
    if (!std::filesystem::exists(*p)) {
      throw DdsError("DDS security file " + p->string() + " of enclave '" + enclave +
                     "' is missing");
    }
  }
  return f;
}

std::vector<std::pair<std::string, std::string>> security_properties(const EnclaveFiles& f) {
  const auto uri = [](const std::filesystem::path& p) { return "file://" + p.string(); };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", uri(f.identity_ca)},
      {auth + "identity_certificate", uri(f.certificate)},
      {auth + "private_key", uri(f.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", uri(f.permissions_ca)},
      {access + "governance", uri(f.governance)},
      {access + "permissions", uri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace eco::dds
