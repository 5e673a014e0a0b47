#include "analysis/AeroelasticAnalysis.hpp"

#include "analysis/CaseBinding.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "analysis/WingAeroelastic.hpp"
#include "analysis/Setup.hpp"
#include "analysis/SteadySolver.hpp"
#include "analysis/StepCallbacks.hpp"
#include "io/Checkpoint.hpp"
#include "io/Output.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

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
    modes.push_back({{"sigma_over_omega_alpha", m.sigma},
                     {"omega_over_omega_alpha", m.omega},
                     {"amplitude", m.amplitude()},
                     {"a", m.a},
                     {"b", m.b}});
  return {{"a0", f.a0},
          {"modes", modes},
          {"relative_residual", f.relative_residual},
          {"iterations", f.iterations},
          {"converged", f.converged}};
}

namespace {

void writeHistory(const std::string& path, const std::vector<coupling::AeroelasticSample>& h, double w_alpha) {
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

// Keys a continuation may change: how long to run, how often to checkpoint, what to write and how
// to identify the result. The steady start is redone on restart only for the mesh and the mode
// shapes' face positions, which its keys do not change. Every other key binds a checkpoint.
const ContinuationRule& transientContinuation() {
  static const ContinuationRule rule{
      [](const std::string& key) {
        for (const char* k : {"aeroelastic.duration", "aeroelastic.checkpoint_every", "aeroelastic.fit_start",
                              "aeroelastic.identify_modes", "analysis.threads"})
          if (key == k) return true;
        return key.rfind("output.", 0) == 0 || key.rfind("steady.", 0) == 0;
      },
      "only aeroelastic.duration, checkpoint_every, fit_start, identify_modes, analysis.threads and the [output] "
      "and [steady] keys may change"};
  return rule;
}

}  // namespace

SectionAeroelasticOptions sectionOptionsFromCase(const io::Case& c) {
  SectionAeroelasticOptions o;
  o.section.a = c.real("structure.a");
  o.section.x_alpha = c.real("structure.x_alpha");
  o.section.r_alpha = c.real("structure.r_alpha");
  o.section.omega_h = c.real("structure.omega_h");
  o.section.omega_alpha = c.real("structure.omega_alpha");
  o.section.mu = c.real("structure.mu");
  o.damping_ratio = c.reals("structure.damping_ratios");
  o.qbar = c.real("aeroelastic.qbar");
  o.initial_velocity = c.reals("aeroelastic.initial_velocity");
  o.excitation_amplitude = c.reals("aeroelastic.excitation_amplitude");
  o.excitation_width = c.real("aeroelastic.excitation_width");
  o.springs.stiffness_power = c.real("motion.spring_power");
  o.springs.jacobi_sweeps = static_cast<int>(c.integer("aeroelastic.jacobi_sweeps"));
  o.scheme = coupling::couplingSchemeFromString(c.text("coupling.scheme"));
  o.march.dt = c.real("aeroelastic.dt");
  o.march.integrator = integratorOptionsFromCase(c);
  if (o.march.integrator.table.empty() && o.march.integrator.kind == time::IntegratorKind::ArkodeDirk)
    o.march.integrator.table = coupling::defaultFlowTable(o.scheme);
  o.march.jacobian_refresh_steps = static_cast<int>(c.integer("aeroelastic.jacobian_refresh_steps"));
  o.partitioned.preconditioner = preconditionerFromCase(c);
  o.partitioned.exact_jacobian_products = exactJacobianProductsFromCase(c);
  o.partitioned.hermite_mesh_motion =
      coupling::hermiteMeshMotionNames().parse(c.text("coupling.mesh_trajectory"), "coupling.mesh_trajectory");
  o.partitioned.static_mode_mesh =
      coupling::staticModeMeshNames().parse(c.text("aeroelastic.mesh_motion"), "aeroelastic.mesh_motion");
  o.partitioned.wall_velocity_from_structure = coupling::wallVelocityFromStructureNames().parse(
      c.text("coupling.load_wall_velocity"), "coupling.load_wall_velocity");
  o.subiteration.acceleration = coupling::interfaceAccelerationFromString(c.text("coupling.acceleration"));
  o.subiteration.tolerance = c.real("coupling.tolerance");
  o.subiteration.max_subiterations = static_cast<int>(c.integer("coupling.max_subiterations"));
  o.monolithic.mesh_relaxation = c.real("coupling.mesh_relaxation");
  o.monolithic.preconditioner = o.partitioned.preconditioner;
  o.monolithic.coupled_preconditioner = coupledPreconditionerFromCase(c);
  return o;
}

WingAeroelasticOptions wingOptionsFromCase(const io::Case& c, const AeroelasticMarchOptions& march) {
  WingAeroelasticOptions o;
  static_cast<AeroelasticMarchOptions&>(o) = march;
  o.wing.modes_file = c.resolvePath("wing.modes_file");
  o.wing.modes = static_cast<std::size_t>(c.integer("wing.modes"));
  o.wing.mass = c.reals("wing.generalized_mass");
  o.wing.stiffness = c.reals("wing.generalized_stiffness");
  o.wing.damping_ratio = c.reals("wing.damping_ratios");
  o.wing.root_chord_m = c.real("wing.root_chord_m");
  o.wing.density = c.real("wing.density");
  o.wing.speed_of_sound = c.real("wing.speed_of_sound");
  o.wing.q_ratio = c.real("wing.q_ratio");
  o.wing.omega_alpha = c.real("wing.omega_alpha");
  o.wing.mass_ratio = c.real("wing.mass_ratio");
  o.initial_velocity = c.reals("aeroelastic.initial_velocity");
  return o;
}

namespace {

ModalDescription describeSection(const SectionAeroelasticOptions& o, double mach) {
  const SectionModes sm = sectionModes(o.section, o.qbar, mach);
  ModalDescription d;
  d.omega_alpha_flow = sm.omega_alpha_flow;
  d.seconds_per_flow_time = sm.seconds_per_flow_time;
  d.parameters = {{"qbar", o.qbar}};
  d.label = fmt::format("Qbar = {}", o.qbar);
  d.wind_off_modes = nlohmann::json::array();
  for (const auto& md : sm.modes) {
    d.wind_off_flow.push_back(md.omega * sm.seconds_per_flow_time);
    d.modes_text += fmt::format("{}{:.3f} rad/s (pivot x/c = {:.4f})", d.modes_text.empty() ? "" : ", ", md.omega,
                                md.pivot_x);
    d.wind_off_modes.push_back({{"omega_rad_s", md.omega},
                                {"omega_over_omega_alpha", md.omega / o.section.omega_alpha},
                                {"h_over_b", md.h_over_b},
                                {"alpha", md.alpha},
                                {"pivot_x_over_c", md.pivot_x}});
  }
  return d;
}

ModalDescription describeWing(const WingAeroelasticOptions& o, double mach, double planform_area) {
  const WingScales sc = wingScales(o.wing, mach, planform_area);
  ModalDescription d;
  d.omega_alpha_flow = sc.omega_alpha_flow;
  d.seconds_per_flow_time = sc.seconds_per_flow_time;
  d.parameters = {{"q_ratio", o.wing.q_ratio},           {"dynamic_pressure_pa", sc.dynamic_pressure},
                  {"density_kg_m3", sc.density},        {"velocity_m_s", sc.velocity},
                  {"mass_ratio", sc.mass_ratio},        {"speed_index", sc.speed_index},
                  {"planform_area", planform_area}};
  d.label = fmt::format("Q/Q_ref = {} (V* = {:.4f})", o.wing.q_ratio, sc.speed_index);
  d.wind_off_modes = nlohmann::json::array();
  for (std::size_t i = 0; i < sc.omega.size(); ++i) {
    d.wind_off_flow.push_back(sc.omega[i] * sc.seconds_per_flow_time);
    d.modes_text += fmt::format("{}{:.3f} rad/s ({:.2f} Hz)", d.modes_text.empty() ? "" : ", ", sc.omega[i],
                                sc.omega[i] / (2.0 * M_PI));
    d.wind_off_modes.push_back({{"omega_rad_s", sc.omega[i]},
                                {"omega_over_omega_alpha", sc.omega[i] / o.wing.omega_alpha},
                                {"generalized_mass", o.wing.mass[i]},
                                {"generalized_stiffness", o.wing.stiffness[i]}});
  }
  return d;
}

}  // namespace

template <int Dim>
RunOutcome runAeroelasticAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                                  bool verbose, const RunControl& control) {
  const auto t_start = std::chrono::steady_clock::now();
  // A checkpoint that is missing, damaged or of another case is refused before the steady start.
  std::unique_ptr<io::CheckpointReader> restart;
  if (!control.restart_dir.empty()) {
    restart = std::make_unique<io::CheckpointReader>(control.restart_dir + "/checkpoint.bin");
    requireSameRun(*restart, c, disc.mesh.block, transientContinuation());
  }
  io::ensureDirectory(out_dir);
  const MeshSetup& m = disc.mesh;
  const bool wing = isWingLayout(m.layout);
  const SectionAeroelasticOptions o = sectionOptionsFromCase(c);
  const WingAeroelasticOptions wo = wing ? wingOptionsFromCase(c, o) : WingAeroelasticOptions{};
  const double t_end = c.real("aeroelastic.duration");
  const long steps = std::lround(t_end / o.march.dt);
  requireStableExplicitStep(c, disc, o.march.dt, "aeroelastic.dt");
  const long checkpoint_every = c.integer("aeroelastic.checkpoint_every");
  if (verbose) fmt::print("mesh: {} ({} cells); steady start ...\n", m.origin, m.metrics.cellCount());
  SteadyOptions steady_options = steadyOptionsFromCase(c);
  steady_options.stop = control.stop;
  const auto steady = solveSteady<Dim>(disc.residual, disc.first_order, m.metrics, disc.residual.freeStreamState(),
                                       steady_options);
  if (!steady.converged) {
    // Nothing lost: the steady start's last state and a summary saying why it ended.
    writeFlowState(out_dir + "/state.bin", steady.state, m.metrics.cellCount(), Dim + 2);
    nlohmann::json s{{"analysis", "aeroelastic"}, {"failure", "steady start: " + steady.failure}, {"steps", 0},
                     {"mesh", m.toJson()}, {"case", c.toJson()}};
    if (steady.stopped) s["stopped"] = "signal";
    io::writeJson(out_dir + "/summary.json", s);
    return {steady.stopped ? 130 : 2, fmt::format("{}: steady start: {} (its last state is in {}/state.bin)", c.source(),
                                                  steady.failure, out_dir)};
  }
  for (const auto& r : steady.restarts) fmt::print(stderr, "aeromol: steady start: {}\n", r);
  if (verbose) fmt::print("steady: {:.2f} orders in {:.2f} s\n", steady.drop_orders, steady.wall_seconds);

  // The structural model: the typical section, or a wing's finite-element modes.
  const ModalDescription sm = wing ? describeWing(wo, disc.free_stream.mach, forceReferenceArea(m))
                                   : describeSection(o, disc.free_stream.mach);
  {
    // Fewer than 20 steps per period of the highest wind-off mode cannot resolve it.
    double w_max = 0.0;
    for (double w : sm.wind_off_flow) w_max = std::max(w_max, w);
    const double steps_per_period = 2.0 * M_PI / w_max / o.march.dt;
    if (steps_per_period < 20)
      fmt::print(stderr, "aeromol: warning: {}: aeroelastic.dt = {} gives {:.1f} steps per period of the highest "
                         "wind-off mode (at least 20 resolve it)\n", c.source(), o.march.dt, steps_per_period);
  }
  std::unique_ptr<coupling::AeroelasticScheme<Dim>> march;
  try {
    if (wing) {
      march = coupling::makeAeroelasticScheme<Dim>(wo.scheme, wingProblem<Dim>(disc.residual, disc.first_order, m,
                                                                               steady.state, wo),
                                                   steady.state, wo.march, wo.partitioned, wo.subiteration,
                                                   wo.monolithic);
    } else {
      march = makeSectionScheme<Dim>(disc.residual, disc.first_order, m.block, m.layout, steady.state, o);
    }
  } catch (const std::runtime_error& e) {
    // The start itself failed (e.g. the first mesh of the initial velocity folds): a failure of
    // the run, not of the input; the last good state is the steady one.
    writeFlowState(out_dir + "/state.bin", steady.state, m.metrics.cellCount(), Dim + 2);
    nlohmann::json s{{"analysis", "aeroelastic"}, {"failure", e.what()}, {"steps", 0},
                     {"steady", {{"iterations", steady.history.back().iteration},
                                 {"residual_drop_orders", steady.drop_orders}}},
                     {"mesh", m.toJson()}, {"case", c.toJson()}};
    io::writeJson(out_dir + "/summary.json", s);
    return {2, fmt::format("{}: aeroelastic start failed (the steady state is in {}/state.bin): {}", c.source(),
                           out_dir, e.what())};
  }
  const std::string checkpoint = out_dir + "/checkpoint.bin";
  if (restart) {
    march->readState(*restart);
    restart.reset();
    if (verbose)
      fmt::print("restarted from {}/checkpoint.bin at step {} (t = {})\n", control.restart_dir, march->stepIndex(),
                 march->time());
  }
  if (verbose)
    fmt::print("modes (wind off): {}; omega_alpha = {:.5f} a_inf/c; {} steps of dt = {} ({} coupling)\n",
               sm.modes_text, sm.omega_alpha_flow, steps, o.march.dt, march->name());
  StepCallbacks callbacks;
  callbacks.add(std::make_unique<StopFlagCallback>(control.stop));
  callbacks.add(std::make_unique<CheckpointCallback>(checkpoint_every, [&] {
    io::CheckpointWriter w;
    writeCaseBinding(w, c, m.block, transientContinuation());
    march->writeState(w);
    w.write(checkpoint);
  }));
  callbacks.add(std::make_unique<SnapshotCallback>(
      out_dir + "/snapshots", c.integer("output.snapshot_every"), o.march.dt,
      [&](const std::vector<double>& U) { return flowFields<Dim>(U, disc.free_stream, m.metrics.cellCount()); }));
  callbacks.add(std::make_unique<ProgressCallback>(control.progress));
  callbacks.add(std::make_unique<FinalOutputCallback>(
      [&] { writeHistory(out_dir + "/history.csv", march->history(), sm.omega_alpha_flow); }));
  auto view = [&] {
    StepView v;
    v.step = march->stepIndex();
    v.last_step = steps;
    v.t = march->time();
    v.mesh = [&] { return march->currentMesh(); };
    v.conserved = [&] { return march->conserved(); };
    v.status = [&] { return fmt::format("q1 = {:+.3e}", march->history().back().q[0]); };
    v.solver_iterations = [&] {
      const auto st = march->statistics();
      return std::make_pair(st.nonlinear_iterations, st.linear_iterations);
    };
    return v;
  };
  callbacks.initialize(view());
  const auto t_loop = std::chrono::steady_clock::now();
  std::string failure;
  bool stopped = false;
  while (march->stepIndex() < steps) {
    if (callbacks.stopRequested()) {
      stopped = true;
      break;
    }
    try {
      march->step();
    } catch (const std::exception& e) {
      failure = e.what();
      break;
    }
    callbacks.afterStep(view());
  }
  // Whatever happened, the last good step is kept.
  callbacks.finalize(view());
  const auto& h = march->history();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const double loop_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_loop).count();

  nlohmann::json s;
  s["analysis"] = "aeroelastic";
  s["coupling_scheme"] = march->name();
  if (!o.march.integrator.table.empty()) s["flow_table"] = o.march.integrator.table;  // chosen per scheme if not given
  for (const auto& [key, value] : sm.parameters.items()) s[key] = value;
  s["dt"] = o.march.dt;
  s["steps"] = march->stepIndex();
  s["omega_alpha_flow"] = sm.omega_alpha_flow;
  s["seconds_per_flow_time"] = sm.seconds_per_flow_time;
  s["wind_off_modes"] = sm.wind_off_modes;
  nlohmann::json ident;
  const int nfit = static_cast<int>(c.integer("aeroelastic.identify_modes"));
  const double fit_start = c.real("aeroelastic.fit_start");
  std::vector<double> t;
  for (const auto& smp : h) t.push_back(smp.t);
  for (std::size_t i = 0; i < sm.wind_off_flow.size(); ++i) {
    std::vector<double> q;
    for (const auto& smp : h) q.push_back(smp.q[i]);
    try {
      ident[fmt::format("q{}", i + 1)] = toJson(identifyInOmegaAlphaUnits(t, q, sm.omega_alpha_flow, fit_start, nfit));
    } catch (const std::exception& e) {
      ident[fmt::format("q{}", i + 1)] = {{"failure", e.what()}};
    }
  }
  ident["fit_start"] = fit_start;
  s["identification"] = ident;
  const auto st = march->statistics();
  s["statistics"] = {{"steps", st.steps},
                     {"nonlinear_iterations", st.nonlinear_iterations},
                     {"nonlinear_failures", st.nonlinear_failures},
                     {"linear_iterations", st.linear_iterations},
                     {"linear_failures", st.linear_failures},
                     {"preconditioner_setups", st.preconditioner_setups},
                     {"jacobian_evaluations", march->jacobianEvaluations()},
                     {"jacobian_times", st.jacobian_times},
                     {"error_test_failures", st.error_test_failures},
                     {"rhs_evaluations", st.rhs_explicit + st.rhs_implicit},
                     {"rhs_explicit", st.rhs_explicit},
                     {"rhs_implicit", st.rhs_implicit},
                     {"flow_steps", march->flowSteps()},
                     {"halved_steps", st.halved_steps},
                     {"substeps", st.substeps}};
  s["wall_seconds"] = wall;
  s["march_wall_seconds"] = loop_wall;
  s["steady"] = {{"iterations", steady.history.back().iteration},
                 {"residual_drop_orders", steady.drop_orders},
                 {"restarts", steady.restarts}};
  if (!failure.empty()) s["failure"] = failure;
  if (stopped) s["stopped"] = "signal";
  s["mesh"] = m.toJson();
  s["case"] = c.toJson();
  io::writeJson(out_dir + "/summary.json", s);
  if (!failure.empty())
    return {2, fmt::format("{}: aeroelastic march failed at step {} (last good state in {}): {}", c.source(),
                           march->stepIndex() + 1, checkpoint, failure)};
  if (stopped)
    return {130, fmt::format("{}: stopped by a signal at step {}; continue with `{}`", c.source(), march->stepIndex(),
                             control.continue_command.empty()
                                 ? fmt::format("aeromol run {} --out {} --restart {}", c.source(), out_dir, out_dir)
                                 : control.continue_command)};
  std::string line = fmt::format("aeroelastic {}: {} steps in {:.1f} s", sm.label, march->stepIndex(), loop_wall);
  if (st.halved_steps > 0)
    line += fmt::format(" ({} flow steps redone as {} substeps after a stage Newton failure; statistics in "
                        "summary.json)",
                        st.halved_steps, st.substeps);
  for (std::size_t i = 0; i < sm.wind_off_flow.size(); ++i) {
    const auto& js = ident[fmt::format("q{}", i + 1)];
    if (!js.contains("modes")) continue;
    line += fmt::format("; q{}:", i + 1);
    for (const auto& md : js["modes"])
      line += fmt::format(" (sigma/w_a {:+.4f}, w/w_a {:.4f})", md["sigma_over_omega_alpha"].get<double>(),
                          md["omega_over_omega_alpha"].get<double>());
  }
  return {0, line + "; results in " + out_dir};
}

template RunOutcome runAeroelasticAnalysis<2>(const io::Case&, const FlowDiscretization<2>&, const std::string&, bool,
                                              const RunControl&);
template RunOutcome runAeroelasticAnalysis<3>(const io::Case&, const FlowDiscretization<3>&, const std::string&, bool,
                                              const RunControl&);

}  // namespace aeromol::analysis
