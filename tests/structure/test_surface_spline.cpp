#define BOOST_TEST_MODULE surface_spline
#include <boost/test/unit_test.hpp>

// The infinite-plate spline (structure/SurfaceSpline.hpp) and the transfer of the AGARD 445.6
// finite-element modes to aeromol's axes (structure/FiniteElementModes.hpp): interpolation of the
// data, exactness for linear fields, rejection of degenerate sites, and the accuracy on the real
// mode table measured by leaving span stations out.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "structure/FiniteElementModes.hpp"
#include "structure/SurfaceSpline.hpp"

using namespace aeromol;
using structure::PlanePoint;

namespace {

std::string modeTable() {
  const char* s = std::getenv("AEROMOL_SOURCE");
  return std::string(s ? s : ".") + "/models/agard445.6/agard_modes.csv";
}

constexpr double kRootChord = 0.5587;

}  // namespace

BOOST_AUTO_TEST_CASE(interpolates_the_data_and_reproduces_linear_fields) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  std::vector<PlanePoint> p;
  for (int i = 0; i < 40; ++i) p.push_back({u(rng), u(rng)});
  Eigen::MatrixXd f(40, 2);
  for (int i = 0; i < 40; ++i) {
    f(i, 0) = std::sin(p[i][0]) * std::cos(2.0 * p[i][1]);  // a smooth field
    f(i, 1) = 0.3 - 1.5 * p[i][0] + 2.5 * p[i][1];          // a linear field
  }
  const structure::SurfaceSpline s(p, f);
  BOOST_TEST(s.fieldCount() == 2u);
  double at_sites = 0.0, linear = 0.0;
  for (int i = 0; i < 40; ++i) {
    const auto v = s(p[i]);
    at_sites = std::max({at_sites, std::fabs(v(0) - f(i, 0)), std::fabs(v(1) - f(i, 1))});
  }
  for (int t = 0; t < 50; ++t) {
    const PlanePoint q{3.0 * u(rng) - 1.0, 3.0 * u(rng) - 1.0};  // inside and outside the sites
    linear = std::max(linear, std::fabs(s(q)(1) - (0.3 - 1.5 * q[0] + 2.5 * q[1])));
  }
  BOOST_TEST(at_sites < 1e-10);
  BOOST_TEST(linear < 1e-10);
}

