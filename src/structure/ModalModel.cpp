#include "structure/ModalModel.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aeromol::structure {

std::vector<SectionMode> freeVibration(const TypicalSection& s) {
  if (s.r_alpha * s.r_alpha <= s.x_alpha * s.x_alpha)
    throw std::invalid_argument("typical section: r_alpha^2 must exceed x_alpha^2 (positive-definite mass matrix)");
  if (s.omega_h <= 0 || s.omega_alpha <= 0) throw std::invalid_argument("typical section: frequencies must be > 0");
  Eigen::Matrix2d M, K;
  M << 1.0, s.x_alpha, s.x_alpha, s.r_alpha * s.r_alpha;
  K << s.omega_h * s.omega_h, 0.0, 0.0, s.r_alpha * s.r_alpha * s.omega_alpha * s.omega_alpha;
  // K phi = omega^2 M phi; Eigen normalizes the eigenvectors to phi^T M phi = 1.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(K, M);
  if (eig.info() != Eigen::Success) throw std::runtime_error("typical section: eigenvalue problem failed");
  std::vector<SectionMode> modes;
  const double x_ea = 0.5 * (1.0 + s.a);  // elastic axis, chords from the leading edge
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector2d phi = eig.eigenvectors().col(i);
    if (phi(1) < 0 || (phi(1) == 0 && phi(0) < 0)) phi = -phi;
    SectionMode m;
    m.omega = std::sqrt(eig.eigenvalues()(i));
    m.h_over_b = phi(0);
    m.alpha = phi(1);
    // Downward displacement h + alpha (x - x_ea) vanishes at x = x_ea - h/alpha (lengths in b = c/2).
    m.pivot_x = m.alpha != 0.0 ? x_ea - 0.5 * m.h_over_b / m.alpha : std::numeric_limits<double>::infinity();
    modes.push_back(m);
  }
  return modes;
}

ModalModel ModalModel::uncoupled(const std::vector<double>& omega, const std::vector<double>& zeta) {
  const auto n = static_cast<Eigen::Index>(omega.size());
  ModalModel m;
  m.mass = Eigen::MatrixXd::Identity(n, n);
  m.stiffness = Eigen::MatrixXd::Zero(n, n);
  m.damping = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    m.stiffness(i, i) = omega[static_cast<std::size_t>(i)] * omega[static_cast<std::size_t>(i)];
    const double z = static_cast<std::size_t>(i) < zeta.size() ? zeta[static_cast<std::size_t>(i)] : 0.0;
    m.damping(i, i) = 2.0 * z * omega[static_cast<std::size_t>(i)];
  }
  return m;
}

StateSpace stateSpace(const ModalModel& m) {
  const auto n = static_cast<Eigen::Index>(m.size());
  const Eigen::MatrixXd Minv = m.mass.inverse();
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  s.A.topRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n);
  s.A.bottomLeftCorner(n, n) = -Minv * m.stiffness;
  s.A.bottomRightCorner(n, n) = -Minv * m.damping;
  s.B = Eigen::MatrixXd::Zero(2 * n, n);
  s.B.bottomRows(n) = Minv;
  return s;
}

}  // namespace aeromol::structure
