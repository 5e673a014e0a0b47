#define BOOST_TEST_MODULE checkpoint
#include <boost/test/unit_test.hpp>

// The checkpoint file format (io/Checkpoint.hpp): named sections round-trip exactly; a corrupt
// byte, a truncated file, a foreign or older file, a wrong or absurd length and a missing section
// are each refused with one line naming the file and what is wrong; a failed write leaves nothing.
#include "io/Checkpoint.hpp"
#include "io/Output.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

using namespace aeromol::io;
namespace fs = std::filesystem;

namespace {

std::string tmp(const char* name) { return (fs::temp_directory_path() / name).string(); }

std::string bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}
void put(const std::string& path, const std::string& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(b.data(), static_cast<std::streamsize>(b.size()));
}

std::string written() {
  const std::string path = tmp("aeromol_ckpt_test.bin");
  CheckpointWriter w;
  w.integer("step", 42);
  w.reals("state", {1.0, -2.5, std::numeric_limits<double>::denorm_min(), 1e300});
  w.integers("empty", {});
  w.write(path);
  return path;
}

template <class F> std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

BOOST_AUTO_TEST_CASE(round_trip_is_exact) {
  const auto path = written();
  const CheckpointReader r(path);
  BOOST_TEST(r.integer("step") == 42);
  const auto v = r.reals("state", 4);
  BOOST_TEST(v[0] == 1.0);
  BOOST_TEST(v[2] == std::numeric_limits<double>::denorm_min());
  BOOST_TEST(v[3] == 1e300);
  BOOST_TEST(r.integers("empty").empty());
  BOOST_TEST(!fs::exists(path + ".tmp"));
}

BOOST_AUTO_TEST_CASE(damage_is_refused_naming_the_file) {
  const auto path = written();
  const std::string good = bytes(path);
  auto refusal = [&](std::string b) {
    put(path, b);
    return errorOf([&] { CheckpointReader r(path); });
  };
  std::string b = good;
  b[b.size() - 3] ^= 0x10;  // a flipped bit in the last value
  BOOST_TEST(refusal(b).find("checksum mismatch") != std::string::npos);
  BOOST_TEST(refusal(good.substr(0, good.size() - 8)).find("truncated") != std::string::npos);
  BOOST_TEST(refusal(good + "x").find("trailing bytes") != std::string::npos);
  BOOST_TEST(refusal("not a checkpoint at all, just text").find("not an aeromol checkpoint") != std::string::npos);
  b = good;
  std::memcpy(b.data(), "aeromol-ckpt-1\0\0", 16);  // the format before sections and checksums
  BOOST_TEST(refusal(b).find("format version 1") != std::string::npos);
  for (int pad = 12; pad < 16; ++pad) {  // the magic's zero padding (outside the checksum)
    b = good;
    b[pad] = 'Q';
    BOOST_TEST(refusal(b).find("not an aeromol checkpoint") != std::string::npos, "byte " << pad);
  }
  const std::string e = refusal(good.substr(0, 10));
  BOOST_TEST(e.find(path) == 0u, e);
}

BOOST_AUTO_TEST_CASE(lengths_are_checked_before_allocating) {
  const auto path = written();
  const CheckpointReader r(path);
  const std::string e = errorOf([&] { r.reals("state", 5); });
  BOOST_TEST(e.find("state has 4 values, this case needs 5") != std::string::npos, e);
  BOOST_TEST(errorOf([&] { r.reals("absent"); }).find("no section 'absent'") != std::string::npos);
  BOOST_TEST(errorOf([&] { r.integers("state"); }).find("wrong type") != std::string::npos);
  // A section whose count claims 2^60 values (checksum made consistent): refused, not allocated.
  CheckpointWriter w;
  w.reals("state", {1.0});
  const std::string small = tmp("aeromol_ckpt_small.bin");
  w.write(small);
  std::string b = bytes(small);
  const std::size_t header = 40, count_at = header + 4 + 5 + 1;
  const std::uint64_t huge = 1ull << 60;
  std::memcpy(b.data() + count_at, &huge, 8);
  const std::uint64_t sum = fnv1a64(b.substr(header));
  std::memcpy(b.data() + 32, &sum, 8);
  put(small, b);
  const std::string e2 = errorOf([&] { CheckpointReader bad(small); });
  BOOST_TEST(e2.find("claims 1152921504606846976 values") != std::string::npos, e2);
}

BOOST_AUTO_TEST_CASE(failed_write_leaves_nothing) {
  CheckpointWriter w;
  w.integer("step", 1);
  const std::string path = tmp("aeromol_no_such_dir/x/checkpoint.bin");
  const std::string e = errorOf([&] { w.write(path); });
  BOOST_TEST(e.find(path + ": cannot open for writing") == 0u, e);
  BOOST_TEST(!fs::exists(path + ".tmp"));
}

// Outputs on a full disk (/dev/full) are an IoError naming the file, not an empty file and exit 0.
BOOST_AUTO_TEST_CASE(full_disk_is_an_error_naming_the_file) {
  if (!fs::exists("/dev/full")) return;
  const std::string link = tmp("aeromol_full.csv");
  fs::remove(link);
  fs::create_symlink("/dev/full", link);
  const std::string e = errorOf([&] {
    aeromol::io::CsvWriter w(link, {"a", "b"});
    w.row(std::vector<double>{1.0, 2.0});
    w.close();
  });
  fs::remove(link);
  BOOST_TEST(e.find(link + ": writing failed") == 0u, e);
}
