#define BOOST_TEST_MODULE study_numerics
#include <boost/test/unit_test.hpp>

// The convergence-study numerics on made-up data: errors against a reference on a finer step are
// taken only where the levels coincide, observed orders of a known power law, Richardson
// extrapolation exact for an error C h^p.
#include "analysis/StudyNumerics.hpp"

#include <cmath>

using namespace aeromol::analysis;

BOOST_AUTO_TEST_CASE(history_errors_on_coinciding_levels) {
  // Reference on dt 0.05 over [0, 1]; the run on dt 0.1 with an error 0.01 t in mode 1 and none
  // in mode 2, plus a level (t = 1.05) the reference does not have.
  std::vector<double> t_ref, t;
  std::vector<std::vector<double>> q_ref(2), q(2);
  for (int k = 0; k <= 20; ++k) {
    t_ref.push_back(0.05 * k);
    q_ref[0].push_back(std::sin(0.05 * k));
    q_ref[1].push_back(2.0 * std::cos(0.05 * k));
  }
  for (int k = 0; k <= 10; ++k) {
    const double tk = 0.1 * k;
    t.push_back(tk);
    q[0].push_back(std::sin(tk) + 0.01 * tk);
    q[1].push_back(2.0 * std::cos(tk));
  }
  t.push_back(1.05);
  q[0].push_back(100.0);
  q[1].push_back(100.0);
  std::size_t matched = 0;
  const auto e = relativeHistoryErrors(t, q, t_ref, q_ref, matched);
  BOOST_TEST(matched == 11u);
  BOOST_TEST(e[0] == 0.01 / std::sin(1.0), boost::test_tools::tolerance(1e-9));
  BOOST_TEST(e[1] < 1e-15);
}

BOOST_AUTO_TEST_CASE(observed_order_and_richardson) {
  const double C = 3.0, p = 2.0, f0 = 0.7;
  auto f = [&](double h) { return f0 + C * std::pow(h, p); };
  BOOST_TEST(observedOrder(C * std::pow(0.2, p), C * std::pow(0.1, p), 0.2, 0.1) == p,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::isnan(observedOrder(0.0, 1e-3, 0.2, 0.1)));
  BOOST_TEST(richardson(f(0.2), f(0.1), 0.2, 0.1, p) == f0, boost::test_tools::tolerance(1e-12));
  // With the wrong order the estimate is off: the test can tell.
  BOOST_TEST(std::fabs(richardson(f(0.2), f(0.1), 0.2, 0.1, 1.0) - f0) > 1e-3);
}
