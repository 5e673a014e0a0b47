#pragma once
// Partitioned aeroelastic time marching as in the paper: at each step
//   structural predictor (eq. 8a) -> mesh motion (spring mesh, eqs. 3-4) -> flow step (any of the
//   project's SUNDIALS integrators on the ALE system, the mesh moving linearly over the step) ->
//   generalized forces -> structural corrector (eq. 8b).
// The structure is a typical section in its coupled modes (unit generalized mass); the modal
// equations are written in the flow's time unit c/a_inf:
//   q_i'' + 2 zeta_i w_i q_i' + w_i^2 q_i = w_alpha^2 (2 Qbar / pi) C_Qi,
//   w = omega c / a_inf = omega * 2 M / (omega_alpha sqrt(Qbar mu)),
//   C_Qi = -∮ Cp n . d_i ds  (d_i: surface displacement of mode i per unit q_i, in chords).
// Derivation, units and the inferred meaning of the paper's initial conditions: docs/aeroelastic.md.
#include "coupling/AleFlowSystem.hpp"
#include "coupling/MonolithicAeroelasticSystem.hpp"
#include "flow/EulerResidual.hpp"
#include "motion/MeshMotion.hpp"
#include "motion/SpringMesh.hpp"
#include "structure/ModalModel.hpp"
#include "structure/StateTransition.hpp"
#include "time/Integrator.hpp"

#include <memory>
#include <string>
#include <vector>

namespace aeromol::analysis {

// Partitioned schemes. Staggered: x^{n+1} = Phi x^n + Theta B u^n (load held over the step), no
// corrector (conventional serial staggered). Stm: the paper's predictor-corrector. Subiterated:
// strongly coupled; the STM predictor starts a fixed-point iteration q^{n+1} -> mesh -> flow step
// -> loads -> corrector q~^{n+1}, accelerated by Aitken relaxation or IQN-ILS, until
// |q~ - q| <= tolerance |q~|.
// Monolithic: fluid, mesh and structure as one ODE system (coupling/MonolithicAeroelasticSystem),
// integrated by ARKODE IMEX (structure explicit) or fully implicitly (time.integrator).
enum class CouplingScheme { Staggered, Stm, Subiterated, MonolithicImex, MonolithicImplicit };
const char* toString(CouplingScheme s);
CouplingScheme couplingSchemeFromString(const std::string& s);
bool isMonolithic(CouplingScheme s);

enum class InterfaceAcceleration { None, Aitken, IqnIls };

struct AeroelasticOptions {
  structure::TypicalSection section;
  double qbar = 0.5;
  std::vector<double> initial_displacement{0.0, 0.0};
  std::vector<double> initial_velocity{2.0, 0.01};  // dq_i/dt at t = 0 in 1/s (dimensional time, as the paper)
  std::vector<double> damping_ratio{0.0, 0.0};
  double dt = 0.1;  // c/a_inf
  CouplingScheme scheme = CouplingScheme::Stm;
  motion::SpringOptions springs;
  time::IntegratorOptions integrator;
  coupling::PreconditionerKind preconditioner = coupling::PreconditionerKind::BlockIlu0;
  // Monolithic schemes: precondition with the KLU-factored coupled Jacobian (all blocks, first-order
  // flow block) instead of block Gauss-Seidel.
  bool coupled_preconditioner = false;
  bool exact_jacobian_products = false;
  int jacobian_refresh_steps = 10;  // the Jacobian (preconditioner, or KLU-direct matrix) is rebuilt every this many steps
  // Partitioned schemes: the wall pressure of u^{n+1} with the wall moving at the structure's
  // predicted q'^{n+1} instead of the step's mean grid speed (X^{n+1} - X^n)/dt (the paper's).
  bool wall_velocity_from_structure = false;
  // Partitioned schemes: interior mesh d = Σ S_j q_j (static spring response to each mode with
  // the reference stiffness, the monolithic system's mesh) instead of the paper's predictor and
  // Jacobi sweeps.
  bool static_mode_mesh = false;
  // Partitioned schemes: the mesh moves over a step on a cubic Hermite path whose wall velocity
  // at both ends is the structure's, instead of linearly (the paper's constant grid speed).
  bool hermite_mesh_motion = false;
  // External generalized force per mode (flow units, added to the aerodynamic u), a smooth pulse
  // amplitude_i exp(-((t - 4 width)/width)^2): a start without the impulsive initial velocity,
  // for clean time-step convergence studies (docs/monolithic.md).
  std::vector<double> excitation_amplitude;
  double excitation_width = 1.0;
  double mesh_relaxation = 1.0;     // monolithic: lambda of the mesh equilibrium's velocity form
  InterfaceAcceleration acceleration = InterfaceAcceleration::IqnIls;  // subiterated
  double coupling_tolerance = 1e-6;                                     // subiterated
  int max_subiterations = 20;                                           // subiterated
};

struct AeroelasticSample {
  double t = 0.0;                       // c/a_inf
  std::vector<double> q, qdot, load;    // qdot per c/a_inf; load = C_Qi
  double cl = 0.0, cm = 0.0;            // cm about the quarter chord
  double min_volume_ratio = 1.0;        // smallest cell volume / its reference volume
};

class AeroelasticMarch {
public:
  AeroelasticMarch(const flow::EulerResidual<2>& residual, const flow::EulerResidual<2>& first_order,
                   const mesh::StructuredBlock& block, const flow::BoundaryLayout& layout,
                   const std::vector<double>& steady_state, const AeroelasticOptions& options);
  ~AeroelasticMarch();

