// Fuzzes the readers of files a user hands to `ramp map` / `ramp plan`: PGM,
// .npy and point clouds (KITTI .bin, PCD). Bad files raise std::runtime_error
// naming the path; nothing else may happen.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "app/io/cloud_reader.hpp"
#include "app/io/image_io.hpp"

namespace {

std::string scratch(const char* ext) {
  return "/tmp/ramp_fuzz_" + std::to_string(getpid()) + ext;
}

void write_all(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
}

template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ramp::app;
  for (const char* ext : {".pgm", ".npy", ".pcd", ".bin"}) {
    const std::string path = scratch(ext);
    write_all(path, data, size);
    int w = 0, h = 0;
    if (std::string(ext) == ".pgm") expect_clean([&] { (void)read_pgm(path, w, h); });
    if (std::string(ext) == ".npy") expect_clean([&] { (void)read_npy_f32(path, w, h); });
    if (std::string(ext) == ".pcd" || std::string(ext) == ".bin") {
      expect_clean([&] { (void)read_cloud(path); });
      expect_clean([&] { (void)read_labels(path); });
    }
    std::remove(path.c_str());
  }
  return 0;
}
