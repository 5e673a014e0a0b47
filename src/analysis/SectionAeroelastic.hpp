#pragma once
// The typical section as a coupled problem for any coupling scheme (coupling/AeroelasticScheme.hpp):
// its coupled wind-off modes (structure::freeVibration) as rigid motions of the wall, the spring
// mesh of the C-mesh, and the modal equations written in the flow's time unit c/a_inf:
//   q_i'' + 2 zeta_i w_i q_i' + w_i^2 q_i = w_alpha^2 (2 Qbar / pi) C_Qi,
//   w = omega c / a_inf = omega * 2 M / (omega_alpha sqrt(Qbar mu)),
//   C_Qi = -∮ Cp n . d_i ds  (d_i: surface displacement of mode i per unit q_i, in chords).
// An extruded 3-D C-mesh gets the same (spanwise uniform) modes. Derivation, units and the
// inferred meaning of the paper's initial conditions: docs/aeroelastic.md.
#include "coupling/AeroelasticScheme.hpp"
#include "flow/EulerResidual.hpp"
#include "motion/SpringMesh.hpp"
#include "structure/ModalModel.hpp"

#include <memory>
#include <vector>

namespace aeromol::analysis {

// How any modal problem (section or wing) is marched: the mesh springs and the coupling scheme.
struct AeroelasticMarchOptions {
  motion::SpringOptions springs;
  coupling::CouplingSchemeKind scheme = coupling::CouplingSchemeKind::Stm;
  coupling::MarchOptions march;
  coupling::PartitionedOptions partitioned;
  coupling::SubiterationOptions subiteration;
  coupling::MonolithicOptions monolithic;  // its split follows `scheme`
};

struct SectionAeroelasticOptions : AeroelasticMarchOptions {
  structure::TypicalSection section;
  double qbar = 0.5;
  std::vector<double> initial_velocity{2.0, 0.01};  // dq_i/dt at t = 0 in 1/s (dimensional time, as the paper)
  std::vector<double> damping_ratio{0.0, 0.0};
  // External generalized force per mode (flow units): see AeroelasticProblem.
  std::vector<double> excitation_amplitude;
  double excitation_width = 1.0;
};

// The section's modes and time scales at a free-stream Mach number.
struct SectionModes {
  std::vector<structure::SectionMode> modes;
  double omega_alpha_flow = 0.0;       // omega_alpha c / a_inf
  double seconds_per_flow_time = 0.0;  // c / a_inf in seconds
};
SectionModes sectionModes(const structure::TypicalSection& section, double qbar, double mach);

// The section's modal equations in flow units at Qbar: x' = A x + B u, u = load_scale C_Q (the
// structural rows of every coupled system; the only part of the linearized problem that moves
// with Qbar at a fixed Mach number, analysis/LinearFlutter.hpp).
struct SectionStructure {
  structure::StateSpace state_space;
  double load_scale = 0.0;
  double omega_alpha_flow = 0.0;  // omega_alpha c / a_inf
};
SectionStructure sectionStructure(const structure::TypicalSection& section, const std::vector<double>& damping_ratio,
                                  double qbar, double mach);

template <int Dim>
coupling::AeroelasticProblem<Dim> sectionProblem(const flow::EulerResidual<Dim>& residual,
                                                 const flow::EulerResidual<Dim>& first_order,
                                                 const mesh::StructuredBlock& block, const flow::BoundaryLayout& layout,
                                                 const std::vector<double>& steady_state,
                                                 const SectionAeroelasticOptions& options);

// sectionProblem marched by options.scheme.
template <int Dim>
std::unique_ptr<coupling::AeroelasticScheme<Dim>> makeSectionScheme(const flow::EulerResidual<Dim>& residual,
                                                                    const flow::EulerResidual<Dim>& first_order,
                                                                    const mesh::StructuredBlock& block,
                                                                    const flow::BoundaryLayout& layout,
                                                                    const std::vector<double>& steady_state,
                                                                    const SectionAeroelasticOptions& options);

}  // namespace aeromol::analysis
