#include "app/io/image_io.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace ramp::app {
namespace {

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ramp_test_" + name)).string();
}

TEST(ImageIo, PgmRoundTrip) {
  const std::vector<std::uint8_t> px = {0, 205, 254, 1, 2, 3};
  const auto path = temp_file("a.pgm");
  write_pgm(path, 3, 2, px);
  int w = 0, h = 0;
  EXPECT_EQ(read_pgm(path, w, h), px);
  EXPECT_EQ(w, 3);
  EXPECT_EQ(h, 2);
}

TEST(ImageIo, NpyRoundTripAndHeaderAlignment) {
  const std::vector<float> v = {1.0f, NAN, -2.5f, 4.0f, 5.0f, 6.0f};
  const auto path = temp_file("a.npy");
  write_npy(path, 2, 3, v);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ((bytes.size() - v.size() * 4) % 64, 0u) << "data starts on a 64-byte boundary";
  EXPECT_NE(bytes.find("'shape': (2, 3)"), std::string::npos);
  int r = 0, c = 0;
  const auto back = read_npy_f32(path, r, c);
  ASSERT_EQ(back.size(), v.size());
  EXPECT_EQ(r, 2);
  EXPECT_EQ(c, 3);
  EXPECT_TRUE(std::isnan(back[1]));
  EXPECT_EQ(back[2], -2.5f);
}

TEST(ImageIo, PngHasSignatureAndChunks) {
  const auto path = temp_file("a.png");
  write_png(path, 2, 2, {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {1, 2, 3}});
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_NE(bytes.find("IHDR"), std::string::npos);
  EXPECT_NE(bytes.find("IDAT"), std::string::npos);
  EXPECT_NE(bytes.find("IEND"), std::string::npos);
}

TEST(ImageIo, PngDecodesBackToTheSamePixels) {
  const auto path = temp_file("c.png");
  std::vector<Rgb> pixels(7 * 5);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    pixels[i] = {static_cast<std::uint8_t>(i * 7), static_cast<std::uint8_t>(255 - i),
                 static_cast<std::uint8_t>(i * i)};
  }
  write_png(path, 7, 5, pixels);
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_file(&image, path.c_str()), 0) << image.message;
  EXPECT_EQ(image.width, 7u);
  EXPECT_EQ(image.height, 5u);
  image.format = PNG_FORMAT_RGB;
  std::vector<Rgb> back(pixels.size());
  ASSERT_NE(png_image_finish_read(&image, nullptr, back.data(), 0, nullptr), 0) << image.message;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    EXPECT_EQ(back[i].r, pixels[i].r) << i;
    EXPECT_EQ(back[i].g, pixels[i].g) << i;
    EXPECT_EQ(back[i].b, pixels[i].b) << i;
  }
}

TEST(ImageIo, PngWriteErrorsNameThePath) {
  try {
    write_png("/nonexistent/dir/x.png", 1, 1, {{1, 2, 3}});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.png"), std::string::npos);
  }
  EXPECT_THROW(write_png(temp_file("d.png"), 2, 2, std::vector<Rgb>(3)), std::runtime_error);
}

TEST(ImageIo, ErrorsNameThePath) {
  int w, h;
  try {
    (void)read_pgm("/nonexistent/x.pgm", w, h);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.pgm"), std::string::npos);
  }
  EXPECT_THROW(write_npy(temp_file("b.npy"), 2, 2, std::vector<float>(3)), std::runtime_error);
}

}  // namespace
}  // namespace ramp::app
