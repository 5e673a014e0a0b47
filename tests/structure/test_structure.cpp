// Modal structure: Isogai Case A free vibration (the paper's frequencies and pivots) and the
// state-transition-matrix integrator (exact free vibration, exact for constant load, second order).
#define BOOST_TEST_MODULE structure
#include <boost/test/unit_test.hpp>

#include "structure/ModalModel.hpp"
#include "structure/StateTransition.hpp"

#include <cmath>

using namespace aeromol::structure;

BOOST_AUTO_TEST_CASE(isogai_case_a_free_vibration) {
  const TypicalSection s;  // defaults are Case A
  const auto modes = freeVibration(s);
  BOOST_REQUIRE(modes.size() == 2);
  BOOST_TEST(modes[0].omega == 71.335, boost::test_tools::tolerance(2e-5));
  BOOST_TEST(modes[1].omega == 535.652, boost::test_tools::tolerance(2e-5));
  // Bending pivot 1.44 chords ahead of the leading edge (x = -1.4325 exactly for these values),
  // torsion pivot 0.068 chords ahead of mid-chord.
  BOOST_TEST(modes[0].pivot_x == -1.44, boost::test_tools::tolerance(0.01));
  BOOST_TEST(0.5 - modes[1].pivot_x == 0.068, boost::test_tools::tolerance(0.01));
  // Unit generalized mass and M-orthogonality.
  const double xa = s.x_alpha, ra2 = s.r_alpha * s.r_alpha;
  auto mdot = [&](const SectionMode& p, const SectionMode& q) {
    return p.h_over_b * q.h_over_b + xa * (p.h_over_b * q.alpha + p.alpha * q.h_over_b) + ra2 * p.alpha * q.alpha;
  };
  BOOST_TEST(mdot(modes[0], modes[0]) == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(mdot(modes[1], modes[1]) == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::fabs(mdot(modes[0], modes[1])) < 1e-12);
}

BOOST_AUTO_TEST_CASE(non_positive_mass_matrix_is_rejected) {
  TypicalSection s;
  s.r_alpha = 1.0;  // r_alpha^2 < x_alpha^2
  BOOST_CHECK_THROW(freeVibration(s), std::invalid_argument);
}

namespace {
StateSpace oscillator(double omega, double zeta) { return stateSpace(ModalModel::uncoupled({omega}, {zeta})); }
}  // namespace

BOOST_AUTO_TEST_CASE(stm_free_vibration_is_exact) {
  const double w = 1.3, zeta = 0.02, dt = 0.37;
  const StateTransitionIntegrator stm(oscillator(w, zeta), dt);
  Eigen::VectorXd x(2), zero = Eigen::VectorXd::Zero(1);
  x << 0.0, 1.0;
  const double wd = w * std::sqrt(1 - zeta * zeta);
  double worst = 0.0;
  for (int n = 1; n <= 500; ++n) {
    x = stm.correct(x, zero, zero);
    const double t = n * dt, q = std::exp(-zeta * w * t) * std::sin(wd * t) / wd;
    worst = std::max(worst, std::fabs(x(0) - q));
  }
  BOOST_TEST(worst < 1e-13);
}

BOOST_AUTO_TEST_CASE(stm_constant_load_is_exact_and_smooth_load_second_order) {
  const double w = 2.0;
  // Constant load u = 3: q -> 3/w^2 (1 - cos w t) exactly.
  {
    const StateTransitionIntegrator stm(oscillator(w, 0.0), 0.25);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2), u = Eigen::VectorXd::Constant(1, 3.0);
    for (int n = 1; n <= 200; ++n) x = stm.correct(x, u, u);
    BOOST_TEST(std::fabs(x(0) - 3.0 / (w * w) * (1 - std::cos(w * 50.0))) < 1e-12);
  }
  // u = sin(t): q(t) = (sin t - sin(w t)/w) / (w^2 - 1) from rest. The corrector with the exact
  // loads at the step ends is second order (trapezoidal load).
  auto error = [&](int steps) {
    const double T = 10.0, dt = T / steps;
    const StateTransitionIntegrator stm(oscillator(w, 0.0), dt);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2), u0(1), u1(1);
    for (int n = 0; n < steps; ++n) {
      u0(0) = std::sin(n * dt);
      u1(0) = std::sin((n + 1) * dt);
      x = stm.correct(x, u1, u0);
    }
    return std::fabs(x(0) - (std::sin(T) - std::sin(w * T) / w) / (w * w - 1));
  };
  const double e1 = error(100), e2 = error(200);
  BOOST_TEST_MESSAGE("STM trapezoidal-load errors " << e1 << ", " << e2);
  BOOST_TEST(std::log2(e1 / e2) == 2.0, boost::test_tools::tolerance(0.05));
  // The predictor alone (extrapolated load) is also second order.
  auto perror = [&](int steps) {
    const double T = 10.0, dt = T / steps;
    const StateTransitionIntegrator stm(oscillator(w, 0.0), dt);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2), u0(1), um(1);
    for (int n = 0; n < steps; ++n) {
      u0(0) = std::sin(n * dt);
      um(0) = std::sin((n - 1) * dt);
      x = stm.predict(x, u0, um);
    }
    return std::fabs(x(0) - (std::sin(T) - std::sin(w * T) / w) / (w * w - 1));
  };
  BOOST_TEST(std::log2(perror(400) / perror(800)) == 2.0, boost::test_tools::tolerance(0.05));
}
