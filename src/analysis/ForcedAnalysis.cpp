#include "analysis/ForcedAnalysis.hpp"

#include "analysis/Discretization.hpp"
#include "analysis/ForcedMotion.hpp"
#include "analysis/SteadySolver.hpp"
#include "analysis/StepCallbacks.hpp"
#include "flow/Surface.hpp"
#include "io/Output.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <tuple>

namespace aeromol::analysis {
namespace {

// VTK snapshots every output.snapshot_every steps into dir, listed in dir/flow.pvd.
template <int Dim>
std::unique_ptr<StepCallbacks> snapshots(const io::Case& c, const std::string& dir, const flow::FreeStream& fs,
                                         const std::atomic<int>* stop) {
  auto callbacks = std::make_unique<StepCallbacks>();
  callbacks->add(std::make_unique<StopFlagCallback>(stop));
  callbacks->add(std::make_unique<SnapshotCallback>(
      dir, c.integer("output.snapshot_every"), 0.0,
      [fs](const std::vector<double>& U) { return flowFields<Dim>(U, fs, U.size() / (Dim + 2)); }));
  return callbacks;
}

struct Forces {
  double cl, cm;
};

// Steady forces on the mesh displaced statically by a * shape (k = 0 limit of the harmonic GAFs).
template <int Dim>
Forces displacedSteady(const MeshSetup& m, const std::vector<mesh::Vec3>& shape, double a, RigidMode mode,
                       const flow::FreeStream& fs, const flow::SpatialScheme& scheme, const SteadyOptions& opt,
                       const std::vector<double>& start) {
  mesh::StructuredBlock b = m.block;
  for (std::size_t n = 0; n < shape.size(); ++n)
    for (int q = 0; q < 3; ++q) b.nodes()[n][q] += a * shape[n][q];
  const auto g = mesh::computeMetrics(b);
  mesh::requirePositiveVolumes(g, fmt::format("statically displaced mesh ({} {:.4g})", toString(mode), a));
  flow::EulerResidual<Dim> r2(g, m.layout, fs, scheme),
      r1(g, m.layout, fs, FlowDiscretization<Dim>::firstOrder(scheme));
  const auto res = solveSteady<Dim>(r2, r1, g, start, opt);
  if (!res.converged) throw std::runtime_error("steady solution on the displaced mesh: " + res.failure);
  const auto f = flow::integrateForces(flow::surfacePressure<Dim>(r2, g, res.state.data()), fs, 0.25,
                                       mode == RigidMode::Plunge ? a : 0.0, forceReferenceArea(m));
  return {f.cl, f.cm};
}

}  // namespace

template <int Dim>
RunOutcome runForcedAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                             bool verbose, const RunControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  io::ensureDirectory(out_dir);
  const MeshSetup& m = disc.mesh;
  const flow::FreeStream& fs = disc.free_stream;
  const flow::SpatialScheme& scheme = disc.scheme;
  const auto& r2 = disc.residual;
  const auto& r1 = disc.first_order;
  if (analysisTypeFromCase(c) == AnalysisType::Pulse) {
    requireStableExplicitStep(c, disc, c.real("time.pulse_dt"), "time.pulse_dt");
  } else {
    // The harmonic runs' smallest step is at the highest reduced frequency.
    const auto ks = c.reals("motion.reduced_frequencies");
    const double k_max = ks.empty() ? 0.0 : *std::max_element(ks.begin(), ks.end());
    if (k_max > 0.0)
      requireStableExplicitStep(c, disc,
                                harmonicStep(k_max, fs.mach, static_cast<int>(c.integer("time.steps_per_cycle"))),
                                "the step of time.steps_per_cycle at the largest motion.reduced_frequencies");
  }
  SteadyOptions sopt = steadyOptionsFromCase(c);
  sopt.stop = control.stop;
  if (verbose) fmt::print("mesh: {} ({} cells); steady start ...\n", m.origin, m.metrics.cellCount());
  const auto steady = solveSteady<Dim>(r2, r1, m.metrics, r2.freeStreamState(), sopt);
  if (!steady.converged) {
    return {steady.stopped ? 130 : 2, fmt::format("{}: steady start: {}", c.source(), steady.failure)};
  }
  for (const auto& r : steady.restarts) fmt::print(stderr, "aeromol: steady start: {}\n", r);
  if (verbose) fmt::print("steady: {:.2f} orders in {:.2f} s\n", steady.drop_orders, steady.wall_seconds);
  // Displaced-mesh solutions restart from the steady state and are measured against its initial
  // residual. 6 orders below it suffice for the k = 0 derivative (forces then change by < 1e-6 of
  // the force differences at 0.1 degree), and on the statically deformed 159 x 49 mesh at M 0.8 the
  // Newton-Krylov solver stalls near 6.5-7.5 orders (open problem, see docs/gaf.md).
  SteadyOptions restart = sopt;
  restart.reference_residual = steady.history.front().residual;
  restart.residual_drop = std::min(sopt.residual_drop, 6.0);

