#include "coupling/PartitionedScheme.hpp"

#include "flow/Surface.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace aeromol::coupling {

template <int Dim>
PartitionedScheme<Dim>::PartitionedScheme(AeroelasticProblem<Dim> problem, const std::vector<double>& steady_state,
                                          const MarchOptions& march, const PartitionedOptions& options)
    : AeroelasticScheme<Dim>(std::move(problem), march),
      stm_(this->problem_.structure, march.dt),
      options_(options),
      motion_(this->problem_.springs.reference()) {
  const auto& p = this->problem_;
  const auto& block = p.springs.reference();
  const std::size_t m = p.modeCount();
  if (options_.static_mode_mesh) {
    std::vector<structure::PointField> s;
    for (std::size_t i = 0; i < m; ++i) s.push_back(p.springs.staticResponse(p.node_shapes[i]));
    static_shapes_ = structure::ModeShapes(std::move(s));
  }
  d_n_ = d_nm1_ = motion::Displacements(block.nodeCount(), {0.0, 0.0, 0.0});
  system_ = std::make_unique<AleFlowSystem<Dim>>(*p.residual, *p.first_order, motion_, options_.preconditioner);
  system_->setExactJacobianProducts(options_.exact_jacobian_products);
  motion_.set(0.0, block.nodes(), march.dt, block.nodes());
  this->y_ = system_->initialState(0.0, steady_state);
  // The load at t = 0 is that of the flow on the wall moving with q'(0): the face pressure
  // depends on the grid velocity, which jumps from 0 to S q'(0) at t = 0+. Evaluated on the
  // steady mesh at rest, u^0 missed this piston term, an O(1) load error over the first step
  // that made the partitioned schemes first-order accurate (docs/aeroelastic.md).
  const auto mi = static_cast<Eigen::Index>(m);
  Eigen::VectorXd x_start = Eigen::VectorXd::Zero(2 * mi);
  x_start.head(mi) = march.dt * this->x_n_.tail(mi);
  double ratio = 1.0;
  motion_.set(0.0, block.nodes(), march.dt, p.springs.displaced(meshFor(x_start, march.dt, ratio)).nodes());
  system_->motionChanged();
  AeroelasticSample s;
  const auto u0 = loads(0.0, this->y_, s, &this->x_n_);
  this->start(u0, s);
}

template <int Dim>
std::vector<double> PartitionedScheme<Dim>::loads(double t, const std::vector<double>& y, AeroelasticSample& s,
                                                  const Eigen::VectorXd* x_struct) {
  const auto& p = this->problem_;
  const std::size_t m = p.modeCount();
  const auto U = system_->conserved(y.data());
  mesh::BlockMetrics g_struct;
  const bool structure_velocity = options_.wall_velocity_from_structure && x_struct;
  if (structure_velocity) {
    // The wall moves with the structure's own q'(t) at t, not with the step's mean grid speed.
    const auto xdot = p.node_shapes.superpose(x_struct->data() + m);
    g_struct = mesh::computeMetrics(system_->meshAt(t), &xdot);
  }
  const auto& g = structure_velocity ? g_struct : system_->geometry(t);
  const auto surface = flow::surfacePressure<Dim>(*p.residual, g, U.data());
  const auto f = flow::integrateForces(surface, p.residual->freeStream(), 0.25, 0.0, p.force_reference_area);
  s.cl = f.cl;
  s.cm = f.cm;
  s.load = flow::modalForceCoefficients(surface, p.face_shapes.fields(), p.force_reference_area);
  std::vector<double> u(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    u[i] = p.load_scale * s.load[i];
    if (i < p.excitation_amplitude.size()) u[i] += this->excitation(i, t);
  }
  return u;
}

template <int Dim>
motion::Displacements PartitionedScheme<Dim>::meshFor(const Eigen::VectorXd& x_hat, double t1, double& min_ratio) {
  const auto& p = this->problem_;
  const std::size_t m = p.modeCount();
  // d = Σ S_j q_j with S_j the static spring response to mode j (reference stiffness), the mesh
  // of the monolithic system; or the paper's predictor and Jacobi sweeps from the wall motion.
  const motion::Displacements d_np1 = options_.static_mode_mesh
                                          ? static_shapes_.superpose(x_hat.data())
                                          : p.springs.advance(d_n_, d_nm1_, p.node_shapes.superpose(x_hat.data()));
  const auto g1 = mesh::computeMetrics(p.springs.displaced(d_np1));
  std::string qs;
  for (std::size_t i = 0; i < m; ++i)
    qs += fmt::format("{}q{} = {:.4g}", i ? ", " : "", i + 1, x_hat(static_cast<Eigen::Index>(i)));
  mesh::requirePositiveVolumes(g1, fmt::format("spring mesh at step {} (t = {:.6g}; {})", this->n_ + 1, t1, qs));
  min_ratio = this->minVolumeRatio(g1);
  return d_np1;
}

