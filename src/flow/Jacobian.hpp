#pragma once
// Sparse Jacobian dR/dU of the Euler residual, assembled exactly by the complex-step method on a
// graph colouring of the residual's dependency stencil: cells of one colour never share a row, so
// one complex residual evaluation per (colour, variable) yields all their columns at once.
// The matrix is block-sparse (Nv x Nv blocks) and stored in a SUNDIALS CSR matrix.
#include "flow/EulerResidual.hpp"
#include "time/Sundials.hpp"

#include <memory>
#include <vector>

namespace aeromol::flow {

template <int Dim> class JacobianAssembler {
public:
  static constexpr int Nv = Dim + 2;

  // The stencil radius follows the residual's reconstruction (2 for MUSCL, 1 for first order).
  explicit JacobianAssembler(const EulerResidual<Dim>& residual);

  std::size_t colorCount() const { return ncolors_; }
  std::size_t nonzeros() const { return nnz_; }
  const std::vector<std::vector<std::size_t>>& blockRows() const { return rows_; }

  // A matrix with this Jacobian's pattern (values zero).
  std::unique_ptr<time::SparseMatrix> createMatrix(const time::Context& ctx) const;

  // J = dR/dU at U, plus diag[c] on every diagonal entry of cell c's block if diag is non-null
  // (the pseudo-time term V/dt). Writes into a matrix made by createMatrix. With the point-vortex
  // far field, J is the local part at fixed circulation (the rank-one rest is
  // EulerResidual::circulationColumn x circulationGradient); `multiply` is always exact.
  void assemble(const mesh::BlockMetrics& geom, const double* U, const double* diag, time::SparseMatrix& J) const;

  // J v exactly, by one complex-step evaluation (matrix-free).
  void multiply(const mesh::BlockMetrics& geom, const double* U, const double* v, double* Jv) const;

private:
  const EulerResidual<Dim>& residual_;
  std::vector<std::vector<std::size_t>> rows_;     // block row -> sorted block columns
  std::vector<std::size_t> row_start_;             // block row -> offset of its first block in values
  std::vector<int> color_;                         // cell -> colour
  std::vector<std::vector<std::size_t>> members_;  // colour -> cells
  // for each cell (column block): (row block, position of this column inside that row)
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> col_rows_;
  std::size_t ncolors_ = 0, nnz_ = 0;
};

}  // namespace aeromol::flow
