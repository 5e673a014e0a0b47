#include "analysis/Aeroelastic.hpp"

#include "flow/Surface.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace aeromol::analysis {

const char* toString(CouplingScheme s) {
  switch (s) {
  case CouplingScheme::Staggered: return "staggered";
  case CouplingScheme::Stm: return "stm";
  case CouplingScheme::Subiterated: return "subiterated";
  case CouplingScheme::MonolithicImex: return "monolithic-imex";
  case CouplingScheme::MonolithicImplicit: return "monolithic-implicit";
  }
  return "?";
}

CouplingScheme couplingSchemeFromString(const std::string& s) {
  for (auto k : {CouplingScheme::Staggered, CouplingScheme::Stm, CouplingScheme::Subiterated,
                 CouplingScheme::MonolithicImex, CouplingScheme::MonolithicImplicit})
    if (s == toString(k)) return k;
  throw std::invalid_argument("unknown coupling scheme '" + s + "'");
}

bool isMonolithic(CouplingScheme s) {
  return s == CouplingScheme::MonolithicImex || s == CouplingScheme::MonolithicImplicit;
}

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
  if (o.static_mode_mesh)
    for (std::size_t i = 0; i < m; ++i) static_shape_.push_back(springs_.staticResponse(wall_shape_[i]));
  const auto g0 = mesh::computeMetrics(block);
  reference_volume_ = g0.volume;
  const auto surface0 = flow::surfacePressure<2>(residual, g0, steady_state.data());
  face_shape_.assign(m, {});
  for (std::size_t i = 0; i < m; ++i)
    for (const auto& p : surface0) face_shape_[i].push_back(sectionDisplacement(p.x, modes_[i], x_ea));

  d_n_ = d_nm1_ = motion::Displacements(block.nodeCount(), {0.0, 0.0, 0.0});
  x_n_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * m));
  for (std::size_t i = 0; i < m; ++i) {
    x_n_(static_cast<Eigen::Index>(i)) = o.initial_displacement[i];
    x_n_(static_cast<Eigen::Index>(m + i)) = o.initial_velocity[i] * secondsPerFlowTime();
  }
  if (x_n_.head(static_cast<Eigen::Index>(m)).norm() != 0.0)
    throw std::invalid_argument("aeroelastic: nonzero initial displacements need a matching start mesh (not supported; "
                                "start from q = 0 with an initial velocity)");
  if (isMonolithic(o.scheme)) {
    coupling::MonolithicOptions mo;
    mo.split = o.scheme == CouplingScheme::MonolithicImex ? coupling::MonolithicSplit::StructureExplicit
                                                          : coupling::MonolithicSplit::FullyImplicit;
    mo.mesh_relaxation = o.mesh_relaxation;
    mo.preconditioner = o.preconditioner;
    mo.coupled_preconditioner = o.coupled_preconditioner;
    mo.excitation_amplitude = o.excitation_amplitude;
    mo.excitation_width = o.excitation_width;
    mono_ = std::make_unique<coupling::MonolithicAeroelasticSystem<2>>(residual, first_order, springs_, wall_shape_,
                                                                        face_shape_, ss_, loadScale(), mo);
    y_ = mono_->initialState(steady_state, x_n_);
  } else {
    if (o.coupled_preconditioner || o.integrator.linear_solver == time::LinearSolverKind::KluDirect)
      throw std::invalid_argument("the coupled KLU preconditioner and the KLU direct solver need a monolithic "
                                  "coupling scheme (the partitioned flow system assembles no coupled Jacobian)");
    if (o.scheme == CouplingScheme::Subiterated && o.integrator.kind == time::IntegratorKind::CvodeBdf)
      throw std::invalid_argument("coupling.scheme = subiterated repeats each flow step and needs a one-step "
                                  "(ARKODE) integrator, not cvode-bdf");
    system_ = std::make_unique<coupling::AleFlowSystem<2>>(residual, first_order, motion_, o.preconditioner);
    system_->setExactJacobianProducts(o.exact_jacobian_products);
    motion_.set(0.0, block.nodes(), o.dt, block.nodes());
    y_ = system_->initialState(0.0, steady_state);
  }
  if (system_) {
    // The load at t = 0 is that of the flow on the wall moving with q'(0): the face pressure
    // depends on the grid velocity, which jumps from 0 to S q'(0) at t = 0+. Evaluated on the
    // steady mesh at rest, u^0 missed this piston term, an O(1) load error over the first step
    // that made the partitioned schemes first-order accurate (docs/aeroelastic.md).
    Eigen::VectorXd x_start = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * m));
    x_start.head(static_cast<Eigen::Index>(m)) = o.dt * x_n_.tail(static_cast<Eigen::Index>(m));
    double ratio = 1.0;
    motion_.set(0.0, block.nodes(), o.dt, springs_.displaced(meshFor(x_start, o.dt, ratio)).nodes());
    system_->motionChanged();
  }
  AeroelasticSample s;
  u_n_ = Eigen::Map<const Eigen::VectorXd>(loads(0.0, y_, s, &x_n_).data(), static_cast<Eigen::Index>(m));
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
  if (o_.scheme == CouplingScheme::MonolithicImex) io.kind = time::IntegratorKind::ArkodeImex;
  if (!io.fixed_step && io.max_step == 0.0) io.max_step = o_.dt;
  if (io.linear_solver == time::LinearSolverKind::KluDirect && io.jacobian_eval_frequency == 0)
    io.jacobian_eval_frequency = o_.jacobian_refresh_steps;
  if (integrator_) stats_before_ += integrator_->statistics();
  time::OdeSystem& sys = mono_ ? static_cast<time::OdeSystem&>(*mono_) : *system_;
  integrator_ = time::makeIntegrator(sys, time(), y_.data(), io);
}

