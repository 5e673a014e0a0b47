#pragma once
// Forced harmonic motion of a rigid airfoil section in plunge (mode 1) or pitch about the quarter
// chord (mode 2), the flow integrated by the ALE method-of-lines system with a SUNDIALS
// integrator, and the generalized aerodynamic forces A_1j = CL, A_2j = CM per unit amplitude from
// the first Fourier harmonic of each cycle (definitions: docs/gaf.md).
//
// Mesh motion as a pure function of time: X = X0 + a(t) S_j, with S_j the static spring-mesh
// response to the unit wall displacement of mode j (reference stiffness; "deforming") or the unit
// displacement applied to every node ("rigid"). Pitch uses the linearized rotation, exact to
// O(a^2) = 3e-6 relative for the paper's 0.1 degree.
#include <cmath>
#include "analysis/StepCallbacks.hpp"
#include "base/NameTable.hpp"
#include "coupling/AleFlowSystem.hpp"
#include "flow/EulerResidual.hpp"
#include "motion/SpringMesh.hpp"
#include "time/Integrator.hpp"

#include <complex>
#include <functional>
#include <vector>

namespace aeromol::analysis {

enum class RigidMode { Plunge, Pitch };
enum class MeshMovement { Deforming, Rigid };
enum class ForcedModes { Plunge, Pitch, Both };  // motion.mode: which modes are moved
inline const NameTable<RigidMode>& rigidModeNames() {
  static const NameTable<RigidMode> t{{RigidMode::Plunge, "plunge"}, {RigidMode::Pitch, "pitch"}};
  return t;
}
inline const NameTable<MeshMovement>& meshMovementNames() {
  static const NameTable<MeshMovement> t{{MeshMovement::Deforming, "deforming"}, {MeshMovement::Rigid, "rigid"}};
  return t;
}
inline const NameTable<ForcedModes>& forcedModeNames() {
  static const NameTable<ForcedModes> t{
      {ForcedModes::Plunge, "plunge"}, {ForcedModes::Pitch, "pitch"}, {ForcedModes::Both, "both"}};
  return t;
}

const char* toString(RigidMode m);
const char* toString(MeshMovement m);

// Node displacements for a unit amplitude of the mode (1 chord up; 1 radian nose up about
// (0.25, 0)); the wall nodes of the C-mesh are those between the trailing-edge nodes of `layout`.
std::vector<mesh::Vec3> modeShape(const mesh::StructuredBlock& block, const flow::BoundaryLayout& layout,
                                  RigidMode mode, MeshMovement movement, const motion::SpringOptions& springs);

// Time step of a harmonic run: 1/steps_per_cycle of the period at reduced frequency
// k = omega c / (2 U) (c = 1, U = M in flow units).
inline double harmonicStep(double reduced_frequency, double mach, int steps_per_cycle) {
  return 2.0 * M_PI / (2.0 * reduced_frequency * mach) / steps_per_cycle;
}

struct HarmonicOptions {
  double amplitude = 0.01;  // chords (plunge) or radians (pitch)
  double reduced_frequency = 0.5;
  int steps_per_cycle = 64;
  int max_cycles = 8;
  double tolerance = 0.005;            // stop when A_1j and A_2j change less than this (relative) between cycles
  time::IntegratorOptions integrator;  // dt is set from steps_per_cycle
  coupling::FlowPreconditionerOptions preconditioner;
  bool exact_jacobian_products = false;
  double force_reference_area = 1.0;   // forces per unit dynamic pressure and this area
  StepCallbacks* callbacks = nullptr;  // side jobs (snapshots) at the start and after every step
};

struct HarmonicSample {
  double t, a, cl, cd, cm;
};

struct HarmonicResult {
  double reduced_frequency = 0.0;
  std::complex<double> lift{0.0, 0.0}, moment{0.0, 0.0};  // A_1j, A_2j of the last cycle
  std::vector<std::pair<std::complex<double>, std::complex<double>>> per_cycle;
  std::vector<HarmonicSample> history;
  int cycles = 0;
  bool converged = false;
  double last_change = 0.0;
  time::IntegratorStatistics statistics;
  double wall_seconds = 0.0;
};

// Starts from steady_state (conserved variables on the mesh at rest).
template <int Dim>
HarmonicResult runHarmonic(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                           const mesh::StructuredBlock& block, const std::vector<mesh::Vec3>& shape, RigidMode mode,
                           const std::vector<double>& steady_state, const HarmonicOptions& options);

struct PulseOptions {
  double amplitude = 0.01;  // peak of the pulse, chords or radians
  double width = 1.0;       // w of a(t) = A exp(-((t - 4w)/w)^2), time units c/a_inf
  double duration = 60.0;   // simulated time (the forces must have decayed by then)
  double dt = 0.05;
  time::IntegratorOptions integrator;
  coupling::FlowPreconditionerOptions preconditioner;
  bool exact_jacobian_products = false;
  double force_reference_area = 1.0;   // forces per unit dynamic pressure and this area
  StepCallbacks* callbacks = nullptr;  // side jobs (snapshots) at the start and after every step
};

struct PulseResult {
  std::vector<HarmonicSample> history;
  std::vector<double> k;                           // FFT bins as reduced frequencies
  std::vector<std::complex<double>> lift, moment;  // A_1j(k), A_2j(k) at the bins
  std::vector<double> input_magnitude;             // |F[a]| at the bins
  time::IntegratorStatistics statistics;
  double wall_seconds = 0.0;
  double final_force_ratio = 0.0;  // max |Q(t_end) - Q(0)| / max |Q(t) - Q(0)|: has the response decayed?
  // A_1j, A_2j at arbitrary reduced frequencies by direct Fourier sums of the same samples.
  std::pair<std::complex<double>, std::complex<double>> at(double k, double mach) const;
};

// Pulse transfer-function analysis (paper): one flow run per mode, A_ij(k) = F[Q_i - Q_i(0)] / F[a_j].
template <int Dim>
PulseResult runPulse(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                     const mesh::StructuredBlock& block, const std::vector<mesh::Vec3>& shape, RigidMode mode,
                     const std::vector<double>& steady_state, const PulseOptions& options);

}  // namespace aeromol::analysis
