// The secure participant's set-up: enclave names, keystore files, the Fast DDS properties, and
// the checks that name a bad file before Fast DDS refuses it. The keystores "ours" and "theirs"
// (other CAs) come from deploy/keystore.sh at build time (ECO_TEST_KEYSTORES); tests that damage
// files do so in copies.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "dds/enclave_check.hpp"
#include "dds/error.hpp"
#include "dds/security.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using eco::dds::check_enclave;
using eco::dds::DdsError;
using eco::dds::enclave_files;
using eco::dds::EnclaveFiles;

namespace {

// The message of the DdsError `f` throws; fails the test when it throws none.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const DdsError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no DdsError thrown";
  return "";
}

class KeystoreTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() /
                         ("eco-dds-security-test-" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static fs::path keystore(const char* name) { return fs::path(ECO_TEST_KEYSTORES) / name; }
  // A keystore holding a copy of one enclave of "ours", which a test may damage.
  static fs::path copy_of(const std::string& enclave) {
    const fs::path copy = *root_ / ("copy-" + std::to_string(copies_++));
    fs::create_directories(copy / "enclaves");
    fs::copy(keystore("ours") / "enclaves" / enclave, copy / "enclaves" / enclave,
             fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    // The links point two levels up; give the copy the shared files they name.
    fs::copy(keystore("ours") / "public", copy / "public", fs::copy_options::recursive);
    fs::copy_file(keystore("ours") / "enclaves" / "governance.p7s",
                  copy / "enclaves" / "governance.p7s");
    return copy;
  }
  static fs::path* root_;  // this process's copies
  inline static int copies_ = 0;
};
fs::path* KeystoreTest::root_ = nullptr;

}  // namespace

TEST(EnclaveOf, ServiceNameWithoutPrefixAndInstance) {
  EXPECT_EQ(eco::dds::enclave_of("eco-simulator"), "simulator");
  EXPECT_EQ(eco::dds::enclave_of("eco-spat"), "spat");
  EXPECT_EQ(eco::dds::enclave_of("eco-rollout-worker w3"), "rollout-worker");
  EXPECT_EQ(eco::dds::enclave_of("eco-trainer mrtl-p20"), "trainer");
  EXPECT_EQ(eco::dds::enclave_of("eco-emission-monitor:monitor-1"), "emission-monitor");
  EXPECT_EQ(eco::dds::enclave_of("lockstep-bench"), "lockstep-bench");
}

TEST(KeystoreFromEnvironment, UnsetOrEmptyIsOpenMode) {
  {
    eco::test::ScopedEnvironment unset(eco::dds::kKeystoreVariable, nullptr);
    EXPECT_FALSE(eco::dds::keystore_from_environment());
  }
  {
    eco::test::ScopedEnvironment empty(eco::dds::kKeystoreVariable, "");
    EXPECT_FALSE(eco::dds::keystore_from_environment());
  }
  eco::test::ScopedEnvironment set(eco::dds::kKeystoreVariable, "some/keystore");
  const auto k = eco::dds::keystore_from_environment();
  ASSERT_TRUE(k);
  EXPECT_EQ(*k, fs::absolute("some/keystore"));
}

TEST_F(KeystoreTest, EveryServiceHasAnEnclaveThatChecksOut) {
  for (const char* e :
       {"simulator", "spat", "policy", "emission-monitor", "trainer", "rollout-worker"}) {
    SCOPED_TRACE(e);
    const EnclaveFiles f = enclave_files(keystore("ours"), e);
    EXPECT_EQ(f.certificate, keystore("ours") / "enclaves" / e / "cert.pem");
    EXPECT_NO_THROW(check_enclave(f));
  }
}

TEST_F(KeystoreTest, PropertiesSwitchOnTheBuiltinPluginsWithFileUris) {
  const EnclaveFiles f = enclave_files(keystore("ours"), "spat");
  std::map<std::string, std::string> p;
  for (const auto& [k, v] : eco::dds::security_properties(f)) p[k] = v;
  EXPECT_EQ(p["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(p["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(p["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.identity_ca"], "file://" + f.identity_ca.string());
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.identity_certificate"],
            "file://" + f.certificate.string());
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.private_key"], "file://" + f.private_key.string());
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.permissions_ca"],
            "file://" + f.permissions_ca.string());
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.governance"],
            "file://" + f.governance.string());
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.permissions"],
            "file://" + f.permissions.string());
  EXPECT_EQ(p.size(), 9u);
}

