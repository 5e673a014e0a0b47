#include "coupling/AeroelasticScheme.hpp"

#include "coupling/MonolithicScheme.hpp"
#include "coupling/PartitionedScheme.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aeromol::coupling {

const std::vector<std::pair<CouplingSchemeKind, const char*>>& couplingSchemeNames() {
  static const std::vector<std::pair<CouplingSchemeKind, const char*>> names{
      {CouplingSchemeKind::Staggered, "staggered"},
      {CouplingSchemeKind::Stm, "stm"},
      {CouplingSchemeKind::Subiterated, "subiterated"},
      {CouplingSchemeKind::MonolithicImex, "monolithic-imex"},
      {CouplingSchemeKind::MonolithicImplicit, "monolithic-implicit"}};
  return names;
}

const char* toString(CouplingSchemeKind s) {
  for (const auto& [k, n] : couplingSchemeNames())
    if (k == s) return n;
  return "?";
}

CouplingSchemeKind couplingSchemeFromString(const std::string& s) {
  std::string all;
  for (const auto& [k, n] : couplingSchemeNames()) {
    if (s == n) return k;
    all += (all.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument("unknown coupling scheme '" + s + "' (expected one of " + all + ")");
}

bool isMonolithic(CouplingSchemeKind s) {
  return s == CouplingSchemeKind::MonolithicImex || s == CouplingSchemeKind::MonolithicImplicit;
}

const char* defaultFlowTable(CouplingSchemeKind s) { return isMonolithic(s) ? "" : "ARKODE_TRBDF2_3_3_2"; }

template <int Dim>
AeroelasticScheme<Dim>::AeroelasticScheme(AeroelasticProblem<Dim> problem, const MarchOptions& march)
    : problem_(std::move(problem)), march_(march) {
  if (!(march_.dt > 0)) throw std::invalid_argument("aeroelastic: dt must be > 0");
  const std::size_t m = problem_.modeCount();
  if (problem_.face_shapes.modeCount() != m || problem_.initial_state.size() != static_cast<Eigen::Index>(2 * m))
    throw std::invalid_argument("aeroelastic: mode shapes, face shapes and initial state disagree on the mode count");
  if (problem_.initial_state.head(static_cast<Eigen::Index>(m)).norm() != 0.0)
    throw std::invalid_argument(
        "aeroelastic: nonzero initial displacements need a matching start mesh (not supported; "
        "start from q = 0 with an initial velocity)");
  reference_volume_ = mesh::computeMetrics(problem_.springs.reference()).volume;
  x_n_ = problem_.initial_state;
}

template <int Dim> AeroelasticScheme<Dim>::~AeroelasticScheme() = default;

template <int Dim> void AeroelasticScheme<Dim>::start(const std::vector<double>& u0, AeroelasticSample s) {
  const std::size_t m = problem_.modeCount();
  u_n_ = Eigen::Map<const Eigen::VectorXd>(u0.data(), static_cast<Eigen::Index>(m));
  u_nm1_ = u_n_;
  s.t = 0.0;
  s.q.assign(x_n_.data(), x_n_.data() + m);
  s.qdot.assign(x_n_.data() + m, x_n_.data() + 2 * m);
  history_.push_back(s);
  makeIntegrator(odeSystem());
}

template <int Dim> void AeroelasticScheme<Dim>::makeIntegrator(time::OdeSystem& system) {
  time::IntegratorOptions io = march_.integrator;
  io.dt = march_.dt;
  if (!io.fixed_step && io.max_step == 0.0) io.max_step = march_.dt;
  if (io.linear_solver == time::LinearSolverKind::KluDirect && io.jacobian_eval_frequency == 0)
    io.jacobian_eval_frequency = march_.jacobian_refresh_steps;
  if (integrator_) stats_before_ += integrator_->statistics();
  integrator_ = time::makeIntegrator(system, time(), y_.data(), io);
  if (!restored_extrapolation_.times.empty()) integrator_->setExtrapolationHistory(std::move(restored_extrapolation_));
  restored_extrapolation_ = {};
}

template <int Dim> time::IntegratorStatistics AeroelasticScheme<Dim>::statistics() const {
  auto s = stats_before_;
  s += integrator_->statistics();
  return s;
}

template <int Dim> void AeroelasticScheme<Dim>::record(AeroelasticSample& s, double min_ratio) {
  const std::size_t m = problem_.modeCount();
  ++n_;
  s.t = n_ * march_.dt;
  s.q.assign(x_n_.data(), x_n_.data() + m);
  s.qdot.assign(x_n_.data() + m, x_n_.data() + 2 * m);
  s.min_volume_ratio = min_ratio;
  history_.push_back(s);
}

template <int Dim> double AeroelasticScheme<Dim>::minVolumeRatio(const mesh::BlockMetrics& g) const {
  double r = 1e300;
  for (std::size_t c = 0; c < g.volume.size(); ++c) r = std::min(r, g.volume[c] / reference_volume_[c]);
  return r;
}

template <int Dim> double AeroelasticScheme<Dim>::excitation(std::size_t mode, double t) const {
  return mode < problem_.excitation_amplitude.size()
             ? excitationPulse(problem_.excitation_amplitude[mode], problem_.excitation_width, t)
             : 0.0;
}

template <int Dim> void AeroelasticScheme<Dim>::writeState(io::CheckpointWriter& w) const {
  const std::size_t m = problem_.modeCount();
  w.integer("step", n_);
  w.real("dt", march_.dt);
  w.reals("flow_state", y_);
  w.reals("structure_state", x_n_.data(), static_cast<std::size_t>(x_n_.size()));
  w.reals("loads", u_n_.data(), static_cast<std::size_t>(u_n_.size()));
  w.reals("previous_loads", u_nm1_.data(), static_cast<std::size_t>(u_nm1_.size()));
  const auto ps = preconditionerState();
  w.integer("jacobian_present", ps.have_jacobian ? 1 : 0);
  w.reals("jacobian_values", ps.jacobian_values);
  w.reals("jacobian_volumes", ps.volume);
  w.reals("jacobian_state", ps.state);
  std::vector<double> scalars, q, qdot, load;
  for (const auto& s : history_) {
    scalars.insert(scalars.end(), {s.t, s.cl, s.cm, s.min_volume_ratio});
    q.insert(q.end(), s.q.begin(), s.q.end());
    qdot.insert(qdot.end(), s.qdot.begin(), s.qdot.end());
    load.insert(load.end(), s.load.begin(), s.load.end());
  }
  w.integer("modes", static_cast<std::int64_t>(m));
  w.integer("history_samples", static_cast<std::int64_t>(history_.size()));
  w.reals("history_scalars", scalars);
  w.reals("history_q", q);
  w.reals("history_qdot", qdot);
  w.reals("history_load", load);
  // Only with time.stage_extrapolation: the step-boundary states its first Newton iterates use.
  const auto eh = integrator_->extrapolationHistory();
  if (!eh.times.empty()) {
    std::vector<double> states;
    for (const auto& v : eh.states) states.insert(states.end(), v.begin(), v.end());
    w.reals("extrapolation_times", eh.times);
    w.reals("extrapolation_states", states);
  }
}

template <int Dim> void AeroelasticScheme<Dim>::readState(const io::CheckpointReader& r) {
  const std::size_t m = problem_.modeCount();
  const double dt = r.real("dt");
  if (dt != march_.dt)
    throw std::runtime_error(
        fmt::format("{}: checkpoint was written with dt = {}, the case has {}", r.path(), dt, march_.dt));
  if (r.integer("modes") != static_cast<std::int64_t>(m))
    throw std::runtime_error(fmt::format("{}: checkpoint has {} modes, this case {}", r.path(), r.integer("modes"), m));
  const auto n = r.integer("step");
  const auto samples = r.integer("history_samples");
  // The history's length comes from its section (bounded by the file), not from a count field.
  const auto scalars = r.reals("history_scalars");
  if (n < 0 || samples != n + 1 || scalars.size() != 4 * static_cast<std::size_t>(samples))
    throw std::runtime_error(fmt::format("{}: checkpoint step {} and history of {} samples ({} values) disagree",
                                         r.path(), n, samples, scalars.size()));
  auto y = r.reals("flow_state", y_.size());
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i]))
      throw std::runtime_error(fmt::format("{}: checkpoint flow state has a non-finite value (entry {})", r.path(), i));
  const auto x = r.reals("structure_state", 2 * m), un = r.reals("loads", m), unm1 = r.reals("previous_loads", m);
  typename FlowPreconditioner<Dim>::State ps;
  ps.have_jacobian = r.integer("jacobian_present") != 0;
  ps.jacobian_values = r.reals("jacobian_values");
  ps.volume = r.reals("jacobian_volumes");
  ps.state = r.reals("jacobian_state");
  const auto count = static_cast<std::size_t>(samples);
  const auto q = r.reals("history_q", m * count),
             qdot = r.reals("history_qdot", m * count), load = r.reals("history_load", m * count);
  std::vector<AeroelasticSample> hist(count);
  for (std::size_t k = 0; k < count; ++k) {
    auto& s = hist[k];
    s.t = scalars[4 * k];
    s.cl = scalars[4 * k + 1];
    s.cm = scalars[4 * k + 2];
    s.min_volume_ratio = scalars[4 * k + 3];
    s.q.assign(q.begin() + m * k, q.begin() + m * (k + 1));
    s.qdot.assign(qdot.begin() + m * k, qdot.begin() + m * (k + 1));
    s.load.assign(load.begin() + m * k, load.begin() + m * (k + 1));
  }
  restorePreconditioner(ps);
  n_ = n;
  y_ = std::move(y);
  x_n_ = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  u_n_ = Eigen::Map<const Eigen::VectorXd>(un.data(), static_cast<Eigen::Index>(un.size()));
  u_nm1_ = Eigen::Map<const Eigen::VectorXd>(unm1.data(), static_cast<Eigen::Index>(unm1.size()));
  history_ = std::move(hist);
  // A checkpoint without them (written without the extrapolation, or before it existed) starts
  // the extrapolation afresh: the first steps then take the trivial predictor.
  restored_extrapolation_ = {};
  if (r.has("extrapolation_times")) {
    auto times = r.reals("extrapolation_times");
    if (times.size() > 3)
      throw std::runtime_error(
          fmt::format("{}: checkpoint has {} extrapolation states (at most 3)", r.path(), times.size()));
    const auto flat = r.reals("extrapolation_states", times.size() * y_.size());
    for (std::size_t k = 0; k < times.size(); ++k)
      restored_extrapolation_.states.emplace_back(flat.begin() + k * y_.size(), flat.begin() + (k + 1) * y_.size());
    restored_extrapolation_.times = std::move(times);
  }
}

