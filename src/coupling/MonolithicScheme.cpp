#include "coupling/MonolithicScheme.hpp"

#include <fmt/format.h>

namespace aeromol::coupling {

template <int Dim> MarchOptions MonolithicScheme<Dim>::withIntegrator(MarchOptions m, MonolithicSplit split) {
  if (split == MonolithicSplit::StructureExplicit) m.integrator.kind = time::IntegratorKind::ArkodeImex;
  return m;
}

template <int Dim>
MonolithicScheme<Dim>::MonolithicScheme(AeroelasticProblem<Dim> problem, const std::vector<double>& steady_state,
                                        const MarchOptions& march, MonolithicOptions options)
    : AeroelasticScheme<Dim>(std::move(problem), withIntegrator(march, options.split)), split_(options.split) {
  const auto& p = this->problem_;
  options.excitation_amplitude = p.excitation_amplitude;
  options.excitation_width = p.excitation_width;
  options.force_reference_area = p.force_reference_area;
  system_ = std::make_unique<MonolithicAeroelasticSystem<Dim>>(*p.residual, *p.first_order, p.springs, p.node_shapes,
                                                               p.face_shapes, p.structure, p.load_scale, options);
  this->y_ = system_->initialState(steady_state, this->x_n_);
  AeroelasticSample s;
  const auto u0 = loads(this->y_, s);
  this->start(u0, s);
}

template <int Dim>
std::vector<double> MonolithicScheme<Dim>::loads(const std::vector<double>& y, AeroelasticSample& s) const {
  const auto l = system_->loads(y.data());
  s.cl = l.cl;
  s.cm = l.cm;
  s.load = l.cq;
  std::vector<double> u(l.cq.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = this->problem_.load_scale * l.cq[i];
  return u;
}

template <int Dim> void MonolithicScheme<Dim>::step() {
  const std::size_t m = this->problem_.modeCount();
  const double t0 = this->time(), t1 = (this->n_ + 1) * this->march_.dt;
  const int every = this->march_.jacobian_refresh_steps;
  if (every <= 0 || this->n_ % every != 0) system_->permitJacobianReuse();
  // A fresh start at every step boundary (a no-op for CVODE, which keeps its history) makes a
  // restart from a checkpoint reproduce the uninterrupted run bit for bit.
  this->integrator_->rightHandSideChanged(t0, this->y_.data());
  std::vector<double> y = this->y_;
  this->integrator_->advance(t1, y.data());
  const auto g1 = system_->geometry(y.data());
  mesh::requirePositiveVolumes(g1, fmt::format("monolithic mesh at step {} (t = {:.6g})", this->n_ + 1, t1));
  const double min_ratio = this->minVolumeRatio(g1);
  AeroelasticSample s;
  const auto u = loads(y, s);
  this->y_ = std::move(y);
  this->u_nm1_ = this->u_n_;
  this->u_n_ = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(m));
  this->x_n_ =
      Eigen::Map<const Eigen::VectorXd>(this->y_.data() + system_->structureOffset(), static_cast<Eigen::Index>(2 * m));
  this->record(s, min_ratio);
}

template <int Dim> void MonolithicScheme<Dim>::readState(const io::CheckpointReader& r) {
  AeroelasticScheme<Dim>::readState(r);
  this->makeIntegrator(*system_);
}

template class MonolithicScheme<2>;
template class MonolithicScheme<3>;

}  // namespace aeromol::coupling