template <int Dim>
std::vector<double> PartitionedScheme<Dim>::flowStep(double t0, double t1, const mesh::StructuredBlock& next,
                                                     bool permit_reuse, const Eigen::VectorXd& x_hat) {
  const auto& p = this->problem_;
  if (options_.hermite_mesh_motion) {
    // Wall nodes move with the structure's velocities at both ends (q'^n corrected, q'^{n+1}
    // predicted); the other nodes with the step's mean speed.
    const std::size_t m = p.modeCount();
    std::vector<mesh::Vec3> x0 = p.springs.displaced(d_n_).nodes(), x1 = next.nodes();
    std::vector<mesh::Vec3> v0 = p.node_shapes.superpose(this->x_n_.data() + m),
                            v1 = p.node_shapes.superpose(x_hat.data() + m);
    const auto& roles = p.springs.roles();
    for (std::size_t n = 0; n < x0.size(); ++n)
      if (roles[n] != motion::NodeRole::Prescribed)
        for (int q = 0; q < 3; ++q) v0[n][q] = v1[n][q] = (x1[n][q] - x0[n][q]) / (t1 - t0);
    motion_.setHermite(t0, std::move(x0), std::move(v0), t1, std::move(x1), std::move(v1));
  } else {
    motion_.set(t0, p.springs.displaced(d_n_).nodes(), t1, next.nodes());
  }
  system_->motionChanged();
  if (permit_reuse) system_->permitJacobianReuse();
  this->integrator_->rightHandSideChanged(t0, this->y_.data());
  std::vector<double> y = this->y_;
  this->integrator_->advance(t1, y.data());
  return y;
}

template <int Dim> void PartitionedScheme<Dim>::evaluate(Evaluation& e, double t0, double t1, bool permit_reuse) {
  const auto mi = static_cast<Eigen::Index>(this->problem_.modeCount());
  e.d = meshFor(e.x_hat, t1, e.min_ratio);
  e.y = flowStep(t0, t1, this->problem_.springs.displaced(e.d), permit_reuse, e.x_hat);
  const auto u = loads(t1, e.y, e.sample, &e.x_hat);
  e.u = Eigen::Map<const Eigen::VectorXd>(u.data(), mi);
  e.x = correct(e.x_hat, e.u);
  ++flow_steps_;
}

template <int Dim> void PartitionedScheme<Dim>::step() {
  const double t0 = this->time(), t1 = (this->n_ + 1) * this->march_.dt;
  const int every = this->march_.jacobian_refresh_steps;
  const bool refresh = every > 0 && this->n_ % every == 0;
  Evaluation e;
  e.x_hat = predict();
  evaluate(e, t0, t1, !refresh);
  iterate(e, t0, t1);
  // Commit step n+1.
  this->y_ = std::move(e.y);
  d_nm1_ = std::move(d_n_);
  d_n_ = std::move(e.d);
  this->u_nm1_ = this->u_n_;
  this->u_n_ = e.u;
  this->x_n_ = e.x;
  this->record(e.sample, e.min_ratio);
}

template <int Dim>
void SubiteratedScheme<Dim>::iterate(typename PartitionedScheme<Dim>::Evaluation& e, double t0, double t1) {
  const auto mi = static_cast<Eigen::Index>(this->problem_.modeCount());
  acceleration_->startStep();
  Eigen::VectorXd q = e.x_hat.head(mi);
  for (int k = 1;; ++k) {
    const Eigen::VectorXd h = e.x.head(mi);
    if (convergence_.converged(q, h)) break;
    if (k >= options_.max_subiterations)
      throw std::runtime_error(
          fmt::format("subiterated coupling did not converge in {} subiterations at step {} "
                      "(t = {:.6g}): |r| = {:.3e}",
                      k, this->n_ + 1, t1, convergence_.residual(q, h)));
    q = acceleration_->next(q, h);
    e.x_hat.head(mi) = q;
    this->evaluate(e, t0, t1, true);
  }
}

template <int Dim> void PartitionedScheme<Dim>::writeState(io::CheckpointWriter& w) const {
  AeroelasticScheme<Dim>::writeState(w);
  std::vector<double> d, dm;
  for (const auto& v : d_n_) d.insert(d.end(), v.begin(), v.end());
  for (const auto& v : d_nm1_) dm.insert(dm.end(), v.begin(), v.end());
  w.reals("mesh_displacements", d);
  w.reals("previous_mesh_displacements", dm);
}

template <int Dim> void PartitionedScheme<Dim>::readState(const io::CheckpointReader& r) {
  const std::size_t nodes = this->problem_.springs.reference().nodeCount();
  const auto d = r.reals("mesh_displacements", 3 * nodes), dm = r.reals("previous_mesh_displacements", 3 * nodes);
  AeroelasticScheme<Dim>::readState(r);
  for (std::size_t i = 0; i < nodes; ++i) {
    d_n_[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
    d_nm1_[i] = {dm[3 * i], dm[3 * i + 1], dm[3 * i + 2]};
  }
  system_->motionChanged();
  this->makeIntegrator(*system_);
}

template class PartitionedScheme<2>;
template class PartitionedScheme<3>;
template class StaggeredScheme<2>;
template class StaggeredScheme<3>;
template class StmScheme<2>;
template class StmScheme<3>;
template class SubiteratedScheme<2>;
template class SubiteratedScheme<3>;

}  // namespace aeromol::coupling
