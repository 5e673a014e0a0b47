#include "analysis/Aeroelastic.hpp"

#include "flow/Surface.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace aeromol::analysis {

const char* toString(CouplingScheme s) { return s == CouplingScheme::Stm ? "stm" : "staggered"; }

namespace {

// Linearized rigid motion of the section for one mode, per unit q: plunge h (down, in semichords)
// and pitch alpha (nose up) about the elastic axis x_ea (chords from the leading edge).
mesh::Vec3 sectionDisplacement(const mesh::Vec3& x, const structure::SectionMode& m, double x_ea) {
  return {m.alpha * x[1], -0.5 * m.h_over_b - m.alpha * (x[0] - x_ea), 0.0};
}

constexpr char kMagic[16] = "aeromol-ckpt-1";

template <class T> void put(std::ostream& f, const T& v) { f.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
void putVector(std::ostream& f, const std::vector<double>& v) {
  put<std::uint64_t>(f, v.size());
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
}
void putEigen(std::ostream& f, const Eigen::VectorXd& v) { putVector(f, std::vector<double>(v.data(), v.data() + v.size())); }
void putNodes(std::ostream& f, const motion::Displacements& d) {
  std::vector<double> v;
  for (const auto& p : d) v.insert(v.end(), p.begin(), p.end());
  putVector(f, v);
}

struct Reader {
  std::ifstream f;
  std::string path;
  template <class T> T get() {
    T v{};
    f.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!f) throw std::runtime_error(path + ": checkpoint is truncated");
    return v;
  }
  std::vector<double> vec(std::size_t expected, const char* what) {
    const auto n = get<std::uint64_t>();
    if (expected != SIZE_MAX && n != expected)
      throw std::runtime_error(fmt::format("{}: checkpoint {} has {} values, this case needs {}", path, what, n, expected));
    std::vector<double> v(n);
    f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(double)));
    if (!f) throw std::runtime_error(path + ": checkpoint is truncated");
    return v;
  }
  Eigen::VectorXd eig(std::size_t n, const char* what) {
    const auto v = vec(n, what);
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  motion::Displacements nodes(std::size_t n, const char* what) {
    const auto v = vec(3 * n, what);
    motion::Displacements d(n);
    for (std::size_t i = 0; i < n; ++i) d[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    return d;
  }
};

}  // namespace

AeroelasticMarch::AeroelasticMarch(const flow::EulerResidual<2>& residual, const flow::EulerResidual<2>& first_order,
                                   const mesh::StructuredBlock& block, const flow::BoundaryLayout& layout,
                                   const std::vector<double>& steady_state, const AeroelasticOptions& o)
    : residual_(residual), o_(o), reference_(block), modes_(structure::freeVibration(o.section)),
      springs_(motion::SpringMesh::forCMesh(block, layout.te_lower_node, o.springs)), motion_(block) {
  if (!(o.qbar > 0)) throw std::invalid_argument("aeroelastic: qbar must be > 0");
  if (!(o.dt > 0)) throw std::invalid_argument("aeroelastic: dt must be > 0");
  const std::size_t m = modes_.size();
  if (o.initial_displacement.size() != m || o.initial_velocity.size() != m)
    throw std::invalid_argument(fmt::format("aeroelastic: initial conditions need {} values (one per mode)", m));
  const double mach = residual.freeStream().mach;
  w_alpha_ = 2.0 * mach / std::sqrt(o.qbar * o.section.mu);
  std::vector<double> w, zeta(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    w.push_back(modes_[i].omega * secondsPerFlowTime());
    if (i < o.damping_ratio.size()) zeta[i] = o.damping_ratio[i];
  }
  ss_ = structure::stateSpace(structure::ModalModel::uncoupled(w, zeta));
  stm_ = std::make_unique<structure::StateTransitionIntegrator>(ss_, o.dt);

  const double x_ea = 0.5 * (1.0 + o.section.a);
  const auto& roles = springs_.roles();
  wall_shape_.assign(m, motion::Displacements(block.nodeCount(), {0.0, 0.0, 0.0}));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t n = 0; n < block.nodeCount(); ++n)
      if (roles[n] == motion::NodeRole::Prescribed) wall_shape_[i][n] = sectionDisplacement(block.nodes()[n], modes_[i], x_ea);
  const auto g0 = mesh::computeMetrics(block);
  reference_volume_ = g0.volume;
  const auto surface0 = flow::surfacePressure<2>(residual, g0, steady_state.data());
  face_shape_.assign(m, {});
  for (std::size_t i = 0; i < m; ++i)
    for (const auto& p : surface0) face_shape_[i].push_back(sectionDisplacement(p.x, modes_[i], x_ea));

  system_ = std::make_unique<coupling::AleFlowSystem<2>>(residual, first_order, motion_, o.preconditioner);
  system_->setExactJacobianProducts(o.exact_jacobian_products);
  motion_.set(0.0, block.nodes(), o.dt, block.nodes());
  y_ = system_->initialState(0.0, steady_state);
  d_n_ = d_nm1_ = motion::Displacements(block.nodeCount(), {0.0, 0.0, 0.0});
  x_n_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * m));
  for (std::size_t i = 0; i < m; ++i) {
    x_n_(static_cast<Eigen::Index>(i)) = o.initial_displacement[i];
    x_n_(static_cast<Eigen::Index>(m + i)) = o.initial_velocity[i] * secondsPerFlowTime();
  }
  if (x_n_.head(static_cast<Eigen::Index>(m)).norm() != 0.0)
    throw std::invalid_argument("aeroelastic: nonzero initial displacements need a matching start mesh (not supported; "
                                "start from q = 0 with an initial velocity)");
  AeroelasticSample s;
  u_n_ = Eigen::Map<const Eigen::VectorXd>(loads(0.0, y_, s).data(), static_cast<Eigen::Index>(m));
  u_nm1_ = u_n_;
  s.t = 0.0;
  s.q.assign(x_n_.data(), x_n_.data() + m);
  s.qdot.assign(x_n_.data() + m, x_n_.data() + 2 * m);
  history_.push_back(s);
  makeIntegrator();
}