time::IntegratorStatistics AeroelasticMarch::statistics() const {
  auto s = stats_before_;
  s += integrator_->statistics();
  return s;
}

double AeroelasticMarch::loadScale() const { return w_alpha_ * w_alpha_ * 2.0 * o_.qbar / M_PI; }

std::vector<double> AeroelasticMarch::loads(double t, const std::vector<double>& y, AeroelasticSample& s,
                                            const Eigen::VectorXd* x_struct) {
  if (mono_) {
    const auto l = mono_->loads(y.data());
    s.cl = l.cl;
    s.cm = l.cm;
    s.load = l.cq;
    std::vector<double> u(modes_.size());
    for (std::size_t i = 0; i < modes_.size(); ++i) u[i] = loadScale() * l.cq[i];
    return u;
  }
  const auto U = system_->conserved(y.data());
  mesh::BlockMetrics g_struct;
  if (o_.wall_velocity_from_structure && x_struct) {
    // The wall moves with the structure's own q'(t) at t, not with the step's mean grid speed.
    const std::size_t m = modes_.size();
    mesh::StructuredBlock b = system_->meshAt(t);
    std::vector<mesh::Vec3> xdot(b.nodeCount(), {0.0, 0.0, 0.0});
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t n = 0; n < xdot.size(); ++n)
        for (int q = 0; q < 3; ++q) xdot[n][q] += (*x_struct)(static_cast<Eigen::Index>(m + i)) * wall_shape_[i][n][q];
    g_struct = mesh::computeMetrics(b, &xdot);
  }
  const auto& g = o_.wall_velocity_from_structure && x_struct ? g_struct : system_->geometry(t);
  const auto surface = flow::surfacePressure<2>(residual_, g, U.data());
  const auto f = flow::integrateForces(surface, residual_.freeStream(), 0.25, 0.0);
  s.cl = f.cl;
  s.cm = f.cm;
  const double scale = loadScale();
  s.load = flow::modalForceCoefficients(surface, face_shape_);
  std::vector<double> u(modes_.size(), 0.0);
  for (std::size_t i = 0; i < modes_.size(); ++i) {
    u[i] = scale * s.load[i];
    if (i < o_.excitation_amplitude.size())
      u[i] += coupling::excitationPulse(o_.excitation_amplitude[i], o_.excitation_width, t);
  }
  return u;
}

motion::Displacements AeroelasticMarch::meshFor(const Eigen::VectorXd& x_hat, double t1, double& min_ratio) {
  const std::size_t m = modes_.size();
  motion::Displacements wall(reference_.nodeCount(), {0.0, 0.0, 0.0});
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t n = 0; n < wall.size(); ++n)
      for (int q = 0; q < 3; ++q) wall[n][q] += x_hat(static_cast<Eigen::Index>(i)) * wall_shape_[i][n][q];
  motion::Displacements d_np1;
  if (o_.static_mode_mesh) {
    // d = Σ S_j q_j with S_j the static spring response to mode j (reference stiffness), the mesh
    // of the monolithic system.
    d_np1.assign(reference_.nodeCount(), {0.0, 0.0, 0.0});
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t n = 0; n < d_np1.size(); ++n)
        for (int q = 0; q < 3; ++q) d_np1[n][q] += x_hat(static_cast<Eigen::Index>(i)) * static_shape_[i][n][q];
  } else {
    d_np1 = springs_.advance(d_n_, d_nm1_, wall);
  }
  const auto g1 = mesh::computeMetrics(springs_.displaced(d_np1));
  std::string qs;
  for (std::size_t i = 0; i < m; ++i) qs += fmt::format("{}q{} = {:.4g}", i ? ", " : "", i + 1, x_hat(static_cast<Eigen::Index>(i)));
  mesh::requirePositiveVolumes(g1, fmt::format("spring mesh at step {} (t = {:.6g}; {})", n_ + 1, t1, qs));
  min_ratio = 1e300;
  for (std::size_t c = 0; c < g1.volume.size(); ++c) min_ratio = std::min(min_ratio, g1.volume[c] / reference_volume_[c]);
  return d_np1;
}

