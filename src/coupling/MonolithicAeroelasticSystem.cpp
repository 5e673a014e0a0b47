#include "coupling/MonolithicAeroelasticSystem.hpp"

#include "time/FiniteDifference.hpp"
#include "time/KluSolver.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aeromol::coupling {

// KLU factorization of I - gamma J~ with J~ the assembled coupled Jacobian (first-order flow block).
template <int Dim> struct MonolithicAeroelasticSystem<Dim>::CoupledPreconditioner {
  CoupledJacobian<Dim> jacobian;
  time::Context ctx;
  std::vector<double> values;         // J~ at the last assembly
  std::vector<std::size_t> diagonal;  // position of each row's diagonal entry
  time::SparseMatrix matrix;          // I - gamma J~ (pattern of J~)
  time::Vector r, z;
  time::KluSolver klu;
  bool have = false;

  CoupledPreconditioner(const MonolithicAeroelasticSystem& system, const flow::EulerResidual<Dim>& first_order)
      : jacobian(system, first_order),
        values(jacobian.pattern().nonzeros(), 0.0),
        diagonal(jacobian.pattern().diagonalPositions()),
        matrix(jacobian.pattern(), ctx),
        r(static_cast<sunindextype>(system.size()), ctx),
        z(static_cast<sunindextype>(system.size()), ctx),
        klu(matrix, r, "coupled KLU preconditioner") {}
  void factor(double gamma) {
    double* a = matrix.values();
    for (std::size_t k = 0; k < values.size(); ++k) a[k] = -gamma * values[k];
    for (std::size_t d : diagonal) a[d] += 1.0;
    klu.factor(matrix);
  }
  void solve(const double* rhs, double* out) {
    std::copy(rhs, rhs + r.size(), r.data());
    klu.solve(matrix, z, r);
    std::copy(z.data(), z.data() + z.size(), out);
  }
};

double excitationPulse(double amplitude, double width, double t) {
  if (amplitude == 0.0) return 0.0;
  const double s = (t - 4.0 * width) / width;
  return amplitude * std::exp(-s * s);
}

template <int Dim>
MonolithicAeroelasticSystem<Dim>::MonolithicAeroelasticSystem(
    const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
    const motion::SpringMesh& springs, const structure::ModeShapes& wall_shapes, structure::ModeShapes face_shapes,
    const structure::StateSpace& structure, double load_scale, MonolithicOptions options)
    : residual_(residual),
      reference_(springs.reference()),
      ncells_(residual.cellCount()),
      modes_(wall_shapes.modeCount()),
      face_shapes_(std::move(face_shapes)),
      A_(structure.A),
      B_(structure.B),
      load_scale_(load_scale),
      options_(options),
      structure_offset_(0),
      first_order_(first_order),
      flow_preconditioner_(residual, first_order, options.preconditioner) {
  if (A_.rows() != static_cast<Eigen::Index>(2 * modes_) || B_.cols() != static_cast<Eigen::Index>(modes_) ||
      face_shapes_.modeCount() != modes_)
    throw std::invalid_argument("monolithic system: structure, wall shapes and face shapes disagree on the mode count");
  if (!(options_.mesh_relaxation >= 0)) throw std::invalid_argument("monolithic system: mesh relaxation must be >= 0");
  const auto& role = springs.roles();
  const auto& rep = springs.representatives();
  const std::size_t nn = reference_.nodeCount();
  free_slot_.assign(nn, -1);
  for (std::size_t n = 0; n < nn; ++n)
    if (rep[n] == n && role[n] == motion::NodeRole::Free) {
      free_slot_[n] = static_cast<long>(free_nodes_.size());
      free_nodes_.push_back(n);
    }
  for (std::size_t n = 0; n < nn; ++n)
    if (free_slot_[n] < 0 && role[rep[n]] == motion::NodeRole::Free) free_slot_[n] = free_slot_[rep[n]];
  // Static spring response of each mode with the reference stiffness.
  if (wall_shapes.modeCount() > 0 && wall_shapes.pointCount() != nn)
    throw std::invalid_argument("monolithic system: a wall shape does not match the mesh");
  std::vector<structure::PointField> responses;
  for (std::size_t j = 0; j < modes_; ++j) responses.push_back(springs.staticResponse(wall_shapes[j]));
  shapes_ = structure::ModeShapes(std::move(responses));
  structure_offset_ = meshOffset() + Dim * free_nodes_.size();
  // The length scale of each free node for the difference products: its shortest grid edge.
  const auto& x0 = reference_.nodes();
  node_scale_.assign(free_nodes_.size(), 0.0);
  for (std::size_t k = 0; k < free_nodes_.size(); ++k) {
    const std::size_t n = free_nodes_[k];
    const int i = static_cast<int>(n % reference_.ni()), j = static_cast<int>(n / reference_.ni() % reference_.nj()),
              l = static_cast<int>(n / (static_cast<std::size_t>(reference_.ni()) * reference_.nj()));
    double h = std::numeric_limits<double>::infinity();
    const int d[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& e : d)
      for (int sgn : {-1, 1}) {
        const int a = i + sgn * e[0], b = j + sgn * e[1], c = l + sgn * e[2];
        if (a < 0 || b < 0 || c < 0 || a >= reference_.ni() || b >= reference_.nj() || c >= reference_.nk()) continue;
        const mesh::Vec3& p = reference_.at(a, b, c);
        const double len = std::sqrt((p[0] - x0[n][0]) * (p[0] - x0[n][0]) + (p[1] - x0[n][1]) * (p[1] - x0[n][1]) +
                                     (p[2] - x0[n][2]) * (p[2] - x0[n][2]));
        if (len > 0.0) h = std::min(h, len);
      }
    node_scale_[k] = std::isfinite(h) ? h : 1.0;
  }
  // Built here, not at the first stage solve, so that its errors reach the caller (a failing
  // preconditioner setup counts as recoverable for SUNDIALS and would only cut the step).
  if (options_.coupled_preconditioner) coupled_ = std::make_unique<CoupledPreconditioner>(*this, first_order_);
}

