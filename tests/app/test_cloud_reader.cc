// PCD and KITTI readers: good files read back, corrupt ones raise an error
// naming the file (never undefined behaviour: the fuzzer's findings).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/io/cloud_reader.hpp"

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

}  // namespace
}  // namespace ramp::app