TEST_F(KeystoreTest, MissingKeystoreEnclaveOrFileIsNamed) {
  const fs::path nowhere = keystore("ours") / "nowhere";
  EXPECT_NE(error_of([&] { enclave_files(nowhere, "spat"); }).find(nowhere.string()),
            std::string::npos);
  const std::string e = error_of([&] { enclave_files(keystore("ours"), "intruder"); });
  EXPECT_NE(e.find("no enclave 'intruder'"), std::string::npos) << e;

  const fs::path copy = copy_of("policy");
  const fs::path key = copy / "enclaves" / "policy" / "key.pem";
  fs::remove(key);
  const std::string m = error_of([&] { enclave_files(copy, "policy"); });
  EXPECT_NE(m.find(key.string()), std::string::npos) << m;
  EXPECT_NE(m.find("missing"), std::string::npos) << m;
}

TEST_F(KeystoreTest, CertificateOfAnotherCaIsNamed) {
  EnclaveFiles f = enclave_files(keystore("ours"), "spat");
  f.certificate = keystore("theirs") / "enclaves" / "spat" / "cert.pem";
  const std::string m = error_of([&] { check_enclave(f); });
  EXPECT_NE(m.find(f.certificate.string()), std::string::npos) << m;
  EXPECT_NE(m.find("identity CA"), std::string::npos) << m;
}

TEST_F(KeystoreTest, KeyOfAnotherEnclaveIsNamed) {
  EnclaveFiles f = enclave_files(keystore("ours"), "spat");
  f.private_key = keystore("ours") / "enclaves" / "policy" / "key.pem";
  const std::string m = error_of([&] { check_enclave(f); });
  EXPECT_NE(m.find(f.private_key.string()), std::string::npos) << m;
  EXPECT_NE(m.find("is not the key of certificate"), std::string::npos) << m;
}

TEST_F(KeystoreTest, PermissionsOfAnotherSubjectAreNamed) {
  // A monitor that presents the SPaT service's grant: signed by the right CA, wrong subject.
  EnclaveFiles f = enclave_files(keystore("ours"), "emission-monitor");
  f.permissions = keystore("ours") / "enclaves" / "spat" / "permissions.p7s";
  const std::string m = error_of([&] { check_enclave(f); });
  EXPECT_NE(m.find(f.permissions.string()), std::string::npos) << m;
  EXPECT_NE(m.find("grants subject 'CN=spat'"), std::string::npos) << m;
}

TEST_F(KeystoreTest, DocumentsSignedByAnotherCaOrEditedAreNamed) {
  EnclaveFiles f = enclave_files(keystore("ours"), "spat");
  f.governance = keystore("theirs") / "enclaves" / "governance.p7s";
  std::string m = error_of([&] { check_enclave(f); });
  EXPECT_NE(m.find(f.governance.string()), std::string::npos) << m;
  EXPECT_NE(m.find("not signed by the permissions CA"), std::string::npos) << m;

  // An extra topic written into the signed grant breaks its signature.
  const EnclaveFiles g = enclave_files(copy_of("emission-monitor"), "emission-monitor");
  std::ifstream in(g.permissions);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("<topic>eco/fleet/trip</topic>");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "<topic>eco/v2x/spat</topic>");
  std::ofstream(g.permissions, std::ios::trunc) << text;
  m = error_of([&] { check_enclave(g); });
  EXPECT_NE(m.find(g.permissions.string()), std::string::npos) << m;
}

TEST_F(KeystoreTest, GarbageIsNamed) {
  const EnclaveFiles f = enclave_files(copy_of("trainer"), "trainer");
  std::ofstream(f.certificate, std::ios::trunc) << "not a certificate\n";
  const std::string m = error_of([&] { check_enclave(f); });
  EXPECT_NE(m.find(f.certificate.string()), std::string::npos) << m;
  EXPECT_NE(m.find("is not a PEM X.509 certificate"), std::string::npos) << m;
}
