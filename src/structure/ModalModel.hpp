#pragma once
// Modal structural dynamics (paper eq. 6): M q'' + C q' + K q = Q for n generalized coordinates.
//
// A typical section (plunge h, positive down, and pitch alpha, positive nose up, about the elastic
// axis at x = (1 + a) b from the leading edge; b = semichord) has, per unit span and divided by
// m b^2, the mass and stiffness matrices in the coordinates xi = [h/b, alpha]
//   M_s = [[1, x_alpha], [x_alpha, r_alpha^2]],   K_s = diag(omega_h^2, r_alpha^2 omega_alpha^2).
// Its free vibration gives the coupled modes phi_i (normalized to unit generalized mass,
// phi_i^T M_s phi_j = delta_ij, phi_i^T K_s phi_i = omega_i^2); each is a rigid motion of the
// section about a pivot. Derivation and units: docs/aeroelastic.md.
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace aeromol::structure {

struct TypicalSection {
  double a = -2.0;             // elastic axis position, semichords aft of mid-chord
  double x_alpha = 1.8;        // centre of mass aft of the elastic axis, semichords
  double r_alpha = 1.865;      // radius of gyration about the elastic axis, semichords
  double omega_h = 100.0;      // uncoupled plunge frequency, rad/s
  double omega_alpha = 100.0;  // uncoupled pitch frequency, rad/s
  double mu = 60.0;            // mass ratio m / (pi rho b^2)
};

struct SectionMode {
  double omega = 0.0;     // wind-off natural frequency, rad/s
  double h_over_b = 0.0;  // plunge component per unit q (positive down)
  double alpha = 0.0;     // pitch component per unit q (radians, nose up)
  // Pivot of the rigid motion (the point that does not move), chords from the leading edge
  // (negative: ahead of it); infinite for pure plunge.
  double pivot_x = 0.0;
};

// Coupled modes of the section, ascending frequency, unit generalized mass, alpha component >= 0.
std::vector<SectionMode> freeVibration(const TypicalSection& s);

// Generalized mass, damping and stiffness in modal coordinates; frequencies in rad/s.
struct ModalModel {
  Eigen::MatrixXd mass, damping, stiffness;
  std::size_t size() const { return static_cast<std::size_t>(mass.rows()); }
  // Uncoupled modes: unit mass, stiffness omega_i^2, damping 2 zeta_i omega_i.
  static ModalModel uncoupled(const std::vector<double>& omega, const std::vector<double>& zeta);
};

// First-order form x' = A x + B u with x = [q; q'] (paper eq. 7): A = [[0, I], [-M^-1 K, -M^-1 C]],
// B = [[0], [M^-1]].
struct StateSpace {
  Eigen::MatrixXd A, B;
};
StateSpace stateSpace(const ModalModel& m);

}  // namespace aeromol::structure
