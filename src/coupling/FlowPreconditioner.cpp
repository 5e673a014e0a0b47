#include "coupling/FlowPreconditioner.hpp"

#include "time/KluSolver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace aeromol::coupling {

const char* toString(PreconditionerKind k) {
  switch (k) {
    case PreconditionerKind::Klu:
      return "klu";
    case PreconditionerKind::BlockIlu0:
      return "ilu0";
    case PreconditionerKind::BlockIlu0Muscl:
      return "ilu0-muscl";
  }
  return "?";
}

std::string describeFlowUnknown(const std::array<int, 3>& cells, int dim, std::size_t i) {
  const std::size_t nv = static_cast<std::size_t>(dim + 2);
  const std::size_t ncells = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  if (i >= ncells * (nv + 1)) return "";
  const std::size_t c = i < ncells * nv ? i / nv : i - ncells * nv;
  const std::size_t ci = c % cells[0], cj = (c / cells[0]) % cells[1], ck = c / (std::size_t(cells[0]) * cells[1]);
  const std::string cell = dim == 2 ? fmt::format("cell (i={}, j={})", ci, cj)
                                    : fmt::format("cell (i={}, j={}, k={})", ci, cj, ck);
  if (i >= ncells * nv) return "the volume of " + cell;
  static const char* names2[] = {"density", "x-momentum", "y-momentum", "energy"};
  static const char* names3[] = {"density", "x-momentum", "y-momentum", "z-momentum", "energy"};
  return cell + ", " + (dim == 2 ? names2 : names3)[i % nv];
}

std::vector<std::vector<std::size_t>> structuredAggregates(std::array<int, 3> cells, int levels) {
  std::vector<std::vector<std::size_t>> maps;
  for (int l = 1; l < levels; ++l) {
    if (cells[0] <= 1 && cells[1] <= 1 && cells[2] <= 1) break;
    std::array<int, 3> coarse{};
    for (int d = 0; d < 3; ++d) coarse[d] = cells[d] > 1 ? cells[d] / 2 : 1;
    std::vector<std::size_t> agg(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]);
    for (int k = 0; k < cells[2]; ++k)
      for (int j = 0; j < cells[1]; ++j)
        for (int i = 0; i < cells[0]; ++i) {
          const int I = std::min(i / 2, coarse[0] - 1), J = std::min(j / 2, coarse[1] - 1),
                    K = std::min(k / 2, coarse[2] - 1);
          agg[static_cast<std::size_t>(i) + static_cast<std::size_t>(cells[0]) * (j + static_cast<std::size_t>(cells[1]) * k)] =
              static_cast<std::size_t>(I) + static_cast<std::size_t>(coarse[0]) * (J + static_cast<std::size_t>(coarse[1]) * K);
        }
    maps.push_back(std::move(agg));
    cells = coarse;
  }
  return maps;
}

template <int Dim>
FlowPreconditioner<Dim>::FlowPreconditioner(const flow::EulerResidual<Dim>& residual,
                                            const flow::EulerResidual<Dim>& first_order,
                                            FlowPreconditionerOptions options)
    : ncells_(residual.cellCount()),
      assembler_(options.kind == PreconditionerKind::BlockIlu0Muscl ? residual : first_order),
      options_(options) {
  if (options.fill_level < 0) throw std::invalid_argument("flow preconditioner: the level of fill must be >= 0");
  if (options.multigrid_levels < 1) throw std::invalid_argument("flow preconditioner: multigrid levels must be >= 1");
  if (options.multigrid_levels > 1 && (options.kind == PreconditionerKind::Klu || options.fill_level > 0))
    throw std::invalid_argument("flow preconditioner: multigrid smooths with block ILU(0), without fill");
}

template <int Dim> FlowPreconditioner<Dim>::~FlowPreconditioner() = default;

template <int Dim>
bool FlowPreconditioner<Dim>::setup(const mesh::BlockMetrics& geometry, const double* U, const double* V, double gamma,
                                    bool reassemble) {
  const std::size_t n = ncells_ * Nv;
  if (!pre_) {
    if (!jac_) jac_ = assembler_.createMatrix(ctx_);
    pre_ = assembler_.createMatrix(ctx_);
    rvec_ = std::make_unique<time::Vector>(static_cast<sunindextype>(n), ctx_);
    zvec_ = std::make_unique<time::Vector>(static_cast<sunindextype>(n), ctx_);
    if (options_.kind == PreconditionerKind::Klu) {
      klu_ = std::make_unique<time::KluSolver>(*pre_, *rvec_, "KLU preconditioner", time::KluOrdering::Amd);
    } else {
      if (options_.multigrid_levels > 1) {
        if (geometry.cellCount() != ncells_)
          throw std::invalid_argument("flow preconditioner: the geometry does not fit the residual");
        multigrid_ = std::make_unique<time::BlockMultigrid<Nv>>(
            *pre_, structuredAggregates(geometry.cells, options_.multigrid_levels), options_.multigrid_cycle);
      } else if (options_.fill_level == 0) {
        ilu_ = std::make_unique<time::BlockIlu<Nv>>(*pre_, ncells_);
      } else {
        buildEliminationOrder(geometry);
        ilu_ = std::make_unique<time::BlockIlu<Nv>>(permuted_row_start_.data(), permuted_column_.data(), n, ncells_,
                                                    options_.fill_level);
      }
    }
  }
  const bool recompute = reassemble || !have_jacobian_;
  if (recompute) {
    assembler_.assemble(geometry, U, nullptr, *jac_);
    col_volume_.assign(V, V + ncells_);
    col_state_.assign(U, U + n);
    have_jacobian_ = true;
    ++jacobian_count_;
  }
  // P_WW = I + gamma J1 diag(1/V): rows of J1 are scaled column by column.
  const sunindextype* rp = jac_->rowPointers();
  const sunindextype* ci = jac_->columnIndices();
  const double* jv = jac_->values();
  double* pv = pre_->values();
  for (std::size_t r = 0; r < n; ++r)
    for (sunindextype k = rp[r]; k < rp[r + 1]; ++k) {
      const std::size_t col = static_cast<std::size_t>(ci[k]);
      pv[k] = gamma * jv[k] / col_volume_[col / Nv] + (col == r ? 1.0 : 0.0);
    }
  if (multigrid_)
    multigrid_->factorize(*pre_);
  else if (ilu_ && order_.empty())
    ilu_->factorize(*pre_);
  else if (ilu_)
    ilu_->factorize([&](std::size_t k) { return pv[permuted_entry_[k]]; });
  else
    klu_->factor(*pre_);
  return recompute;
}

