#pragma once
// The aeroelastic problem as one ODE system: fluid, mesh and structure in one state vector, so
// that a single SUNDIALS integrator (ARKODE IMEX or DIRK, CVODE BDF, ERK) advances all three with
// its own order and error control instead of the paper's partitioned predictor-corrector.
//
// State layout (docs/monolithic.md):
//   y = [ W = V U  (Nv per cell) | V (1 per cell) | d (Dim per free mesh node) | q (m) | q' (m) ]
// Equations (t in c/a_inf):
//   dW/dt  = -R(W/V; X(y), X'(y))                    ALE Euler residual (eqs. 1, 5)
//   dV/dt  =  Σ_faces g_f(X(y), X'(y))               swept volumes: the discrete GCL, as in AleFlowSystem
//   dd/dt  =  S_F q' - lambda (d - S_F q)            mesh equilibrium in velocity form
//   dq/dt  =  q'
//   dq'/dt =  A_21 q + A_22 q' + B u,  u = scale C_Q(W/V, X(y))   modal equations (eqs. 6-7)
// Mesh. The interior nodes' spring equilibrium with the reference (frozen) stiffness K,
//   K_FF d + K_FP P q = 0  (P: wall motion of the modes, outer boundary fixed),
// is linear in q: d = S_F q, S_j = -K_FF^-1 K_FP P_j the static spring response to mode j (one
// sparse Cholesky solve per mode, at construction). Multiplying the velocity form
// K_FF d' = -K_FP P q' - lambda (K_FF d + K_FP P q) by K_FF^-1 gives the row above: an ODE (index 0)
// whose defect e = d - S_F q obeys e' = -lambda e, so the equilibrium is an attracting invariant
// kept to round-off by every Runge-Kutta and multistep method (the drift control is lambda).
// Node velocities are dd/dt itself, so the fluid sees exactly the mesh motion it integrates.
// Differences from the paper's mesh: frozen instead of current-length stiffness and the exact
// equilibrium instead of 2-4 Jacobi sweeps; both are second order in the (small) modal amplitudes.
//
// Split. Fully implicit: everything in f_I. IMEX (StructureExplicit): the modal rows are f_E, the
// fluid and mesh rows f_I (the mesh rows read q' from the state, so the stiff mesh drift term
// stays implicit).
//
// Linear algebra. Jv is a one-sided difference of f_I (one right-hand-side evaluation including the
// geometry; each unknown scaled by its cell volume or node spacing). Two preconditioners:
//  - block Gauss-Seidel (default) in the order structure -> mesh -> cell volumes -> flow: the modal
//    block (I - gamma A) exactly (fully implicit) or identity (IMEX); the mesh block exactly given
//    the structural correction; z_V = r_V; the flow block by FlowPreconditioner (first-order
//    Jacobian, KLU or block ILU(0)). Neglected: the loads' dependence on the flow and the flow's
//    dependence on the mesh; GMRES supplies them;
//  - coupled KLU: I - gamma J~ factored by KLU, J~ the assembled Jacobian of every block
//    (CoupledJacobian) with the first-order flow block.
// For Newton with a direct solver the system also assembles the exact df_I/dy (jacobianMatrix).
#include "coupling/CoupledJacobian.hpp"
#include "coupling/FlowPreconditioner.hpp"
#include "flow/EulerResidual.hpp"
#include "flow/Surface.hpp"
#include "mesh/StructuredBlock.hpp"
#include "motion/SpringMesh.hpp"
#include "structure/ModalModel.hpp"
#include "structure/ModeShapes.hpp"
#include "time/OdeSystem.hpp"

#include <Eigen/Dense>

#include <memory>
#include <vector>

