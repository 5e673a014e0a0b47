#pragma once
// A wing as a coupled problem for any coupling scheme (coupling/AeroelasticScheme.hpp): n natural
// modes from a finite-element table carried to the wall by the infinite-plate spline
// (structure/FiniteElementModes.hpp), the C-H mesh's springs, and the modal equations (paper eq. 6)
//   M q'' + C q' + K q = Q,   Q_i = ∫ (p - p_inf) phi_i . n dA
// in the flow's units (time c_r / a_inf, lengths in root chords c_r, phi per unit q in metres as
// the table, M in the table's units):
//   M q_tt + (c_r / a_inf) C q_t + (c_r / a_inf)^2 K q = load_scale C_Q,
//   load_scale = (1/2) rho_inf M_inf^2 c_r^5 S,   C_Q,i = -Σ Cp (n . phi_i / c_r) dA / S,
// with S the planform area in root chords^2 (so that the history's cl is the wing's CL). The
// dynamic pressure is set by the density at the case's Mach number and speed of sound:
// rho_inf = q_ratio rho_ref. Derivation: docs/wing.md.
#include "analysis/SectionAeroelastic.hpp"
#include "analysis/Setup.hpp"
#include "structure/ModalModel.hpp"

#include <string>
#include <vector>

namespace aeromol::analysis {

struct WingStructure {
  std::string modes_file;               // finite-element mode table (structure/FiniteElementModes.hpp)
  std::size_t modes = 4;                // the first this many modes of the table
  std::vector<double> mass, stiffness;  // generalized (diagonal), the table's units
  std::vector<double> damping_ratio;    // per mode (empty: none)
  double root_chord_m = 0.5587;         // the length unit: the table's metres per root chord
  double density = 0.0;                 // reference free-stream density, kg/m^3
  double speed_of_sound = 0.0;          // free-stream speed of sound, m/s
  double q_ratio = 1.0;                 // dynamic pressure as a multiple of the reference one
  double omega_alpha = 1.0;             // reference frequency of the speed index V*, rad/s
  double mass_ratio = 0.0;              // mass ratio at the reference density (0: V* not reported)
};

struct WingAeroelasticOptions : AeroelasticMarchOptions {
  WingStructure wing;
  std::vector<double> initial_velocity;  // dq_i/dt at t = 0, 1/s
};

// The wing's dimensional scales at a Mach number and planform area (root chords^2).
struct WingScales {
  double seconds_per_flow_time = 0.0;  // c_r / a_inf
  double velocity = 0.0, density = 0.0, dynamic_pressure = 0.0;  // SI
  double load_scale = 0.0;
  double omega_alpha_flow = 0.0;  // omega_alpha c_r / a_inf
  std::vector<double> omega;      // wind-off frequencies sqrt(K_i / M_i), rad/s
  double mass_ratio = 0.0;        // at this density (0 if not given)
  double speed_index = 0.0;       // V* = V / (b_r omega_alpha sqrt(mass_ratio)), b_r = c_r / 2
};
WingScales wingScales(const WingStructure& w, double mach, double planform_area);

// The modal equations in flow units: x' = A x + B u, u = load_scale C_Q.
structure::StateSpace wingStateSpace(const WingStructure& w, const WingScales& scales);

template <int Dim>
coupling::AeroelasticProblem<Dim> wingProblem(const flow::EulerResidual<Dim>& residual,
                                              const flow::EulerResidual<Dim>& first_order, const MeshSetup& mesh,
                                              const std::vector<double>& steady_state,
                                              const WingAeroelasticOptions& options);

// The wing mesh deformed by the modal displacement q (one value per mode): the wall by the modes,
// the interior by the springs' static equilibrium with the reference stiffness (the monolithic
// schemes' mesh; the paper's Jacobi sweeps approach it).
mesh::StructuredBlock deformedWing(const MeshSetup& mesh, const WingAeroelasticOptions& options,
                                   const std::vector<double>& q);

// The wing's modes at its wall nodes as the aeroelastic run carries them (CSV: i, j, k, x, y, z,
// then dx, dy, dz per mode; root chords per unit q, aeromol's axes); for plots and checks.
void writeWallModes(const std::string& path, const MeshSetup& mesh, const WingStructure& wing);

}  // namespace aeromol::analysis
