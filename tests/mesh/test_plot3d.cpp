#define BOOST_TEST_MODULE plot3d
#include <boost/test/unit_test.hpp>

#include "mesh/Plot3D.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace aeromol::mesh;
namespace fs = std::filesystem;

namespace {

// A scratch directory removed at the end of each test.
struct TempDir {
  fs::path dir;
  TempDir() {
    static int counter = 0;
    dir = fs::temp_directory_path() /
          ("aeromol_test_plot3d_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};

// Coordinates that do not survive a sloppy text round trip.
StructuredBlock makeBlock(int ni, int nj, int nk, double seed, bool planar = false) {
  StructuredBlock b(ni, nj, nk);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        Vec3& x = b.at(i, j, k);
        x[0] = i / 3.0 + 0.1 * std::sin(seed + i * 1.7 + j);
        x[1] = j * std::sqrt(2.0) - 1e-7 * std::cos(seed * i + k) + (i == 1 && j == 0 ? 1.234567890123456789e200 : 0.0);
        x[2] = planar ? 0.0 : k * M_PI + seed * 1e-300 * (i + 1);
      }
  if (!planar) b.at(0, 0, 0)[2] = -0.0;
  return b;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void requireBitwiseEqual(const std::vector<StructuredBlock>& a, const std::vector<StructuredBlock>& b) {
  BOOST_REQUIRE_EQUAL(a.size(), b.size());
  for (std::size_t n = 0; n < a.size(); ++n) {
    BOOST_REQUIRE(a[n].dims() == b[n].dims());
    std::size_t mismatches = 0;
    for (std::size_t p = 0; p < a[n].nodeCount(); ++p)
      for (int c = 0; c < 3; ++c)
        if (!sameBits(a[n].nodes()[p][c], b[n].nodes()[p][c])) ++mismatches;
    BOOST_TEST(mismatches == 0u, "block " << n << ": " << mismatches << " coordinates differ");
  }
}

// Little-endian byte writer for hand-made files.
struct ByteFile {
  std::string bytes;
  void i32(std::int32_t v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int s = 0; s < 32; s += 8) bytes.push_back(static_cast<char>((u >> s) & 0xff));
  }
  void f32(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int s = 0; s < 32; s += 8) bytes.push_back(static_cast<char>((u >> s) & 0xff));
  }
  void f64(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    for (int s = 0; s < 64; s += 8) bytes.push_back(static_cast<char>((u >> s) & 0xff));
  }
  void save(const std::string& path) const {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
};

void saveText(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

std::string readError(const std::string& path) {
  try {
    readPlot3D(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no exception>";
}

const Plot3DFormat kFormats[] = {Plot3DFormat::Formatted, Plot3DFormat::Unformatted, Plot3DFormat::Binary};
const char* formatName(Plot3DFormat f) {
  return f == Plot3DFormat::Formatted ? "formatted" : f == Plot3DFormat::Unformatted ? "unformatted" : "binary";
}

// Value (x, y or z) used by the hand-written files: node (i, j, k), coordinate c.
double handValue(int i, int j, int k, int c) { return 0.1 * (c + 1) + i + 10.0 * j + 100.0 * k + 0.3; }

}  // namespace

BOOST_AUTO_TEST_CASE(round_trip_3d_multiblock_all_formats) {
  TempDir tmp;
  // The third block is one plane thick but written in 3-D form (z kept).
  std::vector<StructuredBlock> blocks{makeBlock(5, 4, 3, 0.3), makeBlock(2, 3, 2, 1.1), makeBlock(3, 2, 1, 2.5)};
  for (Plot3DFormat f : kFormats) {
    BOOST_TEST_CONTEXT(formatName(f)) {
      const std::string path = tmp.file(std::string("grid3d_") + formatName(f) + ".xyz");
      writePlot3D(path, blocks, f);
      Plot3DFileInfo info;
      const auto back = readPlot3D(path, info);
      BOOST_TEST(static_cast<int>(info.format) == static_cast<int>(f));
      BOOST_TEST(!info.two_d);
      BOOST_TEST(info.has_block_count);
      BOOST_TEST(!info.has_iblank);
      BOOST_TEST(info.real_bytes == (f == Plot3DFormat::Formatted ? 0 : 8));
      requireBitwiseEqual(blocks, back);
    }
  }
}

BOOST_AUTO_TEST_CASE(round_trip_2d_multiblock_all_formats) {
  TempDir tmp;
  std::vector<StructuredBlock> blocks{makeBlock(6, 4, 1, 0.7, true), makeBlock(2, 5, 1, 1.9, true)};
  for (Plot3DFormat f : kFormats) {
    BOOST_TEST_CONTEXT(formatName(f)) {
      const std::string path = tmp.file(std::string("grid2d_") + formatName(f) + ".xy");
      writePlot3D(path, blocks, f, /*two_d=*/true);
      Plot3DFileInfo info;
      const auto back = readPlot3D(path, info);
      BOOST_TEST(static_cast<int>(info.format) == static_cast<int>(f));
      BOOST_TEST(info.two_d);
      BOOST_REQUIRE_EQUAL(back.size(), 2u);
      BOOST_TEST(back[0].nk() == 1);
      BOOST_TEST(back[0].dimension() == 2);
      requireBitwiseEqual(blocks, back);
    }
  }
}

BOOST_AUTO_TEST_CASE(two_d_write_rejects_thick_block) {
  TempDir tmp;
  const std::string path = tmp.file("bad2d.xy");
  BOOST_CHECK_EXCEPTION(writePlot3D(path, {makeBlock(3, 3, 2, 0.0)}, Plot3DFormat::Binary, true), std::runtime_error,
                        [&](const std::runtime_error& e) {
                          const std::string m = e.what();
                          return m.find(path) != std::string::npos && m.find("nk == 1") != std::string::npos;
                        });
}

BOOST_AUTO_TEST_CASE(unformatted_single_precision_single_block_by_hand) {
  // Single block without the block count, 4-byte reals: [ni nj nk] [x.. y.. z..].
  TempDir tmp;
  const int ni = 3, nj = 2, nk = 2, n = ni * nj * nk;
  ByteFile f;
  f.i32(12), f.i32(ni), f.i32(nj), f.i32(nk), f.i32(12);
  f.i32(n * 3 * 4);
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < nj; ++j)
        for (int i = 0; i < ni; ++i) f.f32(static_cast<float>(handValue(i, j, k, c)));
  f.i32(n * 3 * 4);
  const std::string path = tmp.file("single.x");
  f.save(path);

  Plot3DFileInfo info;
  const auto blocks = readPlot3D(path, info);
  BOOST_TEST(static_cast<int>(info.format) == static_cast<int>(Plot3DFormat::Unformatted));
  BOOST_TEST(info.real_bytes == 4);
  BOOST_TEST(!info.has_block_count);
  BOOST_TEST(!info.two_d);
  BOOST_REQUIRE_EQUAL(blocks.size(), 1u);
  BOOST_TEST(blocks[0].ni() == ni);
  BOOST_TEST(blocks[0].nj() == nj);
  BOOST_TEST(blocks[0].nk() == nk);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        for (int c = 0; c < 3; ++c)
          BOOST_TEST(blocks[0].at(i, j, k)[c] == static_cast<double>(static_cast<float>(handValue(i, j, k, c))));
}

BOOST_AUTO_TEST_CASE(unformatted_single_precision_multiblock_2d_with_iblank_by_hand) {
  TempDir tmp;
  const int dims[2][2] = {{3, 2}, {2, 4}};
  ByteFile f;
  f.i32(4), f.i32(2), f.i32(4);
  f.i32(16);
  for (auto& d : dims) f.i32(d[0]), f.i32(d[1]);
  f.i32(16);
  for (auto& d : dims) {
    const int n = d[0] * d[1];
    f.i32(n * (2 * 4 + 4));
    for (int c = 0; c < 2; ++c)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) f.f32(static_cast<float>(handValue(i, j, 0, c)));
    for (int p = 0; p < n; ++p) f.i32(1);  // iblank
    f.i32(n * (2 * 4 + 4));
  }
  const std::string path = tmp.file("multi2d.x");
  f.save(path);

  Plot3DFileInfo info;
  const auto blocks = readPlot3D(path, info);
  BOOST_TEST(static_cast<int>(info.format) == static_cast<int>(Plot3DFormat::Unformatted));
  BOOST_TEST(info.real_bytes == 4);
  BOOST_TEST(info.two_d);
  BOOST_TEST(info.has_iblank);
  BOOST_REQUIRE_EQUAL(blocks.size(), 2u);
  BOOST_TEST(blocks[1].ni() == 2);
  BOOST_TEST(blocks[1].nj() == 4);
  BOOST_TEST(blocks[1].nk() == 1);
  BOOST_TEST(blocks[1].at(1, 3)[0] == static_cast<double>(static_cast<float>(handValue(1, 3, 0, 0))));
  BOOST_TEST(blocks[1].at(1, 3)[1] == static_cast<double>(static_cast<float>(handValue(1, 3, 0, 1))));
  BOOST_TEST(blocks[1].at(1, 3)[2] == 0.0);
}

BOOST_AUTO_TEST_CASE(unformatted_big_endian_markers_by_hand) {
  TempDir tmp;
  std::string bytes;
  auto be32 = [&](std::uint32_t u) {
    for (int s = 24; s >= 0; s -= 8) bytes.push_back(static_cast<char>((u >> s) & 0xff));
  };
  auto be64 = [&](double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    for (int s = 56; s >= 0; s -= 8) bytes.push_back(static_cast<char>((u >> s) & 0xff));
  };
  be32(8), be32(2), be32(3), be32(8);
  be32(6 * 2 * 8);
  for (int c = 0; c < 2; ++c)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 2; ++i) be64(handValue(i, j, 0, c));
  be32(6 * 2 * 8);
  const std::string path = tmp.file("bigendian.x");
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  Plot3DFileInfo info;
  const auto blocks = readPlot3D(path, info);
  BOOST_TEST(info.big_endian);
  BOOST_TEST(info.two_d);
  BOOST_REQUIRE_EQUAL(blocks.size(), 1u);
  BOOST_TEST(blocks[0].at(1, 2)[0] == handValue(1, 2, 0, 0));
  BOOST_TEST(blocks[0].at(1, 2)[1] == handValue(1, 2, 0, 1));
}

BOOST_AUTO_TEST_CASE(binary_single_precision_detected_from_size) {
  TempDir tmp;
  const int dims[2][3] = {{2, 3, 2}, {3, 2, 2}};
  ByteFile f;
  f.i32(2);
  for (auto& d : dims) f.i32(d[0]), f.i32(d[1]), f.i32(d[2]);
  for (auto& d : dims)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
          for (int i = 0; i < d[0]; ++i) f.f32(static_cast<float>(handValue(i, j, k, c)));
  const std::string path = tmp.file("single.bin");
  f.save(path);
  Plot3DFileInfo info;
  const auto blocks = readPlot3D(path, info);
  BOOST_TEST(static_cast<int>(info.format) == static_cast<int>(Plot3DFormat::Binary));
  BOOST_TEST(info.real_bytes == 4);
  BOOST_REQUIRE_EQUAL(blocks.size(), 2u);
  BOOST_TEST(blocks[1].at(2, 1, 1)[2] == static_cast<double>(static_cast<float>(handValue(2, 1, 1, 2))));
}

BOOST_AUTO_TEST_CASE(formatted_single_block_2d_without_count_fortran_style) {
  // No block count, 2-D dims, Fortran D exponents, commas, and an iblank array.
  TempDir tmp;
  const std::string path = tmp.file("fortran2d.xy");
  saveText(path,
           "  3  2\n"
           " 0.0D+00, 0.5D+00, 1.0D+00\n 0.0D+00 0.5 1.0E0\n"
           " 0.0 0.0 0.0 1.0 1.0 1.25d0\n"
           " 1 1 1 1 1 1\n");
  Plot3DFileInfo info;
  const auto blocks = readPlot3D(path, info);
  BOOST_TEST(info.two_d);
  BOOST_TEST(!info.has_block_count);
  BOOST_TEST(info.has_iblank);
  BOOST_REQUIRE_EQUAL(blocks.size(), 1u);
  BOOST_TEST(blocks[0].ni() == 3);
  BOOST_TEST(blocks[0].nj() == 2);
  BOOST_TEST(blocks[0].at(1, 0)[0] == 0.5);
  BOOST_TEST(blocks[0].at(2, 1)[0] == 1.0);
  BOOST_TEST(blocks[0].at(2, 1)[1] == 1.25);
}

BOOST_AUTO_TEST_CASE(truncated_files_name_the_file) {
  TempDir tmp;
  const std::vector<StructuredBlock> blocks{makeBlock(4, 3, 2, 0.2), makeBlock(3, 3, 3, 0.9)};
  for (Plot3DFormat f : kFormats) {
    BOOST_TEST_CONTEXT(formatName(f)) {
      const std::string path = tmp.file(std::string("cut_") + formatName(f) + ".x");
      writePlot3D(path, blocks, f);
      // Cut inside the first block's data.
      const auto size = fs::file_size(path);
      fs::resize_file(path, size / 3);
      const std::string msg = readError(path);
      BOOST_TEST_INFO("message: " << msg);
      BOOST_TEST(msg.rfind(path + ": ", 0) == 0u);
      BOOST_TEST(msg.find("truncated") != std::string::npos);
      BOOST_TEST(msg.find("block 1 needs 4x3x2 points (x, y, z), found only") != std::string::npos);
      BOOST_TEST(msg.find('\n') == std::string::npos);
    }
  }
  const std::vector<StructuredBlock> planar{makeBlock(4, 3, 1, 0.2, true), makeBlock(3, 5, 1, 0.9, true)};
  for (Plot3DFormat f : kFormats) {
    BOOST_TEST_CONTEXT(formatName(f) << " 2-D") {
      const std::string path = tmp.file(std::string("cut2d_") + formatName(f) + ".x");
      writePlot3D(path, planar, f, /*two_d=*/true);
      fs::resize_file(path, fs::file_size(path) / 3);
      const std::string msg = readError(path);
      BOOST_TEST_INFO("message: " << msg);
      BOOST_TEST(msg.rfind(path + ": truncated Plot3D file: block 1 needs 4x3 points (x, y), found only", 0) == 0u);
    }
  }
  // Unformatted file cut exactly after the header records: the first block is missing entirely.
  const std::string path = tmp.file("header_only.x");
  writePlot3D(path, blocks, Plot3DFormat::Unformatted);
  fs::resize_file(path, 12 + 8 + 2 * 12);
  const std::string msg = readError(path);
  BOOST_TEST(msg.find(path) == 0u);
  BOOST_TEST(msg.find("block 1 needs 4x3x2 points (x, y, z), found only 0 values") != std::string::npos, msg);
}

BOOST_AUTO_TEST_CASE(formatted_truncated_message_counts_values) {
  TempDir tmp;
  const std::string path = tmp.file("grid.x");
  // One block of 4x3x1 needs 36 values; only 10 are present.
  saveText(path, "1\n4 3 1\n0.5 1.5 2.5 3.5 0.5 1.5 2.5 3.5 0.5 1.5\n");
  BOOST_TEST(readError(path) ==
             path + ": truncated Plot3D file: block 1 needs 4x3x1 points (x, y, z), found only 10 values");
}

BOOST_AUTO_TEST_CASE(missing_and_malformed_files) {
  TempDir tmp;
  const std::string missing = tmp.file("does_not_exist.x");
  std::string msg = readError(missing);
  BOOST_TEST(msg.find(missing) == 0u);
  BOOST_TEST(msg.find("no such file") != std::string::npos, msg);

  const std::string empty = tmp.file("empty.x");
  saveText(empty, "");
  BOOST_TEST(readError(empty).find(empty + ": empty file") == 0u);

  const std::string word = tmp.file("word.x");
  saveText(word, "1\n2 2 1\n0.0 1.0 0.0 abc\n");
  msg = readError(word);
  BOOST_TEST(msg.find(word + ": line 3:") == 0u, msg);
  BOOST_TEST(msg.find("'abc'") != std::string::npos, msg);

  const std::string zero = tmp.file("zero.x");
  saveText(zero, "1\n0 2 1\n0.0 1.0 0.0 1.0\n");
  msg = readError(zero);
  BOOST_TEST(msg.find(zero) == 0u);
  BOOST_TEST(msg.find("dimensions 0x2x1") != std::string::npos, msg);

  const std::string neg = tmp.file("neg.bin");
  ByteFile f;
  f.i32(1), f.i32(-3), f.i32(2), f.i32(2);
  for (int p = 0; p < 36; ++p) f.f64(0.5 * p);
  f.save(neg);
  msg = readError(neg);
  BOOST_TEST(msg.find(neg) == 0u);
  BOOST_TEST(msg.find("dimensions -3x2x2") != std::string::npos, msg);

  // Sizes inconsistent: a Fortran record of the wrong length for the block.
  const std::string bad = tmp.file("badrec.x");
  ByteFile g;
  g.i32(8), g.i32(2), g.i32(2), g.i32(8);
  g.i32(7 * 8);
  for (int p = 0; p < 7; ++p) g.f64(p);
  g.i32(7 * 8);
  g.save(bad);
  msg = readError(bad);
  BOOST_TEST(msg.find(bad) == 0u);
  BOOST_TEST(msg.find("record of 56 bytes; expected 64") != std::string::npos, msg);

  // A non-finite coordinate.
  const std::string nan = tmp.file("nan.x");
  saveText(nan, "2 2\n0.0 1.0 0.0 nan\n0.0 0.0 1.0 1.0\n");
  msg = readError(nan);
  BOOST_TEST(msg.find(nan + ": block 1: x coordinate of node (i=2, j=2, k=1)") == 0u, msg);

  // Too many values in a formatted file.
  const std::string extra = tmp.file("extra.x");
  saveText(extra, "2 2\n0.0 1.0 0.0 1.0 0.0 0.0 1.0 1.0 9.0 9.0 9.0 9.0 9.0\n");
  msg = readError(extra);
  BOOST_TEST(msg.find(extra) == 0u);
  BOOST_TEST(msg.find("too many") != std::string::npos, msg);
}

BOOST_AUTO_TEST_CASE(cfl3d_two_d_slice) {
  // CFL3D style: idim = 2, i along the span (y = 0 and y = 1), the grid in the x-z plane.
  const int nj = 5, nk = 4;
  StructuredBlock g(2, nj, nk);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < 2; ++i) g.at(i, j, k) = {j * 0.5 + 0.1 * k, static_cast<double>(i), k * 0.25 - 0.01 * j * j};

