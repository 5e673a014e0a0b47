#include "coupling/AleFlowSystem.hpp"

#include "time/FiniteDifference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aeromol::coupling {

namespace {
constexpr double kStep = 1.0e-30;
}

template <int Dim>
AleFlowSystem<Dim>::AleFlowSystem(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                                  const motion::MeshMotion& motion, FlowPreconditionerOptions preconditioner)
    : residual_(residual),
      first_order_(first_order),
      motion_(motion),
      ncells_(residual.cellCount()),
      block_(motion.reference()),
      preconditioner_(residual, first_order, preconditioner) {}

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

template <int Dim> std::vector<double> AleFlowSystem<Dim>::initialState(double t, const std::vector<double>& U) {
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
  mesh::cellVolumeRates(g, ydot + ncells_ * Nv);
  ++rhs_count_;
}

template <int Dim> bool AleFlowSystem<Dim>::unknownScales(double* scale) const {
  if (reference_volume_.empty()) reference_volume_ = mesh::computeMetrics(motion_.reference()).volume;
  const std::size_t nw = ncells_ * Nv;
  for (std::size_t i = 0; i < size(); ++i) scale[i] = std::abs(reference_volume_[i < nw ? i / Nv : i - nw]);
  return true;
}

template <int Dim>
void AleFlowSystem<Dim>::jacobianTimes(double t, const double* y, const double* fy, const double* v, double* Jv) {
  const std::size_t n = size();
  if (!exact_products_ && fy) {
    // Each cell's W and V at the scale of its volume, so the increment is relative to U = W/V.
    const std::size_t nw = ncells_ * Nv;
    time::finiteDifferenceProduct(
        n, y, fy, v, Jv, [&](const double* yy, double* ff) { rhs(t, yy, ff); }, yp_, fp_,
        [&](std::size_t i) { return y[i < nw ? nw + i / Nv : i]; });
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
  const bool reassemble = !jacobian_ok && !reuse_permitted_;
  reuse_permitted_ = false;
  const std::vector<double> U = conserved(y);
  return preconditioner_.setup(geometry(t), U.data(), y + ncells_ * Nv, gamma, reassemble);
}

template <int Dim> void AleFlowSystem<Dim>::preconditionerSolve(const double* r, double* z) {
  // z_V = r_V exactly (dV/dt does not depend on y), then the W block.
  const std::size_t n = ncells_ * Nv;
  std::copy(r + n, r + n + ncells_, z + n);
  preconditioner_.solve(r, r + n, z);
}

template class AleFlowSystem<2>;
template class AleFlowSystem<3>;

}  // namespace aeromol::coupling
