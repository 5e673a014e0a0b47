#pragma once
// Analysis type "steady": on the case's discretization (analysis/Discretization.hpp), converges the
// steady Euler solution and writes summary.json, surface.csv, residual.csv, flow.vts and the
// final (or last good) state.
#include "flow/Gas.hpp"
#include "io/Case.hpp"
#include "io/Output.hpp"

#include <string>

namespace aeromol::analysis {

struct RunOutcome {
  int exit_code = 0;    // 0 converged, 2 not converged or stopped on a non-physical state
  std::string message;  // one line for the terminal
};

// Density, velocity, pressure, Mach number and Cp per cell (conserved state U) for VTK output.
template <int Dim>
std::vector<io::CellField> flowFields(const std::vector<double>& U, const flow::FreeStream& fs, std::size_t cells);

template <int Dim> struct FlowDiscretization;
template <int Dim>
RunOutcome runSteadyAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                             bool verbose);

}  // namespace aeromol::analysis