BOOST_AUTO_TEST_CASE(degenerate_sites_are_refused) {
  Eigen::MatrixXd f = Eigen::MatrixXd::Ones(3, 1);
  BOOST_CHECK_THROW(structure::SurfaceSpline({{0, 0}, {1, 1}, {2, 2}}, f), std::invalid_argument);  // collinear
  BOOST_CHECK_THROW(structure::SurfaceSpline({{0, 0}, {0, 0}, {1, 0}}, f), std::invalid_argument);  // coincident
  BOOST_CHECK_THROW(structure::SurfaceSpline({{0, 0}, {1, 0}}, Eigen::MatrixXd::Ones(2, 1)), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(agard_table_is_read) {
  const auto fe = structure::readModeTable(modeTable());
  BOOST_TEST(fe.points.size() == 1591u);
  BOOST_TEST(fe.modeCount() == 4u);
  // The wing is clamped at the root: every mode nearly vanishes there (the surface points of the
  // root section move by up to 2e-4 of the largest deflection).
  double root = 0.0, tip = 0.0;
  for (std::size_t i = 0; i < fe.points.size(); ++i)
    for (std::size_t m = 0; m < 4; ++m) {
      const double d = std::fabs(fe.shapes[m][i][2]);
      (fe.points[i][1] == 0.0 ? root : tip) = std::max(fe.points[i][1] == 0.0 ? root : tip, d);
    }
  BOOST_TEST(root < 1e-3 * tip);
}

BOOST_AUTO_TEST_CASE(agard_modes_at_the_sites_and_between_span_stations) {
  const auto fe = structure::readModeTable(modeTable());
  // Interpolation: on the table's points at least 1 mm apart in plan (one of each upper/lower
  // pair), the spline passes through the data.
  structure::FiniteElementModes sparse;
  sparse.shapes.resize(4);
  for (std::size_t i = 0; i < fe.points.size(); ++i) {
    bool near = false;
    for (const auto& q : sparse.points) near = near || std::hypot(q[0] - fe.points[i][0], q[1] - fe.points[i][1]) < 1e-3;
    if (near) continue;
    sparse.points.push_back(fe.points[i]);
    for (std::size_t m = 0; m < 4; ++m) sparse.shapes[m].push_back(fe.shapes[m][i]);
  }
  BOOST_TEST(sparse.points.size() > 300u);
  std::vector<structure::Vec3> targets;
  for (const auto& p : sparse.points) targets.push_back({p[0] / kRootChord, p[2] / kRootChord, p[1] / kRootChord});
  const auto shapes = structure::interpolateModes(sparse, 4, kRootChord, targets);
  BOOST_REQUIRE(shapes.modeCount() == 4u);
  for (std::size_t m = 0; m < 4; ++m) {
    double err = 0.0, peak = 0.0;
    for (std::size_t i = 0; i < sparse.points.size(); ++i) {
      // aeromol (dx, dy, dz) in root chords = file (dX, dZ, dY) in metres / 0.5587
      const auto& d = sparse.shapes[m][i];
      err = std::max({err, std::fabs(shapes[m][i][0] * kRootChord - d[0]), std::fabs(shapes[m][i][1] * kRootChord - d[2]),
                      std::fabs(shapes[m][i][2] * kRootChord - d[1])});
      peak = std::max(peak, std::fabs(d[2]));
    }
    BOOST_TEST_CONTEXT("mode " << m + 1) { BOOST_TEST(err < 1e-9 * peak); }
  }
  // Leave every other span station out and predict the normal displacement there: the spline's
  // error at twice the table's spacing, against the mode's largest deflection (measured: 1.1, 2.7,
  // 3.3 and 3.1 % for modes 1-4; at the table's own spacing the error is smaller).
  std::map<long long, int> station;
  for (const auto& p : fe.points) station.emplace(std::llround(p[1] * 1e4), 0);
  int n = 0;
  for (auto& [y, idx] : station) idx = n++;
  structure::FiniteElementModes kept;
  kept.shapes.resize(4);
  std::vector<std::size_t> left_out;
  for (std::size_t i = 0; i < fe.points.size(); ++i) {
    const int s = station[std::llround(fe.points[i][1] * 1e4)];
    // The tip cap's many close stations are kept (its points carry the cap's shape).
    if (s % 2 == 1 && fe.points[i][1] < 0.70) {
      left_out.push_back(i);
      continue;
    }
    kept.points.push_back(fe.points[i]);
    for (std::size_t m = 0; m < 4; ++m) kept.shapes[m].push_back(fe.shapes[m][i]);
  }
  BOOST_REQUIRE(left_out.size() > 300u);
  std::vector<structure::Vec3> probes;
  for (std::size_t i : left_out)
    probes.push_back({fe.points[i][0] / kRootChord, fe.points[i][2] / kRootChord, fe.points[i][1] / kRootChord});
  const auto predicted = structure::interpolateModes(kept, 4, kRootChord, probes);
  for (std::size_t m = 0; m < 4; ++m) {
    double err = 0.0, peak = 0.0;
    for (std::size_t t = 0; t < left_out.size(); ++t)
      err = std::max(err, std::fabs(predicted[m][t][1] * kRootChord - fe.shapes[m][left_out[t]][2]));
    for (const auto& d : fe.shapes[m]) peak = std::max(peak, std::fabs(d[2]));
    BOOST_TEST_MESSAGE("mode " << m + 1 << ": leave-out error " << err / peak << " of the largest deflection");
    BOOST_TEST_CONTEXT("mode " << m + 1) { BOOST_TEST(err < 0.05 * peak); }
  }
}

BOOST_AUTO_TEST_CASE(malformed_tables_name_file_and_line) {
  const std::string path = (std::filesystem::temp_directory_path() / "surface_spline_bad.csv").string();
  {
    std::ofstream f(path);
    f << "header\n1, 0, 0, 0, 1, 2, 3\n2, 1, 0, 0, 1, 2, x\n";
  }
  try {
    structure::readModeTable(path);
    BOOST_FAIL("accepted");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()) == path + ":3: \"x\" is not a finite number");
  }
  {
    std::ofstream f(path);
    f << "header\n1, 0, 0, 0, 1, 2, 3\n2, 1, 0, 0, 1, 2\n";
  }
  try {
    structure::readModeTable(path);
    BOOST_FAIL("accepted");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()) == path + ":3: 6 columns where the first data line has 7");
  }
  BOOST_CHECK_THROW(structure::readModeTable("no_such_table.csv"), std::runtime_error);
}
