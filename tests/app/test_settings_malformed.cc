// Malformed configuration files: every shape gives a ConfigError naming the
// place, never an abort (issue: `? [a, b]` keys terminated check-config).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/config/settings.hpp"

namespace ramp::app {
namespace {

// Problems of a text, or {"<no error>"} when it loaded.
std::vector<std::string> problems_of(const std::string& yaml) {
  try {
    (void)load_settings_text(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {"<no error>"};
}

bool any_contains(const std::vector<std::string>& lines, const std::string& needle) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.find(needle) != std::string::npos; });
}

std::string joined(const std::vector<std::string>& lines) {
  std::string all;
  for (const auto& l : lines) all += l + "\n";
  return all;
}

TEST(SettingsMalformed, ComplexKeyAtTheTopIsReportedWithItsPlace) {
  const auto p = problems_of("? [a, b]\n: 1\nmap:\n  resolution_m: 0.2\n");
  ASSERT_EQ(p.size(), 1u) << joined(p);
  EXPECT_NE(p[0].find("test.yaml: top level: found a key <a list> (line 1, column 3)"),
            std::string::npos)
      << p[0];
}

TEST(SettingsMalformed, ComplexKeyInASectionNamesTheSection) {
  const auto p = problems_of("map:\n  resolution_m: 0.2\n  ? {x: 1}\n  : 2\n");
  ASSERT_EQ(p.size(), 1u) << joined(p);
  EXPECT_NE(p[0].find("map: found a key <a mapping> (line 3, column 5)"), std::string::npos)
      << p[0];
}

// A second document would be silently ignored by a one-document reader: the
// keys after the '---' never applied.
TEST(SettingsMalformed, ASecondYamlDocumentIsRefusedWithItsPlace) {
  const auto p =
      problems_of("map:\n  resolution_m: 0.2\n---\nvehicle:\n  max_wheel_speed_mps: 1\n");
  ASSERT_EQ(p.size(), 1u) << joined(p);
  EXPECT_NE(p[0].find("test.yaml: the file holds more than one YAML document, the second at "
                      "(line 3"),  // its --- line
            std::string::npos)
      << p[0];
  EXPECT_NE(p[0].find("allowed: one document"), std::string::npos) << p[0];
  EXPECT_TRUE(any_contains(problems_of("a: 1\n---\n---\n"), "holds more than one YAML document"));
  // A malformed stream that yaml-cpp reads as documents without end (the
  // scenario fuzzer's hang under YAML::LoadAll) is refused, not looped on.
  EXPECT_TRUE(any_contains(problems_of("# x\n  count:\n  shape: s\n,  size_min_m: 0.6\n"), "YAML"));
  // One document with its optional start and end markers is one document.
  EXPECT_EQ(problems_of("---\nmap:\n  resolution_m: 0.2\n...\n"),
            std::vector<std::string>{"<no error>"});
}

TEST(SettingsMalformed, SequenceWhereAMappingIsExpected) {
  EXPECT_TRUE(any_contains(problems_of("- map\n- planner\n"),
                           "top level must be a mapping of sections, found <a list> (line 1"));
  EXPECT_TRUE(any_contains(problems_of("planner:\n  - alpha\n"),
                           "planner: found '<a list>', allowed: a mapping of keys (line 2"));
  EXPECT_TRUE(
      any_contains(problems_of("planner:\n  alpha: [1, 2]\n"), "planner.alpha: found '<a list>'"));
}

TEST(SettingsMalformed, AnchorAndAliasLoopsAreRejectedNotFollowed) {
  // A self-referencing alias, in an unknown key and in a known section.
  EXPECT_TRUE(any_contains(problems_of("a: &x [*x]\n"), "a: unknown key"));
  EXPECT_TRUE(any_contains(problems_of("map: &m\n  inner: *m\n"), "map.inner: unknown key"));
  EXPECT_TRUE(any_contains(problems_of("lidar:\n  allowed_sources: &s [*s]\n"),
                           "lidar.allowed_sources: found '<a list>'"));
  // An alias to an anchor never defined is a syntax error, not a crash.
  EXPECT_TRUE(any_contains(problems_of("map: *nowhere\n"), "YAML syntax error"));
}

TEST(SettingsMalformed, DuplicateKeyIsReported) {
  EXPECT_TRUE(any_contains(problems_of("map:\n  resolution_m: 0.2\n  resolution_m: 0.3\n"),
                           "map.resolution_m (line 3, column 3): key given more than once"));
}

TEST(SettingsMalformed, BinaryGarbageIsAConfigError) {
  // Fixed-seed bytes (a linear congruential generator): the same every run.
  std::uint32_t state = 12345;
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes(64 + trial * 7, '\0');
    for (auto& c : bytes) {
      state = state * 1664525u + 1013904223u;
      c = static_cast<char>(state >> 24);
    }
    const auto p = problems_of(bytes);
    EXPECT_FALSE(p.empty());
    for (const auto& line : p) EXPECT_EQ(line.rfind("test.yaml: ", 0), 0u) << line;
  }
}

TEST(SettingsMalformed, EmptyFileIsRefusedButEmptyOverridesAreDefaults) {
  const auto path = std::filesystem::temp_directory_path() / "ramp_empty_config.yaml";
  { std::ofstream(path) << "\n  \n"; }
  try {
    (void)load_settings_file(path.string());
    ADD_FAILURE() << "an empty robot config loaded";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(any_contains(e.problems(), "the file is empty")) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_NO_THROW((void)load_settings_text("", "overrides"));
}

TEST(SettingsMalformed, TenMegabyteFileIsRefusedWithItsSize) {
  std::string big = "map:\n  resolution_m: 0.2\n";
  while (big.size() < 10u << 20) big += "# padding padding padding padding padding padding\n";
  const auto p = problems_of(big);
  ASSERT_EQ(p.size(), 1u) << joined(p);
  EXPECT_NE(p[0].find("allowed: at most 1048576 bytes"), std::string::npos) << p[0];
}

TEST(SettingsMalformed, ManyProblemsAreCappedWithACount) {
  std::string many;
  for (int i = 0; i < 500; ++i) many += "key" + std::to_string(i) + ": 1\n";
  const auto p = problems_of(many);
  EXPECT_EQ(p.size(), 51u);
  EXPECT_TRUE(any_contains(p, "... and 450 more problems"));
}

TEST(SettingsMalformed, DeepNestingIsAConfigError) {
  const std::string deep = "map: " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  EXPECT_FALSE(problems_of(deep).empty());
}

}  // namespace
}  // namespace ramp::app
