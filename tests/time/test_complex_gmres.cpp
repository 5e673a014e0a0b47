// Complex restarted GMRES: it solves non-Hermitian complex systems to the asked tolerance (the
// residual it reports is the true one), restarts without losing progress, a preconditioner makes
// it faster, and a run that cannot reach the tolerance says so.
#define BOOST_TEST_MODULE complex_gmres
#include <boost/test/unit_test.hpp>

#include "time/ComplexGmres.hpp"

#include <Eigen/Dense>

#include <random>

using namespace aeromol;
using Complex = std::complex<double>;

namespace {

// A non-normal complex matrix: a shifted convection-like bidiagonal part plus random coupling.
Eigen::MatrixXcd testMatrix(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXcd A = Eigen::MatrixXcd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    A(i, i) = Complex(3.0 + u(rng), 0.5 * u(rng));
    if (i > 0) A(i, i - 1) = Complex(-2.0, 0.3);
    for (int k = 0; k < 3; ++k) A(i, static_cast<int>(rng() % static_cast<unsigned>(n))) += Complex(0.3 * u(rng), 0.3 * u(rng));
  }
  return A;
}

time::ComplexOperator multiply(const Eigen::MatrixXcd& A) {
  return [&A](const Complex* in, Complex* out) {
    Eigen::Map<Eigen::VectorXcd>(out, A.rows()) = A * Eigen::Map<const Eigen::VectorXcd>(in, A.cols());
  };
}

time::ComplexGmresOptions gmresOptions(double tolerance, int restart, int max_iterations, int deflation = 0) {
  time::ComplexGmresOptions o;
  o.tolerance = tolerance;
  o.restart = restart;
  o.max_iterations = max_iterations;
  o.deflation = deflation;
  return o;
}

}  // namespace

BOOST_AUTO_TEST_CASE(solves_a_non_hermitian_system_to_the_tolerance) {
  const int n = 300;
  const Eigen::MatrixXcd A = testMatrix(n, 1);
  const Eigen::VectorXcd b = Eigen::VectorXcd::Random(n);
  const time::ComplexOperator identity = [n](const Complex* in, Complex* out) { std::copy(in, in + n, out); };
  for (int restart : {10, 40, 400}) {
    Eigen::VectorXcd x = Eigen::VectorXcd::Zero(n);
    time::ComplexGmresOptions o;
    o.tolerance = 1e-11;
    o.restart = restart;
    o.max_iterations = 5000;
    const auto r = time::complexGmres(n, multiply(A), identity, b.data(), x.data(), o);
    BOOST_TEST_INFO("restart " << restart);
    BOOST_TEST(r.converged);
    const double true_residual = (b - A * x).norm() / b.norm();
    BOOST_TEST(true_residual <= 1e-11);
    BOOST_TEST(std::abs(true_residual - r.relative_residual) <= 1e-14);
    BOOST_TEST((x - A.partialPivLu().solve(b)).norm() / x.norm() <= 1e-9);
  }
}

BOOST_AUTO_TEST_CASE(a_preconditioner_cuts_the_iterations_and_the_answer_stays) {
  const int n = 300;
  const Eigen::MatrixXcd A = testMatrix(n, 2);
  const Eigen::VectorXcd b = Eigen::VectorXcd::Random(n);
  // Lower bidiagonal part of A solved exactly: a good, not exact, preconditioner.
  Eigen::MatrixXcd Lp = Eigen::MatrixXcd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    Lp(i, i) = A(i, i);
    if (i > 0) Lp(i, i - 1) = A(i, i - 1);
  }
  const time::ComplexOperator lower = [&Lp, n](const Complex* in, Complex* out) {
    Eigen::Map<Eigen::VectorXcd>(out, n) =
        Lp.triangularView<Eigen::Lower>().solve(Eigen::Map<const Eigen::VectorXcd>(in, n));
  };
  const time::ComplexOperator identity = [n](const Complex* in, Complex* out) { std::copy(in, in + n, out); };
  const time::ComplexGmresOptions o = gmresOptions(1e-10, 30, 5000);
  Eigen::VectorXcd x1 = Eigen::VectorXcd::Zero(n), x2 = Eigen::VectorXcd::Zero(n);
  const auto plain = time::complexGmres(n, multiply(A), identity, b.data(), x1.data(), o);
  const auto pre = time::complexGmres(n, multiply(A), lower, b.data(), x2.data(), o);
  BOOST_TEST(plain.converged);
  BOOST_TEST(pre.converged);
  BOOST_TEST(pre.iterations * 2 < plain.iterations);
  BOOST_TEST((x1 - x2).norm() / x1.norm() <= 1e-8);
}

