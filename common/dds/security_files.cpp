#include "dds/security_files.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

namespace suspension::dds {
namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

constexpr const char* kPrefix = "dds.sec.";

// The property's file, or why it is not one ("" if the property is unset).
struct File {
  std::string role;  // what the file is, for messages
  std::string path;
  std::string text;
};

std::optional<std::string> value_of(const Properties& properties, const std::string& name) {
  for (const auto& [n, v] : properties) {
    if (n == name) return v;
  }
  return std::nullopt;
}

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "not in the expected format";
  char text[256];
  ERR_error_string_n(e, text, sizeof text);
  return text;
}

// Reads the file a property names; `error` says what is wrong.
std::optional<File> read_property_file(const Properties& properties, const std::string& name, const std::string& role,
                                       std::string& error) {
  const auto value = value_of(properties, std::string(kPrefix) + name);
  if (!value) {
    error = "the profile sets no " + std::string(kPrefix) + name + " (the " + role + ")";
    return std::nullopt;
  }
  const std::string scheme = "file://";
  if (value->rfind(scheme, 0) != 0 || value->size() <= scheme.size() || (*value)[scheme.size()] != '/') {
    error = "the " + role + " '" + *value +
            "' is not a file:///absolute/path (SUSPENSION_SECURITY_DIR must be an absolute path)";
    return std::nullopt;
  }
  File f{role, value->substr(scheme.size()), {}};
  std::ifstream in(f.path, std::ios::binary);
  if (!in) {
    error = "the " + role + " '" + f.path + "' is missing or cannot be read (made by tools/pki)";
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  f.text = text.str();
  return f;
}

Bio memory_bio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

Cert read_certificate(const File& f, std::string& error) {
  Cert cert(PEM_read_bio_X509(memory_bio(f.text).get(), nullptr, nullptr, nullptr));
  if (!cert) error = "the " + f.role + " '" + f.path + "' is not a PEM certificate: " + openssl_error();
  return cert;
}

std::string rfc2253_subject(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string common_name(X509* cert) {
  char name[256] = {};
  if (X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, name, sizeof name) < 0) return {};
  return name;
}

// The signed document's content if `f` is S/MIME signed by `ca`.
std::optional<std::string> verified_content(const File& f, X509* ca, long long now, std::string& error) {
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(memory_bio(f.text).get(), &content));
  Bio content_owner(content);
  if (!p7) {
    error = "the " + f.role + " '" + f.path + "' is not an S/MIME signed document: " + openssl_error();
    return std::nullopt;
  }
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  if (now != 0) X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), static_cast<time_t>(now));
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    error = "the " + f.role + " '" + f.path + "' is not signed by the permissions CA: " + openssl_error();
    return std::nullopt;
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// "2036-12-22T10:00:00" (UTC) as seconds since the epoch.
std::optional<long long> xml_time(const std::string& text) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  return static_cast<long long>(timegm(&tm));
}

std::string element(const std::string& xml, const std::string& name) {
  const std::string open = "<" + name + ">", close = "</" + name + ">";
  const auto a = xml.find(open);
  if (a == std::string::npos) return {};
  const auto b = xml.find(close, a + open.size());
  if (b == std::string::npos) return {};
  return xml.substr(a + open.size(), b - a - open.size());
}

}  // namespace

bool secured(const Properties& properties) {
  return value_of(properties, std::string(kPrefix) + "auth.plugin").has_value();
}

std::string check_security_files(const Properties& properties, const std::string& identity, long long now) {
  if (!secured(properties)) return {};
  const long long at = now != 0 ? now : static_cast<long long>(std::time(nullptr));
  std::string error;
  const auto identity_ca = read_property_file(properties, "auth.builtin.PKI-DH.identity_ca", "identity CA", error);
  const auto certificate = identity_ca ? read_property_file(properties, "auth.builtin.PKI-DH.identity_certificate",
                                                            "identity certificate", error)
                                       : std::nullopt;
  const auto private_key = certificate
                               ? read_property_file(properties, "auth.builtin.PKI-DH.private_key", "private key", error)
                               : std::nullopt;
  const auto permissions_ca =
      private_key
          ? read_property_file(properties, "access.builtin.Access-Permissions.permissions_ca", "permissions CA", error)
          : std::nullopt;
  const auto governance =
      permissions_ca
          ? read_property_file(properties, "access.builtin.Access-Permissions.governance", "governance", error)
          : std::nullopt;
  const auto permissions =
      governance ? read_property_file(properties, "access.builtin.Access-Permissions.permissions", "permissions", error)
                 : std::nullopt;
  if (!permissions) return error;

  // The identity: signed by the identity CA, in its validity, ours, with its key.
  const Cert ca = read_certificate(*identity_ca, error);
  if (!ca) return error;
  const Cert cert = read_certificate(*certificate, error);
  if (!cert) return error;
  {
    Store store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), ca.get());
    StoreCtx ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (now != 0) X509_STORE_CTX_set_time(ctx.get(), 0, static_cast<time_t>(now));
    if (X509_verify_cert(ctx.get()) != 1) {
      return "the identity certificate '" + certificate->path + "' does not hold against the identity CA '" +
             identity_ca->path + "': " + X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get()));
    }
  }
  const std::string cn = common_name(cert.get());
  if (!identity.empty() && cn != identity) {
    return "the identity certificate '" + certificate->path + "' is of '" + cn + "', not of '" + identity +
           "' (this program's identity)";
  }
  const Key key(PEM_read_bio_PrivateKey(memory_bio(private_key->text).get(), nullptr, nullptr, nullptr));
  if (!key) return "the private key '" + private_key->path + "' is not a PEM private key: " + openssl_error();
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    return "the private key '" + private_key->path + "' is not the key of '" + certificate->path + "'";
  }

  // Governance and permissions: signed by the permissions CA; the grant
  // names our subject and holds now.
  const Cert permissions_ca_cert = read_certificate(*permissions_ca, error);
  if (!permissions_ca_cert) return error;
  if (!verified_content(*governance, permissions_ca_cert.get(), now, error)) return error;
  const auto granted = verified_content(*permissions, permissions_ca_cert.get(), now, error);
  if (!granted) return error;
  const std::string subject = rfc2253_subject(cert.get());
  const std::string granted_subject = element(*granted, "subject_name");
  if (granted_subject != subject) {
    return "the permissions '" + permissions->path + "' grant '" + granted_subject + "', not '" + subject +
           "' (the identity certificate's subject)";
  }
  const auto not_before = xml_time(element(*granted, "not_before"));
  const auto not_after = xml_time(element(*granted, "not_after"));
  if (!not_before || !not_after) {
    return "the permissions '" + permissions->path + "' have no readable validity (not_before, not_after)";
  }
  if (at < *not_before || at > *not_after) {
    return "the permissions '" + permissions->path + "' are not valid now (valid " + element(*granted, "not_before") +
           " to " + element(*granted, "not_after") + " UTC)";
  }
  return {};
}

}  // namespace suspension::dds
