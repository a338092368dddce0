// CheckProperties on real PKIs made by scripts/make-pki.sh (openssl): a good one passes, and each
// way a PKI goes wrong in the field is reported with the file and what to fix. The verdicts come
// from OpenSSL's own verification of files the script made, not from the code under test.
#include "wmr/security/pki.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace wmr::security {
namespace {

namespace fs = std::filesystem;

// The PKIs `session` (plant, controller) and `other` (plant, another CA), made by the ctest
// fixture wmr_security_make_test_pki with scripts/make-pki.sh; the cases only read them.
class PkiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::is_regular_file(Session() / "plant" / "cert.pem"))
        << "no test PKI in " << WMR_TEST_PKI
        << ": run the ctest fixture wmr_security_make_test_pki";
    scratch_ = fs::temp_directory_path() / ("wmr-pki-test-" + std::to_string(::getpid()));
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }
  static fs::path Session() { return fs::path(WMR_TEST_PKI) / "session"; }
  static fs::path Other() { return fs::path(WMR_TEST_PKI) / "other"; }

  static Properties With(Properties p, std::string_view name, const std::string& value) {
    for (auto& [n, v] : p) {
      if (n == name) v = value;
    }
    return p;
  }
  static std::string Uri(const fs::path& p) { return "file://" + p.string(); }
  static std::string All(const CheckResult& r) {
    std::string s;
    for (const auto& p : r.problems) s += p + "\n";
    return s;
  }

  fs::path scratch_;
};

TEST_F(PkiTest, AGoodIdentityPassesAndNamesItsSubject) {
  const CheckResult r = CheckProperties(ParticipantProperties(Session(), "plant"));
  EXPECT_TRUE(r.ok()) << All(r);
  EXPECT_EQ(r.subject, "CN=plant,O=wmr-hil");
  EXPECT_FALSE(r.not_after.empty());
}

TEST_F(PkiTest, PropertiesAreAbsoluteFileUrisOfTheLayout) {
  const Properties p = ParticipantProperties(Session(), "controller");
  ASSERT_EQ(p.size(), 9u);
  EXPECT_TRUE(EnablesSecurity(p));
  EXPECT_FALSE(EnablesSecurity({{"fastdds.other", "x"}}));
  bool saw_cert = false;
  for (const auto& [n, v] : p) {
    if (n == kIdentityCertificate) {
      saw_cert = true;
      EXPECT_EQ(v, Uri(Session() / "controller" / "cert.pem"));
    }
  }
  EXPECT_TRUE(saw_cert);
  EXPECT_THROW(ParticipantProperties(Session(), ""), std::invalid_argument);
  EXPECT_THROW(ParticipantProperties(Session(), "../plant"), std::invalid_argument);
}

TEST_F(PkiTest, AMissingFileIsNamedWithItsProperty) {
  const CheckResult r = CheckProperties(ParticipantProperties(Session(), "recorder"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(All(r).find(std::string{kIdentityCertificate} + ": '" +
                        (Session() / "recorder" / "cert.pem").string() + "' does not exist"),
            std::string::npos)
      << All(r);
  EXPECT_NE(DescribeProblems(r).find("make-pki.sh"), std::string::npos);
}

TEST_F(PkiTest, ACertificateOfAnotherCaDoesNotVerify) {
  Properties p = ParticipantProperties(Session(), "plant");
  p = With(p, kIdentityCertificate, Uri(Other() / "plant" / "cert.pem"));
  p = With(p, kPrivateKey, Uri(Other() / "plant" / "key.pem"));
  const CheckResult r = CheckProperties(p);
  ASSERT_EQ(r.problems.size(), 1u) << All(r);
  EXPECT_NE(r.problems[0].find("does not verify against the identity CA"), std::string::npos)
      << All(r);
  EXPECT_NE(r.problems[0].find("another CA"), std::string::npos) << All(r);
}

TEST_F(PkiTest, AKeyThatIsNotTheCertificatesIsRefused) {
  const Properties p = With(ParticipantProperties(Session(), "plant"), kPrivateKey,
                            Uri(Session() / "controller" / "key.pem"));
  const CheckResult r = CheckProperties(p);
  ASSERT_EQ(r.problems.size(), 1u) << All(r);
  EXPECT_NE(r.problems[0].find("is not the key of the certificate"), std::string::npos) << All(r);
}

TEST_F(PkiTest, PermissionsSignedByAnotherCaOrForAnotherSubjectAreRefused) {
  const Properties foreign = With(ParticipantProperties(Session(), "plant"), kPermissions,
                                  Uri(Other() / "plant" / "permissions.p7s"));
  const CheckResult r1 = CheckProperties(foreign);
  ASSERT_EQ(r1.problems.size(), 1u) << All(r1);
  EXPECT_NE(r1.problems[0].find("is not signed by the permissions CA"), std::string::npos)
      << All(r1);

  const Properties borrowed = With(ParticipantProperties(Session(), "plant"), kPermissions,
                                   Uri(Session() / "controller" / "permissions.p7s"));
  const CheckResult r2 = CheckProperties(borrowed);
  ASSERT_EQ(r2.problems.size(), 1u) << All(r2);
  EXPECT_NE(r2.problems[0].find("grant nothing to the certificate's subject 'CN=plant,O=wmr-hil'"),
            std::string::npos)
      << All(r2);
}

TEST_F(PkiTest, AnEditedGovernanceNoLongerVerifies) {
  const fs::path edited = scratch_ / "governance-edited.p7s";
  std::ifstream in(Session() / "governance.p7s");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find("<allow_unauthenticated_participants>false");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 41, "<allow_unauthenticated_participants>true ");
  std::ofstream(edited) << text;
  const CheckResult r =
      CheckProperties(With(ParticipantProperties(Session(), "plant"), kGovernance, Uri(edited)));
  ASSERT_EQ(r.problems.size(), 1u) << All(r);
  EXPECT_NE(r.problems[0].find("governance"), std::string::npos) << All(r);
  EXPECT_NE(r.problems[0].find("is not signed by the permissions CA"), std::string::npos) << All(r);
}

TEST_F(PkiTest, PluginsAndUrisAreChecked) {
  Properties p = ParticipantProperties(Session(), "plant");
  p = With(p, kCryptoPlugin, "builtin.NONE");
  p = With(p, kIdentityCa, (Session() / "identity_ca.pem").string());  // no file://
  std::erase_if(p, [](const auto& kv) { return kv.first == kAccessPlugin; });
  const CheckResult r = CheckProperties(p);
  const std::string all = All(r);
  EXPECT_NE(all.find(std::string{kCryptoPlugin} + " = 'builtin.NONE'"), std::string::npos) << all;
  EXPECT_NE(all.find(std::string{kAccessPlugin} + " is not set (access control is required"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("Fast DDS reads only file://PATH"), std::string::npos) << all;
}

}  // namespace
}  // namespace wmr::security
