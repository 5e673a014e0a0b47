#pragma once
// The flow block of the implicit-stage preconditioner, shared by the prescribed-motion ALE system
// and the monolithic aeroelastic system. The unknowns are W = V U (conserved variables times cell
// volume) and the cell volumes V; the approximation of I - gamma df/dy uses the first-order
// residual Jacobian J1 (or the full MUSCL one), including the dependence of dW/dt on V through
// U = W/V:
//   P_WW = I + gamma J1 diag(1/V),   P_WV = -gamma J1 diag(U/V).
// Given z_V, the W block is solved in the form z_W = U z_V + w with P_WW w = r_W - U z_V (the
// P_WV z_V terms cancel), so a uniform-flow-consistent r (r_W = U r_V) gives w = 0 exactly whatever
// the accuracy of the P_WW solve: inexact stage solves keep the discrete GCL invariant.
// P_WW is factored exactly by KLU or incompletely by block ILU(k) on the cells' Nv x Nv blocks.
#include "flow/EulerResidual.hpp"
#include "flow/Jacobian.hpp"
#include "time/BlockIlu.hpp"
#include "time/BlockMultigrid.hpp"
#include "time/KluSolver.hpp"
#include "time/Sundials.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace aeromol::coupling {

// klu: exact LU of the first-order Jacobian system; ilu0: block ILU(0) of the same; ilu0-muscl:
// block ILU(0) of the full (MUSCL) Jacobian system, closer to the true Jacobian, costlier to assemble.
enum class PreconditionerKind { Klu, BlockIlu0, BlockIlu0Muscl };

// The kind, and for the block ILU kinds the level of fill k of ILU(k) (0: the pattern of the
// Jacobian). Fill matters in 3-D, where ILU(0) of the paper's wing mesh leaves 23 GMRES iterations
// per Newton iteration against 7 on the coarse mesh (docs/performance.md). With fill the cells are
// eliminated with j (wall-normal) fastest, then i, then k, so that the fill follows the stiff
// wall-normal lines (for ILU(0) every lexicographic order gives the same factors, so it keeps the
// natural one).
// multigrid_levels > 1 (block ILU(0) kinds, no fill): the ILU(0) becomes the smoother of an
// agglomeration multigrid V-cycle over that many levels (time/BlockMultigrid), the cells lumped
// 2 x 2 (x 2) by their (i, j, k) indices.
struct FlowPreconditionerOptions {
  FlowPreconditionerOptions(PreconditionerKind k = PreconditionerKind::BlockIlu0, int fill = 0)
      : kind(k), fill_level(fill) {}
  PreconditionerKind kind;
  int fill_level;
  int multigrid_levels = 1;
  time::MultigridCycle multigrid_cycle;
};

// The aggregates of `levels - 1` successive coarsenings of a structured block of cells, each
// lumping 2 cells along every index direction that has more than one (the last one of an odd
// count joins the aggregate before it), for time::BlockMultigrid. Stops early where every direction
// is down to one cell.
std::vector<std::vector<std::size_t>> structuredAggregates(std::array<int, 3> cells, int levels);

// What unknown i of the [W (Nv per cell) | V (1 per cell)] layout is, on a block of `cells` cells:
// "cell (i=3, j=0), energy", "the volume of cell (i=3, j=0)"; empty beyond the flow unknowns.
std::string describeFlowUnknown(const std::array<int, 3>& cells, int dim, std::size_t i);
const char* toString(PreconditionerKind k);

template <int Dim> class FlowPreconditioner {
public:
  static constexpr int Nv = Dim + 2;

  // residual: the full scheme; first_order: its first-order counterpart (used unless kind is ilu0-muscl).
  FlowPreconditioner(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                     FlowPreconditionerOptions options);
  ~FlowPreconditioner();

  // Forms and factors P_WW for gamma; the Jacobian is reassembled at (geometry, U, V) if
  // `reassemble` or if there is none yet. Returns whether it was reassembled.
  bool setup(const mesh::BlockMetrics& geometry, const double* U, const double* V, double gamma, bool reassemble);
  // z_W from r_W and the already-solved z_V (see the header comment).
  void solve(const double* r_W, const double* z_V, double* z_W);

  bool haveJacobian() const { return have_jacobian_; }
  long jacobianEvaluations() const { return jacobian_count_; }

  // Everything the preconditioner depends on, for bitwise-reproducible restarts.
  struct State {
    bool have_jacobian = false;
    std::vector<double> jacobian_values, volume, state;
  };
  State state() const;
  void restore(const State& s);

private:
  std::size_t ncells_;
  time::Context ctx_;
  flow::JacobianAssembler<Dim> assembler_;
  std::unique_ptr<time::SparseMatrix> jac_, pre_;
  std::unique_ptr<time::Vector> rvec_, zvec_;
  std::unique_ptr<time::KluSolver> klu_;
  FlowPreconditionerOptions options_;
  std::unique_ptr<time::BlockIlu<Nv>> ilu_;
  std::unique_ptr<time::BlockMultigrid<Nv>> multigrid_;
  // With fill: the ILU's pattern in the elimination order, and for each of its entries the entry
  // of pre_ it holds; order_[r] is the cell eliminated r-th (empty: the natural order).
  std::vector<std::size_t> order_, permuted_entry_;
  std::vector<std::int64_t> permuted_row_start_, permuted_column_;
  std::vector<double> permuted_rhs_;
  void buildEliminationOrder(const mesh::BlockMetrics& geometry);
  std::vector<double> col_volume_, col_state_;  // V and U at the Jacobian's state
  bool have_jacobian_ = false;
  long jacobian_count_ = 0;
};

}  // namespace aeromol::coupling