template <int Dim> MonolithicAeroelasticSystem<Dim>::~MonolithicAeroelasticSystem() = default;

template <int Dim>
void MonolithicAeroelasticSystem<Dim>::nodes(const double* y, std::vector<mesh::Vec3>& x,
                                             std::vector<mesh::Vec3>& xdot) const {
  const double* d = y + meshOffset();
  const double* q = y + structure_offset_;
  const double* qd = q + modes_;
  const double lambda = options_.mesh_relaxation;
  const auto& x0 = reference_.nodes();
  x = x0;
  xdot.assign(x0.size(), {0.0, 0.0, 0.0});
  for (std::size_t n = 0; n < x0.size(); ++n) {
    const mesh::Vec3 sq = shapes_.at(n, q), sqd = shapes_.at(n, qd);
    const long slot = free_slot_[n];
    if (slot < 0) {
      for (int a = 0; a < 3; ++a) {
        x[n][a] += sq[a];
        xdot[n][a] = sqd[a];
      }
    } else {
      for (int a = 0; a < Dim; ++a) {
        const double da = d[slot * Dim + a];
        x[n][a] += da;
        xdot[n][a] = sqd[a] - lambda * (da - sq[a]);
      }
    }
  }
}

template <int Dim> mesh::StructuredBlock MonolithicAeroelasticSystem<Dim>::mesh(const double* y) const {
  std::vector<mesh::Vec3> x, xd;
  nodes(y, x, xd);
  mesh::StructuredBlock b = reference_;
  b.nodes() = x;
  return b;
}

template <int Dim> mesh::BlockMetrics MonolithicAeroelasticSystem<Dim>::geometry(const double* y) const {
  std::vector<mesh::Vec3> x, xd;
  nodes(y, x, xd);
  mesh::StructuredBlock b = reference_;
  b.nodes() = x;
  return mesh::computeMetrics(b, &xd);
}

template <int Dim> std::vector<double> MonolithicAeroelasticSystem<Dim>::conserved(const double* y) const {
  std::vector<double> U(ncells_ * Nv);
  const double* V = y + volumeOffset();
  for (std::size_t c = 0; c < ncells_; ++c)
    for (int a = 0; a < Nv; ++a) U[c * Nv + a] = y[c * Nv + a] / V[c];
  return U;
}