  // Advances one time step; throws (naming the step and time) on a SUNDIALS failure or a folded
  // cell, leaving the last good step intact.
  void step();

  long stepIndex() const { return n_; }
  double time() const { return n_ * o_.dt; }
  const std::vector<AeroelasticSample>& history() const { return history_; }
  const std::vector<structure::SectionMode>& modes() const { return modes_; }
  double omegaAlphaFlow() const { return w_alpha_; }    // omega_alpha c / a_inf
  double secondsPerFlowTime() const { return w_alpha_ / o_.section.omega_alpha; }  // c / a_inf in seconds
  std::vector<double> conserved() const;                // U of the current step
  mesh::StructuredBlock currentMesh() const;
  time::IntegratorStatistics statistics() const;
  long jacobianEvaluations() const { return mono_ ? mono_->jacobianEvaluations() : system_->jacobianEvaluations(); }
  // The monolithic schemes' ODE system and its state (null for the partitioned schemes).
  const coupling::MonolithicAeroelasticSystem<2>* monolithicSystem() const { return mono_.get(); }
  const std::vector<double>& state() const { return y_; }
  long subiterations() const { return subiterations_; }  // flow steps taken by the subiterated scheme

  // Everything the next step depends on, in one binary file (written atomically).
  void writeCheckpoint(const std::string& path) const;
  void readCheckpoint(const std::string& path);

private:
  double loadScale() const;  // u = loadScale * C_Q
  // Loads of the flow state y at t; x_struct: the structural state at t (for
  // wall_velocity_from_structure).
  std::vector<double> loads(double t, const std::vector<double>& y, AeroelasticSample& s,
                            const Eigen::VectorXd* x_struct = nullptr);
  void makeIntegrator();
  void stepMonolithic();
  // Commits step n+1: the step counter and the history sample (q, q' from x_n_).
  void record(AeroelasticSample& s, double min_ratio);
  // One flow step from y_ over [t0, t1] on the mesh moving from level n to `next`.
  std::vector<double> flowStep(double t0, double t1, const mesh::StructuredBlock& next, bool permit_reuse,
                               const Eigen::VectorXd& x_hat);
  // Spring mesh of level n+1 for the structural prediction x_hat (checked for folded cells).
  motion::Displacements meshFor(const Eigen::VectorXd& x_hat, double t1, double& min_ratio);

  const flow::EulerResidual<2>& residual_;
  AeroelasticOptions o_;
  mesh::StructuredBlock reference_;
  std::vector<structure::SectionMode> modes_;
  double w_alpha_ = 0.0;
  motion::SpringMesh springs_;
  std::vector<std::vector<mesh::Vec3>> wall_shape_;   // per mode: node displacement per unit q (wall nodes)
  std::vector<motion::Displacements> static_shape_;    // per mode: static spring response (static_mode_mesh)
  std::vector<std::vector<mesh::Vec3>> face_shape_;   // per mode: displacement at the wall faces' reference centres
  std::vector<double> reference_volume_;
  structure::StateSpace ss_;
  std::unique_ptr<structure::StateTransitionIntegrator> stm_;
  motion::PiecewiseLinearMotion motion_;
  std::unique_ptr<coupling::AleFlowSystem<2>> system_;
  std::unique_ptr<coupling::MonolithicAeroelasticSystem<2>> mono_;
  long subiterations_ = 0;
  std::unique_ptr<time::Integrator> integrator_;
  time::IntegratorStatistics stats_before_;  // statistics of integrators replaced on restart
  // State of step n
  long n_ = 0;
  std::vector<double> y_;
  motion::Displacements d_n_, d_nm1_;
  Eigen::VectorXd x_n_, u_n_, u_nm1_;
  std::vector<AeroelasticSample> history_;
};

}  // namespace aeromol::analysis
