#include "structure/StateTransition.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <stdexcept>

namespace aeromol::structure {

StateTransitionIntegrator::StateTransitionIntegrator(const StateSpace& s, double dt) : dt_(dt) {
  if (!(dt > 0)) throw std::invalid_argument("state-transition integrator: dt must be > 0");
  const auto n = s.A.rows();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  aug.topLeftCorner(n, n) = s.A * dt;
  aug.topRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n) * dt;
  const Eigen::MatrixXd e = aug.exp();
  phi_ = e.topLeftCorner(n, n);
  theta_ = e.topRightCorner(n, n);
  theta_b_ = theta_ * s.B;
}

Eigen::VectorXd StateTransitionIntegrator::predict(const Eigen::VectorXd& x_n, const Eigen::VectorXd& u_n,
                                                   const Eigen::VectorXd& u_nm1) const {
  return phi_ * x_n + theta_b_ * (0.5 * (3.0 * u_n - u_nm1));
}

Eigen::VectorXd StateTransitionIntegrator::correct(const Eigen::VectorXd& x_n, const Eigen::VectorXd& u_np1,
                                                   const Eigen::VectorXd& u_n) const {
  return phi_ * x_n + theta_b_ * (0.5 * (u_np1 + u_n));
}

Eigen::VectorXd StateTransitionIntegrator::step(const Eigen::VectorXd& x_n, const Eigen::VectorXd& u) const {
  return phi_ * x_n + theta_b_ * u;
}

}  // namespace aeromol::structure
