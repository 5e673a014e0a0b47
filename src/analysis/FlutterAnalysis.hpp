#pragma once
// `aeromol flutter CASE`: the flutter point of an aeroelastic case without time marching. One
// steady solve, the exact Jacobian of the monolithic system at that state (once per Mach number),
// then the root locus of every structural branch and its crossings of the imaginary axis from the
// Schur complement D(lambda) (analysis/LinearFlutter.hpp; docs/linear-flutter.md). Writes
// DIR/flutter.json, root_locus.csv and root_locus.svg.
#include "analysis/Discretization.hpp"
#include "analysis/LinearFlutter.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "analysis/SteadyAnalysis.hpp"
#include "io/Case.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace aeromol::analysis {

struct FlutterOutcome {
  RunOutcome run;
  nlohmann::json summary;  // the contents of flutter.json
};

// The section's modal equations as the structural rows of the linearized system (L = B load_scale).
StructuralRows structuralRows(const SectionStructure& s);

// The section's structural parameters x_alpha, r_alpha, a, omega_h/omega_alpha and mu as
// StructuralParameters of the flutter point. A changed section has other coupled modes (and, for a,
// another pivot); each is a rigid motion, i.e. a combination of the assembled section's two modes:
//   C(p) = Psi0^-1 T Psi(p),  Psi = [h/b; alpha] per mode (columns),  T = [[1, a0 - a], [0, 1]]
// (plunge at the assembled elastic axis: h0/b = h/b + alpha (a0 - a)).
std::vector<StructuralParameter> sectionParameters(const structure::TypicalSection& section,
                                                   const std::vector<double>& damping_ratio, double mach);

// The section's plunge (1 chord up) and pitch (1 radian nose up about x = pitch_axis chords) as
// combinations of its coupled modes (CombinedModes): the basis of the paper's Fig. 4 GAFs.
Eigen::MatrixXd sectionPlungePitchBasis(const structure::TypicalSection& section, double pitch_axis);

// The iterative shifted solves' preconditioner on a flow discretization at the steady state U
// (flutter.linear_solver = iterative): the first-order scheme's stencil, with the first-order
// Jacobian of the fluid rows, -J1 diag(1/V) (dW/dt = -R(W/V)), as its values; cells eliminated
// with the wall-normal index fastest.
// With `muscl`, the full scheme's stencil instead, valued by the exact Jacobian itself.
template <int Dim>
ShiftedSolveOptions iterativeShiftedSolve(const flow::EulerResidual<Dim>& first_order,
                                          const flow::EulerResidual<Dim>& residual, const mesh::BlockMetrics& geometry,
                                          const std::vector<double>& U, bool muscl, double pseudo_cfl = 0.0);

template <int Dim>
FlutterOutcome runFlutterAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                                  bool verbose, const RunControl& control);

}  // namespace aeromol::analysis
