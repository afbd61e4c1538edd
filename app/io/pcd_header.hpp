// The header of a PCD v0.7 file up to its DATA line, checked, and where the
// fields ramp reads (x, y, z, intensity) sit in a point. Configuration-time
// only: allocates; throws std::runtime_error naming the file and the problem.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ramp::app {

// The header lines of a PCD file
// (https://pointclouds.org/documentation/tutorials/pcd_file_format.html) up to DATA, and where the
// point data starts.
struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  std::size_t points = 0;
  std::string data;  // "ascii" or "binary"
  std::size_t data_offset = 0;
};

// Where each of x, y, z, intensity sits in a point: byte offset (binary) and
// token index (ascii); -1 in want where the file has no such field.
struct PcdLayout {
  int want[4] = {-1, -1, -1, -1};
  std::vector<std::size_t> byte_at, token_at;
  std::size_t stride = 0, tokens = 0;
};

// The header lines of bytes (the whole file) up to DATA; throws where the
// DATA line has no newline.
PcdHeader parse_pcd_header(const std::string& path, const std::string& bytes);
// Fills COUNT when absent; throws where the lines disagree, a SIZE or COUNT is
// out of range or POINTS exceeds what file_bytes can hold.
void check_pcd_header(const std::string& path, PcdHeader& h, std::size_t file_bytes);
// Throws where x, y or z is missing or a read field is not float32 / float64.
PcdLayout pcd_layout(const std::string& path, const PcdHeader& h);

}  // namespace ramp::app