  const ForcedModes which = forcedModeNames().parse(c.text("motion.mode"), "motion.mode");
  std::vector<RigidMode> modes;
  if (which != ForcedModes::Pitch) modes.push_back(RigidMode::Plunge);
  if (which != ForcedModes::Plunge) modes.push_back(RigidMode::Pitch);
  const MeshMovement movement = meshMovementNames().parse(c.text("motion.mesh"), "motion.mesh");
  motion::SpringOptions springs;
  springs.stiffness_power = c.real("motion.spring_power");
  const std::vector<double>& ks = c.reals("motion.reduced_frequencies");
  const bool pulse_mode = analysisTypeFromCase(c) == AnalysisType::Pulse;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  nlohmann::json gaf;
  gaf["k"] = ks;
  for (const char* n : {"A11", "A21", "A12", "A22"}) {
    gaf[std::string(n) + "_re"] = std::vector<double>(ks.size(), nan);
    gaf[std::string(n) + "_im"] = std::vector<double>(ks.size(), nan);
  }
  nlohmann::json runs = nlohmann::json::array();
  io::CsvWriter table(out_dir + "/gaf.csv",
                      {"k", "mode", "A1j_re", "A1j_im", "A2j_re", "A2j_im", "cycles", "converged"});
  bool all_converged = true, stopped = false;
  for (RigidMode mode : modes) {
    if (stopped) break;
    const int j = mode == RigidMode::Plunge ? 1 : 2;
    const double amplitude = mode == RigidMode::Plunge ? c.real("motion.plunge_amplitude")
                                                       : c.real("motion.pitch_amplitude_deg") * M_PI / 180.0;
    const auto shape = modeShape(m.block, m.layout, mode, movement, springs);
    PulseResult pulse;
    for (std::size_t ik = 0; ik < ks.size() && !stopped; ++ik) {
      const double k = ks[ik];
      std::complex<double> lift, moment;
      nlohmann::json run{{"mode", toString(mode)}, {"k", k}};
      try {
        if (pulse_mode) {
          if (ik == 0) {
            PulseOptions po;
            po.amplitude = amplitude;
            po.width = c.real("motion.pulse_width");
            po.duration = c.real("time.pulse_duration");
            po.dt = c.real("time.pulse_dt");
            po.integrator = integratorOptionsFromCase(c);
            po.preconditioner = preconditionerFromCase(c);
            po.exact_jacobian_products = exactJacobianProductsFromCase(c);
            po.force_reference_area = forceReferenceArea(m);
            const auto callbacks = snapshots<Dim>(c, fmt::format("{}/snapshots_{}_pulse", out_dir, toString(mode)), fs, control.stop);
            po.callbacks = callbacks.get();
            pulse = runPulse<Dim>(r2, r1, m.block, shape, mode, steady.state, po);
            io::CsvWriter h(fmt::format("{}/history_{}_pulse.csv", out_dir, toString(mode)),
                            {"t", "displacement", "cl", "cd", "cm"});
            for (const auto& smp : pulse.history) h.row({smp.t, smp.a, smp.cl, smp.cd, smp.cm});
            h.close();
            io::CsvWriter sp(fmt::format("{}/transfer_{}.csv", out_dir, toString(mode)),
                             {"k", "A1j_re", "A1j_im", "A2j_re", "A2j_im", "input_magnitude"});
            for (std::size_t b = 0; b < pulse.k.size() && pulse.k[b] <= 1.5; ++b)
              sp.row({pulse.k[b], pulse.lift[b].real(), pulse.lift[b].imag(), pulse.moment[b].real(),
                      pulse.moment[b].imag(), pulse.input_magnitude[b]});
            sp.close();
          }
          std::tie(lift, moment) = pulse.at(k, fs.mach);
          run["method"] = "pulse transfer function";
          run["final_force_ratio"] = pulse.final_force_ratio;
          run["wall_seconds"] = pulse.wall_seconds;
          table.row({k, double(j), lift.real(), lift.imag(), moment.real(), moment.imag(), 0.0,
                     pulse.final_force_ratio < 0.01 ? 1.0 : 0.0});
          all_converged = all_converged && pulse.final_force_ratio < 0.01;
        } else if (k == 0.0) {
          const auto plus = displacedSteady<Dim>(m, shape, amplitude, mode, fs, scheme, restart, steady.state);
          const auto minus = displacedSteady<Dim>(m, shape, -amplitude, mode, fs, scheme, restart, steady.state);
          lift = (plus.cl - minus.cl) / (2.0 * amplitude);
          moment = (plus.cm - minus.cm) / (2.0 * amplitude);
          run["method"] = "steady central difference";
          table.row({k, double(j), lift.real(), lift.imag(), moment.real(), moment.imag(), 0.0, 1.0});
        } else {
          HarmonicOptions ho;
          ho.amplitude = amplitude;
          ho.reduced_frequency = k;
          ho.steps_per_cycle = static_cast<int>(c.integer("time.steps_per_cycle"));
          ho.max_cycles = static_cast<int>(c.integer("time.max_cycles"));
          ho.tolerance = c.real("time.cycle_tolerance");
          ho.integrator = integratorOptionsFromCase(c);
          ho.preconditioner = preconditionerFromCase(c);
          ho.exact_jacobian_products = exactJacobianProductsFromCase(c);
          ho.force_reference_area = forceReferenceArea(m);
          const auto callbacks = snapshots<Dim>(c, fmt::format("{}/snapshots_{}_k{}", out_dir, toString(mode), k), fs, control.stop);
          ho.callbacks = callbacks.get();
          const auto r = runHarmonic<Dim>(r2, r1, m.block, shape, mode, steady.state, ho);
          lift = r.lift;
          moment = r.moment;
          all_converged = all_converged && r.converged;
          io::CsvWriter h(fmt::format("{}/history_{}_k{}.csv", out_dir, toString(mode), k),
                          {"t", "displacement", "cl", "cd", "cm"});
          for (const auto& s : r.history) h.row({s.t, s.a, s.cl, s.cd, s.cm});
          h.close();
          run["method"] = "harmonic, first Fourier harmonic of the last cycle";
          run["cycles"] = r.cycles;
          run["converged"] = r.converged;
          run["last_cycle_change"] = r.last_change;
          run["wall_seconds"] = r.wall_seconds;
          run["statistics"] = {{"steps", r.statistics.steps},
                               {"nonlinear_iterations", r.statistics.nonlinear_iterations},
                               {"nonlinear_failures", r.statistics.nonlinear_failures},
                               {"linear_iterations", r.statistics.linear_iterations},
                               {"preconditioner_setups", r.statistics.preconditioner_setups},
                               {"jacobian_times", r.statistics.jacobian_times},
                               {"error_test_failures", r.statistics.error_test_failures},
                               {"rhs_evaluations", r.statistics.rhs_explicit + r.statistics.rhs_implicit},
                               {"halved_steps", r.statistics.halved_steps},
                               {"substeps", r.statistics.substeps}};
          table.row({k, double(j), lift.real(), lift.imag(), moment.real(), moment.imag(), double(r.cycles),
                     r.converged ? 1.0 : 0.0});
        }
      } catch (const StopRequested& e) {
        // A signal: the runs so far are written, the others are not started.
        stopped = true;
        run["failure"] = e.what();
        lift = moment = std::complex<double>(nan, nan);
      } catch (const std::exception& e) {
        // One failed run (e.g. a SUNDIALS convergence failure) is reported; the others go on.
        run["failure"] = e.what();
        all_converged = false;
        lift = moment = std::complex<double>(nan, nan);
        if (verbose) fmt::print(stderr, "{} k = {}: {}\n", toString(mode), k, e.what());
      }
      gaf[fmt::format("A1{}_re", j)][ik] = lift.real();
      gaf[fmt::format("A1{}_im", j)][ik] = lift.imag();
      gaf[fmt::format("A2{}_re", j)][ik] = moment.real();
      gaf[fmt::format("A2{}_im", j)][ik] = moment.imag();
      run["A1j"] = {lift.real(), lift.imag()};
      run["A2j"] = {moment.real(), moment.imag()};
      runs.push_back(run);
      if (verbose)
        fmt::print("{} k = {:.4g}: A1{} = {:.5f} {:+.5f}i, A2{} = {:.5f} {:+.5f}i\n", toString(mode), k, j, lift.real(),
                   lift.imag(), j, moment.real(), moment.imag());
    }
  }
  table.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json s;
  s["analysis"] = pulse_mode ? "pulse" : "forced";
  s["gaf"] = gaf;
  s["runs"] = runs;
  s["mesh_motion"] = toString(movement);
  s["steady"] = {{"iterations", steady.history.back().iteration},
                 {"residual_drop_orders", steady.drop_orders},
                 {"restarts", steady.restarts}};
  s["wall_seconds"] = wall;
  s["mesh"] = m.toJson();
  s["case"] = c.toJson();
  if (stopped) s["stopped"] = "signal";
  io::writeJson(out_dir + "/summary.json", s);
  RunOutcome o;
  if (stopped) return {130, fmt::format("{}: stopped by a signal; the results so far are in {}", c.source(), out_dir)};
  o.exit_code = all_converged ? 0 : 2;
  o.message = all_converged
                  ? fmt::format("{}: {} results in {:.1f} s; results in {}", pulse_mode ? "pulse" : "forced",
                                runs.size(), wall, out_dir)
                  : fmt::format("{}: {}", c.source(),
                                pulse_mode ? "pulse: the forces had not decayed to 1 % of their peak by "
                                             "time.pulse_duration (see summary.json)"
                                           : "forced: some runs did not converge to time.cycle_tolerance within "
                                             "time.max_cycles (see summary.json)");
  return o;
}

template RunOutcome runForcedAnalysis<2>(const io::Case&, const FlowDiscretization<2>&, const std::string&, bool,
                                         const RunControl&);
template RunOutcome runForcedAnalysis<3>(const io::Case&, const FlowDiscretization<3>&, const std::string&, bool,
                                         const RunControl&);

}  // namespace aeromol::analysis