  // Through a file, as it would arrive from CFL3D.
  TempDir tmp;
  const std::string path = tmp.file("cfl3d.x");
  writePlot3D(path, {g}, Plot3DFormat::Unformatted);
  const auto read = readPlot3D(path);
  const StructuredBlock s = planarSliceFromCfl3d2D(read.at(0));
  BOOST_TEST(s.ni() == nj);
  BOOST_TEST(s.nj() == nk);
  BOOST_TEST(s.nk() == 1);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j) {
      BOOST_TEST(s.at(j, k)[0] == g.at(0, j, k)[0]);
      BOOST_TEST(s.at(j, k)[1] == g.at(0, j, k)[2]);
      BOOST_TEST(s.at(j, k)[2] == 0.0);
    }

  // The two-plane direction may be any index; here k, with the planes offset in z.
  StructuredBlock h(3, 4, 2);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) h.at(i, j, k) = {i + 0.2 * j, j * 1.5, -2.0 * k};
  const StructuredBlock t = planarSliceFromCfl3d2D(h);
  BOOST_TEST(t.ni() == 3);
  BOOST_TEST(t.nj() == 4);
  BOOST_TEST(t.at(2, 3)[0] == h.at(2, 3, 0)[0]);
  BOOST_TEST(t.at(2, 3)[1] == h.at(2, 3, 0)[1]);

  // Not a CFL3D 2-D grid: the planes differ by more than a constant offset.
  StructuredBlock bad = g;
  bad.at(1, 2, 3)[0] += 0.1;
  BOOST_CHECK_EXCEPTION(planarSliceFromCfl3d2D(bad), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("not a CFL3D 2-D grid") != std::string::npos;
  });
  // No index direction with two nodes.
  BOOST_CHECK_EXCEPTION(
      planarSliceFromCfl3d2D(StructuredBlock(3, 3, 3)), std::runtime_error,
      [](const std::runtime_error& e) { return std::string(e.what()).find("exactly 2 nodes") != std::string::npos; });
}

// One stray value after the coordinates of a formatted grid is named as such, not as truncation;
// a file cut inside an iblank array is still "truncated".
BOOST_AUTO_TEST_CASE(formatted_extra_value_is_named_as_extra) {
  TempDir t;
  const std::string path = t.file("extra.x");
  writePlot3D(path, {makeBlock(5, 4, 1, 0.3, true)}, Plot3DFormat::Formatted, true);
  { std::ofstream(path, std::ios::app) << " 0.5\n"; }
  std::string message;
  try {
    readPlot3D(path);
  } catch (const std::exception& e) {
    message = e.what();
  }
  BOOST_TEST(message.find(path) == 0u, message);
  BOOST_TEST(message.find("1 more than the 40 coordinates") != std::string::npos, message);
  BOOST_TEST(message.find("truncated") == std::string::npos, message);
}
