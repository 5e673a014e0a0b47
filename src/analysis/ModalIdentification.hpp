#pragma once
// Modal identification of a transient (paper eq. 9, after Bennett and Desmarais): least-squares fit
//   q(t) = a0 + Σ_{j=1..m} e^{sigma_j t} [a_j cos(omega_j t) + b_j sin(omega_j t)]
// to uniformly sampled data. Starting values from a matrix-pencil estimate (Hankel SVD, 2m+1
// poles: the m complex pairs and the constant), refined by Levenberg-Marquardt on all 4m+1
// parameters with the analytic Jacobian. Time is measured from the first sample of the window.
#include <vector>

namespace aeromol::analysis {

struct DampedMode {
  double sigma = 0.0, omega = 0.0;  // per unit of the sample time
  double a = 0.0, b = 0.0;          // cosine and sine amplitudes at the window start
  double amplitude() const;
};

struct ModalFit {
  double a0 = 0.0;
  std::vector<DampedMode> modes;   // ascending omega
  double relative_residual = 0.0;  // ||fit - q|| / ||q - mean(q)||
  int iterations = 0;
  bool converged = false;
  double evaluate(double t) const;  // t from the window start
};

struct IdentificationOptions {
  int modes = 2;
  int max_iterations = 200;
  double tolerance = 1e-12;  // relative reduction of the sum of squares that ends the iteration
};

// t must be uniformly spaced (checked); throws std::invalid_argument otherwise or if there are too
// few samples for the number of modes.
ModalFit identifyModes(const std::vector<double>& t, const std::vector<double>& q, const IdentificationOptions& o);
// The same on the samples with t >= from only, with `modes` damped sinusoids.
ModalFit identifyModesFrom(const std::vector<double>& t, const std::vector<double>& q, double from, int modes);

// Matrix-pencil poles alone (used as the starting guess; exposed for tests).
ModalFit matrixPencil(const std::vector<double>& t, const std::vector<double>& q, int modes);

}  // namespace aeromol::analysis