std::vector<double> AeroelasticMarch::flowStep(double t0, double t1, const mesh::StructuredBlock& next, bool permit_reuse,
                                               const Eigen::VectorXd& x_hat) {
  if (o_.hermite_mesh_motion) {
    // Wall nodes move with the structure's velocities at both ends (q'^n corrected, q'^{n+1}
    // predicted); the other nodes with the step's mean speed.
    const std::size_t m = modes_.size();
    std::vector<mesh::Vec3> x0 = springs_.displaced(d_n_).nodes(), x1 = next.nodes(), v0(x0.size()), v1(x0.size());
    const auto& roles = springs_.roles();
    for (std::size_t n = 0; n < x0.size(); ++n)
      for (int q = 0; q < 3; ++q) {
        if (roles[n] == motion::NodeRole::Prescribed) {
          double a = 0.0, b = 0.0;
          for (std::size_t i = 0; i < m; ++i) {
            a += x_n_(static_cast<Eigen::Index>(m + i)) * wall_shape_[i][n][q];
            b += x_hat(static_cast<Eigen::Index>(m + i)) * wall_shape_[i][n][q];
          }
          v0[n][q] = a;
          v1[n][q] = b;
        } else {
          v0[n][q] = v1[n][q] = (x1[n][q] - x0[n][q]) / (t1 - t0);
        }
      }
    motion_.setHermite(t0, std::move(x0), std::move(v0), t1, std::move(x1), std::move(v1));
  } else {
    motion_.set(t0, springs_.displaced(d_n_).nodes(), t1, next.nodes());
  }
  system_->motionChanged();
  if (permit_reuse) system_->permitJacobianReuse();
  integrator_->rightHandSideChanged(t0, y_.data());
  std::vector<double> y = y_;
  integrator_->advance(t1, y.data());
  return y;
}

void AeroelasticMarch::record(AeroelasticSample& s, double min_ratio) {
  const std::size_t m = modes_.size();
  ++n_;
  s.t = n_ * o_.dt;
  s.q.assign(x_n_.data(), x_n_.data() + m);
  s.qdot.assign(x_n_.data() + m, x_n_.data() + 2 * m);
  s.min_volume_ratio = min_ratio;
  history_.push_back(s);
}

void AeroelasticMarch::stepMonolithic() {
  const std::size_t m = modes_.size();
  const double t0 = time(), t1 = (n_ + 1) * o_.dt;
  if (o_.jacobian_refresh_steps <= 0 || n_ % o_.jacobian_refresh_steps != 0) mono_->permitJacobianReuse();
  // A fresh start at every step boundary (a no-op for CVODE, which keeps its history) makes a
  // restart from a checkpoint reproduce the uninterrupted run bit for bit.
  integrator_->rightHandSideChanged(t0, y_.data());
  std::vector<double> y = y_;
  integrator_->advance(t1, y.data());
  const auto g1 = mono_->geometry(y.data());
  mesh::requirePositiveVolumes(g1, fmt::format("monolithic mesh at step {} (t = {:.6g})", n_ + 1, t1));
  double min_ratio = 1e300;
  for (std::size_t c = 0; c < g1.volume.size(); ++c) min_ratio = std::min(min_ratio, g1.volume[c] / reference_volume_[c]);
  AeroelasticSample s;
  const auto u = loads(t1, y, s);
  y_ = std::move(y);
  u_nm1_ = u_n_;
  u_n_ = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(m));
  x_n_ = Eigen::Map<const Eigen::VectorXd>(y_.data() + mono_->structureOffset(), static_cast<Eigen::Index>(2 * m));
  record(s, min_ratio);
}