template <int Dim>
std::unique_ptr<AeroelasticScheme<Dim>> makeAeroelasticScheme(CouplingSchemeKind kind, AeroelasticProblem<Dim> problem,
                                                              const std::vector<double>& steady_state,
                                                              const MarchOptions& march,
                                                              const PartitionedOptions& partitioned,
                                                              const SubiterationOptions& subiteration,
                                                              const MonolithicOptions& monolithic) {
  if (!isMonolithic(kind) &&
      (monolithic.coupled_preconditioner || march.integrator.linear_solver == time::LinearSolverKind::KluDirect))
    throw std::invalid_argument(
        "the coupled KLU preconditioner and the KLU direct solver need a monolithic "
        "coupling scheme (the partitioned flow system assembles no coupled Jacobian)");
  if (kind == CouplingSchemeKind::Subiterated && march.integrator.kind == time::IntegratorKind::CvodeBdf)
    throw std::invalid_argument(
        "coupling.scheme = subiterated repeats each flow step and needs a one-step "
        "(ARKODE) integrator, not cvode-bdf");
  switch (kind) {
    case CouplingSchemeKind::Staggered:
      return std::make_unique<StaggeredScheme<Dim>>(std::move(problem), steady_state, march, partitioned);
    case CouplingSchemeKind::Stm:
      return std::make_unique<StmScheme<Dim>>(std::move(problem), steady_state, march, partitioned);
    case CouplingSchemeKind::Subiterated:
      return std::make_unique<SubiteratedScheme<Dim>>(std::move(problem), steady_state, march, partitioned,
                                                      subiteration);
    case CouplingSchemeKind::MonolithicImex:
    case CouplingSchemeKind::MonolithicImplicit: {
      MonolithicOptions mo = monolithic;
      mo.split = kind == CouplingSchemeKind::MonolithicImex ? MonolithicSplit::StructureExplicit
                                                            : MonolithicSplit::FullyImplicit;
      return std::make_unique<MonolithicScheme<Dim>>(std::move(problem), steady_state, march, mo);
    }
  }
  throw std::invalid_argument("unknown coupling scheme");
}

#define AEROMOL_INSTANTIATE(D)                                                                    \
  template class AeroelasticScheme<D>;                                                            \
  template std::unique_ptr<AeroelasticScheme<D>> makeAeroelasticScheme<D>(                        \
      CouplingSchemeKind, AeroelasticProblem<D>, const std::vector<double>&, const MarchOptions&, \
      const PartitionedOptions&, const SubiterationOptions&, const MonolithicOptions&);
AEROMOL_INSTANTIATE(2)
AEROMOL_INSTANTIATE(3)
#undef AEROMOL_INSTANTIATE

}  // namespace aeromol::coupling
