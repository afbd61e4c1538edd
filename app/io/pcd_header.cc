#include "app/io/pcd_header.hpp"

#include <sstream>
#include <stdexcept>

namespace ramp::app {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

}  // namespace

PcdHeader parse_pcd_header(const std::string& path, const std::string& bytes) {
  PcdHeader h;
  std::istringstream header(bytes);
  std::string line;
  while (std::getline(header, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      for (std::string f; ls >> f;) h.fields.push_back(f);
    } else if (key == "SIZE") {
      for (int s; ls >> s;) h.sizes.push_back(s);
    } else if (key == "TYPE") {
      for (char t; ls >> t;) h.types.push_back(t);
    } else if (key == "COUNT") {
      for (int c; ls >> c;) h.counts.push_back(c);
    } else if (key == "POINTS") {
      ls >> h.points;
    } else if (key == "DATA") {
      ls >> h.data;
      // A DATA line without its newline leaves the stream at EOF, where
      // tellg() is -1: no point data follows (found by the fuzzer).
      const auto at = header.tellg();
      if (at < 0) fail(path, "DATA line is not terminated: no point data follows");
      h.data_offset = static_cast<std::size_t>(at);
      break;
    }
  }
  return h;
}

void check_pcd_header(const std::string& path, PcdHeader& h, std::size_t file_bytes) {
  if (h.data.empty()) fail(path, "no DATA line: not a PCD file");
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() ||
      h.counts.size() != h.fields.size()) {
    fail(path, "FIELDS, SIZE, TYPE and COUNT disagree");
  }
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    if (h.sizes[f] <= 0 || h.sizes[f] > 8 || h.counts[f] <= 0 || h.counts[f] > 65536) {
      fail(path, "field " + h.fields[f] + " has a bad SIZE or COUNT");
    }
  }
  // Every point takes at least one byte of the file: a POINTS count beyond
  // that is a corrupt header, refused before anything is allocated.
  if (h.points > file_bytes) fail(path, "POINTS exceeds what the file can hold");
}

PcdLayout pcd_layout(const std::string& path, const PcdHeader& h) {
  PcdLayout l;
  l.byte_at.resize(h.fields.size());
  l.token_at.resize(h.fields.size());
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    l.byte_at[f] = l.stride;
    l.token_at[f] = l.tokens;
    l.stride += static_cast<std::size_t>(h.sizes[f] * h.counts[f]);
    l.tokens += static_cast<std::size_t>(h.counts[f]);
    for (int k = 0; k < 4; ++k) {
      if (h.fields[f] == names[k]) {
        if (h.types[f] != 'F' || (h.sizes[f] != 4 && h.sizes[f] != 8)) {
          fail(path, "field " + h.fields[f] + " must be float32 or float64");
        }
        l.want[k] = static_cast<int>(f);
      }
    }
  }
  if (l.want[0] < 0 || l.want[1] < 0 || l.want[2] < 0) fail(path, "needs fields x, y and z");
  return l;
}

}  // namespace ramp::app
