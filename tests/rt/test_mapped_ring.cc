#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "ramp/rt/allocation_counter.hpp"
#include "ramp/rt/mapped_ring.hpp"
#include "ramp/rt/record_schema.hpp"

namespace ramp::rt {
namespace {

struct Sample {
  std::uint64_t seq = 0;
  std::int64_t wake_ns = 0;
  double x_m = 0.0;
  float v_mps = 0.0f;
  std::uint8_t state = 0;

  template <class V>
  void visit(V& v) const {
    v.field("seq", seq, "", "sequence");
    v.field("wake_ns", wake_ns, "ns", "time");
    v.field("x_m", x_m, "m", "position");
    v.field("v_mps", v_mps, "m/s", "speed");
    v.label("state", state, label_of, "a state");
  }
  static const char* label_of(int i) noexcept {
    constexpr const char* kNames[] = {"idle", "driving, fast"};
    return i < 2 ? kNames[i] : "?";
  }
};

std::string temp_path(const char* name) {
  return ::testing::TempDir() + "/" + name + "-" + std::to_string(getpid());
}

Sample from(const std::vector<unsigned char>& bytes) {
  Sample s;
  std::memcpy(&s, bytes.data(), sizeof s);
  return s;
}

TEST(MappedRing, KeepsTheNewestCapacityRecordsOldestFirst) {
  const std::string path = temp_path("ring");
  MappedRingWriter w;
  std::string error;
  ASSERT_EQ(w.open(path, sizeof(Sample), 8, record_schema<Sample>(), error), RingOpenStatus::kOk)
      << error;
  for (std::uint64_t i = 0; i < 21; ++i) {
    const Sample s{.seq = i,
                   .wake_ns = static_cast<std::int64_t>(i) * 50'000'000,
                   .x_m = 0.5 * static_cast<double>(i)};
    w.append(&s);
  }
  const RingContents c = read_ring_file(path);  // read while the writer is open
  EXPECT_EQ(c.header.appended, 21u);
  EXPECT_EQ(c.torn, 0u);
  ASSERT_EQ(c.records.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(from(c.records[i]).seq, 13 + i);
    EXPECT_DOUBLE_EQ(from(c.records[i]).x_m, 0.5 * static_cast<double>(13 + i));
  }
  std::remove(path.c_str());
}

TEST(MappedRing, TheFileCarriesTheSchemaItsReaderDecodesBy) {
  const std::string path = temp_path("schema");
  MappedRingWriter w;
  std::string error;
  ASSERT_EQ(w.open(path, sizeof(Sample), 4, record_schema<Sample>(), error), RingOpenStatus::kOk);
  const Sample s{.seq = 7, .wake_ns = -3, .x_m = 1.25, .v_mps = 2.5f, .state = 1};
  w.append(&s);
  const RingContents c = read_ring_file(path);
  const auto fields = parse_record_schema(c.schema, c.header.record_bytes);
  ASSERT_EQ(fields.size(), 5u);
  EXPECT_EQ(fields[0].name, "seq");
  EXPECT_EQ(fields[1].type, "i64");
  EXPECT_EQ(fields[2].unit, "m");
  EXPECT_EQ(fields[4].offset, offsetof(Sample, state));
  ASSERT_EQ(c.records.size(), 1u);
  const unsigned char* r = c.records[0].data();
  EXPECT_EQ(record_text(fields[0], r), "7");
  EXPECT_EQ(record_text(fields[1], r), "-3");
  EXPECT_EQ(record_text(fields[2], r), "1.25");
  EXPECT_DOUBLE_EQ(record_value(fields[3], r), 2.5);
  EXPECT_EQ(record_text(fields[4], r), "driving, fast");
  std::remove(path.c_str());
}

TEST(MappedRing, AppendAllocatesNothing) {
  const std::string path = temp_path("alloc");
  MappedRingWriter w;
  std::string error;
  ASSERT_EQ(w.open(path, sizeof(Sample), 64, record_schema<Sample>(), error), RingOpenStatus::kOk);
  Sample s;
  const AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    s.seq = static_cast<std::uint64_t>(i);
    w.append(&s);
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(w.appended(), 1000u);
  std::remove(path.c_str());
}

TEST(MappedRing, ATornSlotIsSkipped) {
  const std::string path = temp_path("torn");
  {
    MappedRingWriter w;
    std::string error;
    ASSERT_EQ(w.open(path, sizeof(Sample), 4, record_schema<Sample>(), error), RingOpenStatus::kOk);
    for (std::uint64_t i = 0; i < 3; ++i) {
      const Sample s{.seq = i};
      w.append(&s);
    }
  }
  // A writer that died mid-copy left the middle slot's tag at 0.
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  const std::uint64_t zero = 0;
  f.seekp(static_cast<std::streamoff>(kRingHeaderBytes + 1 * (8 + sizeof(Sample))));
  f.write(reinterpret_cast<const char*>(&zero), sizeof zero);
  f.close();
  const RingContents c = read_ring_file(path);
  EXPECT_EQ(c.torn, 1u);
  ASSERT_EQ(c.records.size(), 2u);
  EXPECT_EQ(from(c.records[0]).seq, 0u);
  EXPECT_EQ(from(c.records[1]).seq, 2u);
  std::remove(path.c_str());
}

TEST(MappedRing, AnUnwritablePathIsReportedNotThrown) {
  MappedRingWriter w;
  std::string error;
  EXPECT_EQ(w.open("/nonexistent-dir/ring", sizeof(Sample), 4, "", error),
            RingOpenStatus::kCannotOpen);
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(w.is_open());
  const Sample s;
  w.append(&s);  // a closed ring takes appends and drops them
  EXPECT_EQ(w.open("", sizeof(Sample), 4, "", error), RingOpenStatus::kOff);
}

TEST(MappedRing, AFullDiskIsFoundAtOpen) {
  // The file size limit stands in for a full disk: the allocation of the
  // whole file fails at open, never later on the control path.
  const std::string path = temp_path("full");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{.rlim_cur = 64 * 1024, .rlim_max = 64 * 1024};
    setrlimit(RLIMIT_FSIZE, &lim);
    MappedRingWriter w;
    std::string error;
    const RingOpenStatus st = w.open(path, 1024, 1000, "", error);
    _exit(st == RingOpenStatus::kNoSpace && !w.is_open() ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::remove(path.c_str());
}

TEST(MappedRing, NotARingFileIsRefusedWithItsName) {
  const std::string path = temp_path("notring");
  std::ofstream(path) << "platform: warthog\n";
  try {
    (void)read_ring_file(path);
    FAIL() << "a YAML file was read as a ring";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not a ramp recorder file"), std::string::npos);
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace ramp::rt
