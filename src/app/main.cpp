// aeromol command line: `aeromol run CASE.toml [--out DIR] [--set key=value ...]` and helpers.
#include "analysis/AeroelasticAnalysis.hpp"
#include "analysis/CaseKeys.hpp"
#include "analysis/Discretization.hpp"
#include "analysis/ForcedAnalysis.hpp"
#include "analysis/Setup.hpp"
#include "analysis/SteadyAnalysis.hpp"
#include "app/Flutter.hpp"
#include "app/Study.hpp"
#include "app/Sweep.hpp"
#include "io/Case.hpp"
#include "io/Output.hpp"
#include "mesh/Plot3D.hpp"
#include "time/Threads.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace {

// The one piece of process-wide state: a signal handler can only set a flag. Long analyses poll
// it, write a checkpoint and stop.
std::atomic<int> g_stop_signal{0};
extern "C" void onStopSignal(int sig) { g_stop_signal.store(sig); }

// SIGINT and SIGTERM set the flag. Without SA_RESTART, so that a sweep's or study's waitpid returns
// and can forward the signal to its children.
void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// A generalized-displacement column of history.csv: q1, q2, ... (as many as the case has modes).
const CLI::Validator kModalSignal(
    [](std::string& v) {
      const bool ok =
          v.size() > 1 && v[0] == 'q' && v[1] != '0' && v.find_first_not_of("0123456789", 1) == std::string::npos;
      return ok ? std::string() : "expected q1, q2, ... (a generalized displacement), not '" + v + "'";
    },
    "q<mode>");

