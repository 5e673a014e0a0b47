#pragma once
// Aeroelastic time marching as coupling schemes, in the manner of preCICE's cplscheme/: one
// interface (AeroelasticScheme: advance one step, report the state, checkpoint it) and one small
// class per scheme:
//   staggered    x^{n+1} = Phi x^n + Theta B u^n (load held over the step), no corrector;
//   stm          the paper's predictor (eq. 8a) -> mesh (eqs. 3-4) -> flow step -> loads ->
//                corrector (eq. 8b);
//   subiterated  strongly coupled: the STM predictor starts a fixed point on q^{n+1}, accelerated
//                by an InterfaceAcceleration until a ConvergenceMeasure holds;
//   monolithic   fluid, mesh and structure in one ODE system (MonolithicAeroelasticSystem),
//                ARKODE IMEX (structure explicit) or fully implicit.
// The partitioned schemes are in PartitionedScheme.hpp, the monolithic one in MonolithicScheme.hpp.
// Every scheme marches the same AeroelasticProblem (any dimension, any number of modes); the
// modal equations are in the flow's time unit c/a_inf (docs/aeroelastic.md):
//   q'' + 2 zeta w q' + w^2 q = u,   u = load_scale C_Q,   C_Qi = -∮ Cp n . S_i ds.
#include "base/NameTable.hpp"
#include "coupling/InterfaceAcceleration.hpp"
#include "coupling/MonolithicAeroelasticSystem.hpp"
#include "flow/EulerResidual.hpp"
#include "io/Checkpoint.hpp"
#include "motion/SpringMesh.hpp"
#include "structure/ModalModel.hpp"
#include "structure/ModeShapes.hpp"
#include "time/Integrator.hpp"

#include <Eigen/Dense>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace aeromol::coupling {

enum class CouplingSchemeKind { Staggered, Stm, Subiterated, MonolithicImex, MonolithicImplicit };
// The one name table of the schemes (case key coupling.scheme, outputs, messages).
const std::vector<std::pair<CouplingSchemeKind, const char*>>& couplingSchemeNames();
const char* toString(CouplingSchemeKind s);
CouplingSchemeKind couplingSchemeFromString(const std::string& s);  // throws std::invalid_argument
bool isMonolithic(CouplingSchemeKind s);
// The ARKODE table a scheme's flow integration takes when time.table is empty ("" = the
// integrator's own default, ESDIRK3). The partitioned schemes are at most second order in Δt
// (the STM corrector, eqs. 8a-b), so their flow needs no third-order method: TRBDF2's two
// implicit stages replace ESDIRK3's three at an unchanged answer (docs/performance.md).
const char* defaultFlowTable(CouplingSchemeKind s);

// The coupled problem that every scheme marches.
template <int Dim> struct AeroelasticProblem {
  explicit AeroelasticProblem(motion::SpringMesh mesh_springs) : springs(std::move(mesh_springs)) {}
  const flow::EulerResidual<Dim>* residual = nullptr;
  const flow::EulerResidual<Dim>* first_order = nullptr;  // preconditions the implicit solves
  motion::SpringMesh springs;         // the mesh at rest, its node roles (wall prescribed) and springs
  structure::ModeShapes node_shapes;  // per mode, at the mesh nodes (read at the prescribed wall nodes)
  structure::ModeShapes face_shapes;  // per mode, at the wall faces (the generalized forces)
  structure::StateSpace structure;    // x' = A x + B u, x = [q; q'], flow time units
  double load_scale = 1.0;            // u = load_scale * C_Q
  Eigen::VectorXd initial_state;      // x(0) = [q(0); q'(0)], flow units (q(0) = 0)
  double force_reference_area = 1.0;  // C_Q, cl, cm per unit dynamic pressure and this area
  // External generalized force per mode (flow units, added to u): a smooth pulse
  // amplitude_i exp(-((t - 4 width)/width)^2), for a start without the impulsive velocity.
  std::vector<double> excitation_amplitude;
  double excitation_width = 1.0;
  std::size_t modeCount() const { return node_shapes.modeCount(); }
};

struct AeroelasticSample {
  double t = 0.0;                     // c/a_inf
  std::vector<double> q, qdot, load;  // qdot per c/a_inf; load = C_Qi
  double cl = 0.0, cm = 0.0;          // cm about the quarter chord
  double min_volume_ratio = 1.0;      // smallest cell volume / its reference volume
};

// Options every scheme has.
struct MarchOptions {
  double dt = 0.1;  // c/a_inf
  time::IntegratorOptions integrator;
  // The Jacobian (preconditioner, or KLU-direct matrix) is rebuilt every this many steps.
  int jacobian_refresh_steps = 10;
};

