#include "analysis/AeroelasticAnalysis.hpp"

#include "analysis/Aeroelastic.hpp"
#include "analysis/Setup.hpp"
#include "analysis/SteadySolver.hpp"
#include "io/Output.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace aeromol::analysis {

ModalFit identifyInOmegaAlphaUnits(const std::vector<double>& t, const std::vector<double>& q, double omega_alpha_flow,
                                   double fit_start, int modes) {
  std::vector<double> tau;
  for (double tk : t) tau.push_back(omega_alpha_flow * tk);
  return identifyModesFrom(tau, q, fit_start, modes);
}

nlohmann::json toJson(const ModalFit& f) {
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : f.modes)
    modes.push_back({{"sigma_over_omega_alpha", m.sigma}, {"omega_over_omega_alpha", m.omega}, {"amplitude", m.amplitude()},
                     {"a", m.a}, {"b", m.b}});
  return {{"a0", f.a0}, {"modes", modes}, {"relative_residual", f.relative_residual}, {"iterations", f.iterations},
          {"converged", f.converged}};
}

namespace {


std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long v = std::lround(s);
  return v >= 3600 ? fmt::format("{}h{:02}m", v / 3600, (v / 60) % 60) : fmt::format("{}m{:02}s", v / 60, v % 60);
}

void writeHistory(const std::string& path, const std::vector<AeroelasticSample>& h, double w_alpha) {
  const std::size_t m = h.front().q.size();
  std::vector<std::string> cols{"t", "tau"};
  for (std::size_t i = 1; i <= m; ++i) cols.push_back(fmt::format("q{}", i));
  for (std::size_t i = 1; i <= m; ++i) cols.push_back(fmt::format("qdot{}", i));
  for (std::size_t i = 1; i <= m; ++i) cols.push_back(fmt::format("CQ{}", i));
  for (const char* n : {"cl", "cm", "min_volume_ratio"}) cols.push_back(n);
  io::CsvWriter w(path, cols);
  for (const auto& s : h) {
    std::vector<double> r{s.t, w_alpha * s.t};
    r.insert(r.end(), s.q.begin(), s.q.end());
    r.insert(r.end(), s.qdot.begin(), s.qdot.end());
    r.insert(r.end(), s.load.begin(), s.load.end());
    r.insert(r.end(), {s.cl, s.cm, s.min_volume_ratio});
    w.row(r);
  }
  w.close();
}

}  // namespace

