#pragma once
// Algebraic multigrid by agglomeration for block-sparse systems (one B x B block row per cell):
// the preconditioner that stays effective as the mesh is refined, where block ILU alone weakens
// (on the paper's wing mesh ILU(0) of the stage systems needs 2.5 times the GMRES iterations it
// needs on the nested coarse mesh, docs/performance.md).
//
// Level l+1 lumps the cells of level l into aggregates given by the caller (on a structured mesh:
// 2 x 2 x 2 cells). Prolongation P is piecewise constant, restriction R = P^T, and the coarse
// operator is the Galerkin product A_{l+1} = R A_l P, i.e. the sum of the blocks of A_l between
// the cells of two aggregates: the "additive correction" multigrid of Hutchinson & Raithby (1986),
// which needs no geometry and keeps the block structure. Every level is smoothed by block ILU(0);
// one application of the preconditioner is one V-cycle:
//   z = S r (pre-smoothings), z += P M_{l+1}(R (r - A z)), z += S (r - A z) (post-smoothings),
// with S = (LU)^{-1} of the level's ILU(0), and on the coarsest level `coarse_sweeps` ILU
// iterations. The cycle is a fixed linear operator of r, as GMRES's right preconditioning needs.
#include "time/BlockIlu.hpp"
#include "time/Sundials.hpp"

#include <complex>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <type_traits>
#include <vector>

namespace aeromol::time {

struct MultigridCycle {
  int pre_smoothings = 1;   // ILU(0) applications before the coarse correction (>= 0)
  int post_smoothings = 1;  // after it (>= 1 on the finest level keeps the cycle an ILU(0) at worst)
  int coarse_sweeps = 2;    // ILU iterations on the coarsest level (>= 1)
};

template <int B, class Scalar = double, class Storage = Scalar> class BlockMultigrid {
public:
  // The finest matrix's CSR pattern (rows [0, rows), whole B x B blocks, sorted columns; it must
  // outlive this object, whose residuals read it), the aggregates: aggregates[l][c] is the aggregate
  // of level l's cell c on level l+1 (aggregates[0] has rows/B entries, each next one as many as the
  // previous one has aggregates, numbered 0..n-1 without gaps), the cycle, and the level of fill of
  // every level's block ILU smoother (time/BlockIlu). Throws std::invalid_argument for a map that
  // does not fit, and for a pattern BlockIlu rejects.
  BlockMultigrid(const std::int64_t* row_start, const std::int64_t* column, std::size_t rows,
                 std::vector<std::vector<std::size_t>> aggregates, MultigridCycle cycle, int fill_level = 0);
  BlockMultigrid(const SparseMatrix& fine, std::vector<std::vector<std::size_t>> aggregates, MultigridCycle cycle)
      : BlockMultigrid(fine.rowPointers(), fine.columnIndices(), static_cast<std::size_t>(fine.rows()),
                       std::move(aggregates), cycle) {}
  ~BlockMultigrid();

  // Takes the finest matrix's values (in its CSR order; kept, in Storage precision, for the
  // residuals), forms the coarse operators and factors every level.
  void factorize(const Scalar* values);
  void factorize(const std::function<Scalar(std::size_t)>& entry);
  template <class S = Scalar, class = std::enable_if_t<std::is_same_v<S, double>>>
  void factorize(const SparseMatrix& A) {
    factorize(A.values());
  }
  // z = M^{-1} r by one V-cycle; r and z must not alias.
  void solve(const Scalar* r, Scalar* z) const;

  int levels() const { return static_cast<int>(levels_.size()); }
  std::size_t cells(int level) const { return levels_[static_cast<std::size_t>(level)].cells; }
  // Blocks of every level's ILU factors, and of the coarse operators (the memory it adds).
  std::size_t blockNonzeros() const;

private:
  struct Level {
    std::size_t cells = 0;
    // The level's matrix in CSR of whole blocks (level 0: the caller's pattern, not copied).
    std::vector<std::int64_t> row_start, column;
    std::vector<Storage> values;
    // For levels > 0: for each block of the finer level's matrix (numbered row by row), its slot
    // (position among the block columns of the coarse row) in this level's matrix.
    std::vector<std::uint32_t> slot_of_finer_block;
    std::vector<std::size_t> aggregate;  // this level's cell -> next level's aggregate (not on the coarsest)
    std::unique_ptr<BlockIlu<B, Scalar, Storage>> ilu;
    mutable std::vector<Scalar> r, z, t;  // work vectors of the cycle
  };
  void factorizeLevels();
  void cycle(std::size_t l, const Scalar* r, Scalar* z) const;
  void residual(std::size_t l, const Scalar* r, const Scalar* z, Scalar* out) const;  // out = r - A z
  const std::int64_t* rowStart(std::size_t l) const;
  const std::int64_t* column(std::size_t l) const;

  const std::int64_t* fine_row_start_;
  const std::int64_t* fine_column_;
  MultigridCycle cycle_;
  std::vector<Level> levels_;
};

}  // namespace aeromol::time