template <int Dim> void FlowPreconditioner<Dim>::solve(const double* r_W, const double* z_V, double* z_W) {
  const std::size_t n = ncells_ * Nv;
  double* rv = rvec_->data();
  for (std::size_t c = 0; c < ncells_; ++c)
    for (int a = 0; a < Nv; ++a) rv[c * Nv + a] = r_W[c * Nv + a] - col_state_[c * Nv + a] * z_V[c];
  if (multigrid_) {
    multigrid_->solve(rv, z_W);
  } else if (ilu_ && order_.empty()) {
    ilu_->solve(rv, z_W);
  } else if (ilu_) {
    double* pr = permuted_rhs_.data();
    for (std::size_t r = 0; r < ncells_; ++r)
      for (int a = 0; a < Nv; ++a) pr[r * Nv + a] = rv[order_[r] * Nv + a];
    ilu_->solve(pr, pr);
    for (std::size_t r = 0; r < ncells_; ++r)
      for (int a = 0; a < Nv; ++a) z_W[order_[r] * Nv + a] = pr[r * Nv + a];
  } else {
    klu_->solve(*pre_, *zvec_, *rvec_);
    std::copy(zvec_->data(), zvec_->data() + n, z_W);
  }
  for (std::size_t c = 0; c < ncells_; ++c)
    for (int a = 0; a < Nv; ++a) z_W[c * Nv + a] += col_state_[c * Nv + a] * z_V[c];
}

template <int Dim> void FlowPreconditioner<Dim>::buildEliminationOrder(const mesh::BlockMetrics& geometry) {
  if (geometry.cellCount() != ncells_) throw std::invalid_argument("flow preconditioner: the geometry does not fit the residual");
  order_ = geometry.wallNormalFirstOrder();
  std::vector<std::size_t> position(ncells_);
  for (std::size_t r = 0; r < ncells_; ++r) position[order_[r]] = r;
  const sunindextype* rp = pre_->rowPointers();
  const sunindextype* ci = pre_->columnIndices();
  const std::size_t n = ncells_ * Nv;
  permuted_row_start_.assign(1, 0);
  permuted_row_start_.reserve(n + 1);
  permuted_column_.clear();
  permuted_entry_.clear();
  permuted_column_.reserve(static_cast<std::size_t>(pre_->nnz()));
  permuted_entry_.reserve(static_cast<std::size_t>(pre_->nnz()));
  std::vector<std::pair<std::int64_t, std::size_t>> row;
  for (std::size_t r = 0; r < ncells_; ++r)
    for (int a = 0; a < Nv; ++a) {
      const std::size_t old_row = order_[r] * Nv + static_cast<std::size_t>(a);
      row.clear();
      for (sunindextype k = rp[old_row]; k < rp[old_row + 1]; ++k) {
        const std::size_t col = static_cast<std::size_t>(ci[k]);
        row.emplace_back(static_cast<std::int64_t>(position[col / Nv] * Nv + col % Nv), static_cast<std::size_t>(k));
      }
      std::sort(row.begin(), row.end());
      for (const auto& [col, k] : row) {
        permuted_column_.push_back(col);
        permuted_entry_.push_back(k);
      }
      permuted_row_start_.push_back(static_cast<std::int64_t>(permuted_column_.size()));
    }
  permuted_rhs_.assign(n, 0.0);
}

template <int Dim> typename FlowPreconditioner<Dim>::State FlowPreconditioner<Dim>::state() const {
  State s;
  s.have_jacobian = have_jacobian_;
  if (have_jacobian_) {
    s.jacobian_values.assign(jac_->values(), jac_->values() + jac_->nnz());
    s.volume = col_volume_;
    s.state = col_state_;
  }
  return s;
}

template <int Dim> void FlowPreconditioner<Dim>::restore(const State& s) {
  have_jacobian_ = false;
  if (!s.have_jacobian) return;
  if (!jac_) jac_ = assembler_.createMatrix(ctx_);
  if (s.jacobian_values.size() != static_cast<std::size_t>(jac_->nnz()) || s.volume.size() != ncells_ ||
      s.state.size() != ncells_ * Nv)
    throw std::invalid_argument("preconditioner state does not fit this mesh");
  std::copy(s.jacobian_values.begin(), s.jacobian_values.end(), jac_->values());
  col_volume_ = s.volume;
  col_state_ = s.state;
  have_jacobian_ = true;
}

template class FlowPreconditioner<2>;
template class FlowPreconditioner<3>;

}  // namespace aeromol::coupling
