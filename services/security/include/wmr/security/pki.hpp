#pragma once

// DDS Security for a participant: the Fast DDS properties that turn on the builtin plugins
// (authentication builtin.PKI-DH, access control builtin.Access-Permissions, encryption
// builtin.AES-GCM-GMAC) for one identity of a PKI made by scripts/make-pki.sh, and a check of the
// files those properties name, so that a bad PKI is reported in one clear message before Fast
// DDS refuses the participant. No DDS here: OpenSSL and files only. Set-up code.
// docs/SECURITY.md has the layout, the threat model and the rotation of a certificate.

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wmr::security {

// Fast DDS 2.9 property names (DDS Security 1.1, section 9 and Fast DDS's builtin plugins).
inline constexpr std::string_view kAuthPlugin = "dds.sec.auth.plugin";
inline constexpr std::string_view kAccessPlugin = "dds.sec.access.plugin";
inline constexpr std::string_view kCryptoPlugin = "dds.sec.crypto.plugin";
inline constexpr std::string_view kIdentityCa = "dds.sec.auth.builtin.PKI-DH.identity_ca";
inline constexpr std::string_view kIdentityCertificate =
    "dds.sec.auth.builtin.PKI-DH.identity_certificate";
inline constexpr std::string_view kPrivateKey = "dds.sec.auth.builtin.PKI-DH.private_key";
inline constexpr std::string_view kPermissionsCa =
    "dds.sec.access.builtin.Access-Permissions.permissions_ca";
inline constexpr std::string_view kGovernance =
    "dds.sec.access.builtin.Access-Permissions.governance";
inline constexpr std::string_view kPermissions =
    "dds.sec.access.builtin.Access-Permissions.permissions";

// Name, value; in the order Fast DDS gets them.
using Properties = std::vector<std::pair<std::string, std::string>>;

// make-pki.sh's layout: DIR/identity_ca.pem, DIR/permissions_ca.pem, DIR/governance.p7s and
// DIR/<identity>/{cert.pem,key.pem,permissions.p7s}. The values are file:// URIs of absolute
// paths (Fast DDS reads file://PATH only). Throws std::invalid_argument for an empty identity or
// one that is not a plain folder name.
Properties ParticipantProperties(const std::filesystem::path& pki_dir, std::string_view identity);

// True if any property is a dds.sec.* one (a profile that already turns security on).
bool EnablesSecurity(const Properties& properties);

// What CheckProperties found.
struct CheckResult {
  std::vector<std::string> problems;  // empty: every file is there and every signature verifies
  std::string subject;                // the identity certificate's subject (RFC 2253)
  std::string not_after;              // its expiry, e.g. "Dec 18 05:45:17 2027 GMT"
  bool ok() const noexcept { return problems.empty(); }
};

// Checks what Fast DDS will check at participant creation, with a message that says what to fix:
// the three builtin plugins are named; each file property is a file:// URI of a readable file;
// the identity certificate verifies against the identity CA (and is within its validity); the
// private key is the certificate's; the governance and the permissions are S/MIME documents
// signed by the permissions CA; the permissions grant the certificate's subject. Never throws.
CheckResult CheckProperties(const Properties& properties);

// The problems as one message: "DDS Security: <p1>; <p2>" with a hint to make-pki.sh.
std::string DescribeProblems(const CheckResult& result);

}  // namespace wmr::security
