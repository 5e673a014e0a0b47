#pragma once
// Shared test fixture: a small synthetic aeroelastic system for the linear flutter tests.
#include "analysis/LinearFlutter.hpp"

#include <Eigen/Dense>

#include <memory>
#include <random>

namespace aeromol::testing {

using analysis::Complex;

// A synthetic aeroelastic system: a stable "fluid" of nf unknowns driven by the modes, whose
// response feeds back as generalized forces; the structure x' = A x + L u of two modes whose
// frequencies scale as 1/sqrt(Qbar) (as the section's in flow units) with load rows L = B.
struct Synthetic {
  int nf = 8, m = 2;
  Eigen::MatrixXd Jff, Jfs, Gf, Gs;
  Synthetic() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Jff = Eigen::MatrixXd::Zero(nf, nf);
    for (int i = 0; i < nf; ++i) {
      Jff(i, i) = -0.3 - 0.2 * i;
      for (int j = 0; j < nf; ++j)
        if (j != i) Jff(i, j) = 0.15 * u(rng);
    }
    Jfs = Eigen::MatrixXd::Zero(nf, 2 * m);
    Gf = Eigen::MatrixXd::Zero(m, nf);
    for (int i = 0; i < nf; ++i)
      for (int j = 0; j < 2 * m; ++j) Jfs(i, j) = u(rng);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < nf; ++j) Gf(i, j) = 0.2 * u(rng);
    // From the same generator (not Eigen's Random, whose global state would make the system depend
    // on how many were built before it, i.e. on the order of the tests).
    Gs = Eigen::MatrixXd::Zero(m, 2 * m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < 2 * m; ++j) Gs(i, j) = 0.05 * u(rng);
  }
  analysis::StructuralRows rows(double qbar) const {
    analysis::StructuralRows r;
    const double w0 = 0.8 / std::sqrt(qbar);
    r.omega_alpha_flow = w0;
    const double w[2] = {0.7 * w0, 1.6 * w0};
    r.A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
    r.L = Eigen::MatrixXd::Zero(2 * m, m);
    for (int i = 0; i < m; ++i) {
      r.A(i, m + i) = 1.0;
      r.A(m + i, i) = -w[i] * w[i];
      r.A(m + i, m + i) = -0.01 * w[i];
      r.L(m + i, i) = 0.6;
    }
    return r;
  }
  Eigen::MatrixXd full(double qbar) const {
    const auto r = rows(qbar);
    Eigen::MatrixXd J(nf + 2 * m, nf + 2 * m);
    J << Jff, Jfs, r.L * Gf, r.A + r.L * Gs;
    return J;
  }
  static std::pair<time::CsrPattern, std::vector<double>> csr(const Eigen::MatrixXd& J) {
    time::CsrPattern p;
    std::vector<double> v;
    p.row_start.push_back(0);
    for (Eigen::Index i = 0; i < J.rows(); ++i) {
      for (Eigen::Index j = 0; j < J.cols(); ++j)
        if (J(i, j) != 0.0) {
          p.column.push_back(j);
          v.push_back(J(i, j));
        }
      p.row_start.push_back(static_cast<std::int64_t>(p.column.size()));
    }
    return {p, v};
  }
  std::unique_ptr<analysis::LinearizedAeroelasticSystem> linearized(double qbar) const {
    const auto [p, v] = csr(full(qbar));
    return std::make_unique<analysis::LinearizedAeroelasticSystem>(p, v, static_cast<std::size_t>(nf), rows(qbar));
  }
  Eigen::MatrixXcd gamma(Complex lambda) const {
    const Eigen::MatrixXcd M = lambda * Eigen::MatrixXcd::Identity(nf, nf) - Jff.cast<Complex>();
    return Gs.cast<Complex>() + Gf.cast<Complex>() * M.partialPivLu().solve(Jfs.cast<Complex>());
  }
};

}  // namespace aeromol::testing
