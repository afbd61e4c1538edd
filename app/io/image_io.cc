#include "app/io/image_io.hpp"

#include <png.h>

#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ramp::app {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

// Bytes left from the current read position to the end of the file: sizes
// read from a header are checked against it before anything is allocated.
std::size_t remaining_bytes(std::ifstream& in) {
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  return here < 0 || end < here ? 0 : static_cast<std::size_t>(end - here);
}

std::ofstream open_out(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) fail(path, "cannot open for writing");
  return out;
}

// The .npy v1.0 header: magic, version, header length, a Python dict padded
// with spaces so the data starts on a 64-byte boundary.
std::string npy_header(const char* descr, int rows, int cols) {
  std::ostringstream dict;
  dict << "{'descr': '" << descr << "', 'fortran_order': False, 'shape': (" << rows << ", " << cols
       << "), }";
  std::string h = dict.str();
  const std::size_t preamble = 10;
  std::size_t total = preamble + h.size() + 1;
  h.append((64 - total % 64) % 64, ' ');
  h.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(h.size() & 0xFF));
  out.push_back(static_cast<char>((h.size() >> 8) & 0xFF));
  return out + h;
}

template <class T>
void write_npy_impl(const std::string& path, const char* descr, int rows, int cols,
                    const std::vector<T>& data) {
  if (rows < 0 || cols < 0 || data.size() != static_cast<std::size_t>(rows) * cols) {
    fail(path, "npy shape does not match the data size");
  }
  auto out = open_out(path);
  const auto header = npy_header(descr, rows, cols);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(reinterpret_cast<const char*>(data.data()),
            static_cast<std::streamsize>(data.size() * sizeof(T)));
  if (!out) fail(path, "write failed");
}

}  // namespace

void write_png(const std::string& path, int width, int height, const std::vector<Rgb>& pixels) {
  static_assert(sizeof(Rgb) == 3, "Rgb is passed to libpng as packed 8-bit RGB");
  if (width <= 0 || height <= 0 || pixels.size() != static_cast<std::size_t>(width) * height) {
    fail(path, "png size does not match the pixel count");
  }
  // libpng's simplified API: one call, errors reported in image.message.
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  if (png_image_write_to_file(&image, path.c_str(), 0, pixels.data(), 0, nullptr) == 0) {
    const std::string why = image.message;
    png_image_free(&image);
    fail(path, "cannot write png: " + why);
  }
}

void write_pgm(const std::string& path, int width, int height,
               const std::vector<std::uint8_t>& pixels) {
  if (width <= 0 || height <= 0 || pixels.size() != static_cast<std::size_t>(width) * height) {
    fail(path, "pgm size does not match the pixel count");
  }
  auto out = open_out(path);
  out << "P5\n" << width << ' ' << height << "\n255\n";
  out.write(reinterpret_cast<const char*>(pixels.data()),
            static_cast<std::streamsize>(pixels.size()));
  if (!out) fail(path, "write failed");
}

std::vector<std::uint8_t> read_pgm(const std::string& path, int& width, int& height) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  // Header tokens may be separated by whitespace and '#' comments.
  auto token = [&]() {
    std::string t;
    char c;
    while (in.get(c)) {
      if (c == '#') {
        std::string skip;
        std::getline(in, skip);
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!t.empty()) break;
        continue;
      }
      t.push_back(c);
    }
    return t;
  };
  if (token() != "P5") fail(path, "not a binary PGM (P5)");
  try {
    width = std::stoi(token());
    height = std::stoi(token());
    if (std::stoi(token()) != 255) fail(path, "only maxval 255 is supported");
  } catch (const std::logic_error&) {
    fail(path, "malformed PGM header");
  }
  if (width <= 0 || height <= 0 || width > 100000 || height > 100000) fail(path, "bad PGM size");
  if (static_cast<std::size_t>(width) * height > remaining_bytes(in)) fail(path, "PGM data truncated");
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height);
  in.read(reinterpret_cast<char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  if (in.gcount() != static_cast<std::streamsize>(pixels.size())) fail(path, "PGM data truncated");
  return pixels;
}

void write_npy(const std::string& path, int rows, int cols, const std::vector<float>& data) {
  write_npy_impl(path, "<f4", rows, cols, data);
}

void write_npy(const std::string& path, int rows, int cols, const std::vector<std::uint8_t>& data) {
  write_npy_impl(path, "|u1", rows, cols, data);
}

std::vector<float> read_npy_f32(const std::string& path, int& rows, int& cols) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  std::array<char, 10> pre{};
  in.read(pre.data(), pre.size());
  if (!in || std::memcmp(pre.data(), "\x93NUMPY", 6) != 0) fail(path, "not a .npy file");
  std::size_t header_len = 0;
  if (pre[6] == 1) {
    header_len = static_cast<unsigned char>(pre[8]) | (static_cast<unsigned char>(pre[9]) << 8);
  } else {
    std::array<char, 2> more{};
    in.read(more.data(), 2);
    header_len = static_cast<unsigned char>(pre[8]) | (static_cast<unsigned char>(pre[9]) << 8) |
                 (static_cast<unsigned char>(more[0]) << 16) |
                 (static_cast<std::size_t>(static_cast<unsigned char>(more[1])) << 24);
  }
  if (header_len > 65536 || header_len > remaining_bytes(in)) fail(path, "bad .npy header length");
  std::string header(header_len, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header_len));
  if (!in) fail(path, "truncated .npy header");
  if (header.find("'<f4'") == std::string::npos) fail(path, "dtype must be little-endian float32");
  if (header.find("'fortran_order': False") == std::string::npos) fail(path, "must be C order");
  const auto open = header.find('(');
  const auto close = header.find(')', open);
  if (open == std::string::npos || close == std::string::npos) fail(path, "no shape in header");
  std::istringstream shape(header.substr(open + 1, close - open - 1));
  char comma = 0;
  if (!(shape >> rows >> comma >> cols) || comma != ',' || rows < 0 || cols < 0) {
    fail(path, "shape must be 2-D");
  }
  if (static_cast<double>(rows) * cols * sizeof(float) > static_cast<double>(remaining_bytes(in))) {
    fail(path, "npy data truncated");
  }
  std::vector<float> data(static_cast<std::size_t>(rows) * cols);
  in.read(reinterpret_cast<char*>(data.data()),
          static_cast<std::streamsize>(data.size() * sizeof(float)));
  if (in.gcount() != static_cast<std::streamsize>(data.size() * sizeof(float))) {
    fail(path, "npy data truncated");
  }
  return data;
}

}  // namespace ramp::app
