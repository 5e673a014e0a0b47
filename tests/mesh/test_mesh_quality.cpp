#define BOOST_TEST_MODULE mesh_quality
#include <boost/test/unit_test.hpp>

#include "mesh/MeshQuality.hpp"
#include "mesh/Metrics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

using namespace aeromol::mesh;
namespace tt = boost::test_tools;

namespace {

StructuredBlock cartesian(int ni, int nj, int nk, double dx, double dy, double dz) {
  StructuredBlock b(ni, nj, nk);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) b.at(i, j, k) = {i * dx, j * dy, nk == 1 ? 0.0 : k * dz};
  return b;
}

MeshQualityReport assess(const StructuredBlock& b) { return assessMesh(b, computeMetrics(b)); }

constexpr double kDeg = M_PI / 180.0;

}  // namespace

BOOST_AUTO_TEST_CASE(uniform_cartesian_2d) {
  const auto r = assess(cartesian(5, 4, 1, 1.0, 2.0, 0.0));
  BOOST_TEST(r.dim == 2);
  BOOST_TEST(r.cells == 12u);
  BOOST_TEST(r.min_volume == 2.0, tt::tolerance(1e-14));
  BOOST_TEST(r.max_volume == 2.0, tt::tolerance(1e-14));
  BOOST_TEST(r.max_aspect_ratio == 2.0, tt::tolerance(1e-14));
  BOOST_TEST(r.max_skew_deg == 0.0, tt::tolerance(1e-12));
  BOOST_TEST(r.max_skew_deg < 1e-12);
  BOOST_TEST(r.max_volume_ratio == 1.0, tt::tolerance(1e-14));
  const std::string text = r.toText();
  BOOST_TEST(text.find("cells: 12") != std::string::npos, text);
  BOOST_TEST(text.find("aspect ratio: 2") != std::string::npos, text);

  const auto sq = assess(cartesian(3, 3, 1, 0.5, 0.5, 0.0));
  BOOST_TEST(sq.max_aspect_ratio == 1.0, tt::tolerance(1e-14));
}

BOOST_AUTO_TEST_CASE(uniform_cartesian_3d) {
  const auto cube = assess(cartesian(4, 3, 5, 0.25, 0.25, 0.25));
  BOOST_TEST(cube.dim == 3);
  BOOST_TEST(cube.cells == 3u * 2u * 4u);
  BOOST_TEST(cube.max_aspect_ratio == 1.0, tt::tolerance(1e-12));
  BOOST_TEST(cube.max_skew_deg < 1e-12);
  BOOST_TEST(cube.max_volume_ratio == 1.0, tt::tolerance(1e-12));
  BOOST_TEST(cube.min_volume == 0.25 * 0.25 * 0.25, tt::tolerance(1e-12));

  const auto slab = assess(cartesian(3, 3, 3, 1.0, 1.0, 3.0));
  BOOST_TEST(slab.max_aspect_ratio == 3.0, tt::tolerance(1e-12));
  BOOST_TEST(slab.max_volume == 3.0, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(stretched_grid_volume_ratio) {
  // Geometric stretching in i with ratio 1.2: neighbouring cell areas differ by exactly that factor.
  const double ratio = 1.2;
  StructuredBlock b(8, 3);
  for (int j = 0; j < 3; ++j) {
    double x = 0.0, dx = 0.1;
    for (int i = 0; i < 8; ++i) {
      b.at(i, j) = {x, 0.1 * j, 0.0};
      x += dx;
      dx *= ratio;
    }
  }
  const auto r = assess(b);
  BOOST_TEST(r.max_volume_ratio == ratio, tt::tolerance(1e-12));
  BOOST_TEST(r.max_skew_deg < 1e-12);
  // Largest cell is the last in i: 0.1 * 1.2^6 long, 0.1 high.
  BOOST_TEST(r.max_aspect_ratio == std::pow(ratio, 6), tt::tolerance(1e-12));
  BOOST_TEST(r.max_aspect_cell.i == 6);
}

BOOST_AUTO_TEST_CASE(folded_cell_is_located) {
  // Pushing interior node (3, 4) of a unit grid by (-1.5, -1.5) folds only cell (2, 3), whose
  // upper-right corner it is; the other three cells touching the node keep positive area.
  StructuredBlock b = cartesian(7, 7, 1, 1.0, 1.0, 0.0);
  b.at(3, 4)[0] -= 1.5;
  b.at(3, 4)[1] -= 1.5;
  const BlockMetrics m = computeMetrics(b);
  BOOST_CHECK_EXCEPTION(requirePositiveVolumes(m, "folded"), std::runtime_error, [](const std::runtime_error& e) {
    const std::string msg = e.what();
    BOOST_TEST_MESSAGE(msg);
    return msg.find("folded") == 0 && msg.find("i=2, j=3") != std::string::npos;
  });
  const auto r = assessMesh(b, m);
  BOOST_TEST(r.min_volume < 0.0);
  BOOST_TEST(r.min_volume == -0.5, tt::tolerance(1e-12));
  BOOST_TEST(r.min_volume_cell.i == 2);
  BOOST_TEST(r.min_volume_cell.j == 3);
  BOOST_TEST(r.toText().find("NON-POSITIVE") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(sheared_blocks_give_shear_angle) {
  // 2-D: the j lines lean by 30 degrees, so every corner angle is 60 or 120 degrees.
  const double alpha = 30.0;
  StructuredBlock b(5, 4);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 5; ++i) b.at(i, j) = {0.5 * i + 0.8 * j * std::tan(alpha * kDeg), 0.8 * j, 0.0};
  const auto r = assess(b);
  BOOST_TEST(r.max_skew_deg == alpha, tt::tolerance(1e-10));
  BOOST_TEST(r.max_volume_ratio == 1.0, tt::tolerance(1e-12));
  // Edge lengths 0.5 (i) and 0.8 / cos(30 deg) (j).
  BOOST_TEST(r.max_aspect_ratio == 0.8 / std::cos(alpha * kDeg) / 0.5, tt::tolerance(1e-12));

  // 3-D: the k lines lean by 25 degrees towards +x; i-j stays orthogonal.
  const double beta = 25.0;
  StructuredBlock c(3, 4, 3);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) c.at(i, j, k) = {1.0 * i + 0.7 * k * std::tan(beta * kDeg), 1.0 * j, 0.7 * k};
  const auto s = assess(c);
  BOOST_TEST(s.max_skew_deg == beta, tt::tolerance(1e-10));
  BOOST_TEST(s.min_volume == 0.7, tt::tolerance(1e-12));
  BOOST_TEST(s.max_volume_ratio == 1.0, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(metrics_of_another_block_are_rejected) {
  const StructuredBlock a = cartesian(4, 4, 1, 1.0, 1.0, 0.0);
  const StructuredBlock b = cartesian(5, 4, 1, 1.0, 1.0, 0.0);
  BOOST_CHECK_THROW(assessMesh(a, computeMetrics(b)), std::invalid_argument);
}