template <int Dim>
std::vector<double> MonolithicAeroelasticSystem<Dim>::initialState(const std::vector<double>& U,
                                                                   const Eigen::VectorXd& x) {
  if (U.size() != ncells_ * Nv || x.size() != static_cast<Eigen::Index>(2 * modes_))
    throw std::invalid_argument("monolithic system: initial state has the wrong size");
  std::vector<double> y(size(), 0.0);
  std::copy(x.data(), x.data() + x.size(), y.begin() + static_cast<std::ptrdiff_t>(structure_offset_));
  for (std::size_t k = 0; k < free_nodes_.size(); ++k) {
    const mesh::Vec3 v = shapes_.at(free_nodes_[k], x.data());
    for (int a = 0; a < Dim; ++a) y[meshOffset() + k * Dim + a] = v[a];
  }
  const auto g = geometry(y.data());
  for (std::size_t c = 0; c < ncells_; ++c) {
    for (int a = 0; a < Nv; ++a) y[c * Nv + a] = g.volume[c] * U[c * Nv + a];
    y[volumeOffset() + c] = g.volume[c];
  }
  return y;
}

template <int Dim> double MonolithicAeroelasticSystem<Dim>::meshEquilibriumDefect(const double* y) const {
  const double* q = y + structure_offset_;
  double worst = 0.0;
  for (std::size_t k = 0; k < free_nodes_.size(); ++k) {
    const mesh::Vec3 sq = shapes_.at(free_nodes_[k], q);
    for (int a = 0; a < Dim; ++a) worst = std::max(worst, std::abs(y[meshOffset() + k * Dim + a] - sq[a]));
  }
  return worst;
}

template <int Dim>
void MonolithicAeroelasticSystem<Dim>::flowAndMeshRates(const double* y, double* ydot, mesh::BlockMetrics& g) const {
  g = geometry(y);
  const std::vector<double> U = conserved(y);
  residual_.evaluate(g, U.data(), ydot);
  for (std::size_t i = 0; i < ncells_ * Nv; ++i) ydot[i] = -ydot[i];
  mesh::cellVolumeRates(g, ydot + volumeOffset());
  const double* d = y + meshOffset();
  const double* q = y + structure_offset_;
  const double* qd = q + modes_;
  const double lambda = options_.mesh_relaxation;
  for (std::size_t k = 0; k < free_nodes_.size(); ++k) {
    const mesh::Vec3 sq = shapes_.at(free_nodes_[k], q), sqd = shapes_.at(free_nodes_[k], qd);
    for (int a = 0; a < Dim; ++a) ydot[meshOffset() + k * Dim + a] = sqd[a] - lambda * (d[k * Dim + a] - sq[a]);
  }
  ++rhs_count_;
}

template <int Dim>
void MonolithicAeroelasticSystem<Dim>::structureRates(double t, const double* y, const mesh::BlockMetrics& g,
                                                      double* ydot) const {
  const std::vector<double> U = conserved(y);
  const auto cq = flow::modalForceCoefficients(flow::surfacePressure<Dim>(residual_, g, U.data()),
                                               face_shapes_.fields(), options_.force_reference_area);
  const Eigen::Map<const Eigen::VectorXd> x(y + structure_offset_, static_cast<Eigen::Index>(2 * modes_));
  Eigen::VectorXd u(static_cast<Eigen::Index>(modes_));
  for (std::size_t j = 0; j < modes_; ++j) {
    u(static_cast<Eigen::Index>(j)) = load_scale_ * cq[j];
    if (j < options_.excitation_amplitude.size())
      u(static_cast<Eigen::Index>(j)) +=
          excitationPulse(options_.excitation_amplitude[j], options_.excitation_width, t);
  }
  Eigen::Map<Eigen::VectorXd>(ydot + structure_offset_, static_cast<Eigen::Index>(2 * modes_)) = A_ * x + B_ * u;
}

template <int Dim> void MonolithicAeroelasticSystem<Dim>::rhs(double t, const double* y, double* ydot) {
  mesh::BlockMetrics g;
  flowAndMeshRates(y, ydot, g);
  structureRates(t, y, g, ydot);
}

