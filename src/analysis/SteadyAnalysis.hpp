#pragma once
// Analysis type "steady": on the case's discretization (analysis/Discretization.hpp), converges the
// steady Euler solution and writes summary.json, surface.csv, residual.csv, flow.vts and the
// final (or last good) state.
#include "flow/Gas.hpp"
#include "io/Case.hpp"
#include "io/Output.hpp"

#include <atomic>
#include <string>

namespace aeromol::analysis {

struct RunOutcome {
  int exit_code = 0;    // 0 converged, 2 not converged or stopped on a non-physical state, 130 signal
  std::string message;  // one line for the terminal
};

// How a run is controlled from outside.
struct RunControl {
  std::string restart_dir;                 // aeroelastic: continue from restart_dir/checkpoint.bin
  const std::atomic<int>* stop = nullptr;  // nonzero: stop, write what is done (set by a signal handler)
  bool progress = false;                   // progress bar with ETA on stderr
  std::string continue_command;            // aeroelastic: the command line that continues a stopped run
};

// Density, velocity, pressure, Mach number and Cp per cell (conserved state U) for VTK output.
template <int Dim>
std::vector<io::CellField> flowFields(const std::vector<double>& U, const flow::FreeStream& fs, std::size_t cells);

// The conserved state U (cells x nv doubles after a header of two u64: cells, nv), as state.bin.
void writeFlowState(const std::string& path, const std::vector<double>& U, std::size_t cells, int nv);

template <int Dim> struct FlowDiscretization;
template <int Dim>
RunOutcome runSteadyAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                             bool verbose, const RunControl& control = {});

}  // namespace aeromol::analysis
