// aeromol command line: `aeromol run CASE.toml [--out DIR] [--set key=value ...]` and helpers.
#include "analysis/Setup.hpp"
#include "analysis/AeroelasticAnalysis.hpp"
#include "analysis/ForcedAnalysis.hpp"
#include "analysis/SteadyAnalysis.hpp"
#include "io/Case.hpp"
#include "mesh/Plot3D.hpp"

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

namespace {

// The one piece of process-wide state: a signal handler can only set a flag. Long analyses poll
// it, write a checkpoint and stop.
std::atomic<int> g_stop_signal{0};
extern "C" void onStopSignal(int sig) { g_stop_signal.store(sig); }

std::string defaultOutDir(const std::string& case_path) {
  return "results/" + std::filesystem::path(case_path).stem().string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace aeromol;
  CLI::App app{
      "aeromol: computational aeroelasticity with the Euler equations on structured deforming meshes.\n"
      "Case files are TOML; every key is listed by `aeromol keys` (docs/case-reference.md)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "aeromol 0.1.0");

  std::string case_path, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run the analysis selected by the case's [analysis] type: steady, forced, pulse, aeroelastic.\n"
                                        "Writes DIR/summary.json, surface.csv, residual.csv, flow.vts, state.bin.");
  run->add_option("case", case_path, "Case file (TOML)")->required();
  run->add_option("--out", out_dir, "Output directory (default results/<case name>)");
  run->add_option("--set", overrides, "Override a case key with type checking, e.g. --set flow.mach=0.5 "
                                      "--set flow.alpha_deg=1.25 --set mesh.ni=97 (repeatable)")
      ->type_name("KEY=VALUE");
  run->add_flag("-q,--quiet", quiet, "Print only the final line");
  std::string restart_dir;
  run->add_option("--restart", restart_dir, "Continue an aeroelastic run from DIR/checkpoint.bin");

  std::string mesh_out, mesh_format = "unformatted";
  auto* meshcmd = app.add_subcommand("mesh", "Build the case's mesh, print its quality report and boundary layout, "
                                             "optionally write it as Plot3D.");
  meshcmd->add_option("case", case_path, "Case file (TOML)")->required();
  meshcmd->add_option("--set", overrides, "Override a case key (repeatable)")->type_name("KEY=VALUE");
  meshcmd->add_option("--write", mesh_out, "Write the mesh to this Plot3D file");
  meshcmd->add_option("--format", mesh_format, "Plot3D format: formatted, unformatted (Fortran records) or binary")
      ->check(CLI::IsMember({"formatted", "unformatted", "binary"}));

  auto* keys = app.add_subcommand("keys", "Print every case key with its type, default, allowed values and meaning "
                                          "(Markdown).");

  CLI11_PARSE(app, argc, argv);
  try {
    if (keys->parsed()) {
      std::cout << io::caseReferenceMarkdown();
      return 0;
    }
    const io::Case c = io::Case::fromFile(case_path, overrides);
    if (meshcmd->parsed()) {
      const auto m = analysis::buildMesh(c);
      fmt::print("mesh: {} ({} cells)\n{}{}\n", m.origin, m.metrics.cellCount(), m.layout.describe(),
                 m.quality.toText());
      if (!mesh_out.empty()) {
        const auto fmtv = mesh_format == "formatted"     ? mesh::Plot3DFormat::Formatted
                          : mesh_format == "binary"      ? mesh::Plot3DFormat::Binary
                                                         : mesh::Plot3DFormat::Unformatted;
        mesh::writePlot3D(mesh_out, {m.block}, fmtv, true);
        fmt::print("wrote {}\n", mesh_out);
      }
      return 0;
    }
    if (out_dir.empty()) out_dir = defaultOutDir(case_path);
    const std::string type = c.text("analysis.type");
    analysis::RunOutcome outcome;
    if (type == "steady") outcome = analysis::runSteadyAnalysis(c, out_dir, !quiet);
    else if (type == "forced" || type == "pulse") outcome = analysis::runForcedAnalysis(c, out_dir, !quiet);
    else if (type == "aeroelastic") {
      std::signal(SIGINT, onStopSignal);
      std::signal(SIGTERM, onStopSignal);
      analysis::AeroelasticRunControl control;
      control.restart_dir = restart_dir;
      control.stop = &g_stop_signal;
      control.progress = !quiet;
      outcome = analysis::runAeroelasticAnalysis(c, out_dir, !quiet, control);
    }
    if (!restart_dir.empty() && type != "aeroelastic")
      throw std::invalid_argument("--restart applies to analysis.type = \"aeroelastic\" only");
    fmt::print("{}\n", outcome.message);
    return outcome.exit_code;
  } catch (const std::exception& e) {
    fmt::print(stderr, "aeromol: {}\n", e.what());
    return 1;
  }
}