template <int Dim> void MonolithicAeroelasticSystem<Dim>::explicitPart(double t, const double* y, double* ydot) {
  if (options_.split == MonolithicSplit::FullyImplicit) {
    std::fill(ydot, ydot + size(), 0.0);
    return;
  }
  std::fill(ydot, ydot + structure_offset_, 0.0);
  structureRates(t, y, geometry(y), ydot);
}

template <int Dim> void MonolithicAeroelasticSystem<Dim>::implicitPart(double t, const double* y, double* ydot) {
  if (options_.split == MonolithicSplit::FullyImplicit) {
    rhs(t, y, ydot);
    return;
  }
  mesh::BlockMetrics g;
  flowAndMeshRates(y, ydot, g);
  std::fill(ydot + structure_offset_, ydot + size(), 0.0);
}

template <int Dim>
void MonolithicAeroelasticSystem<Dim>::jacobianTimes(double t, const double* y, const double* fy, const double* v,
                                                     double* Jv) {
  // Each unknown at its own scale (cell volume for W and V, the node's shortest grid edge for d),
  // so that one increment is small for every cell and node of a mesh whose volumes span decades.
  time::finiteDifferenceProduct(
      size(), y, fy, v, Jv, [&](const double* yy, double* ff) { implicitPart(t, yy, ff); }, yp_, fp_,
      [&](std::size_t i) { return unknownScale(y, i); });
}

template <int Dim> double MonolithicAeroelasticSystem<Dim>::unknownScale(const double* y, std::size_t i) const {
  const std::size_t nw = volumeOffset(), nd = meshOffset();
  if (i < nw) return y[nw + i / Nv];
  if (i < nd) return y[i];
  if (i < structure_offset_) return node_scale_[(i - nd) / Dim];
  return 1.0;
}

template <int Dim> bool MonolithicAeroelasticSystem<Dim>::unknownScales(double* scale) const {
  if (reference_volume_.empty()) reference_volume_ = mesh::computeMetrics(reference_).volume;
  const std::size_t nw = volumeOffset(), nd = meshOffset();
  for (std::size_t i = 0; i < size(); ++i) {
    if (i < nd)
      scale[i] = std::abs(reference_volume_[i < nw ? i / Nv : i - nw]);
    else
      scale[i] = i < structure_offset_ ? node_scale_[(i - nd) / Dim] : 1.0;
  }
  return true;
}

template <int Dim>
bool MonolithicAeroelasticSystem<Dim>::preconditionerSetup(double t, const double* y, double gamma, bool jacobian_ok) {
  const bool reassemble = !jacobian_ok && !reuse_permitted_;
  reuse_permitted_ = false;
  gamma_ = gamma;
  if (options_.coupled_preconditioner) {
    if (!coupled_) coupled_ = std::make_unique<CoupledPreconditioner>(*this, first_order_);
    const bool recompute = reassemble || !coupled_->have;
    if (recompute) {
      coupled_->jacobian.assemble(t, y, coupled_->values.data());
      coupled_->have = true;
      ++coupled_evaluations_;
    }
    coupled_->factor(gamma);
    return recompute;
  }
  const auto g = geometry(y);
  const std::vector<double> U = conserved(y);
  const bool recomputed = flow_preconditioner_.setup(g, U.data(), y + volumeOffset(), gamma, reassemble);
  if (options_.split == MonolithicSplit::FullyImplicit) {
    const auto m2 = static_cast<Eigen::Index>(2 * modes_);
    structure_lu_.compute(Eigen::MatrixXd::Identity(m2, m2) - gamma * A_);
  }
  gamma_ = gamma;
  return recomputed;
}

