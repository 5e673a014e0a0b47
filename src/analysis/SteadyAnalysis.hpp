#pragma once
// Analysis type "steady": builds the mesh and the discretization from the case, converges the
// steady Euler solution and writes summary.json, surface.csv, residual.csv, flow.vts and the
// final (or last good) state.
#include "io/Case.hpp"

#include <string>

namespace aeromol::analysis {

struct RunOutcome {
  int exit_code = 0;      // 0 converged, 2 not converged or stopped on a non-physical state
  std::string message;    // one line for the terminal
};

RunOutcome runSteadyAnalysis(const io::Case& c, const std::string& out_dir, bool verbose);

}  // namespace aeromol::analysis
