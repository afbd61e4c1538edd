// PCD and KITTI readers: good files read back, corrupt ones raise an error
// naming the file (never undefined behaviour: the fuzzer's findings).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/io/cloud_reader.hpp"
#include "app/io/pcd_header.hpp"

namespace ramp::app {
namespace {

std::string write_temp(const std::string& name, const std::string& bytes) {
  const auto path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

const char* kHeader =
    "VERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
    "WIDTH 2\nHEIGHT 1\nPOINTS 2\n";

std::string floats(std::initializer_list<float> v) {
  std::string out(v.size() * 4, '\0');
  std::memcpy(out.data(), std::data(v), out.size());
  return out;
}

TEST(CloudReader, BinaryAndAsciiPcdReadBack) {
  const auto bin =
      read_pcd(write_temp("ramp_bin.pcd", std::string(kHeader) + "DATA binary\n" +
                                              floats({1, 2, 3, 0.5f, 4, 5, 6, 0.25f})));
  ASSERT_EQ(bin.size(), 2u);
  EXPECT_FLOAT_EQ(bin[1].y_m, 5.0f);
  EXPECT_FLOAT_EQ(bin[1].intensity, 0.25f);
  const auto ascii = read_pcd(
      write_temp("ramp_ascii.pcd", std::string(kHeader) + "DATA ascii\n1 2 3 0.5\n4 5 6 0.25\n"));
  ASSERT_EQ(ascii.size(), 2u);
  EXPECT_FLOAT_EQ(ascii[0].z_m, 3.0f);
}

TEST(CloudReader, UnterminatedDataLineIsAnErrorNamingTheFile) {
  // The fuzzer's input: "DATA binary" then bytes with no newline; the data
  // offset was taken from a failed tellg() (-1).
  const auto path = write_temp("ramp_nonl.pcd", std::string(kHeader) + "DATA binary\x0b\x00\x80");
  try {
    (void)read_pcd(path);
    FAIL() << "read a PCD whose DATA line has no newline";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not terminated"), std::string::npos) << e.what();
  }
}

TEST(CloudReader, TruncatedBinaryDataIsAnError) {
  EXPECT_THROW((void)read_pcd(write_temp(
                   "ramp_trunc.pcd", std::string(kHeader) + "DATA binary\n" + floats({1, 2, 3}))),
               std::runtime_error);
}

// The header stages on their own: a field with COUNT 3 and a uint field the
// reader skips shift the byte offsets and token indices of the fields after them.
TEST(PcdHeader, LayoutSkipsFieldsItDoesNotRead) {
  const std::string bytes =
      "# comment\nFIELDS normal x ring y z\nSIZE 4 8 2 4 4\nTYPE F F U F F\n"
      "COUNT 3 1 1 1 1\nPOINTS 5\nDATA binary\n0123456789";
  PcdHeader h = parse_pcd_header("f.pcd", bytes);
  EXPECT_EQ(h.data, "binary");
  EXPECT_EQ(h.points, 5u);
  EXPECT_EQ(h.data_offset, bytes.size() - 10);
  check_pcd_header("f.pcd", h, bytes.size());
  const PcdLayout l = pcd_layout("f.pcd", h);
  EXPECT_EQ(l.want[0], 1);   // x
  EXPECT_EQ(l.want[1], 3);   // y
  EXPECT_EQ(l.want[2], 4);   // z
  EXPECT_EQ(l.want[3], -1);  // no intensity
  EXPECT_EQ(l.byte_at, (std::vector<std::size_t>{0, 12, 20, 22, 26}));
  EXPECT_EQ(l.token_at, (std::vector<std::size_t>{0, 3, 4, 5, 6}));
  EXPECT_EQ(l.stride, 30u);
  EXPECT_EQ(l.tokens, 7u);
}

TEST(PcdHeader, MissingCountIsOneAndTooManyPointsIsRefused) {
  const std::string bytes = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 99\nDATA ascii\n1 2 3\n";
  PcdHeader h = parse_pcd_header("g.pcd", bytes);
  check_pcd_header("g.pcd", h, 1000);
  EXPECT_EQ(h.counts, (std::vector<int>{1, 1, 1}));
  EXPECT_THROW(check_pcd_header("g.pcd", h, 50), std::runtime_error);
}

}  // namespace
}  // namespace ramp::app