AeroelasticMarch::~AeroelasticMarch() = default;

void AeroelasticMarch::makeIntegrator() {
  time::IntegratorOptions io = o_.integrator;
  io.dt = o_.dt;
  if (!io.fixed_step && io.max_step == 0.0) io.max_step = o_.dt;
  if (integrator_) stats_before_ += integrator_->statistics();
  integrator_ = time::makeIntegrator(*system_, time(), y_.data(), io);
}

time::IntegratorStatistics AeroelasticMarch::statistics() const {
  auto s = stats_before_;
  s += integrator_->statistics();
  return s;
}

std::vector<double> AeroelasticMarch::loads(double t, const std::vector<double>& y, AeroelasticSample& s) {
  const auto& g = system_->geometry(t);
  const auto U = system_->conserved(y.data());
  const auto surface = flow::surfacePressure<2>(residual_, g, U.data());
  const auto f = flow::integrateForces(surface, residual_.freeStream(), 0.25, 0.0);
  s.cl = f.cl;
  s.cm = f.cm;
  const double scale = w_alpha_ * w_alpha_ * 2.0 * o_.qbar / M_PI;
  std::vector<double> u(modes_.size(), 0.0);
  s.load.assign(modes_.size(), 0.0);
  for (std::size_t i = 0; i < modes_.size(); ++i) {
    double cq = 0.0;
    for (std::size_t k = 0; k < surface.size(); ++k) {
      const auto& p = surface[k];
      const auto& d = face_shape_[i][k];
      cq -= p.cp * (p.normal[0] * d[0] + p.normal[1] * d[1] + p.normal[2] * d[2]) * p.area;
    }
    s.load[i] = cq;
    u[i] = scale * cq;
  }
  return u;
}

void AeroelasticMarch::step() {
  const std::size_t m = modes_.size();
  const double t0 = time(), t1 = (n_ + 1) * o_.dt;
  const Eigen::VectorXd x_hat =
      o_.scheme == CouplingScheme::Stm ? stm_->predict(x_n_, u_n_, u_nm1_) : stm_->step(x_n_, u_n_);
  motion::Displacements wall(reference_.nodeCount(), {0.0, 0.0, 0.0});
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t n = 0; n < wall.size(); ++n)
      for (int q = 0; q < 3; ++q) wall[n][q] += x_hat(static_cast<Eigen::Index>(i)) * wall_shape_[i][n][q];
  const motion::Displacements d_np1 = springs_.advance(d_n_, d_nm1_, wall);
  const mesh::StructuredBlock next = springs_.displaced(d_np1);
  const auto g1 = mesh::computeMetrics(next);
  std::string qs;
  for (std::size_t i = 0; i < m; ++i) qs += fmt::format("{}q{} = {:.4g}", i ? ", " : "", i + 1, x_hat(static_cast<Eigen::Index>(i)));
  mesh::requirePositiveVolumes(g1, fmt::format("spring mesh at step {} (t = {:.6g}; {})", n_ + 1, t1, qs));
  double min_ratio = 1e300;
  for (std::size_t c = 0; c < g1.volume.size(); ++c) min_ratio = std::min(min_ratio, g1.volume[c] / reference_volume_[c]);

  motion_.set(t0, springs_.displaced(d_n_).nodes(), t1, next.nodes());
  system_->motionChanged();
  if (o_.jacobian_refresh_steps <= 0 || n_ % o_.jacobian_refresh_steps != 0) system_->permitJacobianReuse();
  integrator_->rightHandSideChanged(t0, y_.data());
  std::vector<double> y = y_;
  integrator_->advance(t1, y.data());

  AeroelasticSample s;
  const auto u = loads(t1, y, s);
  const Eigen::VectorXd u_np1 = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(m));
  const Eigen::VectorXd x_np1 = o_.scheme == CouplingScheme::Stm ? stm_->correct(x_n_, u_np1, u_n_) : x_hat;
  // Commit step n+1.
  y_ = std::move(y);
  d_nm1_ = std::move(d_n_);
  d_n_ = d_np1;
  u_nm1_ = u_n_;
  u_n_ = u_np1;
  x_n_ = x_np1;
  ++n_;
  s.t = t1;
  s.q.assign(x_n_.data(), x_n_.data() + m);
  s.qdot.assign(x_n_.data() + m, x_n_.data() + 2 * m);
  s.min_volume_ratio = min_ratio;
  history_.push_back(s);
}

