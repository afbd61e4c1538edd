// Reads the nebula reference clouds (binary PCD, any float/uint fields).
#pragma once

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ramp::test {

struct PcdCloud {
  std::vector<std::string> fields;
  std::vector<int> sizes, offsets;
  std::vector<char> types;
  std::size_t points = 0, stride = 0;
  std::vector<unsigned char> data;
  double get(std::size_t i, const std::string& field) const {
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (fields[f] != field) continue;
      const unsigned char* p = data.data() + i * stride + offsets[f];
      if (types[f] == 'F' && sizes[f] == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      if (types[f] == 'F' && sizes[f] == 8) {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
      unsigned long long v = 0;
      std::memcpy(&v, p, sizes[f]);
      return static_cast<double>(v);
    }
    throw std::runtime_error("pcd: no field " + field);
  }
};

inline PcdCloud read_pcd(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path);
  PcdCloud c;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      std::string s;
      while (ls >> s) c.fields.push_back(s);
    } else if (key == "SIZE") {
      int s;
      while (ls >> s) c.sizes.push_back(s);
    } else if (key == "TYPE") {
      char s;
      while (ls >> s) c.types.push_back(s);
    } else if (key == "POINTS")
      ls >> c.points;
    else if (key == "DATA")
      break;
  }
  for (int s : c.sizes) {
    c.offsets.push_back(static_cast<int>(c.stride));
    c.stride += s;
  }
  c.data.resize(c.points * c.stride);
  f.read(reinterpret_cast<char*>(c.data.data()), static_cast<std::streamsize>(c.data.size()));
  if (static_cast<std::size_t>(f.gcount()) != c.data.size()) throw std::runtime_error("pcd short");
  return c;
}

}  // namespace ramp::test
