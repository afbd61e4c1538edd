// Image and array files for people and for checks: PNG (RGB), PGM (8-bit
// grey, the ROS map_server format) and NumPy .npy (float32 / uint8, 2-D).
// Configuration-time / offline tools only: these allocate and throw.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ramp::app {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

// Row 0 of `pixels` is the TOP row of the picture. Throws std::runtime_error.
void write_png(const std::string& path, int width, int height, const std::vector<Rgb>& pixels);

// Binary P5 PGM, row 0 = top row (map_server convention). Throws on error.
void write_pgm(const std::string& path, int width, int height,
               const std::vector<std::uint8_t>& pixels);
// Reads P5 (maxval 255) PGM; throws with the path and reason on error.
std::vector<std::uint8_t> read_pgm(const std::string& path, int& width, int& height);

// 2-D .npy, C order, shape (rows, cols). Throws on error.
void write_npy(const std::string& path, int rows, int cols, const std::vector<float>& data);
void write_npy(const std::string& path, int rows, int cols, const std::vector<std::uint8_t>& data);
// Reads a 2-D little-endian float32 ('<f4') .npy in C order.
std::vector<float> read_npy_f32(const std::string& path, int& rows, int& cols);

}  // namespace ramp::app
