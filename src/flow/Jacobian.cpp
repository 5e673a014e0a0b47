#include "flow/Jacobian.hpp"

#include "time/Colouring.hpp"

#include <algorithm>

namespace aeromol::flow {

namespace {
constexpr double kComplexStep = 1.0e-30;
}

template <int Dim> JacobianAssembler<Dim>::JacobianAssembler(const EulerResidual<Dim>& residual) : residual_(residual) {
  rows_ = residual.dependencyStencil(residual.scheme().reconstruction.stencilRadius());
  const std::size_t n = rows_.size();
  col_rows_.assign(n, {});
  row_start_.resize(n + 1, 0);
  for (std::size_t r = 0; r < n; ++r) {
    row_start_[r + 1] = row_start_[r] + rows_[r].size();
    for (std::size_t p = 0; p < rows_[r].size(); ++p) col_rows_[rows_[r][p]].push_back({r, p});
  }
  nnz_ = row_start_[n] * Nv * Nv;
  // Distance-2 colouring: a column may not share a colour with any column that appears in one of
  // the rows it appears in.
  std::vector<std::vector<std::size_t>> column_rows(n);
  for (std::size_t c = 0; c < n; ++c)
    for (const auto& rp : col_rows_[c]) column_rows[c].push_back(rp.first);
  color_ = time::greedyColouring(column_rows, n, ncolors_);
  members_.assign(ncolors_, {});
  for (std::size_t c = 0; c < n; ++c) members_[color_[c]].push_back(c);
}

template <int Dim>
std::unique_ptr<time::SparseMatrix> JacobianAssembler<Dim>::createMatrix(const time::Context& ctx) const {
  const std::size_t n = rows_.size();
  auto J = std::make_unique<time::SparseMatrix>(static_cast<sunindextype>(n * Nv), static_cast<sunindextype>(n * Nv),
                                                static_cast<sunindextype>(nnz_), ctx);
  sunindextype* rp = J->rowPointers();
  sunindextype* ci = J->columnIndices();
  // Scalar row r*Nv+a holds, for each block column b of block row r, the Nv columns b*Nv + v.
  sunindextype k = 0;
  for (std::size_t r = 0; r < n; ++r)
    for (int a = 0; a < Nv; ++a) {
      rp[r * Nv + a] = k;
      for (std::size_t b : rows_[r])
        for (int v = 0; v < Nv; ++v) ci[k++] = static_cast<sunindextype>(b * Nv + v);
    }
  rp[n * Nv] = k;
  std::fill(J->values(), J->values() + nnz_, 0.0);
  return J;
}

template <int Dim>
void JacobianAssembler<Dim>::assemble(const mesh::BlockMetrics& geom, const double* U, const double* diag,
                                      time::SparseMatrix& J) const {
  const std::size_t n = rows_.size();
  std::vector<Complex> Uc(n * Nv), Rc(n * Nv);
  ResidualWorkspace<Complex> ws;
  double* val = J.values();
  // The point vortex's circulation couples every far-field cell to the wall: the colouring holds
  // for the local part only, taken at fixed circulation (the rank-one rest: EulerResidual).
  const Complex frozen(residual_.circulation(geom, U), 0.0);
  const Complex* circulation = residual_.pointVortex() ? &frozen : nullptr;
  for (std::size_t color = 0; color < ncolors_; ++color)
    for (int v = 0; v < Nv; ++v) {
      for (std::size_t i = 0; i < n * Nv; ++i) Uc[i] = Complex(U[i], 0.0);
      for (std::size_t c : members_[color]) Uc[c * Nv + v] += Complex(0.0, kComplexStep);
      residual_.evaluate(geom, Uc.data(), Rc.data(), ws, circulation);
      for (std::size_t c : members_[color])
        for (const auto& [r, p] : col_rows_[c]) {
          const std::size_t width = rows_[r].size() * Nv;
          for (int a = 0; a < Nv; ++a) {
            // Row r*Nv+a starts at row_start_[r]*Nv*Nv + a*width; block p, column v.
            val[row_start_[r] * Nv * Nv + a * width + p * Nv + v] = Rc[r * Nv + a].imag() / kComplexStep;
          }
        }
    }
  if (diag)
    for (std::size_t r = 0; r < n; ++r) {
      const auto it = std::lower_bound(rows_[r].begin(), rows_[r].end(), r);
      const std::size_t p = static_cast<std::size_t>(it - rows_[r].begin());
      const std::size_t width = rows_[r].size() * Nv;
      for (int a = 0; a < Nv; ++a) val[row_start_[r] * Nv * Nv + a * width + p * Nv + a] += diag[r];
    }
}

template <int Dim>
void JacobianAssembler<Dim>::multiply(const mesh::BlockMetrics& geom, const double* U, const double* v,
                                      double* Jv) const {
  const std::size_t N = rows_.size() * Nv;
  std::vector<Complex> Uc(N), Rc(N);
  ResidualWorkspace<Complex> ws;
  for (std::size_t i = 0; i < N; ++i) Uc[i] = Complex(U[i], kComplexStep * v[i]);
  residual_.evaluate(geom, Uc.data(), Rc.data(), ws);
  for (std::size_t i = 0; i < N; ++i) Jv[i] = Rc[i].imag() / kComplexStep;
}

template class JacobianAssembler<2>;
template class JacobianAssembler<3>;

}  // namespace aeromol::flow
