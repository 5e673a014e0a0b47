#pragma once
// The paper's modified state-transition-matrix structural integrator (eqs. 7, 8a, 8b), after
// Edwards et al.: over a step dt, x^{n+1} = Phi x^n + Theta B u~, Phi = e^{A dt},
// Theta = ∫_0^dt e^{A tau} d tau, both exact from one matrix exponential of the augmented matrix
// [[A, I], [0, 0]] dt = [[Phi, Theta], [0, I]]. The load u~ is (3u^n - u^{n-1})/2 in the
// predictor (8a) and (u^{n+1} + u^n)/2 in the corrector (8b): exact for a constant load, second
// order for a smooth one, and exact free vibration.
#include "structure/ModalModel.hpp"

namespace aeromol::structure {

class StateTransitionIntegrator {
public:
  StateTransitionIntegrator(const StateSpace& system, double dt);

  double dt() const { return dt_; }
  const Eigen::MatrixXd& phi() const { return phi_; }
  const Eigen::MatrixXd& theta() const { return theta_; }

  // Eq. (8a): prediction of x^{n+1} from x^n with the load extrapolated from u^n, u^{n-1}.
  Eigen::VectorXd predict(const Eigen::VectorXd& x_n, const Eigen::VectorXd& u_n, const Eigen::VectorXd& u_nm1) const;
  // Eq. (8b): x^{n+1} from x^n with the trapezoidal load.
  Eigen::VectorXd correct(const Eigen::VectorXd& x_n, const Eigen::VectorXd& u_np1, const Eigen::VectorXd& u_n) const;
  // x^{n+1} = Phi x^n + Theta B u for a load u held over the step.
  Eigen::VectorXd step(const Eigen::VectorXd& x_n, const Eigen::VectorXd& u) const;

private:
  double dt_;
  Eigen::MatrixXd phi_, theta_, theta_b_;
};

}  // namespace aeromol::structure
