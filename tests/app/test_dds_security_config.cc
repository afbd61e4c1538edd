// dds.security and dds.require_security at configuration time: all six
// files or none, each readable, the problem naming the key, the value and
// what is allowed. And security given by Cyclone's own <Security> section
// (no dds.security): the participant detects it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "app/dds/dds_entities.hpp"
#include "config_problems.hpp"

namespace ramp::app {
namespace {

using test::any_contains;
using test::config_problems;

// A readable file for each key, in a directory of this test's own.
std::string file_for(const std::string& key) {
  const std::string path =
      ::testing::TempDir() + "/dds_sec_" + std::to_string(getpid()) + "_" + key + ".pem";
  std::ofstream(path) << "-----BEGIN CERTIFICATE-----\n";
  return path;
}

std::string security_yaml(const std::string& permissions) {
  std::string y = "dds:\n  security:\n";
  for (const auto& f : DdsSecurityParams::kFiles) {
    const std::string key(f.key);
    y += "    " + key + ": \"" + (key == "permissions" ? permissions : file_for(key)) + "\"\n";
  }
  return y;
}

TEST(DdsSecurityConfig, NoneGivenIsOff) {
  const Settings s = load_settings_text("dds:\n  require_security: true\n");
  EXPECT_FALSE(s.dds.security.configured());
  EXPECT_TRUE(s.dds.require_security);
}

TEST(DdsSecurityConfig, AllReadableIsTaken) {
  const std::string perm = file_for("permissions");
  const Settings s = load_settings_text(security_yaml(perm));
  EXPECT_TRUE(s.dds.security.configured());
  EXPECT_EQ(s.dds.security.permissions, perm);
  EXPECT_EQ(s.dds.security.identity_ca, file_for("identity_ca"));
}

TEST(DdsSecurityConfig, OneMissingIsNamed) {
  const auto problems = config_problems(security_yaml(""));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(
      any_contains(problems, "dds.security.permissions: found '', allowed: a readable file"))
      << problems[0];
}

TEST(DdsSecurityConfig, UnreadableIsNamedWithItsPath) {
  const auto problems = config_problems(security_yaml("/nonexistent/permissions.p7s"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(any_contains(problems,
                           "dds.security.permissions: found '/nonexistent/permissions.p7s', "
                           "allowed: a readable file (No such file or directory)"))
      << problems[0];
}

TEST(DdsSecurityConfig, DirectoryIsNotAFile) {
  const auto problems = config_problems(security_yaml(::testing::TempDir()));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(any_contains(problems, "dds.security.permissions: found '")) << problems[0];
  EXPECT_TRUE(any_contains(problems, "allowed: a readable file (")) << problems[0];
}

TEST(DdsSecurityConfig, RequireSecurityIsABool) {
  const auto problems = config_problems("dds:\n  require_security: maybe\n");
  EXPECT_TRUE(any_contains(problems, "dds.require_security")) << problems.size();
}

// The only participant of this process (Cyclone loads security once per
// domain and process): ramp's identity from scripts/security, given in the
// XML; required, and reported as Cyclone's.
TEST(DdsSecurityConfig, CycloneSecuritySectionIsDetected) {
  const std::string dir = ::testing::TempDir() + "/dds_sec_xml_" + std::to_string(getpid());
  ASSERT_EQ(std::system((std::string(RAMP_SOURCE_DIR) + "/scripts/security " + dir + "/keys > " +
                         dir + ".log")
                            .c_str()),
            0);
  const std::string k = "file:" + dir + "/keys/";
  std::ofstream(dir + "/cyclonedds.xml")
      << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\">"
      << "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
      << "<AllowMulticast>false</AllowMulticast></General><Security><Authentication>"
      << "<IdentityCA>" << k << "ca.cert.pem</IdentityCA><IdentityCertificate>" << k
      << "ramp/cert.pem</IdentityCertificate><PrivateKey>" << k
      << "ramp/key.pem</PrivateKey></Authentication><AccessControl><PermissionsCA>" << k
      << "ca.cert.pem</PermissionsCA><Governance>" << k << "governance.p7s</Governance>"
      << "<Permissions>" << k << "ramp/permissions.p7s</Permissions></AccessControl>"
      << "</Security></Domain></CycloneDDS>\n";
  const int domain = 20 + static_cast<int>(getpid() % 80);
  const dds::Participant p(domain, "file://" + dir + "/cyclonedds.xml", "", {}, true);
  EXPECT_EQ(p.security(), dds::SecurityMode::kCycloneXml);
  EXPECT_EQ(dds::security_mode_name(p.security()), "on (Cyclone <Security>)");
  EXPECT_EQ(std::system(("rm -rf " + dir).c_str()), 0);
}

}  // namespace
}  // namespace ramp::app
