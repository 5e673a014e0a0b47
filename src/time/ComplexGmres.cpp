#include "time/ComplexGmres.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <vector>

namespace aeromol::time {

using Complex = std::complex<double>;

namespace {

// Plane rotation on rows (i, i+1): [c, s; -conj(s), c], c real.
struct Rotation {
  Eigen::Index i;
  double c;
  Complex s;
  template <class V> void apply(V& v) const {
    const Complex t = c * v(i) + s * v(i + 1);
    v(i + 1) = -std::conj(s) * v(i) + c * v(i + 1);
    v(i) = t;
  }
};

// The rotation that zeroes v(i+1) against v(i).
Rotation zeroing(Eigen::Index i, Complex a, Complex b) {
  const double aa = std::abs(a), bb = std::abs(b), rho = std::hypot(aa, bb);
  if (rho == 0.0) return {i, 1.0, Complex(0.0)};
  const Complex phase = aa > 0.0 ? a / aa : Complex(1.0);
  return {i, aa / rho, phase * std::conj(b) / rho};
}

// GMRES-DR(m, k) (k = 0: restarted GMRES(m)): the first cycle is GMRES(m); every later one starts
// from k harmonic Ritz vectors and the residual, V_{k+1} = V_{m+1} Q with H_k = Q^H H_m Q, and extends them by m - k
// Arnoldi steps. The least-squares problem keeps its QR by plane rotations: the full leading
// (k+1) x k block is triangularized by (k+1)k/2 of them, the Hessenberg columns after it by one each.
}  // namespace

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
  const Eigen::Index m = std::max(2, o.restart);
  const Eigen::Index kd = std::clamp<Eigen::Index>(o.deflation, 0, m - 1);
  Eigen::MatrixXcd V(N, m + 1), Vnew;
  Eigen::MatrixXcd H = Eigen::MatrixXcd::Zero(m + 1, m);  // the Arnoldi relation A M^-1 V_m = V_{m+1} H
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(m + 1);      // residual = V_{m+1} (c - H y)
  Eigen::VectorXcd z(N), w(N), r(N);
  auto trueResidual = [&] {
    A(x.data(), w.data());
    r = b - w;
    return r.norm();
  };
  double beta = trueResidual();
  Eigen::Index start = 0;  // columns of H already built (k after a deflated restart)
  auto plainRestart = [&] {  // from the true residual r = b - A x, |r| = beta
    V.col(0) = r / beta;
    H.setZero();
    c.setZero();
    c(0) = beta;
    start = 0;
  };
  plainRestart();
  while (true) {
    res.relative_residual = beta / bnorm;
    if (res.relative_residual <= o.tolerance) {
      res.converged = true;
      return res;
    }
    if (res.iterations >= o.max_iterations) break;
    // The rotations that triangularize the leading block, and the rotated right-hand side.
    std::vector<Rotation> rot;
    Eigen::MatrixXcd R = H;
    Eigen::VectorXcd g = c;
    for (Eigen::Index j = 0; j < start; ++j) {
      auto col = R.col(j);
      for (const auto& q : rot) q.apply(col);
      for (Eigen::Index i = start - 1; i >= j; --i) {
        const Rotation q = zeroing(i, col(i), col(i + 1));
        q.apply(col);
        col(i + 1) = 0.0;
        rot.push_back(q);
      }
    }
    for (const auto& q : rot) q.apply(g);
    Eigen::Index k = start;
    bool small = false;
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
      auto col = R.col(k);
      col = H.col(k);
      for (const auto& q : rot) q.apply(col);
      const Rotation q = zeroing(k, col(k), col(k + 1));
      q.apply(col);
      col(k + 1) = 0.0;
      rot.push_back(q);
      q.apply(g);
      if (std::abs(g(k + 1)) / bnorm <= 0.5 * o.tolerance || std::abs(H(k + 1, k)) == 0.0) {
        ++k;
        small = true;
        break;
      }
    }
    // x += M^-1 V_k y with R y = g (upper triangular k x k). The preconditioner is fixed, so one
    // more preconditioner solve per cycle replaces storing the preconditioned directions (half the
    // memory on a 3-D mesh).
    const Eigen::VectorXcd y = R.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
    w = V.leftCols(k) * y;
    preconditioner(w.data(), z.data());
    x += z;
    beta = trueResidual();
    if (small || k < m || kd == 0) {
      // Converged in the recurrence, out of iterations, or no deflation: restart from the true residual.
      if (beta / bnorm <= o.tolerance || res.iterations >= o.max_iterations) continue;
      plainRestart();
      continue;
    }
    // Deflated restart: harmonic Ritz vectors of H_m, (H_m + |h|^2 H_m^-H e_m e_m^T) q = theta q.
    const Eigen::VectorXcd s = c - H * y;  // the residual in the basis V_{m+1}
    Eigen::MatrixXcd Hm = H.topRows(m);
    Eigen::VectorXcd em = Eigen::VectorXcd::Zero(m);
    em(m - 1) = 1.0;
    const Eigen::VectorXcd f = Hm.adjoint().partialPivLu().solve(em);
    Eigen::MatrixXcd T = Hm;
    T.col(m - 1) += std::norm(H(m, m - 1)) * f;
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(T);
    if (eig.info() != Eigen::Success) {
      plainRestart();
      continue;
    }
    std::vector<Eigen::Index> order(static_cast<std::size_t>(m));
    for (Eigen::Index i = 0; i < m; ++i) order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(),
              [&](Eigen::Index a, Eigen::Index bb) { return std::abs(eig.eigenvalues()(a)) < std::abs(eig.eigenvalues()(bb)); });
    Eigen::MatrixXcd P = Eigen::MatrixXcd::Zero(m + 1, kd + 1);
    for (Eigen::Index i = 0; i < kd; ++i) P.col(i).head(m) = eig.eigenvectors().col(order[static_cast<std::size_t>(i)]);
    P.col(kd) = s;
    Eigen::HouseholderQR<Eigen::MatrixXcd> qr(P);
    const Eigen::MatrixXcd Q = qr.householderQ() * Eigen::MatrixXcd::Identity(m + 1, kd + 1);
    const Eigen::MatrixXcd Rq = qr.matrixQR().topRows(kd + 1).triangularView<Eigen::Upper>();
    if (std::abs(Rq(kd, kd)) <= 1e-12 * Rq.diagonal().cwiseAbs().maxCoeff()) {
      // The residual lies in the Ritz space: nothing to deflate against; plain restart.
      plainRestart();
      continue;
    }
    Vnew.noalias() = V * Q;
    V.leftCols(kd + 1) = Vnew;
    const Eigen::MatrixXcd Hk = Q.adjoint() * H * Q.topLeftCorner(m, kd);
    H.setZero();
    H.topLeftCorner(kd + 1, kd) = Hk;
    c.setZero();
    c.head(kd + 1) = Q.adjoint() * s;
    start = kd;
  }
  res.relative_residual = beta / bnorm;
  res.converged = res.relative_residual <= o.tolerance;
  return res;
}


}  // namespace aeromol::time
