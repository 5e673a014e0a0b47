#include "coupling/AleFlowSystem.hpp"

#include <sunlinsol/sunlinsol_klu.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aeromol::coupling {

namespace {
constexpr double kStep = 1.0e-30;
}

template <int Dim>
AleFlowSystem<Dim>::AleFlowSystem(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                                  const motion::MeshMotion& motion, PreconditionerKind preconditioner)
    : residual_(residual), first_order_(first_order), motion_(motion), ncells_(residual.cellCount()),
      block_(motion.reference()),
      assembler_(preconditioner == PreconditionerKind::BlockIlu0Muscl ? residual : first_order),
      preconditioner_(preconditioner) {}

const char* toString(PreconditionerKind k) {
  switch (k) {
  case PreconditionerKind::Klu: return "klu";
  case PreconditionerKind::BlockIlu0: return "ilu0";
  case PreconditionerKind::BlockIlu0Muscl: return "ilu0-muscl";
  }
  return "?";
}

template <int Dim> AleFlowSystem<Dim>::~AleFlowSystem() = default;

template <int Dim> const mesh::BlockMetrics& AleFlowSystem<Dim>::geometry(double t) {
  if (!cached_ || t != cached_t_) {
    motion_.evaluate(t, x_, xdot_);
    block_.nodes() = x_;
    geom_ = mesh::computeMetrics(block_, &xdot_);
    cached_t_ = t;
    cached_ = true;
  }
  return geom_;
}

template <int Dim> mesh::StructuredBlock AleFlowSystem<Dim>::meshAt(double t) const {
  std::vector<mesh::Vec3> x, xd;
  motion_.evaluate(t, x, xd);
  mesh::StructuredBlock b = motion_.reference();
  b.nodes() = x;
  return b;
}

template <int Dim>
std::vector<double> AleFlowSystem<Dim>::initialState(double t, const std::vector<double>& U) {
  const auto& g = geometry(t);
  std::vector<double> y(size());
  for (std::size_t c = 0; c < ncells_; ++c) {
    for (int a = 0; a < Nv; ++a) y[c * Nv + a] = g.volume[c] * U[c * Nv + a];
    y[ncells_ * Nv + c] = g.volume[c];
  }
  return y;
}

template <int Dim> std::vector<double> AleFlowSystem<Dim>::conserved(const double* y) const {
  std::vector<double> U(ncells_ * Nv);
  for (std::size_t c = 0; c < ncells_; ++c)
    for (int a = 0; a < Nv; ++a) U[c * Nv + a] = y[c * Nv + a] / y[ncells_ * Nv + c];
  return U;
}

template <int Dim> void AleFlowSystem<Dim>::rhs(double t, const double* y, double* ydot) {
  const auto& g = geometry(t);
  const std::vector<double> U = conserved(y);
  residual_.evaluate(g, U.data(), ydot);
  for (std::size_t i = 0; i < ncells_ * Nv; ++i) ydot[i] = -ydot[i];
  // Swept-volume rate of every cell: its outward face grid fluxes.
  for (std::size_t c = 0; c < ncells_; ++c) {
    const auto ijk = g.cellIjk(c);
    double rate = 0.0;
    for (int d = 0; d < Dim; ++d) {
      std::array<int, 3> lo{ijk.i, ijk.j, ijk.k}, hi = lo;
      hi[d] += 1;
      rate += g.face_grid_flux[d][g.face(d, hi[0], hi[1], hi[2])] - g.face_grid_flux[d][g.face(d, lo[0], lo[1], lo[2])];
    }
    ydot[ncells_ * Nv + c] = rate;
  }
  ++rhs_count_;
}

template <int Dim>
void AleFlowSystem<Dim>::jacobianTimes(double t, const double* y, const double* fy, const double* v, double* Jv) {
  const std::size_t n = size();
  if (!exact_products_ && fy) {
    // sigma = sqrt(eps) (1 + rms y) / rms v: the perturbation sits ~8 digits below the state.
    double yy = 0.0, vv = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      yy += y[i] * y[i];
      vv += v[i] * v[i];
    }
    if (vv == 0.0) {
      std::fill(Jv, Jv + n, 0.0);
      return;
    }
    const double sigma = 1.4901161193847656e-8 * (1.0 + std::sqrt(yy / n)) / std::sqrt(vv / n);
    yp_.resize(n);
    fp_.resize(n);
    for (std::size_t i = 0; i < n; ++i) yp_[i] = y[i] + sigma * v[i];
    rhs(t, yp_.data(), fp_.data());
    for (std::size_t i = 0; i < n; ++i) Jv[i] = (fp_[i] - fy[i]) / sigma;
    for (std::size_t c = 0; c < ncells_; ++c) Jv[ncells_ * Nv + c] = 0.0;  // exactly: dV/dt does not depend on y
    return;
  }
  const auto& g = geometry(t);
  std::vector<flow::Complex> U(ncells_ * Nv), R(ncells_ * Nv);
  for (std::size_t c = 0; c < ncells_; ++c) {
    const flow::Complex V(y[ncells_ * Nv + c], kStep * v[ncells_ * Nv + c]);
    for (int a = 0; a < Nv; ++a) U[c * Nv + a] = flow::Complex(y[c * Nv + a], kStep * v[c * Nv + a]) / V;
  }
  flow::ResidualWorkspace<flow::Complex> ws;
  residual_.evaluate(g, U.data(), R.data(), ws);
  for (std::size_t i = 0; i < ncells_ * Nv; ++i) Jv[i] = -R[i].imag() / kStep;
  for (std::size_t c = 0; c < ncells_; ++c) Jv[ncells_ * Nv + c] = 0.0;  // dV/dt does not depend on y
}

