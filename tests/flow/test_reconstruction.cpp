#define BOOST_TEST_MODULE reconstruction
#include <boost/test/unit_test.hpp>

// MUSCL face values of flow::Reconstruction (van Leer's kappa scheme with optional limiters):
// exactness for linear data, third order of kappa = 1/3 (exact for the cell averages of a
// parabola), limiter behaviour at extrema and in monotone data, first order, symmetries and the
// complex-step derivative through the limiter.

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "flow/Reconstruction.hpp"

using aeromol::flow::Limiter;
using aeromol::flow::Reconstruction;

namespace {

Reconstruction make(int order, double kappa, Limiter lim, double eps = 1e-6) {
  Reconstruction r;
  r.order = order;
  r.kappa = kappa;
  r.limiter = lim;
  r.epsilon = eps;
  return r;
}

const Limiter kLimiters[] = {Limiter::None, Limiter::MinMod, Limiter::VanAlbada};
const double kKappas[] = {-1.0, 0.0, 1.0 / 3.0, 0.5};

const char* name(Limiter l) {
  switch (l) {
    case Limiter::None:
      return "none";
    case Limiter::MinMod:
      return "minmod";
    case Limiter::VanAlbada:
      return "van-albada";
  }
  return "?";
}

// Cell averages over [x0 - h/2, x0 + h/2] of sin(x): (cos(a) - cos(b)) / h, written with the
// product formula to avoid cancellation: 2 sin(x0) sin(h/2) / h.
double averageSin(double x0, double h) { return 2.0 * std::sin(x0) * std::sin(0.5 * h) / h; }

}  // namespace

BOOST_AUTO_TEST_CASE(linear_data_is_exact_for_every_limiter) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> value(-2.0, 2.0), slope(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double q0 = value(rng);
    double d = slope(rng);
    if (std::fabs(d) < 1e-2) d = std::copysign(1e-2, d);  // epsilon = 1e-6 << d^2
    const double qm = q0 - d, qp = q0 + d;
    const double exact = q0 + 0.5 * d;  // the linear function at the face x = h/2
    for (Limiter lim : kLimiters)
      for (double kappa : kKappas) {
        const auto rec = make(2, kappa, lim);
        const double err = std::fabs(rec.face(qm, q0, qp) - exact);
        worst = std::max(worst, err);
        BOOST_TEST_CONTEXT(name(lim) << " kappa " << kappa << " q0 " << q0 << " d " << d) {
          BOOST_TEST(err <= 1e-9 * std::max(1.0, std::fabs(exact)));
          // Also exact to round-off (the van Albada factor is 1 up to rounding for equal slopes).
          BOOST_TEST(err <= 8e-16 * (std::fabs(q0) + std::fabs(d)) * 4);
        }
      }
  }
  BOOST_TEST_MESSAGE("linear data: worst error " << worst);
}

BOOST_AUTO_TEST_CASE(parabola_cell_averages_kappa_one_third_exact) {
  // q(x) = c0 + c1 x + c2 x^2 with cells of width h centred at -h, 0, h. The cell averages are
  //   qbar(x0) = c0 + c1 x0 + c2 (x0^2 + h^2 / 12),
  // so d- = c1 h - c2 h^2, d+ = c1 h + c2 h^2 and the unlimited kappa scheme gives
  //   q_face = c0 + c1 h / 2 + c2 h^2 (1/12 + kappa/2),
  // which is the point value q(h/2) = c0 + c1 h/2 + c2 h^2/4 exactly when kappa = 1/3.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> coef(-1.0, 1.0), width(0.01, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const double c0 = coef(rng), c1 = coef(rng), c2 = coef(rng), h = width(rng);
    auto avg = [&](double x0) { return c0 + c1 * x0 + c2 * (x0 * x0 + h * h / 12.0); };
    const double qm = avg(-h), q0 = avg(0.0), qp = avg(h);
    const double point = c0 + c1 * 0.5 * h + c2 * 0.25 * h * h;
    const double scale = std::fabs(c0) + std::fabs(c1) * h + std::fabs(c2) * h * h;
    const auto third = make(2, 1.0 / 3.0, Limiter::None);
    BOOST_TEST(std::fabs(third.face(qm, q0, qp) - point) <= 1e-14 * scale);
    // Other kappas miss by c2 h^2 (1/12 + kappa/2 - 1/4): the formula above, not the point value.
    for (double kappa : {-1.0, 0.0, 0.5}) {
      const auto rec = make(2, kappa, Limiter::None);
      const double predicted = c0 + c1 * 0.5 * h + c2 * h * h * (1.0 / 12.0 + 0.5 * kappa);
      BOOST_TEST(std::fabs(rec.face(qm, q0, qp) - predicted) <= 1e-14 * scale);
    }
  }
}

