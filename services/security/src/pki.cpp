#include "wmr/security/pki.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <system_error>

namespace wmr::security {
namespace {

namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const noexcept { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

// The last OpenSSL error as text (and the queue emptied), or `fallback`.
std::string OpensslError(std::string_view fallback) {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return std::string{fallback};
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

const std::string* Find(const Properties& properties, std::string_view name) {
  for (const auto& [n, v] : properties) {
    if (n == name) return &v;
  }
  return nullptr;
}

std::string FileUri(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  return "file://" + (ec ? p : abs).lexically_normal().string();
}

// RFC 2253 text of a name, normalised for comparison: no spaces around ',' and '=', attribute
// types in upper case (what Fast DDS's comparison tolerates too).
std::string Normalise(std::string_view name) {
  std::string out;
  bool in_type = true;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == ' ' && (out.empty() || out.back() == ',' || out.back() == '=' ||
                     (i + 1 < name.size() && (name[i + 1] == ',' || name[i + 1] == '=')))) {
      continue;
    }
    if (c == '=') in_type = false;
    if (c == ',') in_type = true;
    out.push_back(in_type ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c);
  }
  return out;
}

std::string NameText(const X509_NAME* name) {
  Bio bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string TimeText(const ASN1_TIME* t) {
  Bio bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// Collects the problems of one check run; each file is named with the property that names it.
class Checker {
 public:
  explicit Checker(const Properties& properties) : properties_(properties) {}

  // The file a file:// property names, if it is there and readable.
  std::optional<fs::path> File(std::string_view property) {
    const std::string* value = Find(properties_, property);
    if (value == nullptr) {
      Problem(std::string{property} + " is not set");
      return std::nullopt;
    }
    if (value->rfind("file://", 0) != 0) {
      Problem(std::string{property} + " = '" + *value +
              "': Fast DDS reads only file://PATH (e.g. file:///etc/wmr/pki/plant/cert.pem)");
      return std::nullopt;
    }
    fs::path path = value->substr(7);
    std::ifstream probe(path, std::ios::binary);
    if (!probe) {
      std::error_code ec;
      Problem(std::string{property} + ": '" + path.string() + "' " +
              (fs::exists(path, ec) ? "cannot be read (permissions?)" : "does not exist"));
      return std::nullopt;
    }
    return path;
  }

  X509Ptr Certificate(std::string_view property, const fs::path& path) {
    Bio bio(BIO_new_file(path.c_str(), "r"));
    X509Ptr cert(bio ? PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!cert) {
      Problem(std::string{property} + ": '" + path.string() +
              "' is not a PEM certificate: " + OpensslError("unreadable"));
    }
    return cert;
  }

  // A store holding the CA certificate(s) of `path`.
  StorePtr Store(std::string_view property, const fs::path& path) {
    X509Ptr ca = Certificate(property, path);
    if (!ca) return nullptr;
    StorePtr store(X509_STORE_new());
    if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1) {
      Problem(std::string{property} + ": " + OpensslError("cannot build a store"));
      return nullptr;
    }
    return store;
  }

  void Plugin(std::string_view property, std::string_view wanted, std::string_view what) {
    const std::string* value = Find(properties_, property);
    if (value == nullptr) {
      Problem(std::string{property} + " is not set (" + std::string{what} +
              " is required: set it to " + std::string{wanted} + ")");
    } else if (*value != wanted) {
      Problem(std::string{property} + " = '" + *value + "': only " + std::string{wanted} +
              " is supported");
    }
  }

  // The content of an S/MIME document signed by a certificate of `store` (empty on failure).
  std::optional<std::string> SignedDocument(std::string_view property, const fs::path& path,
                                            X509_STORE* store) {
    Bio in(BIO_new_file(path.c_str(), "r"));
    BIO* content = nullptr;
    Pkcs7Ptr p7(in ? SMIME_read_PKCS7(in.get(), &content) : nullptr);
    Bio content_owner(content);
    if (!p7) {
      Problem(std::string{property} + ": '" + path.string() +
              "' is not an S/MIME signed document (sign it with openssl smime -sign -text): " +
              OpensslError("unreadable"));
      return std::nullopt;
    }
    Bio out(BIO_new(BIO_s_mem()));
    // PKCS7_TEXT: the document was signed as text/plain, as Fast DDS verifies it.
    if (PKCS7_verify(p7.get(), nullptr, store, content, out.get(), PKCS7_TEXT) != 1) {
      Problem(std::string{property} + ": '" + path.string() +
              "' is not signed by the permissions CA (" + OpensslError("bad signature") + ")");
      return std::nullopt;
    }
    char* data = nullptr;
    const long n = BIO_get_mem_data(out.get(), &data);
    return std::string(data, static_cast<std::size_t>(n));
  }

  void Problem(std::string p) { result.problems.push_back(std::move(p)); }

  CheckResult result;

 private:
  const Properties& properties_;
};

}  // namespace

Properties ParticipantProperties(const fs::path& pki_dir, std::string_view identity) {
  if (identity.empty() || identity.find('/') != std::string_view::npos || identity == "." ||
      identity == "..") {
    throw std::invalid_argument("DDS Security identity '" + std::string{identity} +
                                "': must be a component folder name of the PKI (plant, ...)");
  }
  const fs::path id = pki_dir / identity;
  return {
      {std::string{kAuthPlugin}, "builtin.PKI-DH"},
      {std::string{kIdentityCa}, FileUri(pki_dir / "identity_ca.pem")},
      {std::string{kIdentityCertificate}, FileUri(id / "cert.pem")},
      {std::string{kPrivateKey}, FileUri(id / "key.pem")},
      {std::string{kAccessPlugin}, "builtin.Access-Permissions"},
      {std::string{kPermissionsCa}, FileUri(pki_dir / "permissions_ca.pem")},
      {std::string{kGovernance}, FileUri(pki_dir / "governance.p7s")},
      {std::string{kPermissions}, FileUri(id / "permissions.p7s")},
      {std::string{kCryptoPlugin}, "builtin.AES-GCM-GMAC"},
  };
}

bool EnablesSecurity(const Properties& properties) {
  return std::any_of(properties.begin(), properties.end(),
                     [](const auto& p) { return p.first.rfind("dds.sec.", 0) == 0; });
}

CheckResult CheckProperties(const Properties& properties) {
  Checker c(properties);
  c.Plugin(kAuthPlugin, "builtin.PKI-DH", "authentication");
  c.Plugin(kAccessPlugin, "builtin.Access-Permissions", "access control");
  c.Plugin(kCryptoPlugin, "builtin.AES-GCM-GMAC", "encryption");

  const auto identity_ca = c.File(kIdentityCa);
  const auto cert_file = c.File(kIdentityCertificate);
  const auto key_file = c.File(kPrivateKey);
  const auto permissions_ca = c.File(kPermissionsCa);
  const auto governance = c.File(kGovernance);
  const auto permissions = c.File(kPermissions);

  X509Ptr cert = cert_file ? c.Certificate(kIdentityCertificate, *cert_file) : nullptr;
  if (cert) {
    c.result.subject = NameText(X509_get_subject_name(cert.get()));
    c.result.not_after = TimeText(X509_get0_notAfter(cert.get()));
  }
  if (StorePtr store = identity_ca ? c.Store(kIdentityCa, *identity_ca) : nullptr; store && cert) {
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    if (ctx && X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) == 1 &&
        X509_verify_cert(ctx.get()) != 1) {
      const int err = X509_STORE_CTX_get_error(ctx.get());
      c.Problem("the identity certificate '" + cert_file->string() + "' (" + c.result.subject +
                ") does not verify against the identity CA '" + identity_ca->string() +
                "': " + X509_verify_cert_error_string(err) +
                (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY
                     ? " (issued by another CA: make-pki.sh issues both from the same folder)"
                     : ""));
    }
    ERR_clear_error();
  }
  if (key_file && cert) {
    Bio bio(BIO_new_file(key_file->c_str(), "r"));
    KeyPtr key(bio ? PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!key) {
      c.Problem(std::string{kPrivateKey} + ": '" + key_file->string() +
                "' is not an unencrypted PEM private key: " + OpensslError("unreadable"));
    } else if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      c.Problem("the private key '" + key_file->string() + "' is not the key of the certificate '" +
                cert_file->string() + "' (a certificate and its key are issued together)");
    }
  }
  if (StorePtr store = permissions_ca ? c.Store(kPermissionsCa, *permissions_ca) : nullptr) {
    if (governance) c.SignedDocument(kGovernance, *governance, store.get());
    if (permissions) {
      const auto doc = c.SignedDocument(kPermissions, *permissions, store.get());
      if (doc && cert) {
        // Each <subject_name>…</subject_name> of the grants; one must be the certificate's.
        const std::string want = Normalise(c.result.subject);
        std::vector<std::string> seen;
        const std::string open = "<subject_name>", close = "</subject_name>";
        for (std::size_t at = doc->find(open); at != std::string::npos;
             at = doc->find(open, at + 1)) {
          const std::size_t from = at + open.size(), to = doc->find(close, from);
          if (to == std::string::npos) break;
          seen.push_back(doc->substr(from, to - from));
        }
        if (std::none_of(seen.begin(), seen.end(),
                         [&](const std::string& s) { return Normalise(s) == want; })) {
          std::string list;
          for (const auto& s : seen) list += (list.empty() ? "'" : ", '") + s + "'";
          c.Problem("the permissions '" + permissions->string() +
                    "' grant nothing to the certificate's subject '" + c.result.subject +
                    "' (grants: " + (list.empty() ? "none" : list) + ")");
        }
      }
    }
  }
  ERR_clear_error();
  return std::move(c.result);
}

std::string DescribeProblems(const CheckResult& result) {
  std::string s = "DDS Security: ";
  for (std::size_t i = 0; i < result.problems.size(); ++i) {
    s += (i == 0 ? "" : "; ") + result.problems[i];
  }
  s += " (scripts/make-pki.sh makes a consistent PKI; docs/SECURITY.md)";
  return s;
}

}  // namespace wmr::security
