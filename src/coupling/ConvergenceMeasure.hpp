#pragma once
// Convergence of the subiterated coupling's fixed point q = H(q): relative residual test
// |H(q) - q| <= tolerance |H(q)|, the same arithmetic as the former inline test of
// AeroelasticMarch::step() (r = h - q formed once, then its norm), so results stay bit-for-bit.
#include <Eigen/Core>

namespace aeromol::coupling {

struct RelativeConvergence {
  double tolerance;

  // h = H(q).
  bool converged(const Eigen::VectorXd& q, const Eigen::VectorXd& h) const {
    return residual(q, h) <= tolerance * h.norm();
  }
  // |h - q|
  double residual(const Eigen::VectorXd& q, const Eigen::VectorXd& h) const {
    const Eigen::VectorXd r = h - q;
    return r.norm();
  }
};

}  // namespace aeromol::coupling
