#include "time/ComplexGmres.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace aeromol::time {

using Complex = std::complex<double>;

ComplexGmresResult complexGmres(std::size_t n, const ComplexOperator& A, const ComplexOperator& preconditioner,
                                const Complex* b_in, Complex* x_out, const ComplexGmresOptions& o) {
  const auto N = static_cast<Eigen::Index>(n);
  Eigen::Map<const Eigen::VectorXcd> b(b_in, N);
  Eigen::Map<Eigen::VectorXcd> x(x_out, N);
  ComplexGmresResult res;
  const double bnorm = b.norm();
  if (bnorm == 0.0) {
    x.setZero();
    res.converged = true;
    return res;
  }
  const int m = std::max(1, o.restart);
  // The preconditioner is fixed, so x = x0 + M^-1 (V y): one more preconditioner solve per cycle
  // instead of storing the preconditioned directions (half the memory on a 3-D mesh).
  Eigen::MatrixXcd V(N, m + 1);
  Eigen::VectorXcd z(N);
  Eigen::MatrixXcd H = Eigen::MatrixXcd::Zero(m + 1, m);
  Eigen::VectorXcd r(N), w(N), g(m + 1);
  // Rotation i: [c, s; -conj(s), c] on rows (i, i+1), c real.
  std::vector<double> cs(static_cast<std::size_t>(m));
  std::vector<Complex> sn(static_cast<std::size_t>(m));
  auto residual = [&] {
    A(x.data(), w.data());
    r = b - w;
    return r.norm();
  };
  double beta = residual();
  while (res.iterations < o.max_iterations) {
    res.relative_residual = beta / bnorm;
    if (res.relative_residual <= o.tolerance) {
      res.converged = true;
      return res;
    }
    V.col(0) = r / beta;
    g.setZero();
    g(0) = beta;
    H.setZero();
    int k = 0;
    for (; k < m && res.iterations < o.max_iterations; ++k) {
      if (o.interrupt && o.interrupt()) {
        res.interrupted = true;
        res.relative_residual = std::abs(g(k)) / bnorm;
        return res;
      }
      ++res.iterations;
      preconditioner(V.col(k).data(), z.data());
      A(z.data(), w.data());
      // Classical Gram-Schmidt (level-2 products instead of k dot products), repeated only when the
      // first pass cancelled most of w ("twice is enough").
      for (int pass = 0; pass < 2; ++pass) {
        const double before = w.norm();
        const Eigen::VectorXcd h = V.leftCols(k + 1).adjoint() * w;
        w -= V.leftCols(k + 1) * h;
        H.col(k).head(k + 1) += h;
        if (w.norm() > 0.7 * before) break;
      }
      H(k + 1, k) = w.norm();
      if (std::abs(H(k + 1, k)) > 0.0) V.col(k + 1) = w / H(k + 1, k);
      // Givens rotations of the Hessenberg column.
      for (int i = 0; i < k; ++i) {
        const Complex t = cs[i] * H(i, k) + sn[i] * H(i + 1, k);
        H(i + 1, k) = -std::conj(sn[i]) * H(i, k) + cs[i] * H(i + 1, k);
        H(i, k) = t;
      }
      const double a = std::abs(H(k, k)), c = std::abs(H(k + 1, k));
      const double rho = std::hypot(a, c);
      if (rho == 0.0) {
        ++k;
        break;
      }
      const Complex phase = a > 0.0 ? H(k, k) / a : Complex(1.0);
      cs[k] = a / rho;
      sn[k] = phase * std::conj(H(k + 1, k)) / rho;
      H(k, k) = phase * rho;
      H(k + 1, k) = 0.0;
      g(k + 1) = -std::conj(sn[k]) * g(k);
      g(k) = cs[k] * g(k);
      if (std::abs(g(k + 1)) / bnorm <= 0.5 * o.tolerance) {
        ++k;
        break;
      }
    }
    // x += Z y with H y = g (upper triangular k x k).
    const Eigen::VectorXcd y =
        H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
    w = V.leftCols(k) * y;
    preconditioner(w.data(), z.data());
    x += z;
    beta = residual();
  }
  res.relative_residual = beta / bnorm;
  res.converged = res.relative_residual <= o.tolerance;
  return res;
}

}  // namespace aeromol::time