// Partitioned schemes: the flow system's solver and the paper's mesh and load options.
struct PartitionedOptions {
  FlowPreconditionerOptions preconditioner;
  bool exact_jacobian_products = false;
  // The wall pressure of u^{n+1} with the wall moving at the structure's predicted q'^{n+1}
  // instead of the step's mean grid speed (X^{n+1} - X^n)/dt (the paper's).
  bool wall_velocity_from_structure = false;
  // Interior mesh d = Σ S_j q_j (static spring response to each mode with the reference
  // stiffness, the monolithic system's mesh) instead of the paper's predictor and Jacobi sweeps.
  bool static_mode_mesh = false;
  // The mesh moves over a step on a cubic Hermite path whose wall velocity at both ends is the
  // structure's, instead of linearly (the paper's constant grid speed).
  bool hermite_mesh_motion = false;
};

// The name tables of the partitioned options (aeroelastic.mesh_motion, coupling.mesh_trajectory,
// coupling.load_wall_velocity): false is the paper's choice.
inline const NameTable<bool>& staticModeMeshNames() {
  static const NameTable<bool> t{{false, "spring-jacobi"}, {true, "static-modes"}};
  return t;
}
inline const NameTable<bool>& hermiteMeshMotionNames() {
  static const NameTable<bool> t{{false, "linear"}, {true, "hermite"}};
  return t;
}
inline const NameTable<bool>& wallVelocityFromStructureNames() {
  static const NameTable<bool> t{{false, "grid"}, {true, "structure"}};
  return t;
}

// Subiterated scheme: the fixed point on q^{n+1}.
struct SubiterationOptions {
  InterfaceAccelerationKind acceleration = InterfaceAccelerationKind::IqnIls;
  double tolerance = 1e-6;  // |H(q) - q| <= tolerance |H(q)|
  int max_subiterations = 20;
};

template <int Dim> class AeroelasticScheme {
public:
  virtual ~AeroelasticScheme();

  // Advances one time step; throws (naming the step and time) on a SUNDIALS failure or a folded
  // cell, leaving the last good step intact.
  virtual void step() = 0;
  virtual const char* name() const = 0;

  long stepIndex() const { return n_; }
  double time() const { return n_ * march_.dt; }
  double dt() const { return march_.dt; }
  const std::vector<AeroelasticSample>& history() const { return history_; }
  const AeroelasticProblem<Dim>& problem() const { return problem_; }
  virtual std::vector<double> conserved() const = 0;  // U of the current step
  virtual mesh::StructuredBlock currentMesh() const = 0;
  time::IntegratorStatistics statistics() const;
  virtual long jacobianEvaluations() const = 0;
  virtual long flowSteps() const { return n_; }  // flow solves so far (more than steps when subiterating)
  // The ODE system the integrator advances and its state.
  const std::vector<double>& state() const { return y_; }

  // Everything the next step depends on, as named checkpoint sections.
  virtual void writeState(io::CheckpointWriter& w) const;
  virtual void readState(const io::CheckpointReader& r);
  // writeState into `path` (atomically), readState from it.
  void writeCheckpoint(const std::string& path) const {
    io::CheckpointWriter w;
    writeState(w);
    w.write(path);
  }
  void readCheckpoint(const std::string& path) { readState(io::CheckpointReader(path)); }

protected:
  AeroelasticScheme(AeroelasticProblem<Dim> problem, const MarchOptions& march);
  // Called once the derived class has its ODE system and the state at t = 0: records the first
  // sample (loads at t = 0) and builds the integrator.
  void start(const std::vector<double>& u0, AeroelasticSample s0);
  void makeIntegrator(time::OdeSystem& system);
  // Commits step n+1: the step counter and the history sample (q, q' from x_n_).
  void record(AeroelasticSample& s, double min_ratio);
  double minVolumeRatio(const mesh::BlockMetrics& g) const;
  double excitation(std::size_t mode, double t) const;
  // The derived scheme's ODE system (for a new integrator after a restart).
  virtual time::OdeSystem& odeSystem() = 0;
  virtual void restorePreconditioner(const typename FlowPreconditioner<Dim>::State& s) = 0;
  virtual typename FlowPreconditioner<Dim>::State preconditionerState() const = 0;

  AeroelasticProblem<Dim> problem_;
  MarchOptions march_;
  std::vector<double> reference_volume_;
  std::unique_ptr<time::Integrator> integrator_;
  time::IntegratorStatistics stats_before_;  // statistics of integrators replaced on restart
  // State of step n.
  long n_ = 0;
  std::vector<double> y_;
  Eigen::VectorXd x_n_, u_n_, u_nm1_;
  std::vector<AeroelasticSample> history_;
  // A checkpoint's stage-extrapolation states, handed to the next integrator makeIntegrator builds.
  time::ExtrapolationHistory restored_extrapolation_;
};

// The scheme of `kind` (subiteration options are read by the subiterated scheme, partitioned
// options by the partitioned ones). Impossible combinations are refused here, in one line.
template <int Dim>
std::unique_ptr<AeroelasticScheme<Dim>> makeAeroelasticScheme(CouplingSchemeKind kind, AeroelasticProblem<Dim> problem,
                                                              const std::vector<double>& steady_state,
                                                              const MarchOptions& march,
                                                              const PartitionedOptions& partitioned,
                                                              const SubiterationOptions& subiteration,
                                                              const MonolithicOptions& monolithic);

}  // namespace aeromol::coupling