RunOutcome runAeroelasticAnalysis(const io::Case& c, const std::string& out_dir, bool verbose,
                                  const AeroelasticRunControl& control) {
  const auto t_start = std::chrono::steady_clock::now();
  // A missing checkpoint is refused before the steady start, not after it.
  if (!control.restart_dir.empty() && !std::filesystem::exists(control.restart_dir + "/checkpoint.bin"))
    throw std::runtime_error(control.restart_dir + "/checkpoint.bin: cannot open checkpoint");
  io::ensureDirectory(out_dir);
  const MeshSetup m = buildMesh(c);
  const flow::FreeStream fs = freeStreamFromCase(c);
  const flow::SpatialScheme scheme = schemeFromCase(c);
  flow::SpatialScheme first = scheme;
  first.reconstruction.order = 1;
  flow::EulerResidual<2> r2(m.metrics, m.layout, fs, scheme), r1(m.metrics, m.layout, fs, first);

  AeroelasticOptions o;
  o.section.a = c.real("structure.a");
  o.section.x_alpha = c.real("structure.x_alpha");
  o.section.r_alpha = c.real("structure.r_alpha");
  o.section.omega_h = c.real("structure.omega_h");
  o.section.omega_alpha = c.real("structure.omega_alpha");
  o.section.mu = c.real("structure.mu");
  o.damping_ratio = c.reals("structure.damping_ratios");
  o.qbar = c.real("aeroelastic.qbar");
  o.initial_velocity = c.reals("aeroelastic.initial_velocity");
  o.dt = c.real("aeroelastic.dt");
  o.scheme = couplingSchemeFromString(c.text("coupling.scheme"));
  o.mesh_relaxation = c.real("coupling.mesh_relaxation");
  o.excitation_amplitude = c.reals("aeroelastic.excitation_amplitude");
  o.excitation_width = c.real("aeroelastic.excitation_width");
  o.hermite_mesh_motion = c.text("coupling.mesh_trajectory") == "hermite";
  o.static_mode_mesh = c.text("aeroelastic.mesh_motion") == "static-modes";
  o.wall_velocity_from_structure = c.text("coupling.load_wall_velocity") == "structure";
  const std::string& acc = c.text("coupling.acceleration");
  o.acceleration = acc == "none" ? InterfaceAcceleration::None
                   : acc == "aitken" ? InterfaceAcceleration::Aitken : InterfaceAcceleration::IqnIls;
  o.coupling_tolerance = c.real("coupling.tolerance");
  o.max_subiterations = static_cast<int>(c.integer("coupling.max_subiterations"));
  o.springs.stiffness_power = c.real("motion.spring_power");
  o.springs.jacobi_sweeps = static_cast<int>(c.integer("aeroelastic.jacobi_sweeps"));
  o.integrator = integratorOptionsFromCase(c);
  o.preconditioner = preconditionerFromCase(c);
  o.coupled_preconditioner = c.text("time.preconditioner") == "coupled-klu";
  o.exact_jacobian_products = exactJacobianProductsFromCase(c);
  o.jacobian_refresh_steps = static_cast<int>(c.integer("aeroelastic.jacobian_refresh_steps"));
  const double t_end = c.real("aeroelastic.duration");
  const long steps = std::lround(t_end / o.dt);
  const long checkpoint_every = c.integer("aeroelastic.checkpoint_every");

  // Scheme/integrator combinations that cannot work are refused before the steady start.
  if (!isMonolithic(o.scheme) && (o.coupled_preconditioner || o.integrator.linear_solver == time::LinearSolverKind::KluDirect))
    throw std::invalid_argument(c.source() + ": " +
                                (o.coupled_preconditioner ? "time.preconditioner = \"coupled-klu\"" : "time.linear_solver = \"klu\"") +
                                " needs a monolithic coupling.scheme (monolithic-imex or monolithic-implicit), not \"" +
                                c.text("coupling.scheme") + "\"");
  if (o.scheme == CouplingScheme::Subiterated && o.integrator.kind == time::IntegratorKind::CvodeBdf)
    throw std::invalid_argument(c.source() + ": coupling.scheme = \"subiterated\" repeats each flow step and needs an "
                                "ARKODE time.integrator, not \"cvode-bdf\"");
  if (o.scheme == CouplingScheme::MonolithicImex && !o.integrator.table.empty() &&
      (o.integrator.table.rfind("ARKODE_ARK", 0) != 0 || o.integrator.table.find("_DIRK_") == std::string::npos))
    throw std::invalid_argument(c.source() + ": time.table = \"" + o.integrator.table +
                                "\": coupling.scheme = \"monolithic-imex\" needs the DIRK table of an ARK pair "
                                "(e.g. ARKODE_ARK324L2SA_DIRK_4_2_3) or an empty time.table");
  if (verbose) fmt::print("mesh: {} ({} cells); steady start ...\n", m.origin, m.metrics.cellCount());
  const auto steady = solveSteady<2>(r2, r1, m.metrics, r2.freeStreamState(), steadyOptionsFromCase(c));
  if (!steady.converged) return {2, fmt::format("{}: steady start: {}", c.source(), steady.failure)};
  if (verbose) fmt::print("steady: {:.2f} orders in {:.2f} s\n", steady.drop_orders, steady.wall_seconds);

  AeroelasticMarch march(r2, r1, m.block, m.layout, steady.state, o);
  const std::string checkpoint = out_dir + "/checkpoint.bin";
  if (!control.restart_dir.empty()) {
    march.readCheckpoint(control.restart_dir + "/checkpoint.bin");
    if (verbose) fmt::print("restarted from {}/checkpoint.bin at step {} (t = {})\n", control.restart_dir, march.stepIndex(), march.time());
  }
  if (verbose) {
    const auto& md = march.modes();
    fmt::print("modes (wind off): {:.3f} rad/s (pivot x/c = {:.4f}), {:.3f} rad/s (pivot x/c = {:.4f}); "
               "omega_alpha = {:.5f} a_inf/c; {} steps of dt = {} ({} coupling)\n",
               md[0].omega, md[0].pivot_x, md[1].omega, md[1].pivot_x, march.omegaAlphaFlow(), steps, o.dt,
               toString(o.scheme));
  }
  const long snapshot_every = c.integer("output.snapshot_every");
  std::vector<std::pair<double, std::string>> snapshots;
  auto snapshot = [&] {
    const std::string dir = out_dir + "/snapshots";
    io::ensureDirectory(dir);
    const std::string name = fmt::format("flow_{:06d}.vts", march.stepIndex());
    io::writeVtkStructuredGrid(dir + "/" + name, march.currentMesh(), flowFields(march.conserved(), fs, m.metrics.cellCount()));
    snapshots.emplace_back(march.time(), name);
    io::writePvdCollection(dir + "/flow.pvd", snapshots);
  };
  if (snapshot_every > 0) {
    // A restarted run keeps the snapshots written before its checkpoint.
    for (long k = 0; k < march.stepIndex(); k += snapshot_every) {
      const std::string name = fmt::format("flow_{:06d}.vts", k);
      if (std::filesystem::exists(out_dir + "/snapshots/" + name)) snapshots.emplace_back(k * o.dt, name);
    }
    if (march.stepIndex() % snapshot_every == 0) snapshot();
  }
  const bool bar = control.progress && isatty(STDERR_FILENO);
  const long first_step = march.stepIndex();
  const auto t_loop = std::chrono::steady_clock::now();
  std::string failure;
  bool stopped = false;
  while (march.stepIndex() < steps) {
    if (control.stop && control.stop->load() != 0) {
      stopped = true;
      break;
    }
    try {
      march.step();
    } catch (const std::exception& e) {
      failure = e.what();
      break;
    }
    if (march.stepIndex() % checkpoint_every == 0) march.writeCheckpoint(checkpoint);
    if (snapshot_every > 0 && march.stepIndex() % snapshot_every == 0) snapshot();
    if (bar) {
      const double done = double(march.stepIndex() - first_step), total = double(steps - first_step);
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_loop).count();
      const int width = 30, fill = static_cast<int>(width * march.stepIndex() / double(steps));
      fmt::print(stderr, "\r[{}{}] {:3.0f}% step {}/{} t = {:.2f} q1 = {:+.3e} ETA {}   ", std::string(fill, '#'),
                 std::string(width - fill, ' '), 100.0 * march.stepIndex() / steps, march.stepIndex(), steps,
                 march.time(), march.history().back().q[0], duration(el / done * (total - done)));
    }
  }
  if (bar) fmt::print(stderr, "\n");
  // Whatever happened, the last good step is kept.
  march.writeCheckpoint(checkpoint);
  const auto& h = march.history();
  writeHistory(out_dir + "/history.csv", h, march.omegaAlphaFlow());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const double loop_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_loop).count();

  nlohmann::json s;
  s["analysis"] = "aeroelastic";
  s["coupling_scheme"] = toString(o.scheme);
  s["qbar"] = o.qbar;
  s["dt"] = o.dt;
  s["steps"] = march.stepIndex();
  s["omega_alpha_flow"] = march.omegaAlphaFlow();
  s["seconds_per_flow_time"] = march.secondsPerFlowTime();
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& md : march.modes())
    modes.push_back({{"omega_rad_s", md.omega}, {"omega_over_omega_alpha", md.omega / o.section.omega_alpha},
                     {"h_over_b", md.h_over_b}, {"alpha", md.alpha}, {"pivot_x_over_c", md.pivot_x}});
  s["wind_off_modes"] = modes;
  nlohmann::json ident;
  const int nfit = static_cast<int>(c.integer("aeroelastic.identify_modes"));
  const double fit_start = c.real("aeroelastic.fit_start");
  std::vector<double> t;
  for (const auto& smp : h) t.push_back(smp.t);
  for (std::size_t i = 0; i < march.modes().size(); ++i) {
    std::vector<double> q;
    for (const auto& smp : h) q.push_back(smp.q[i]);
    try {
      ident[fmt::format("q{}", i + 1)] = toJson(identifyInOmegaAlphaUnits(t, q, march.omegaAlphaFlow(), fit_start, nfit));
    } catch (const std::exception& e) {
      ident[fmt::format("q{}", i + 1)] = {{"failure", e.what()}};
    }
  }
  ident["fit_start"] = fit_start;
  s["identification"] = ident;
  const auto st = march.statistics();
  s["statistics"] = {{"steps", st.steps},
                     {"nonlinear_iterations", st.nonlinear_iterations},
                     {"nonlinear_failures", st.nonlinear_failures},
                     {"linear_iterations", st.linear_iterations},
                     {"linear_failures", st.linear_failures},
                     {"preconditioner_setups", st.preconditioner_setups},
                     {"jacobian_evaluations", march.jacobianEvaluations()},
                     {"jacobian_times", st.jacobian_times},
                     {"error_test_failures", st.error_test_failures},
                     {"rhs_evaluations", st.rhs_explicit + st.rhs_implicit},
                     {"rhs_explicit", st.rhs_explicit},
                     {"rhs_implicit", st.rhs_implicit},
                     {"flow_steps", march.subiterations()}};
  s["wall_seconds"] = wall;
  s["march_wall_seconds"] = loop_wall;
  s["steady"] = {{"iterations", steady.history.back().iteration}, {"residual_drop_orders", steady.drop_orders}};
  if (!failure.empty()) s["failure"] = failure;
  if (stopped) s["stopped"] = "signal";
  s["mesh"] = m.toJson();
  s["case"] = c.toJson();
  io::writeJson(out_dir + "/summary.json", s);
  if (!failure.empty())
    return {2, fmt::format("{}: aeroelastic march failed at step {} (last good state in {}): {}", c.source(),
                           march.stepIndex() + 1, checkpoint, failure)};
  if (stopped)
    return {130, fmt::format("{}: stopped by a signal at step {}; continue with `aeromol run {} --restart {}`",
                             c.source(), march.stepIndex(), c.source(), out_dir)};
  std::string line = fmt::format("aeroelastic Qbar = {}: {} steps in {:.1f} s", o.qbar, march.stepIndex(), loop_wall);
  for (std::size_t i = 0; i < march.modes().size(); ++i) {
    const auto& js = ident[fmt::format("q{}", i + 1)];
    if (!js.contains("modes")) continue;
    line += fmt::format("; q{}:", i + 1);
    for (const auto& md : js["modes"])
      line += fmt::format(" (sigma/w_a {:+.4f}, w/w_a {:.4f})", md["sigma_over_omega_alpha"].get<double>(),
                          md["omega_over_omega_alpha"].get<double>());
  }
  return {0, line + "; results in " + out_dir};
}

}  // namespace aeromol::analysis
