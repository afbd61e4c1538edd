// dds.security and dds.require_security at configuration time: all six
// files or none, each readable, the problem naming the key, the value and
// what is allowed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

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

}  // namespace
}  // namespace ramp::app
