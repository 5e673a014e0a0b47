#pragma once
// The Euler equations on a moving, deforming mesh as one ODE system for the SUNDIALS integrators.
//
// State y = [ W = V U (conserved variables times cell volume, Nv per cell) | V (one per cell) ].
//   dW/dt = -R(U = W/V, X(t), X'(t))          (eq. 1 in the ALE form of eqs. 5a-b: d(QV)/dt)
//   dV/dt = Σ_faces g_f(X(t), X'(t))          (the same face grid fluxes that enter R)
// Integrating the cell volumes with the same method as W makes the discrete geometric
// conservation law hold for every integrator: for a uniform state U∞ the residual is
// -U∞ Σ g_f (face vectors of a closed cell sum to zero), so d(W - U∞ V)/dt = 0 exactly, a linear
// invariant that every Runge-Kutta and multistep method preserves to round-off.
//
// Jacobian-vector products are by default a one-sided finite difference from f(t, y)
// (time/FiniteDifference.hpp: one residual evaluation, relative error ~1e-8); they are exact, by
// complex step through the whole right-hand side, with time.jacobian_product = complex-step
// (setExactJacobianProducts) or when the integrator does not pass f(t, y). The
// preconditioner is I - gamma J~ with J~ the same system built on the first-order residual
// Jacobian J1, *including* its dependence on V (dW/dt depends on V through U = W/V):
//   [ I + gamma J1 diag(1/V)   -gamma J1 diag(U/V) ] [z_W]   [r_W]
//   [ 0                          I                  ] [z_V] = [r_V]
// solved on the first block after z_V = r_V, in the form z_W = U z_V + w (see preconditionerSolve). Keeping the V coupling matters: it makes the
// preconditioner map uniform-flow-consistent vectors (W part = U∞ times V part) onto such vectors,
// so inexact Newton-Krylov stage solves still preserve the GCL invariant to round-off.
// The W block is factored either exactly by KLU or incompletely by block ILU(0) (4x4 / 5x5 blocks
// of a cell); ILU(0) is ~15x cheaper per solve and, at unsteady time steps, needs few more GMRES
// iterations (docs/performance.md).
#include "base/NameTable.hpp"
#include "coupling/FlowPreconditioner.hpp"
#include "flow/EulerResidual.hpp"
#include "motion/MeshMotion.hpp"
#include "time/OdeSystem.hpp"

#include <memory>
#include <vector>

namespace aeromol::coupling {

// time.jacobian_product: exact (complex-step) Jacobian-vector products instead of differences.
inline const NameTable<bool>& exactJacobianProductNames() {
  static const NameTable<bool> t{{false, "finite-difference"}, {true, "complex-step"}};
  return t;
}

template <int Dim> class AleFlowSystem final : public time::OdeSystem {
public:
  static constexpr int Nv = Dim + 2;

  AleFlowSystem(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                const motion::MeshMotion& motion, FlowPreconditionerOptions preconditioner = PreconditionerKind::Klu);
  ~AleFlowSystem() override;

  std::size_t size() const override { return ncells_ * (Nv + 1); }
  std::string describeUnknown(std::size_t i) const override { return describeFlowUnknown(geom_.cells, Dim, i); }
  // Each cell's W and V at the size of its volume in the undeformed mesh (time.atol_scaling).
  bool unknownScales(double* scale) const override;
  std::size_t cellCount() const { return ncells_; }
  void rhs(double t, const double* y, double* ydot) override;
  void jacobianTimes(double t, const double* y, const double* fy, const double* v, double* Jv) override;
  // Jv by a one-sided real difference from fy (default: one residual evaluation, relative error
  // ~1e-8, ample for inexact Newton; the GCL test holds to round-off with it) or by complex step
  // (exact, ~4.5 residual evaluations).
  void setExactJacobianProducts(bool exact) { exact_products_ = exact; }
  bool preconditionerSetup(double t, const double* y, double gamma, bool jacobian_ok) override;
  void preconditionerSolve(const double* r, double* z) override;

  // y at time t for the conserved state U (volumes from the mesh at t).
  std::vector<double> initialState(double t, const std::vector<double>& U);
  // U = W / V from y.
  std::vector<double> conserved(const double* y) const;
  // Mesh geometry (metrics and grid fluxes) at time t.
  const mesh::BlockMetrics& geometry(double t);
  mesh::StructuredBlock meshAt(double t) const;

  long rhsEvaluations() const { return rhs_count_; }
  long jacobianEvaluations() const { return preconditioner_.jacobianEvaluations(); }

  // The mesh motion changed (a new segment of a piecewise motion): drop the cached geometry.
  void motionChanged() { cached_ = false; }
  // Lets the next preconditioner setup keep the current Jacobian even if the integrator asks for
  // a new one (it does after every rightHandSideChanged); a second request in a row recomputes it,
  // so a convergence failure still gets a fresh Jacobian. The partitioned scheme uses this to
  // refresh the Jacobian every few steps rather than every step.
  void permitJacobianReuse() { reuse_permitted_ = true; }

  // Everything the preconditioner depends on, for bitwise-reproducible restarts.
  using PreconditionerState = typename FlowPreconditioner<Dim>::State;
  PreconditionerState preconditionerState() const { return preconditioner_.state(); }
  void restorePreconditionerState(const PreconditionerState& s) { preconditioner_.restore(s); }

private:
  const flow::EulerResidual<Dim>& residual_;
  const flow::EulerResidual<Dim>& first_order_;
  const motion::MeshMotion& motion_;
  std::size_t ncells_;
  // Geometry cache keyed by time: a pure function of t, cached because every stage asks again.
  double cached_t_ = 0.0;
  bool cached_ = false;
  mesh::BlockMetrics geom_;
  mutable std::vector<double> reference_volume_;  // of the undeformed mesh, on first use (unknownScales)
  mesh::StructuredBlock block_;
  std::vector<mesh::Vec3> x_, xdot_;
  FlowPreconditioner<Dim> preconditioner_;
  long rhs_count_ = 0;
  bool exact_products_ = false;
  bool reuse_permitted_ = false;
  std::vector<double> yp_, fp_;
};

}  // namespace aeromol::coupling