namespace aeromol::coupling {

enum class MonolithicSplit { FullyImplicit, StructureExplicit };

struct MonolithicOptions {
  MonolithicSplit split = MonolithicSplit::FullyImplicit;
  double mesh_relaxation = 1.0;                                       // lambda (per c/a_inf)
  FlowPreconditionerOptions preconditioner;  // flow block of block Gauss-Seidel
  bool coupled_preconditioner = false;  // KLU of I - gamma J~ over all blocks instead of block Gauss-Seidel
  // External generalized force added to u (a smooth pulse, for verification with a smooth start):
  // u_i += amplitude_i exp(-((t - 4 width) / width)^2).
  std::vector<double> excitation_amplitude;
  double excitation_width = 1.0;
  double force_reference_area = 1.0;  // C_Q, cl and cm per unit dynamic pressure and this area
};

// The smooth external pulse of MonolithicOptions / AeroelasticOptions at t (per mode).
double excitationPulse(double amplitude, double width, double t);

template <int Dim> class MonolithicAeroelasticSystem final : public time::OdeSystem {
public:
  static constexpr int Nv = Dim + 2;

  // springs: the mesh's node roles (wall prescribed, outer fixed) and stiffness; wall_shapes[j]:
  // node displacement of mode j per unit q_j (read at prescribed nodes); face_shapes[j]: the same
  // at the wall faces (flow::surfacePressure order) for the generalized forces;
  // structure: x' = A x + B u with x = [q; q']; load_scale: u = load_scale * C_Q.
  MonolithicAeroelasticSystem(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                              const motion::SpringMesh& springs, const structure::ModeShapes& wall_shapes,
                              structure::ModeShapes face_shapes, const structure::StateSpace& structure,
                              double load_scale, MonolithicOptions options);
  ~MonolithicAeroelasticSystem() override;

  std::size_t size() const override { return structure_offset_ + 2 * modes_; }
  std::string describeUnknown(std::size_t i) const override;
  // W and V at the size of their cell's volume, d at its node's shortest grid edge, q and q' at 1,
  // all of the undeformed mesh (time.atol_scaling = per-unknown).
  bool unknownScales(double* scale) const override;
  void rhs(double t, const double* y, double* ydot) override;
  void explicitPart(double t, const double* y, double* ydot) override;
  void implicitPart(double t, const double* y, double* ydot) override;
  void jacobianTimes(double t, const double* y, const double* fy, const double* v, double* Jv) override;
  bool preconditionerSetup(double t, const double* y, double gamma, bool jacobian_ok) override;
  void preconditionerSolve(const double* r, double* z) override;
  // The exact df_I/dy, assembled (CoupledJacobian with the full flow scheme); built on first use.
  const time::CsrPattern* jacobianPattern() override;
  void jacobianMatrix(double t, const double* y, double* values) override;
  // Frees the exact Jacobian's assembler (its pattern and work arrays), for a caller that has
  // taken what it needs (the linear flutter analysis); a later jacobianPattern() rebuilds it.
  void releaseExactJacobian() { exact_jacobian_.reset(); }
  // The exact df_I/dy's terms outside the pattern (the point-vortex far field's rank-one coupling).
  std::vector<typename CoupledJacobian<Dim>::RankOneTerm> jacobianLowRankTerms(double t, const double* y) {
    return exactJacobian().lowRankTerms(t, y);
  }

  // Layout: offsets of the blocks in y.
  std::size_t cellCount() const { return ncells_; }
  std::size_t volumeOffset() const { return ncells_ * Nv; }
  std::size_t meshOffset() const { return ncells_ * (Nv + 1); }
  std::size_t freeNodeCount() const { return free_nodes_.size(); }
  std::size_t structureOffset() const { return structure_offset_; }
  std::size_t modeCount() const { return modes_; }

  // y for the flow state U and structural state x = [q; q'] on the equilibrium mesh d = S_F q.
  std::vector<double> initialState(const std::vector<double>& U, const Eigen::VectorXd& x);
  std::vector<double> conserved(const double* y) const;
  // The mesh X(y) and its metrics (with grid fluxes from X'(y)).
  mesh::StructuredBlock mesh(const double* y) const;
  mesh::BlockMetrics geometry(const double* y) const;
  // Static spring response S_j of mode j (all nodes).
  const motion::Displacements& staticShape(std::size_t j) const { return shapes_[j]; }
  // max over free nodes of |d - S_F q|: the mesh-equilibrium defect (a length, chords).
  double meshEquilibriumDefect(const double* y) const;

  struct Loads {
    std::vector<double> cq;  // C_Qi
    double cl = 0.0, cm = 0.0;
  };
  Loads loads(const double* y) const;

  long rhsEvaluations() const { return rhs_count_; }
  long jacobianEvaluations() const { return flow_preconditioner_.jacobianEvaluations() + coupled_evaluations_; }
  void permitJacobianReuse() { reuse_permitted_ = true; }
  using PreconditionerState = typename FlowPreconditioner<Dim>::State;
  PreconditionerState preconditionerState() const;
  void restorePreconditionerState(const PreconditionerState& s);

private:
  // The natural size of unknown i at y: its cell's volume (W, V), its node's shortest edge (d), 1 (q, q').
  double unknownScale(const double* y, std::size_t i) const;
  template <int> friend class CoupledJacobian;
  struct CoupledPreconditioner;
  const CoupledJacobian<Dim>& exactJacobian();

  // Node positions and velocities from y (velocities need dd/dt, i.e. q' and the defect).
  void nodes(const double* y, std::vector<mesh::Vec3>& x, std::vector<mesh::Vec3>& xdot) const;
  // Writes the fluid, volume and mesh rows (and returns the geometry used).
  void flowAndMeshRates(const double* y, double* ydot, mesh::BlockMetrics& g) const;
  void structureRates(double t, const double* y, const mesh::BlockMetrics& g, double* ydot) const;

  const flow::EulerResidual<Dim>& residual_;
  mesh::StructuredBlock reference_;
  std::size_t ncells_, modes_;
  std::vector<std::size_t> free_nodes_;  // representative free nodes, in d's order
  mutable std::vector<double> reference_volume_;  // of the undeformed mesh, on first use (unknownScales)
  std::vector<double> node_scale_;       // per free node: its shortest grid edge (difference products)
  std::vector<long> free_slot_;          // per node: its d slot (its representative's), or -1
  structure::ModeShapes shapes_;         // S_j at every node
  structure::ModeShapes face_shapes_;
  Eigen::MatrixXd A_, B_;
  double load_scale_;
  MonolithicOptions options_;
  std::size_t structure_offset_;
  const flow::EulerResidual<Dim>& first_order_;
  FlowPreconditioner<Dim> flow_preconditioner_;
  std::unique_ptr<CoupledJacobian<Dim>> exact_jacobian_;
  std::unique_ptr<CoupledPreconditioner> coupled_;
  long coupled_evaluations_ = 0;
  Eigen::PartialPivLU<Eigen::MatrixXd> structure_lu_;
  double gamma_ = 0.0;
  bool reuse_permitted_ = false;
  mutable long rhs_count_ = 0;
  std::vector<double> yp_, fp_, zs_;
};

}  // namespace aeromol::coupling
