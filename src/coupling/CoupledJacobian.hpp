#pragma once
// The Jacobian df_I/dy of the monolithic aeroelastic system's implicit part, assembled as one
// sparse CSR matrix with every coupling block (docs/monolithic.md, "Assembled Jacobian"):
//
//              W            V             d               q, q'
//   W rows  [ -J_R/V      J_R U/V      dR/dX (FD)     dR/dX S, dR/dX' (FD) ]   fluid
//   V rows  [   0           0          dg/dX (FD)     (FD)                 ]   swept volumes (GCL)
//   d rows  [   0           0          -lambda I      lambda S, S          ]   mesh equilibrium
//   q rows  [ B dC_Q/dW   B dC_Q/dV       0           A + B dC_Q/dq (FD)   ]   modes (fully implicit only)
//
// How each block is computed:
//   - fluid-fluid: J_R = dR/dU exactly by complex step on a colouring of the flow stencil
//     (flow::JacobianAssembler), with the chain rule through U = W/V;
//   - fluid/volume-mesh: central differences of the right-hand side in the free-node
//     coordinates, one pair of evaluations per colour of nodes whose adjacent cells are disjoint
//     (a node moves only the metrics and grid fluxes of the cells around it and, on a boundary
//     plane, the mirror ghosts read by the next cells inwards);
//   - everything-modal: central differences in q_j and q'_j (dense columns: the modes move the wall
//     and, through the mesh velocity S q' - lambda (d - S q), every grid flux);
//   - structure-fluid: the generalized forces' dependence on the wall-face pressures, exactly by
//     complex step of the wall fluxes on a colouring of the cells the wall faces depend on.
// The modal forces do not depend on free-node positions: the wall faces are made of prescribed
// nodes and the reconstruction is index-based (tests/test_monolithic checks every block column).
//
// With the first-order flow residual as `flow_scheme`, the fluid-fluid block is the first-order
// (5-point) one and the rest is unchanged: the approximate Jacobian whose KLU factorization
// preconditions Newton-Krylov on production meshes.
#include "flow/EulerResidual.hpp"
#include "flow/Jacobian.hpp"
#include "time/OdeSystem.hpp"
#include "time/Sundials.hpp"

#include <memory>
#include <vector>

namespace aeromol::coupling {

template <int Dim> class MonolithicAeroelasticSystem;

template <int Dim> class CoupledJacobian {
public:
  static constexpr int Nv = Dim + 2;

  CoupledJacobian(const MonolithicAeroelasticSystem<Dim>& system, const flow::EulerResidual<Dim>& flow_scheme);
  ~CoupledJacobian();

  const time::CsrPattern& pattern() const { return pattern_; }
  // df_I/dy at (t, y), in the pattern's order.
  void assemble(double t, const double* y, double* values) const;

  // The part of df_I/dy outside the pattern: with the point-vortex far field, the circulation
  // (from the wall cells' W and V) sets every far-field ghost, a rank-one term column row^T in
  // the fluid rows (`assemble` holds its local part at fixed circulation; the modal columns, being
  // differences of the whole right-hand side, already contain it). Empty otherwise.
  struct RankOneTerm {
    std::vector<double> column;                          // size() values
    std::vector<std::pair<std::size_t, double>> row;     // (column index, value), sparse
  };
  std::vector<RankOneTerm> lowRankTerms(double t, const double* y) const;

  // Right-hand-side evaluations (real) and complex residual evaluations per assembly.
  std::size_t realEvaluations() const { return 2 * (node_groups_.size() + modal_columns_); }
  std::size_t complexEvaluations() const { return assembler_.colorCount() * Nv + wall_colors_ * Nv; }

private:
  std::size_t position(std::size_t row, std::size_t col) const;  // index into values; throws if absent

  const MonolithicAeroelasticSystem<Dim>& system_;
  const flow::EulerResidual<Dim>& flow_scheme_;
  flow::JacobianAssembler<Dim> assembler_;
  time::Context ctx_;
  std::unique_ptr<time::SparseMatrix> flow_jacobian_;
  time::CsrPattern pattern_;
  std::vector<std::size_t> flow_to_w_, flow_to_v_;  // flow-Jacobian entry -> position of its W / V entry
  // Free-node slots: adjacent cells and finite-difference step; groups of (slots, component) moved together.
  std::vector<std::vector<std::size_t>> slot_cells_;
  std::vector<double> slot_step_;
  struct NodeGroup {
    int component = 0;
    std::vector<std::size_t> slots;
  };
  std::vector<NodeGroup> node_groups_;
  std::size_t modal_columns_ = 0;
  std::vector<double> modal_step_;
  // Wall: cells each wall face's pressure depends on; colouring of those cells.
  std::vector<std::vector<std::size_t>> face_cells_;
  std::vector<std::size_t> wall_cells_;
  std::vector<int> wall_color_;   // per cell, -1 if not a wall-stencil cell
  std::vector<long> wall_index_;  // per cell, its index in wall_cells_, -1 if none
  std::size_t wall_colors_ = 0;
  std::vector<std::size_t> load_rows_;  // structure rows through which the loads enter (B row nonzero)
};

}  // namespace aeromol::coupling