BOOST_AUTO_TEST_CASE(reports_a_run_that_does_not_converge) {
  const int n = 200;
  const Eigen::MatrixXcd A = testMatrix(n, 3);
  const Eigen::VectorXcd b = Eigen::VectorXcd::Random(n);
  const time::ComplexOperator identity = [n](const Complex* in, Complex* out) { std::copy(in, in + n, out); };
  Eigen::VectorXcd x = Eigen::VectorXcd::Zero(n);
  time::ComplexGmresOptions o;
  o.tolerance = 1e-12;
  o.restart = 5;
  o.max_iterations = 7;
  const auto r = time::complexGmres(n, multiply(A), identity, b.data(), x.data(), o);
  BOOST_TEST(!r.converged);
  BOOST_TEST(r.iterations == 7);
  BOOST_TEST(r.relative_residual > 1e-12);
  BOOST_TEST(std::abs(r.relative_residual - (b - A * x).norm() / b.norm()) <= 1e-14);
  // An interrupt ends the solve at once.
  int polls = 0;
  o.max_iterations = 100;
  o.interrupt = [&polls] { return ++polls > 3; };
  x.setZero();
  const auto stopped = time::complexGmres(n, multiply(A), identity, b.data(), x.data(), o);
  BOOST_TEST(stopped.interrupted);
  BOOST_TEST(!stopped.converged);
  BOOST_TEST(stopped.iterations == 3);
  o.interrupt = nullptr;
  // A zero right-hand side gives x = 0 at once.
  const Eigen::VectorXcd zero = Eigen::VectorXcd::Zero(n);
  const auto z = time::complexGmres(n, multiply(A), identity, zero.data(), x.data(), o);
  BOOST_TEST(z.converged);
  BOOST_TEST(x.norm() == 0.0);
}

// GMRES-DR: with a few eigenvalues near zero, plain restarted GMRES loses their components at
// every restart and stagnates; keeping the harmonic Ritz vectors of the cycle (deflation) does
// not. The answer and the reported (true) residual are those of the same system.
BOOST_AUTO_TEST_CASE(deflated_restarts_remove_the_stagnation_of_small_eigenvalues) {
  const int n = 400;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // A = S D S^-1 with S = I + 0.1 (random, strictly upper): non-normal, known spectrum D.
  Eigen::MatrixXcd S = Eigen::MatrixXcd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < std::min(n, i + 6); ++j) S(i, j) = Complex(0.1 * u(rng), 0.1 * u(rng));
  Eigen::VectorXcd d(n);
  for (int i = 0; i < n; ++i) d(i) = Complex(1.0 + 3.0 * (i % 37) / 37.0, 0.5 * u(rng));
  for (int i = 0; i < 6; ++i) d(i * 50) = Complex(1e-3 * (i + 1), 2e-3 * u(rng));  // near zero
  const Eigen::MatrixXcd A = S * d.asDiagonal() * S.inverse();
  Eigen::VectorXcd b(n);
  for (int i = 0; i < n; ++i) b(i) = Complex(u(rng), u(rng));
  const time::ComplexOperator identity = [n](const Complex* in, Complex* out) { std::copy(in, in + n, out); };
  const Eigen::VectorXcd exact = A.partialPivLu().solve(b);
  time::ComplexGmresOptions o = gmresOptions(1e-10, 30, 20000);
  Eigen::VectorXcd x0 = Eigen::VectorXcd::Zero(n), x1 = Eigen::VectorXcd::Zero(n);
  const auto plain = time::complexGmres(n, multiply(A), identity, b.data(), x0.data(), o);
  o.deflation = 8;
  const auto dr = time::complexGmres(n, multiply(A), identity, b.data(), x1.data(), o);
  BOOST_TEST_MESSAGE("GMRES(30): " << plain.iterations << " iterations, GMRES-DR(30, 8): " << dr.iterations);
  BOOST_TEST(dr.converged);
  BOOST_TEST(dr.iterations * 3 < plain.iterations);
  const double true_residual = (b - A * x1).norm() / b.norm();
  BOOST_TEST(true_residual <= 1e-10);
  BOOST_TEST(std::abs(true_residual - dr.relative_residual) <= 1e-14);
  BOOST_TEST((x1 - exact).norm() / exact.norm() <= 1e-6);
  // From a good initial guess it needs fewer iterations, and deflation 0 is plain GMRES exactly.
  Eigen::VectorXcd x2 = exact + 1e-4 * Eigen::VectorXcd::Ones(n);
  const auto warm = time::complexGmres(n, multiply(A), identity, b.data(), x2.data(), o);
  BOOST_TEST(warm.converged);
  BOOST_TEST(warm.iterations < dr.iterations);
  o.deflation = 0;
  Eigen::VectorXcd x3 = Eigen::VectorXcd::Zero(n);
  const auto again = time::complexGmres(n, multiply(A), identity, b.data(), x3.data(), o);
  BOOST_TEST(again.iterations == plain.iterations);
  BOOST_TEST((x3 - x0).norm() == 0.0);
}