BOOST_AUTO_TEST_CASE(kappa_one_third_is_third_order_for_smooth_averages) {
  // Face value at x0 + h/2 from the cell averages of sin(x) at x0 - h, x0, x0 + h. The error of
  // kappa = 1/3 falls by ~8 per halving of h (third order); Fromm's kappa = 0 only by ~4.
  const double x0 = 0.3;
  auto error = [&](const Reconstruction& rec, double h) {
    const double f = rec.face(averageSin(x0 - h, h), averageSin(x0, h), averageSin(x0 + h, h));
    return std::fabs(f - std::sin(x0 + 0.5 * h));
  };
  const auto third = make(2, 1.0 / 3.0, Limiter::None);
  const auto third_va = make(2, 1.0 / 3.0, Limiter::VanAlbada, 1e-12);
  const auto fromm = make(2, 0.0, Limiter::None);
  for (double h = 0.1; h > 0.005; h *= 0.5) {
    const double r3 = error(third, h) / error(third, 0.5 * h);
    const double r3va = error(third_va, h) / error(third_va, 0.5 * h);
    const double r2 = error(fromm, h) / error(fromm, 0.5 * h);
    BOOST_TEST_MESSAGE("h " << h << ": kappa=1/3 ratio " << r3 << ", with van Albada " << r3va << ", kappa=0 ratio "
                            << r2);
    BOOST_TEST_CONTEXT("h " << h) {
      BOOST_TEST(r3 > 7.5);
      BOOST_TEST(r3 < 8.5);
      BOOST_TEST(r3va > 7.0);
      BOOST_TEST(r3va < 9.0);
      BOOST_TEST(r2 > 3.0);  // second order (pre-asymptotic at the largest h)
      BOOST_TEST(r2 < 4.5);
    }
  }
}

BOOST_AUTO_TEST_CASE(minmod_returns_first_order_value_at_extrema) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-2.0, 2.0), mag(1e-8, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double q0 = value(rng);
    const double a = mag(rng), b = mag(rng);
    const bool maximum = trial % 2 == 0;
    // Neighbours both below (maximum) or both above (minimum) q0, or one of them equal to q0.
    double qm = maximum ? q0 - a : q0 + a;
    double qp = maximum ? q0 - b : q0 + b;
    if (trial % 7 == 0) qm = q0;
    if (trial % 11 == 0) qp = q0;
    for (double kappa : kKappas) {
      const auto rec = make(2, kappa, Limiter::MinMod);
      BOOST_TEST(rec.face(qm, q0, qp) == q0);
    }
  }
}