std::vector<double> AeroelasticMarch::conserved() const { return system_->conserved(y_.data()); }

mesh::StructuredBlock AeroelasticMarch::currentMesh() const { return springs_.displaced(d_n_); }

void AeroelasticMarch::writeCheckpoint(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(tmp + ": cannot write checkpoint");
    f.write(kMagic, sizeof(kMagic));
    put<std::int64_t>(f, n_);
    put<double>(f, o_.dt);
    putVector(f, y_);
    putNodes(f, d_n_);
    putNodes(f, d_nm1_);
    putEigen(f, x_n_);
    putEigen(f, u_n_);
    putEigen(f, u_nm1_);
    const auto ps = system_->preconditionerState();
    put<std::uint8_t>(f, ps.have_jacobian ? 1 : 0);
    putVector(f, ps.jacobian_values);
    putVector(f, ps.volume);
    putVector(f, ps.state);
    put<std::uint64_t>(f, history_.size());
    for (const auto& s : history_) {
      putVector(f, {s.t, s.cl, s.cm, s.min_volume_ratio});
      putVector(f, s.q);
      putVector(f, s.qdot);
      putVector(f, s.load);
    }
    if (!f) throw std::runtime_error(tmp + ": writing the checkpoint failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot replace the checkpoint");
}

void AeroelasticMarch::readCheckpoint(const std::string& path) {
  Reader r{std::ifstream(path, std::ios::binary), path};
  if (!r.f) throw std::runtime_error(path + ": cannot open checkpoint");
  char magic[sizeof(kMagic)];
  r.f.read(magic, sizeof(magic));
  if (!r.f || std::string(magic) != kMagic) throw std::runtime_error(path + ": not an aeromol checkpoint");
  const auto n = r.get<std::int64_t>();
  const double dt = r.get<double>();
  if (dt != o_.dt) throw std::runtime_error(fmt::format("{}: checkpoint was written with dt = {}, the case has {}", path, dt, o_.dt));
  const std::size_t m = modes_.size(), nodes = reference_.nodeCount();
  auto y = r.vec(y_.size(), "flow state");
  auto dn = r.nodes(nodes, "mesh displacements");
  auto dnm1 = r.nodes(nodes, "previous mesh displacements");
  auto x = r.eig(2 * m, "structural state");
  auto un = r.eig(m, "loads");
  auto unm1 = r.eig(m, "previous loads");
  coupling::AleFlowSystem<2>::PreconditionerState ps;
  ps.have_jacobian = r.get<std::uint8_t>() != 0;
  ps.jacobian_values = r.vec(SIZE_MAX, "Jacobian");
  ps.volume = r.vec(SIZE_MAX, "Jacobian volumes");
  ps.state = r.vec(SIZE_MAX, "Jacobian state");
  const auto count = r.get<std::uint64_t>();
  std::vector<AeroelasticSample> hist;
  for (std::uint64_t k = 0; k < count; ++k) {
    AeroelasticSample s;
    const auto a = r.vec(4, "history");
    s.t = a[0];
    s.cl = a[1];
    s.cm = a[2];
    s.min_volume_ratio = a[3];
    s.q = r.vec(m, "history q");
    s.qdot = r.vec(m, "history qdot");
    s.load = r.vec(m, "history load");
    hist.push_back(std::move(s));
  }
  system_->restorePreconditionerState(ps);
  n_ = n;
  y_ = std::move(y);
  d_n_ = std::move(dn);
  d_nm1_ = std::move(dnm1);
  x_n_ = x;
  u_n_ = un;
  u_nm1_ = unm1;
  history_ = std::move(hist);
  system_->motionChanged();
  makeIntegrator();
}

}  // namespace aeromol::analysis