template <int Dim> void MonolithicAeroelasticSystem<Dim>::preconditionerSolve(const double* r, double* z) {
  if (options_.coupled_preconditioner) {
    coupled_->solve(r, z);
    return;
  }
  // Block Gauss-Seidel: structure, mesh, volumes, flow.
  const auto m2 = static_cast<Eigen::Index>(2 * modes_);
  const Eigen::Map<const Eigen::VectorXd> rs(r + structure_offset_, m2);
  Eigen::Map<Eigen::VectorXd> zs(z + structure_offset_, m2);
  if (options_.split == MonolithicSplit::FullyImplicit)
    zs = structure_lu_.solve(rs);
  else
    zs = rs;
  const double lambda = options_.mesh_relaxation;
  const double* zq = z + structure_offset_;
  const double* zqd = zq + modes_;
  std::vector<double> w(modes_);  // the mesh row's right-hand side per mode: lambda z_q + z_q'
  for (std::size_t j = 0; j < modes_; ++j) w[j] = lambda * zq[j] + zqd[j];
  for (std::size_t k = 0; k < free_nodes_.size(); ++k) {
    const mesh::Vec3 s = shapes_.at(free_nodes_[k], w.data());
    for (int a = 0; a < Dim; ++a) {
      const std::size_t i = meshOffset() + k * Dim + a;
      z[i] = (r[i] + gamma_ * s[a]) / (1.0 + gamma_ * lambda);
    }
  }
  std::copy(r + volumeOffset(), r + volumeOffset() + ncells_, z + volumeOffset());
  flow_preconditioner_.solve(r, z + volumeOffset(), z);
}

template <int Dim> const CoupledJacobian<Dim>& MonolithicAeroelasticSystem<Dim>::exactJacobian() {
  if (!exact_jacobian_) exact_jacobian_ = std::make_unique<CoupledJacobian<Dim>>(*this, residual_);
  return *exact_jacobian_;
}

template <int Dim> const time::CsrPattern* MonolithicAeroelasticSystem<Dim>::jacobianPattern() {
  return &exactJacobian().pattern();
}

template <int Dim> void MonolithicAeroelasticSystem<Dim>::jacobianMatrix(double t, const double* y, double* values) {
  exactJacobian().assemble(t, y, values);
  ++coupled_evaluations_;
}

template <int Dim>
typename MonolithicAeroelasticSystem<Dim>::PreconditionerState MonolithicAeroelasticSystem<Dim>::preconditionerState()
    const {
  if (!options_.coupled_preconditioner) return flow_preconditioner_.state();
  PreconditionerState s;
  if (coupled_ && coupled_->have) {
    s.have_jacobian = true;
    s.jacobian_values = coupled_->values;
  }
  return s;
}

template <int Dim> void MonolithicAeroelasticSystem<Dim>::restorePreconditionerState(const PreconditionerState& s) {
  if (!options_.coupled_preconditioner) {
    flow_preconditioner_.restore(s);
    return;
  }
  if (!coupled_) coupled_ = std::make_unique<CoupledPreconditioner>(*this, first_order_);
  coupled_->have = false;
  if (!s.have_jacobian) return;
  if (s.jacobian_values.size() != coupled_->values.size() || !s.volume.empty())
    throw std::invalid_argument("preconditioner state does not fit this coupled Jacobian");
  coupled_->values = s.jacobian_values;
  coupled_->have = true;
}

template <int Dim>
typename MonolithicAeroelasticSystem<Dim>::Loads MonolithicAeroelasticSystem<Dim>::loads(const double* y) const {
  const auto g = geometry(y);
  const std::vector<double> U = conserved(y);
  const auto surface = flow::surfacePressure<Dim>(residual_, g, U.data());
  Loads l;
  l.cq = flow::modalForceCoefficients(surface, face_shapes_.fields(), options_.force_reference_area);
  const auto f = flow::integrateForces(surface, residual_.freeStream(), 0.25, 0.0, options_.force_reference_area);
  l.cl = f.cl;
  l.cm = f.cm;
  return l;
}

template <int Dim> std::string MonolithicAeroelasticSystem<Dim>::describeUnknown(std::size_t i) const {
  if (i < meshOffset()) {
    const std::array<int, 3> cells{reference_.ni() - 1, reference_.nj() - 1, Dim == 3 ? reference_.nk() - 1 : 1};
    return describeFlowUnknown(cells, Dim, i);
  }
  if (i < structure_offset_) {
    const std::size_t slot = (i - meshOffset()) / Dim;
    return fmt::format("the displacement of mesh node {} ({})", slot < free_nodes_.size() ? free_nodes_[slot] : slot,
                       "xyz"[(i - meshOffset()) % Dim]);
  }
  const std::size_t k = i - structure_offset_;
  return k < modes_ ? fmt::format("q{}", k + 1) : fmt::format("q{}'", k - modes_ + 1);
}

template class MonolithicAeroelasticSystem<2>;
template class MonolithicAeroelasticSystem<3>;

}  // namespace aeromol::coupling