BOOST_AUTO_TEST_CASE(minmod_face_values_stay_between_neighbours_in_monotone_data) {
  // The compression factor b = (3 - kappa) / (1 - kappa) is the largest that keeps the face value
  // between q0 and q+1; equality is reached for steep d- and a small d+.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> value(-2.0, 2.0), mag(1e-6, 1.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const double q0 = value(rng), sgn = trial % 2 ? 1.0 : -1.0;
    const double dm = sgn * mag(rng), dp = sgn * mag(rng) * (trial % 3 == 0 ? 1e-3 : 1.0);
    const double qm = q0 - dm, qp = q0 + dp;
    for (double kappa : kKappas) {
      const double f = make(2, kappa, Limiter::MinMod).face(qm, q0, qp);
      const double tol = 1e-14 * (std::fabs(q0) + 1.0);
      BOOST_TEST_CONTEXT("kappa " << kappa << " dm " << dm << " dp " << dp) {
        BOOST_TEST(f >= std::min(q0, qp) - tol);
        BOOST_TEST(f <= std::max(q0, qp) + tol);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(first_order_returns_the_cell_value) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double qm = value(rng), q0 = value(rng), qp = value(rng);
    for (Limiter lim : kLimiters)
      for (double kappa : kKappas) {
        const auto rec = make(1, kappa, lim);
        BOOST_TEST(rec.face(qm, q0, qp) == q0);
        const std::complex<double> z =
            rec.face(std::complex<double>(qm, 1.0), std::complex<double>(q0, 2.0), std::complex<double>(qp, 3.0));
        BOOST_TEST(z.real() == q0);
        BOOST_TEST(z.imag() == 2.0);
        BOOST_TEST(rec.stencilRadius() == 1);
      }
  }
  BOOST_TEST(make(2, 1.0 / 3.0, Limiter::VanAlbada).stencilRadius() == 2);
}

BOOST_AUTO_TEST_CASE(symmetries_of_the_face_value) {
  // Odd symmetry face(-q) = -face(q) and translation face(q + c) = face(q) + c for every limiter;
  // the unlimited and minmod schemes are also positively homogeneous (van Albada's epsilon is not).
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> value(-1.0, 1.0), shift(-5.0, 5.0), scale(0.1, 10.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double qm = value(rng), q0 = value(rng), qp = value(rng), c = shift(rng), lam = scale(rng);
    for (Limiter lim : kLimiters)
      for (double kappa : kKappas) {
        const auto rec = make(2, kappa, lim);
        const double f = rec.face(qm, q0, qp);
        BOOST_TEST_CONTEXT(name(lim) << " kappa " << kappa) {
          BOOST_TEST(rec.face(-qm, -q0, -qp) == -f);
          BOOST_TEST(std::fabs(rec.face(qm + c, q0 + c, qp + c) - (f + c)) <= 1e-14 * (std::fabs(c) + 1.0) * 8);
          if (lim != Limiter::VanAlbada)
            BOOST_TEST(std::fabs(rec.face(lam * qm, lam * q0, lam * qp) - lam * f) <= 1e-14 * lam * 4);
        }
      }
  }
}

BOOST_AUTO_TEST_CASE(van_albada_complex_step_matches_finite_differences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const auto rec = make(2, 1.0 / 3.0, Limiter::VanAlbada, 1e-6);
  for (int trial = 0; trial < 500; ++trial) {
    double q[3] = {value(rng), value(rng), value(rng)};
    for (int k = 0; k < 3; ++k) {
      std::complex<double> z[3] = {q[0], q[1], q[2]};
      const double hc = 1e-30;
      z[k] += std::complex<double>(0.0, hc);
      const double cs = rec.face(z[0], z[1], z[2]).imag() / hc;
      const double h = 1e-7;
      double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]};
      qp[k] += h;
      qm[k] -= h;
      const double fd = (rec.face(qp[0], qp[1], qp[2]) - rec.face(qm[0], qm[1], qm[2])) / (2 * h);
      BOOST_TEST_CONTEXT("trial " << trial << " k " << k) {
        BOOST_TEST(std::fabs(cs - fd) <= 1e-6 * std::max(1.0, std::fabs(cs)));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(van_albadas_constant_decides_where_a_smooth_peak_is_resolved) {
  // Why scheme.limiter_epsilon moves the flutter point of resolved meshes (docs/linear-flutter.md,
  // "Why the constant matters"). A peak shaped like the stagnation pressure of NACA 0012 at M 0.8
  // (p/(rho a^2): height 0.37, width 0.0144 chord, so p'' = -3570 at the peak, as measured on a
  // 639-point surface), sampled as cell averages at the leading-edge surface steps of the 111-,
  // 225- and 449-point meshes and beyond. The limiter's change of the face values,
  // max |limited - unlimited|, is the same for both constants on the coarse steps, where the slope
  // products exceed both; where h |p'| < sqrt(epsilon) the limiter switches off, so a larger
  // constant reaches the unlimited third-order scheme at a coarser step.
  const double height = 0.37, width = 0.0144;
  auto average = [&](double a, double b) {
    return -height * width * std::sqrt(std::acos(-1.0)) / 2.0 * (std::erf(b / width) - std::erf(a / width)) / (b - a);
  };
  auto change = [&](double eps, double h) {
    const auto limited = make(2, 1.0 / 3.0, Limiter::VanAlbada, eps), plain = make(2, 1.0 / 3.0, Limiter::None);
    std::vector<double> q;
    for (double x = -0.1 + 0.3 * h; x < 0.1; x += h) q.push_back(average(x, x + h));
    double worst = 0.0;
    for (std::size_t i = 1; i + 1 < q.size(); ++i)
      worst = std::max(worst, std::fabs(limited.face(q[i - 1], q[i], q[i + 1]) - plain.face(q[i - 1], q[i], q[i + 1])));
    return worst;
  };
  for (double h = 0.0048; h > 0.0002; h *= 0.5)
    BOOST_TEST_MESSAGE("h " << h << ": limiter change, epsilon 1e-6: " << change(1e-6, h)
                            << ", 1e-4: " << change(1e-4, h));
  // 111 points (step 0.0048): the limiter acts fully with either constant.
  BOOST_TEST(std::fabs(change(1e-4, 0.0048) / change(1e-6, 0.0048) - 1.0) < 0.05);
  // 449 points (0.0012): 1e-4 changes the faces at least 3 times less than 1e-6.
  BOOST_TEST(change(1e-4, 0.0012) < change(1e-6, 0.0012) / 3.0);
  // From the 225-point step on, 1e-4's change falls at least as fast as third order (8 per
  // halving); 1e-6's is still pre-asymptotic between the 225- and the 449-point step.
  for (double h = 0.0024; h > 0.0005; h *= 0.5) BOOST_TEST_CONTEXT("h " << h) {
      BOOST_TEST(change(1e-4, h) / change(1e-4, 0.5 * h) > 7.5);
    }
  BOOST_TEST(change(1e-6, 0.0024) / change(1e-6, 0.0012) < 4.0);
}
