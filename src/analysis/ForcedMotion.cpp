#include "analysis/ForcedMotion.hpp"

#include "analysis/Spectral.hpp"

#include <algorithm>
#include "coupling/AleFlowSystem.hpp"
#include "flow/Surface.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace aeromol::analysis {

const char* toString(RigidMode m) { return rigidModeNames().name(m); }
const char* toString(MeshMovement m) { return meshMovementNames().name(m); }

namespace {
constexpr double kPivotX = 0.25;

mesh::Vec3 unitDisplacement(const mesh::Vec3& x, RigidMode mode) {
  if (mode == RigidMode::Plunge) return {0.0, 1.0, 0.0};
  // Unit rotation about the quarter chord, nose up: clockwise in the x (downstream) - y (up) plane.
  return {x[1] - 0.0, -(x[0] - kPivotX), 0.0};
}
}  // namespace

std::vector<mesh::Vec3> modeShape(const mesh::StructuredBlock& block, const flow::BoundaryLayout& layout,
                                  RigidMode mode, MeshMovement movement, const motion::SpringOptions& springs) {
  std::vector<mesh::Vec3> d(block.nodeCount(), {0, 0, 0});
  if (movement == MeshMovement::Rigid) {
    for (std::size_t n = 0; n < d.size(); ++n) d[n] = unitDisplacement(block.nodes()[n], mode);
    return d;
  }
  const auto sm = motion::SpringMesh::forCMesh(block, layout.te_lower_node, springs);
  for (std::size_t n = 0; n < d.size(); ++n)
    if (sm.roles()[n] == motion::NodeRole::Prescribed) d[n] = unitDisplacement(block.nodes()[n], mode);
  // The equilibrium is linear in the wall displacement for a fixed (reference) stiffness.
  return sm.solveEquilibrium(d, std::vector<mesh::Vec3>(d.size(), {0, 0, 0}));
}

namespace {
// The step callbacks' view of a forced run at step n, time t.
template <int Dim>
StepView forcedView(long n, long last, double t, const coupling::AleFlowSystem<Dim>& system,
                    const std::vector<double>& y, const time::Integrator& integrator) {
  StepView v;
  v.solver_iterations = [&integrator] {
    const auto st = integrator.statistics();
    return std::make_pair(st.nonlinear_iterations, st.linear_iterations);
  };
  v.step = n;
  v.last_step = last;
  v.t = t;
  v.mesh = [&system, t] { return system.meshAt(t); };
  v.conserved = [&system, &y] { return system.conserved(y.data()); };
  return v;
}
}  // namespace

template <int Dim>
HarmonicResult runHarmonic(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                           const mesh::StructuredBlock& block, const std::vector<mesh::Vec3>& shape, RigidMode mode,
                           const std::vector<double>& steady_state, const HarmonicOptions& o) {
  if (o.reduced_frequency <= 0.0) throw std::invalid_argument("runHarmonic: reduced frequency must be > 0");
  const auto t_start = std::chrono::steady_clock::now();
  const flow::FreeStream& fs = residual.freeStream();
  const double omega = 2.0 * o.reduced_frequency * fs.mach;  // k = omega c / (2 U), c = 1, U = M
  const double dt = harmonicStep(o.reduced_frequency, fs.mach, o.steps_per_cycle);
  const double A = o.amplitude;
  motion::ShapeMotion motion(block, shape, [A, omega](double t) {
    return std::pair{A * std::sin(omega * t), A * omega * std::cos(omega * t)};
  });
  coupling::AleFlowSystem<Dim> system(residual, first_order, motion, o.preconditioner);
  system.setExactJacobianProducts(o.exact_jacobian_products);
  auto y = system.initialState(0.0, steady_state);
  time::IntegratorOptions io = o.integrator;
  io.dt = dt;
  if (!io.fixed_step && io.max_step == 0.0) io.max_step = dt;
  auto integrator = time::makeIntegrator(system, 0.0, y.data(), io);

  HarmonicResult r;
  r.reduced_frequency = o.reduced_frequency;
  auto sample = [&](double t) {
    const auto& g = system.geometry(t);
    const auto U = system.conserved(y.data());
    const auto surface = flow::surfacePressure<Dim>(residual, g, U.data());
    const double a = A * std::sin(omega * t);
    const auto f =
        flow::integrateForces(surface, fs, kPivotX, mode == RigidMode::Plunge ? a : 0.0, o.force_reference_area);
    r.history.push_back({t, a, f.cl, f.cd, f.cm});
  };
  sample(0.0);
  const long last = static_cast<long>(o.max_cycles) * o.steps_per_cycle;
  if (o.callbacks) o.callbacks->initialize(forcedView<Dim>(0, last, 0.0, system, y, *integrator));
  const std::complex<double> a_hat(0.0, -A);  // first harmonic of A sin(omega t)
  for (int cycle = 1; cycle <= o.max_cycles; ++cycle) {
    for (int n = 1; n <= o.steps_per_cycle; ++n) {
      const double t = ((cycle - 1) * o.steps_per_cycle + n) * dt;
      integrator->advance(t, y.data());
      sample(t);
      if (o.callbacks) {
        o.callbacks->afterStep(forcedView<Dim>((cycle - 1) * o.steps_per_cycle + n, last, t, system, y, *integrator));
        if (o.callbacks->stopRequested()) throw StopRequested();
      }
    }
    std::vector<double> cl(o.steps_per_cycle + 1), cm(o.steps_per_cycle + 1);
    const std::size_t first = r.history.size() - o.steps_per_cycle - 1;
    for (int n = 0; n <= o.steps_per_cycle; ++n) {
      cl[n] = r.history[first + n].cl;
      cm[n] = r.history[first + n].cm;
    }
    const double t0 = r.history[first].t;
    const auto lift = firstHarmonic(cl, t0, dt, omega) / a_hat;
    const auto moment = firstHarmonic(cm, t0, dt, omega) / a_hat;
    if (!r.per_cycle.empty()) {
      const auto& [pl, pm] = r.per_cycle.back();
      r.last_change = std::max(std::abs(lift - pl) / std::abs(lift), std::abs(moment - pm) / std::abs(moment));
    }
    r.per_cycle.push_back({lift, moment});
    r.lift = lift;
    r.moment = moment;
    r.cycles = cycle;
    if (cycle > 1 && r.last_change < o.tolerance) {
      r.converged = true;
      break;
    }
  }
  if (o.callbacks)
    o.callbacks->finalize(forcedView<Dim>(long(r.history.size()) - 1, last, r.history.back().t, system, y, *integrator));
  r.statistics = integrator->statistics();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return r;
}

