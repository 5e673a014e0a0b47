// Flutter point by quadratic interpolation of the damping, and the automatic sweep refinement.
#define BOOST_TEST_MODULE flutter
#include <boost/test/unit_test.hpp>

#include "analysis/Flutter.hpp"

#include <cmath>

using namespace aeromol::analysis;

BOOST_AUTO_TEST_CASE(exact_for_a_quadratic_damping_curve) {
  auto sigma = [](double q) { return 0.05 * (q - 0.47) * (q + 0.3); };
  std::vector<double> q{0.8, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7}, s;  // unsorted on purpose
  for (double v : q) s.push_back(sigma(v));
  const auto f = flutterByQuadraticInterpolation(q, s);
  BOOST_REQUIRE(f.has_value());
  BOOST_TEST(std::fabs(f->qbar - 0.47) < 1e-12);
  BOOST_TEST(f->lo == 0.4);
  BOOST_TEST(f->hi == 0.5);
  BOOST_TEST(f->used.size() == 3u);
}

BOOST_AUTO_TEST_CASE(paper_table_1_points_give_about_0_43) {
  // The paper's CFL3D damping of mode 1 at Qbar 0.2, 0.5, 0.8 (Table 1): the quadratic through
  // them crosses zero near 0.43, not at the 0.48 the paper quotes from its full 7-point sweep.
  const auto f = flutterByQuadraticInterpolation({0.2, 0.5, 0.8}, {-0.011, 0.004, 0.026});
  BOOST_REQUIRE(f.has_value());
  BOOST_TEST(f->qbar == 0.43, boost::test_tools::tolerance(0.02));
}

BOOST_AUTO_TEST_CASE(no_crossing_and_refinement) {
  BOOST_TEST(!flutterByQuadraticInterpolation({0.2, 0.3}, {-0.02, -0.01}).has_value());
  BOOST_TEST(!flutterByQuadraticInterpolation({0.2, 0.3}, {NAN, 0.01}).has_value());
  // Unbracketed, all stable: the next point lies above the range.
  const auto up = nextSweepPoint({0.2, 0.3}, {-0.02, -0.01}, 0.02);
  BOOST_REQUIRE(up.has_value());
  BOOST_TEST(*up > 0.3);
  // All unstable: below.
  const auto down = nextSweepPoint({0.6, 0.7}, {0.01, 0.02}, 0.02);
  BOOST_REQUIRE(down.has_value());
  BOOST_TEST(*down < 0.6);
  // Bracketed but wide: the midpoint; narrow enough: done.
  BOOST_TEST(*nextSweepPoint({0.2, 0.6}, {-0.01, 0.01}, 0.05) == 0.4);
  BOOST_TEST(!nextSweepPoint({0.4, 0.45}, {-0.01, 0.01}, 0.05).has_value());
}
