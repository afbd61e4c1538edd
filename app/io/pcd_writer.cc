#include "app/io/pcd_writer.hpp"

#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

namespace ramp::app {

void write_pcd_xyzirt(const std::string& path, const core::ScanSlice& scan) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw std::runtime_error("pcd: cannot write " + path);
  std::fprintf(f.get(),
               "# .PCD v0.7 - Point Cloud Data file format\n"
               "VERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\n"
               "TYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH %zu\nHEIGHT 1\n"
               "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA binary\n",
               scan.count, scan.count);
  constexpr std::size_t kRecord = 22;  // packed on disk, as PCL writes it
  std::vector<unsigned char> buf(scan.count * kRecord);
  for (std::size_t i = 0; i < scan.count; ++i) {
    const core::LidarPoint& p = scan.points[i];
    unsigned char* o = buf.data() + i * kRecord;
    std::memcpy(o + 0, &p.x_m, 4);
    std::memcpy(o + 4, &p.y_m, 4);
    std::memcpy(o + 8, &p.z_m, 4);
    std::memcpy(o + 12, &p.intensity, 4);
    std::memcpy(o + 16, &p.ring, 2);
    std::memcpy(o + 18, &p.time_s, 4);
  }
  if (!buf.empty() && std::fwrite(buf.data(), 1, buf.size(), f.get()) != buf.size()) {
    throw std::runtime_error("pcd: short write to " + path);
  }
  if (std::fflush(f.get()) != 0) throw std::runtime_error("pcd: flush failed for " + path);
}

}  // namespace ramp::app