template <int Dim>
PulseResult runPulse(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                     const mesh::StructuredBlock& block, const std::vector<mesh::Vec3>& shape, RigidMode mode,
                     const std::vector<double>& steady_state, const PulseOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const flow::FreeStream& fs = residual.freeStream();
  const GaussianPulse pulse{o.amplitude, 4.0 * o.width, o.width};
  motion::ShapeMotion motion(block, shape, [pulse](double t) { return std::pair{pulse.value(t), pulse.rate(t)}; });
  coupling::AleFlowSystem<Dim> system(residual, first_order, motion, o.preconditioner);
  system.setExactJacobianProducts(o.exact_jacobian_products);
  auto y = system.initialState(0.0, steady_state);
  time::IntegratorOptions io = o.integrator;
  io.dt = o.dt;
  if (!io.fixed_step && io.max_step == 0.0) io.max_step = o.dt;
  auto integrator = time::makeIntegrator(system, 0.0, y.data(), io);
  PulseResult r;
  auto sample = [&](double t) {
    const auto& g = system.geometry(t);
    const auto U = system.conserved(y.data());
    const auto surface = flow::surfacePressure<Dim>(residual, g, U.data());
    const double a = pulse.value(t);
    const auto f =
        flow::integrateForces(surface, fs, kPivotX, mode == RigidMode::Plunge ? a : 0.0, o.force_reference_area);
    r.history.push_back({t, a, f.cl, f.cd, f.cm});
  };
  sample(0.0);
  const int steps = static_cast<int>(std::ceil(o.duration / o.dt - 1e-9));
  if (o.callbacks) o.callbacks->initialize(forcedView<Dim>(0, steps, 0.0, system, y, *integrator));
  for (int n = 1; n <= steps; ++n) {
    integrator->advance(n * o.dt, y.data());
    sample(n * o.dt);
    if (o.callbacks) {
      o.callbacks->afterStep(forcedView<Dim>(n, steps, n * o.dt, system, y, *integrator));
      if (o.callbacks->stopRequested()) throw StopRequested();
    }
  }
  if (o.callbacks) o.callbacks->finalize(forcedView<Dim>(steps, steps, steps * o.dt, system, y, *integrator));
  std::vector<double> a(r.history.size()), cl(a.size()), cm(a.size());
  double peak = 0.0;
  for (std::size_t n = 0; n < a.size(); ++n) {
    a[n] = r.history[n].a;
    cl[n] = r.history[n].cl - r.history[0].cl;
    cm[n] = r.history[n].cm - r.history[0].cm;
    peak = std::max({peak, std::fabs(cl[n]), std::fabs(cm[n])});
  }
  r.final_force_ratio = peak > 0.0 ? std::max(std::fabs(cl.back()), std::fabs(cm.back())) / peak : 0.0;
  const auto tl = transferFunction(a, cl, o.dt), tm = transferFunction(a, cm, o.dt);
  for (std::size_t k = 0; k < tl.omega.size(); ++k) {
    r.k.push_back(tl.omega[k] / (2.0 * fs.mach));
    r.lift.push_back(tl.value[k]);
    r.moment.push_back(tm.value[k]);
    r.input_magnitude.push_back(tl.input_magnitude[k]);
  }
  r.statistics = integrator->statistics();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return r;
}

#define AEROMOL_INSTANTIATE(D)                                                                                    \
  template HarmonicResult runHarmonic<D>(const flow::EulerResidual<D>&, const flow::EulerResidual<D>&,            \
                                         const mesh::StructuredBlock&, const std::vector<mesh::Vec3>&, RigidMode, \
                                         const std::vector<double>&, const HarmonicOptions&);                     \
  template PulseResult runPulse<D>(const flow::EulerResidual<D>&, const flow::EulerResidual<D>&,                  \
                                   const mesh::StructuredBlock&, const std::vector<mesh::Vec3>&, RigidMode,       \
                                   const std::vector<double>&, const PulseOptions&);
AEROMOL_INSTANTIATE(2)
AEROMOL_INSTANTIATE(3)
#undef AEROMOL_INSTANTIATE

std::pair<std::complex<double>, std::complex<double>> PulseResult::at(double k, double mach) const {
  const double omega = 2.0 * k * mach;
  std::complex<double> A(0, 0), L(0, 0), M(0, 0);
  for (const auto& s : history) {
    const std::complex<double> e(std::cos(omega * s.t), -std::sin(omega * s.t));
    A += s.a * e;
    L += (s.cl - history.front().cl) * e;
    M += (s.cm - history.front().cm) * e;
  }
  return {L / A, M / A};
}

}  // namespace aeromol::analysis
