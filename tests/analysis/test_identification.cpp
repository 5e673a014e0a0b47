// Modal identification (eq. 9) on synthetic signals with known damping and frequency.
#define BOOST_TEST_MODULE identification
#include <boost/test/unit_test.hpp>

#include "analysis/ModalIdentification.hpp"

#include <cmath>
#include <random>

using namespace aeromol::analysis;

namespace {
struct Signal {
  std::vector<double> t, q;
};
Signal twoModes(double noise, unsigned seed, double t0 = 0.0) {
  // Like Isogai Case A in flow time units: a slow bending-like mode and a fast torsion-like one.
  Signal s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k <= 1500; ++k) {
    const double t = t0 + 0.1 * k;
    const double v = 0.3 + std::exp(0.004 * t) * (0.8 * std::cos(0.27 * t) - 0.5 * std::sin(0.27 * t)) +
                     std::exp(-0.05 * t) * (0.2 * std::cos(1.56 * t) + 0.1 * std::sin(1.56 * t));
    s.t.push_back(t);
    s.q.push_back(v + noise * n(rng));
  }
  return s;
}
}  // namespace

BOOST_AUTO_TEST_CASE(exact_signal_is_recovered) {
  const auto s = twoModes(0.0, 1);
  const auto f = identifyModes(s.t, s.q, {});
  BOOST_REQUIRE(f.modes.size() == 2);
  BOOST_TEST(f.converged);
  BOOST_TEST(std::fabs(f.modes[0].sigma - 0.004) < 1e-9);
  BOOST_TEST(std::fabs(f.modes[0].omega - 0.27) < 1e-9);
  BOOST_TEST(std::fabs(f.modes[1].sigma + 0.05) < 1e-9);
  BOOST_TEST(std::fabs(f.modes[1].omega - 1.56) < 1e-9);
  BOOST_TEST(std::fabs(f.a0 - 0.3) < 1e-9);
  BOOST_TEST(f.relative_residual < 1e-9);
}

BOOST_AUTO_TEST_CASE(window_not_starting_at_zero) {
  const auto s = twoModes(0.0, 1, 20.0);
  const auto f = identifyModes(s.t, s.q, {});
  BOOST_TEST(std::fabs(f.modes[0].sigma - 0.004) < 1e-9);
  BOOST_TEST(std::fabs(f.modes[1].omega - 1.56) < 1e-9);
  // Amplitudes refer to the window start: mode 1 at t = 20.
  const double e = std::exp(0.004 * 20.0);
  const double a = e * (0.8 * std::cos(0.27 * 20) - 0.5 * std::sin(0.27 * 20));
  BOOST_TEST(std::fabs(f.modes[0].a - a) < 1e-8);
}

BOOST_AUTO_TEST_CASE(noisy_signal_gives_close_estimates) {
  const auto s = twoModes(0.01, 7);
  const auto f = identifyModes(s.t, s.q, {});
  BOOST_TEST(std::fabs(f.modes[0].sigma - 0.004) < 2e-4);
  BOOST_TEST(std::fabs(f.modes[0].omega - 0.27) / 0.27 < 2e-3);
  BOOST_TEST(std::fabs(f.modes[1].sigma + 0.05) < 5e-3);
  BOOST_TEST(std::fabs(f.modes[1].omega - 1.56) / 1.56 < 5e-3);
  BOOST_TEST(f.relative_residual < 0.05);
  // The matrix pencil alone is already close; the least-squares fit is at least as good.
  const auto p = matrixPencil(s.t, s.q, 2);
  BOOST_TEST(f.relative_residual <= p.relative_residual + 1e-12);
}

BOOST_AUTO_TEST_CASE(bad_input_is_rejected) {
  auto s = twoModes(0.0, 1);
  s.t[10] += 0.05;
  BOOST_CHECK_THROW(identifyModes(s.t, s.q, {}), std::invalid_argument);
  std::vector<double> t{0, 1, 2, 3}, q{1, 2, 3, 4};
  BOOST_CHECK_THROW(identifyModes(t, q, {}), std::invalid_argument);
}