// A word for a POSIX shell: as is when it is plain, else in single quotes.
std::string shellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=.,/:@%") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string defaultOutDir(const std::string& case_path) {
  return "results/" + std::filesystem::path(case_path).stem().string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace aeromol;
  // Progress lines reach a redirected log as they are written: a paper-mesh run's log would
  // otherwise stay empty for its first hour (stdio buffers files in blocks).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  CLI::App app{
      "aeromol: computational aeroelasticity with the Euler equations on structured deforming meshes.\n"
      "Case files are TOML; every key is listed by `aeromol keys` (docs/case-reference.md)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "aeromol 0.1.0");

  std::string case_path, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  auto* run = app.add_subcommand(
      "run",
      "Run the analysis selected by the case's [analysis] type: steady, forced, pulse, aeroelastic.\n"
      "Writes DIR/summary.json, surface.csv, residual.csv, flow.vts, state.bin.");
  run->add_option("case", case_path, "Case file (TOML)")->required();
  run->add_option("--out", out_dir, "Output directory (default results/<case name>)");
  run->add_option("--set", overrides,
                  "Override a case key with type checking, e.g. --set flow.mach=0.5 "
                  "--set flow.alpha_deg=1.25 --set mesh.ni=97 (repeatable)")
      ->type_name("KEY=VALUE");
  run->add_flag("-q,--quiet", quiet, "Print only the final line");
  std::string restart_dir;
  run->add_option("--restart", restart_dir, "Continue an aeroelastic run from DIR/checkpoint.bin");

  std::string mesh_out, modes_out, mesh_format = "unformatted";
  auto* meshcmd = app.add_subcommand("mesh",
                                     "Build the case's mesh, print its quality report and boundary layout, "
                                     "optionally write it as Plot3D.");
  meshcmd->add_option("case", case_path, "Case file (TOML)")->required();
  meshcmd->add_option("--set", overrides, "Override a case key (repeatable)")->type_name("KEY=VALUE");
  meshcmd->add_option("--write", mesh_out, "Write the mesh to this Plot3D file");
  meshcmd->add_option("--modes", modes_out,
                      "Wing cases: write the mode shapes at the wall nodes, as the aeroelastic run carries them "
                      "(CSV)");
  std::string deform_text;
  meshcmd->add_option("--deform", deform_text,
                      "Wing cases: deform the mesh by these modal amplitudes q1,q2,... (the wall by the modes, the "
                      "interior by the springs' static equilibrium) and report its quality; --write writes it");
  meshcmd->add_option("--format", mesh_format, "Plot3D format: formatted, unformatted (Fortran records) or binary")
      ->check(CLI::IsMember({"formatted", "unformatted", "binary"}));

  std::string qbar_text;
  app::SweepRequest sweep_request;
  auto* sweep = app.add_subcommand("sweep",
                                   "Aeroelastic transients at several Qbar in parallel (one process per core); "
                                   "damping and frequency vs Qbar (sweep.csv, sweep.json, sweep.svg) and the "
                                   "flutter Qbar by quadratic interpolation of the mode-1 damping.");
  sweep->add_option("case", case_path, "Aeroelastic case file (TOML)")->required();
  std::string q_ratio_text;
  auto* qbar_option = sweep->add_option("--qbar", qbar_text, "Qbar values: 0.2,0.3,0.5 or a range FIRST:LAST:STEP");
  auto* q_ratio_option =
      sweep->add_option("--q-ratio", q_ratio_text,
                        "Wing cases: dynamic pressures as multiples of the case's reference (wing.q_ratio), "
                        "e.g. 0.9,1.0,1.1; the signal is then q1 unless --signal says otherwise");
  qbar_option->excludes(q_ratio_option);
  sweep->add_option("--out", out_dir, "Output directory (default results/<case name>_sweep)");
  sweep->add_option("--set", overrides, "Override a case key for every point (repeatable)")->type_name("KEY=VALUE");
  sweep->add_option("--jobs", sweep_request.jobs, "Parallel runs (default: the number of cores)");
  sweep->add_flag("--auto", sweep_request.auto_refine,
                  "Add points until the damping crossing is bracketed and refined");
  sweep->add_option("--resolution", sweep_request.resolution, "With --auto: refine until the bracket is this narrow");
  sweep->add_option("--max-points", sweep_request.max_points, "With --auto: at most this many points in all");
  sweep->add_flag("--collect", sweep_request.collect_only,
                  "Do not run: re-identify the histories already in the output "
                  "directory (e.g. with another --set aeroelastic.fit_start)");
  sweep
      ->add_option("--signal", sweep_request.signal,
                   "Generalized displacement whose fit gives the damping (q1, q2, ...)")
      ->check(kModalSignal);

  std::string history_path, signal_name = "q2";
  int fit_modes = 2;
  double fit_from = 0.0, fit_to = 0.0;
  auto* identify = app.add_subcommand("identify",
                                      "Modal identification (eq. 9) of one column of an aeroelastic "
                                      "history.csv against its tau = omega_alpha t column; prints JSON "
                                      "with sigma/omega_alpha and omega/omega_alpha per fitted mode.");
  identify->add_option("history", history_path, "history.csv of an aeroelastic run")->required();
  identify->add_option("--signal", signal_name, "Column to fit (q1, q2, ...)");
  identify->add_option("--modes", fit_modes, "Number of damped sinusoids")->check(CLI::Range(1, 6));
  identify->add_option("--from", fit_from, "Start of the window, in tau = omega_alpha t");
  identify->add_option("--to", fit_to, "End of the window, in tau (0: the end)");

  // Convergence and coupling studies share one engine (app/Study.hpp).
  app::StudyRequest study;
  std::string study_dt, study_methods;
  auto addStudy = [&](const char* name, const char* help, const char* default_methods) {
    auto* cmd = app.add_subcommand(name, help);
    cmd->add_option("case", case_path, "Aeroelastic case file (TOML)")->required();
    cmd->add_option("--dt", study_dt, "Time steps, e.g. 0.2,0.1,0.05 (default: the case's aeroelastic.dt)");
    cmd->add_option(
        "--methods", study_methods, std::string("Comma-separated methods (default ") + default_methods + "): " + [] {
          std::string k;
          for (const auto& m : app::knownMethods()) k += (k.empty() ? "" : ", ") + m;
          return k;
        }());
    cmd->add_option("--reference-dt", study.reference_dt, "Step of the reference run (default: smallest --dt / 4)");
    cmd->add_option("--reference-rtol", study.reference_rtol, "Stage tolerance of the reference run (default 1e-10)");
    cmd->add_option("--out", out_dir, std::string("Output directory (default results/<case name>_") + name + ")");
    cmd->add_option("--set", overrides, "Override a case key for every run (repeatable)")->type_name("KEY=VALUE");
    cmd->add_option("--jobs", study.jobs, "Parallel runs (default: the number of cores)");
    cmd->add_flag(
        "--reuse", study.reuse,
        "Keep runs in the output directory that finished without failure and with the case keys this study gives them");
    cmd->add_option("--signal", study.signal, "Generalized displacement whose fit gives sigma and omega (q1, q2, ...)")
        ->check(kModalSignal);
    study.methods.clear();
    return cmd;
  };
  auto* convergence = addStudy("convergence",
                               "Time-step convergence study: every method at every --dt against a tight-tolerance "
                               "reference run; errors of q(t), sigma and omega, observed orders, Richardson estimates "
                               "(convergence.csv, summary.json, convergence.svg).",
                               "stm,monolithic-imex,monolithic-implicit");
  auto* couplingcmd =
      addStudy("coupling",
               "Coupling-strategy comparison: the same aeroelastic case with every coupling scheme; "
               "sigma, omega, error vs a reference run, wall time, error-vs-cost plot "
               "(coupling.csv, summary.json, coupling.svg).",
               "staggered,stm,subiterated-aitken,subiterated-iqn-ils,monolithic-imex,monolithic-implicit");

  std::string mach_text;
  auto* fluttercmd = app.add_subcommand(
      "flutter",
      "Linear flutter analysis of an aeroelastic case: steady state, exact coupled Jacobian, root locus of "
      "every structural branch and the flutter Qbar (a wing: Q/Q_ref) where one crosses the imaginary axis "
      "(flutter.json, root_locus.csv, root_locus.svg); with --mach, the boundary over Mach.");
  fluttercmd->add_option("case", case_path, "Aeroelastic case file (TOML)")->required();
  fluttercmd->add_option("--mach", mach_text, "Mach numbers: 0.7,0.8 or a range FIRST:LAST:STEP");
  fluttercmd->add_option("--out", out_dir, "Output directory (default results/<case name>_flutter)");
  fluttercmd->add_option("--set", overrides, "Override a case key (repeatable)")->type_name("KEY=VALUE");
  fluttercmd->add_flag("-q,--quiet", quiet, "Print only the final line");
  std::string flutter_restart_dir;
  fluttercmd->add_option("--restart", flutter_restart_dir,
                         "Continue the greedy reduced basis of an earlier run of this case from "
                         "DIR/flutter_checkpoint.bin (its steady state too)");

  auto* keys = app.add_subcommand("keys",
                                  "Print every case key with its type, default, allowed values and meaning "
                                  "(Markdown).");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help); a command-line mistake is bad input: exit 1.
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    if (keys->parsed()) {
      std::cout << io::caseReferenceMarkdown(aeromol::analysis::caseSchema());
      return 0;
    }
    if (identify->parsed()) {
      const auto table = io::readCsvColumns(history_path, {"tau", signal_name});
      std::vector<double> tau, q;
      for (std::size_t k = 0; k < table[0].size(); ++k)
        if (table[0][k] >= fit_from - 1e-12 && (fit_to <= 0 || table[0][k] <= fit_to + 1e-12)) {
          tau.push_back(table[0][k]);
          q.push_back(table[1][k]);
        }
      analysis::IdentificationOptions io;
      io.modes = fit_modes;
      auto j = analysis::toJson(analysis::identifyModes(tau, q, io));
      j["signal"] = signal_name;
      j["from_tau"] = tau.empty() ? 0.0 : tau.front();
      j["to_tau"] = tau.empty() ? 0.0 : tau.back();
      std::cout << j.dump() << "\n";
      return 0;
    }
    const io::Case c = aeromol::analysis::readCase(case_path, overrides);
    for (const auto& w : analysis::caseWarnings(c)) fmt::print(stderr, "aeromol: warning: {}\n", w);
    // analysis.threads, else OMP_NUM_THREADS (read by the OpenMP runtime), else every core.
    if (const long threads = c.integer("analysis.threads"); threads > 0) {
      if (!time::threadsAvailable() && threads > 1)
        throw std::invalid_argument(c.source() + ": analysis.threads = " + std::to_string(threads) +
                                    ": this build has no OpenMP (AEROMOL_OPENMP=OFF), only 1 thread is available");
      time::setThreadCount(static_cast<int>(threads));
    }
    if (sweep->parsed()) {
      if (analysis::analysisTypeFromCase(c) != analysis::AnalysisType::Aeroelastic)
        throw std::invalid_argument(case_path + ": analysis.type must be \"aeroelastic\" for a sweep");
      sweep_request.case_path = case_path;
      sweep_request.out_dir = out_dir.empty() ? defaultOutDir(case_path) + "_sweep" : out_dir;
      sweep_request.overrides = overrides;
      if (qbar_text.empty() && q_ratio_text.empty())
        throw std::invalid_argument("sweep: give the points with --qbar (typical section) or --q-ratio (wing)");
      sweep_request.q_ratio = !q_ratio_text.empty();
      sweep_request.qbar = sweep_request.q_ratio ? app::parseNumberList(q_ratio_text, "--q-ratio")
                                                 : app::parseQbarList(qbar_text);
      if (sweep_request.q_ratio && sweep->count("--signal") == 0) sweep_request.signal = "q1";
      sweep_request.fit_start = c.real("aeroelastic.fit_start");
      sweep_request.fit_modes = static_cast<int>(c.integer("aeroelastic.identify_modes"));
      sweep_request.executable = std::filesystem::read_symlink("/proc/self/exe").string();
      sweep_request.stop = &g_stop_signal;
      io::ensureDirectory(sweep_request.out_dir);
      const io::OutputLock lock(sweep_request.out_dir);
      installStopHandlers();
      return app::runSweep(sweep_request);
    }
    if (fluttercmd->parsed()) {
      if (analysis::analysisTypeFromCase(c) != analysis::AnalysisType::Aeroelastic)
        throw std::invalid_argument(case_path + ": analysis.type must be \"aeroelastic\" for a flutter analysis");
      app::FlutterRequest fr;
      fr.case_path = case_path;
      fr.overrides = overrides;
      if (!mach_text.empty()) fr.mach = app::parseNumberList(mach_text, "--mach");
      if (!flutter_restart_dir.empty() && !fr.mach.empty())
        throw std::invalid_argument("--restart continues one flutter point: give it without --mach (the point's "
                                    "folder is DIR/mach_<M>)");
      fr.restart_dir = flutter_restart_dir;
      fr.out_dir = out_dir.empty() ? defaultOutDir(case_path) + "_flutter" : out_dir;
      fr.verbose = !quiet;
      fr.stop = &g_stop_signal;
      io::ensureDirectory(fr.out_dir);
      const io::OutputLock lock(fr.out_dir);
      installStopHandlers();
      return app::runFlutter(fr);
    }
    if (convergence->parsed() || couplingcmd->parsed()) {
      if (analysis::analysisTypeFromCase(c) != analysis::AnalysisType::Aeroelastic)
        throw std::invalid_argument(case_path + ": analysis.type must be \"aeroelastic\" for a study");
      study.kind = convergence->parsed() ? "convergence" : "coupling";
      const std::string methods =
          !study_methods.empty() ? study_methods
          : convergence->parsed()
              ? "stm,monolithic-imex,monolithic-implicit"
              : "staggered,stm,subiterated-aitken,subiterated-iqn-ils,monolithic-imex,monolithic-implicit";
      std::stringstream ms(methods);
      for (std::string m; std::getline(ms, m, ',');) study.methods.push_back(m);
      if (!study_dt.empty()) study.dt = app::parseNumberList(study_dt, "--dt");
      study.case_dt = c.real("aeroelastic.dt");
      study.case_path = case_path;
      study.overrides = overrides;
      study.out_dir = out_dir.empty() ? defaultOutDir(case_path) + "_" + study.kind : out_dir;
      study.fit_start = c.real("aeroelastic.fit_start");
      study.fit_modes = static_cast<int>(c.integer("aeroelastic.identify_modes"));
      study.executable = std::filesystem::read_symlink("/proc/self/exe").string();
      study.stop = &g_stop_signal;
      io::ensureDirectory(study.out_dir);
      const io::OutputLock lock(study.out_dir);
      installStopHandlers();
      return app::runStudy(study);
    }
    if (meshcmd->parsed()) {
      auto m = analysis::buildMesh(c);
      if (!deform_text.empty()) {
        const auto q = app::parseNumberList(deform_text, "--deform", false);
        const auto wing_options = analysis::wingOptionsFromCase(c, {});
        if (q.size() != wing_options.wing.modes)
          throw std::invalid_argument(fmt::format("{}: --deform has {} values: expected wing.modes = {}", c.source(),
                                                  q.size(), wing_options.wing.modes));
        const double v0 = m.quality.min_volume;
        const std::vector<double> reference_volume = m.metrics.volume;
        m.block = analysis::deformedWing(m, wing_options, q);
        m.metrics = mesh::computeMetrics(m.block);
        m.quality = mesh::assessMesh(m.block, m.metrics);
        double ratio = 1e300;
        for (std::size_t n = 0; n < reference_volume.size(); ++n)
          ratio = std::min(ratio, m.metrics.volume[n] / reference_volume[n]);
        fmt::print("deformed by q = {}: smallest cell volume {:.6g} (undeformed {:.6g}); smallest ratio of a cell's "
                   "volume to its undeformed one {:.6f}{}\n", deform_text, m.quality.min_volume, v0, ratio,
                   ratio > 0.0 ? "" : ": FOLDED");
      }
      fmt::print("mesh: {} ({} cells)\n{}{}\n", m.origin, m.metrics.cellCount(), m.layout.describe(),
                 m.quality.toText());
      if (!mesh_out.empty()) {
        const auto fmtv = mesh_format == "formatted" ? mesh::Plot3DFormat::Formatted
                          : mesh_format == "binary"  ? mesh::Plot3DFormat::Binary
                                                     : mesh::Plot3DFormat::Unformatted;
        mesh::writePlot3D(mesh_out, {m.block}, fmtv, m.block.dimension() == 2);
        fmt::print("wrote {}\n", mesh_out);
      }
      if (!modes_out.empty()) {
        if (c.text("wing.modes_file").empty())
          throw std::invalid_argument(c.source() + ": --modes needs wing.modes_file (the wing's mode table)");
        analysis::writeWallModes(modes_out, m, analysis::wingOptionsFromCase(c, {}).wing);
        fmt::print("wrote {}\n", modes_out);
      }
      return 0;
    }
    if (out_dir.empty()) out_dir = defaultOutDir(case_path);
    using analysis::AnalysisType;
    const AnalysisType type = analysis::analysisTypeFromCase(c);
    if (!restart_dir.empty() && type != AnalysisType::Aeroelastic)
      throw std::invalid_argument(c.source() + ": --restart applies to analysis.type = \"aeroelastic\" only, not \"" +
                                  c.text("analysis.type") + "\"");
    // One run per output folder (io::OutputLock).
    io::ensureDirectory(out_dir);
    const io::OutputLock lock(out_dir);
    // Every run stops cleanly on SIGINT/SIGTERM: it writes what it has and exits with 130.
    installStopHandlers();
    analysis::RunControl control;
    control.restart_dir = restart_dir;
    control.stop = &g_stop_signal;
    control.progress = !quiet;
    control.continue_command = "aeromol run " + shellQuote(case_path) + " --out " + shellQuote(out_dir);
    for (const auto& o : overrides) control.continue_command += " --set " + shellQuote(o);
    control.continue_command += " --restart " + shellQuote(out_dir);
    const analysis::RunOutcome outcome = analysis::withDiscretization(c, [&](const auto& disc) {
      if (type == AnalysisType::Forced || type == AnalysisType::Pulse)
        return analysis::runForcedAnalysis(c, disc, out_dir, !quiet, control);
      if (type == AnalysisType::Aeroelastic) return analysis::runAeroelasticAnalysis(c, disc, out_dir, !quiet, control);
      return analysis::runSteadyAnalysis(c, disc, out_dir, !quiet, control);
    });
    fmt::print("{}\n", outcome.message);
    return outcome.exit_code;
  } catch (const io::IoError& e) {
    fmt::print(stderr, "aeromol: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "aeromol: {}\n", e.what());
    return 1;
  }
}
