#include "dds/enclave_check.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <memory>
#include <regex>
#include <string>

#include "dds/error.hpp"

namespace eco::dds {

namespace {

template <auto Free>
struct Deleter {
  template <typename T>
  void operator()(T* p) const {
    Free(p);
  }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  ERR_clear_error();
  throw DdsError("DDS security file " + file.string() + ": " + what);
}

Bio open(const std::filesystem::path& file) {
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(file, "cannot be read");
  return bio;
}

Cert read_certificate(const std::filesystem::path& file) {
  Cert cert(PEM_read_bio_X509(open(file).get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "is not a PEM X.509 certificate");
  return cert;
}

Store store_of(const X509* ca) {
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), const_cast<X509*>(ca)) != 1) {
    throw DdsError("OpenSSL cannot build a certificate store");
  }
  return store;
}

std::string subject_of(const X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

void verify_certificate(const std::filesystem::path& file, X509* cert,
                        const std::filesystem::path& ca_file, const X509* ca) {
  const Store store = store_of(ca);
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1) {
    throw DdsError("OpenSSL cannot set up a certificate check");
  }
  if (X509_verify_cert(ctx.get()) != 1) {
    fail(file, std::string("is not a valid certificate of the identity CA ") + ca_file.string() +
                   " (" + X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  }
}

// The signed document's content once its signature checks out against the permissions CA.
std::string verify_signed(const std::filesystem::path& file, const std::filesystem::path& ca_file,
                          const X509* ca) {
  BIO* content = nullptr;
  const Bio in = open(file);
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  const Bio content_owner(content);
  if (!p7) fail(file, "is not an S/MIME signed document");
  const Store store = store_of(ca);
  Bio out(BIO_new(BIO_s_mem()));
  // PKCS7_TEXT as Fast DDS reads it: the signed part is text/plain (openssl smime -text).
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    fail(file, "is not signed by the permissions CA " + ca_file.string());
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

}  // namespace

void check_enclave(const EnclaveFiles& f) {
  const Cert identity_ca = read_certificate(f.identity_ca);
  const Cert cert = read_certificate(f.certificate);
  verify_certificate(f.certificate, cert.get(), f.identity_ca, identity_ca.get());

  const Key key(PEM_read_bio_PrivateKey(open(f.private_key).get(), nullptr, nullptr, nullptr));
  if (!key) fail(f.private_key, "is not an unencrypted PEM private key");
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    fail(f.private_key, "is not the key of certificate " + f.certificate.string());
  }

  const Cert permissions_ca = read_certificate(f.permissions_ca);
  verify_signed(f.governance, f.permissions_ca, permissions_ca.get());
  const std::string grant = verify_signed(f.permissions, f.permissions_ca, permissions_ca.get());
  std::smatch m;
  static const std::regex subject_re("<subject_name>\\s*([^<]*?)\\s*</subject_name>");
  if (!std::regex_search(grant, m, subject_re)) fail(f.permissions, "has no <subject_name>");
  const std::string subject = subject_of(cert.get());
  if (m[1].str() != subject) {
    fail(f.permissions, "grants subject '" + m[1].str() + "', but certificate " +
                            f.certificate.string() + " is '" + subject + "'");
  }
}

}  // namespace eco::dds