template <int Dim>
bool AleFlowSystem<Dim>::preconditionerSetup(double t, const double* y, double gamma, bool jacobian_ok) {
  const std::size_t n = ncells_ * Nv;
  if (!pre_) {
    if (!jac_) jac_ = assembler_.createMatrix(ctx_);
    pre_ = assembler_.createMatrix(ctx_);
    rvec_ = std::make_unique<time::Vector>(static_cast<sunindextype>(n), ctx_);
    zvec_ = std::make_unique<time::Vector>(static_cast<sunindextype>(n), ctx_);
    if (preconditioner_ == PreconditionerKind::Klu) {
      klu_ = time::LinearSolver(SUNLinSol_KLU(rvec_->get(), pre_->get(), ctx_.get()));
      if (!klu_.get()) throw time::SundialsError("SUNLinSol_KLU failed");
      time::checkLinearSolver(SUNLinSol_KLUSetOrdering(klu_.get(), 0), "SUNLinSol_KLUSetOrdering");
      time::checkLinearSolver(SUNLinSolInitialize(klu_.get()), "SUNLinSolInitialize(KLU)");
    } else {
      ilu_ = std::make_unique<time::BlockIlu0<Nv>>(*pre_, ncells_);
    }
  }
  const bool recompute = !have_jacobian_ || (!jacobian_ok && !reuse_permitted_);
  reuse_permitted_ = false;
  if (recompute) {
    const auto& g = geometry(t);
    const std::vector<double> U = conserved(y);
    assembler_.assemble(g, U.data(), nullptr, *jac_);
    col_volume_.assign(y + n, y + n + ncells_);
    col_state_ = U;
    have_jacobian_ = true;
    ++jacobian_count_;
  }
  // P = I + gamma J1 diag(1/V): rows of J1 are scaled column by column.
  const sunindextype* rp = jac_->rowPointers();
  const sunindextype* ci = jac_->columnIndices();
  const double* jv = jac_->values();
  double* pv = pre_->values();
  for (std::size_t r = 0; r < n; ++r)
    for (sunindextype k = rp[r]; k < rp[r + 1]; ++k) {
      const std::size_t col = static_cast<std::size_t>(ci[k]);
      pv[k] = gamma * jv[k] / col_volume_[col / Nv] + (col == r ? 1.0 : 0.0);
    }
  if (ilu_)
    ilu_->factorize(*pre_);
  else
    time::checkLinearSolver(SUNLinSolSetup(klu_.get(), pre_->get()), "SUNLinSolSetup(KLU preconditioner)");
  gamma_ = gamma;
  return recompute;
}

template <int Dim> void AleFlowSystem<Dim>::preconditionerSolve(const double* r, double* z) {
  const std::size_t n = ncells_ * Nv;
  // z_V = r_V. Writing z_W = U z_V + w turns the W block into P_WW w = r_W - U z_V (the
  // gamma J1 diag(1/V) U z_V terms cancel), so a uniform-flow-consistent r (r_W = U r_V) gives
  // w = 0 exactly whatever the accuracy of the P_WW solve (KLU or ILU(0)).
  double* rv = rvec_->data();
  for (std::size_t c = 0; c < ncells_; ++c)
    for (int a = 0; a < Nv; ++a) rv[c * Nv + a] = r[c * Nv + a] - col_state_[c * Nv + a] * r[n + c];
  if (ilu_) {
    ilu_->solve(rv, z);
  } else {
    time::checkLinearSolver(SUNLinSolSolve(klu_.get(), pre_->get(), zvec_->get(), rvec_->get(), 0.0),
                            "SUNLinSolSolve(KLU preconditioner)");
    std::copy(zvec_->data(), zvec_->data() + n, z);
  }
  for (std::size_t c = 0; c < ncells_; ++c)
    for (int a = 0; a < Nv; ++a) z[c * Nv + a] += col_state_[c * Nv + a] * r[n + c];
  std::copy(r + n, r + n + ncells_, z + n);
}

template <int Dim>
typename AleFlowSystem<Dim>::PreconditionerState AleFlowSystem<Dim>::preconditionerState() const {
  PreconditionerState s;
  s.have_jacobian = have_jacobian_;
  if (have_jacobian_) {
    s.jacobian_values.assign(jac_->values(), jac_->values() + jac_->nnz());
    s.volume = col_volume_;
    s.state = col_state_;
  }
  return s;
}

template <int Dim> void AleFlowSystem<Dim>::restorePreconditionerState(const PreconditionerState& s) {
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

template class AleFlowSystem<2>;
template class AleFlowSystem<3>;

}  // namespace aeromol::coupling
