#define BOOST_TEST_MODULE fuzz
#include <boost/test/unit_test.hpp>

// Bounded fuzzing with a fixed seed (a few seconds, label fast): random mutations of a valid case
// file, Plot3D grid and checkpoint are fed to their readers, which must either accept the input
// or refuse it with an exception whose message is one line naming the file; never crash, hang or
// allocate without bound (the sanitizer build runs the same loops, docs/verification.md).
// AEROMOL_FUZZ_SCALE multiplies the trial counts and moves the seeds (CTest fuzz_long, label
// verification: 20 times as many trials on other inputs, meant for the sanitizer build).
#include "analysis/CaseKeys.hpp"
#include "io/Checkpoint.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/Plot3D.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

using namespace aeromol;

namespace {
// The trial-count multiplier (>= 1) from AEROMOL_FUZZ_SCALE; the seeds move with it, so a long run
// tries other mutations than the fast one.
int fuzzScale() {
  const char* e = std::getenv("AEROMOL_FUZZ_SCALE");
  const int s = e ? std::atoi(e) : 1;
  return s >= 1 ? s : 1;
}
unsigned seed(unsigned base) { return base + 7919u * static_cast<unsigned>(fuzzScale() - 1); }
}  // namespace
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}
void put(const std::string& path, const std::string& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(b.data(), static_cast<std::streamsize>(b.size()));
}

// Flips, overwrites, inserts or deletes a few bytes, or truncates.
std::string mutate(std::string s, std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 4), byte(0, 255), count(1, 4);
  const int n = count(rng);
  for (int m = 0; m < n && !s.empty(); ++m) {
    std::uniform_int_distribution<std::size_t> at(0, s.size() - 1);
    switch (kind(rng)) {
      case 0: s[at(rng)] ^= static_cast<char>(1 << (byte(rng) % 8)); break;
      case 1: s[at(rng)] = static_cast<char>(byte(rng)); break;
      case 2: s.insert(at(rng), 1, static_cast<char>(byte(rng))); break;
      case 3: s.erase(at(rng), 1); break;
      default: s.resize(at(rng)); break;
    }
  }
  return s;
}

// The reader either succeeds or throws a one-line message; counts the refusals.
template <class F> void expectCleanOutcome(F&& read, const std::string& what, int& refused) {
  try {
    read();
  } catch (const std::exception& e) {
    ++refused;
    const std::string m = e.what();
    BOOST_TEST(!m.empty(), what);
    BOOST_TEST(m.find('\n') == std::string::npos, what << ": " << m);
  }
}

std::string tmp(const char* name) { return (fs::temp_directory_path() / name).string(); }

}  // namespace

BOOST_AUTO_TEST_CASE(case_reader) {
  const char* src = std::getenv("AEROMOL_SOURCE");
  const std::string text = slurp(std::string(src ? src : ".") + "/models/isogai_case_a.toml");
  BOOST_REQUIRE(!text.empty());
  std::mt19937 rng(seed(20261216));
  int refused = 0;
  for (int trial = 0; trial < 3000 * fuzzScale(); ++trial) {
    const std::string bad = mutate(text, rng);
    expectCleanOutcome([&] { analysis::readCaseString(bad, "fuzz.toml"); }, "case", refused);
  }
  BOOST_TEST(refused > 300);  // the mutations do reach the checks
}

BOOST_AUTO_TEST_CASE(plot3d_reader) {
  mesh::CMeshSpec spec;
  spec.ni = 41;
  spec.nj = 13;
  spec.airfoil_points = 25;
  const auto block = mesh::generateCMesh(mesh::Airfoil::byName("naca0012", ""), spec);
  std::mt19937 rng(seed(12));
  int refused = 0;
  for (const auto format : {mesh::Plot3DFormat::Formatted, mesh::Plot3DFormat::Unformatted, mesh::Plot3DFormat::Binary}) {
    const std::string good_path = tmp("aeromol_fuzz_good.x");
    mesh::writePlot3D(good_path, {block}, format, true);
    const std::string good = slurp(good_path);
    const std::string path = tmp("aeromol_fuzz.x");
    for (int trial = 0; trial < 300 * fuzzScale(); ++trial) {
      put(path, mutate(good, rng));
      expectCleanOutcome([&] { mesh::readPlot3D(path); }, "plot3d", refused);
    }
  }
  BOOST_TEST(refused > 100);
}

BOOST_AUTO_TEST_CASE(checkpoint_reader) {
  io::CheckpointWriter w;
  w.integer("step", 3);
  w.reals("flow_state", std::vector<double>(500, 1.25));
  w.text("case_values", "aeroelastic.qbar = 0.5\n");
  const std::string path = tmp("aeromol_fuzz_ckpt.bin");
  w.write(path);
  const std::string good = slurp(path);
  std::mt19937 rng(seed(7));
  int refused = 0, mutated = 0;
  for (int trial = 0; trial < 2000 * fuzzScale(); ++trial) {
    const std::string bad = mutate(good, rng);
    if (bad == good) continue;  // two flips of one bit
    ++mutated;
    put(path, bad);
    expectCleanOutcome(
        [&] {
          io::CheckpointReader r(path);
          r.reals("flow_state", 500);
          r.integer("step");
        },
        "checkpoint", refused);
  }
  BOOST_TEST(refused == mutated);  // every change is caught (header, checksum, sizes)
  BOOST_TEST(mutated > 1900);
}