void AeroelasticMarch::step() {
  if (mono_) {
    stepMonolithic();
    return;
  }
  const std::size_t m = modes_.size();
  const auto mi = static_cast<Eigen::Index>(m);
  const double t0 = time(), t1 = (n_ + 1) * o_.dt;
  const bool refresh = o_.jacobian_refresh_steps > 0 && n_ % o_.jacobian_refresh_steps == 0;
  Eigen::VectorXd x_hat = o_.scheme == CouplingScheme::Staggered ? stm_->step(x_n_, u_n_) : stm_->predict(x_n_, u_n_, u_nm1_);
  double min_ratio = 1.0;
  motion::Displacements d_np1 = meshFor(x_hat, t1, min_ratio);
  std::vector<double> y = flowStep(t0, t1, springs_.displaced(d_np1), !refresh, x_hat);
  AeroelasticSample s;
  auto u = loads(t1, y, s, &x_hat);
  Eigen::VectorXd u_np1 = Eigen::Map<const Eigen::VectorXd>(u.data(), mi);
  Eigen::VectorXd x_np1 = o_.scheme == CouplingScheme::Staggered ? x_hat : stm_->correct(x_n_, u_np1, u_n_);
  ++subiterations_;
  if (o_.scheme == CouplingScheme::Subiterated) {
    // Fixed point on the interface displacement q^{n+1}: H(q) = corrector q after a flow step on
    // the mesh of q. Residual r = H(q) - q.
    std::vector<Eigen::VectorXd> dr, dh;  // IQN-ILS: differences of residuals and of H against the latest
    Eigen::VectorXd q = x_hat.head(mi), r_prev, h_prev;
    double omega = 1.0;  // first relaxation (Aitken's start; IQN-ILS's first step): the map contracts strongly
    for (int k = 1;; ++k) {
      const Eigen::VectorXd h = x_np1.head(mi), r = h - q;
      if (r.norm() <= o_.coupling_tolerance * h.norm()) break;
      if (k >= o_.max_subiterations)
        throw std::runtime_error(fmt::format("subiterated coupling did not converge in {} subiterations at step {} "
                                             "(t = {:.6g}): |r| = {:.3e}", k, n_ + 1, t1, r.norm()));
      Eigen::VectorXd q_next;
      if (o_.acceleration == InterfaceAcceleration::IqnIls && k > 1) {
        dr.insert(dr.begin(), r - r_prev);
        dh.insert(dh.begin(), h - h_prev);
        const auto cols = static_cast<Eigen::Index>(std::min<std::size_t>(dr.size(), m));  // keep it well posed
        Eigen::MatrixXd V(mi, cols), W(mi, cols);
        for (Eigen::Index c = 0; c < cols; ++c) {
          V.col(c) = dr[static_cast<std::size_t>(c)];
          W.col(c) = dh[static_cast<std::size_t>(c)];
        }
        const Eigen::VectorXd alpha = V.colPivHouseholderQr().solve(-r);
        q_next = h + W * alpha;
      } else if (o_.acceleration == InterfaceAcceleration::Aitken && k > 1) {
        const Eigen::VectorXd d = r - r_prev;
        if (d.squaredNorm() > 0) omega = -omega * r_prev.dot(d) / d.squaredNorm();
        q_next = q + omega * r;
      } else {
        q_next = q + (o_.acceleration == InterfaceAcceleration::None ? 1.0 : omega) * r;
      }
      r_prev = r;
      h_prev = h;
      q = q_next;
      x_hat.head(mi) = q;
      d_np1 = meshFor(x_hat, t1, min_ratio);
      y = flowStep(t0, t1, springs_.displaced(d_np1), true, x_hat);
      u = loads(t1, y, s, &x_hat);
      u_np1 = Eigen::Map<const Eigen::VectorXd>(u.data(), mi);
      x_np1 = stm_->correct(x_n_, u_np1, u_n_);
      ++subiterations_;
    }
  }
  // Commit step n+1.
  y_ = std::move(y);
  d_nm1_ = std::move(d_n_);
  d_n_ = d_np1;
  u_nm1_ = u_n_;
  u_n_ = u_np1;
  x_n_ = x_np1;
  record(s, min_ratio);
}

std::vector<double> AeroelasticMarch::conserved() const {
  return mono_ ? mono_->conserved(y_.data()) : system_->conserved(y_.data());
}

mesh::StructuredBlock AeroelasticMarch::currentMesh() const {
  return mono_ ? mono_->mesh(y_.data()) : springs_.displaced(d_n_);
}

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
    const auto ps = mono_ ? mono_->preconditionerState() : system_->preconditionerState();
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
  if (mono_)
    mono_->restorePreconditionerState(ps);
  else
    system_->restorePreconditionerState(ps);
  n_ = n;
  y_ = std::move(y);
  d_n_ = std::move(dn);
  d_nm1_ = std::move(dnm1);
  x_n_ = x;
  u_n_ = un;
  u_nm1_ = unm1;
  history_ = std::move(hist);
  if (system_) system_->motionChanged();
  makeIntegrator();
}

}  // namespace aeromol::analysis
