#pragma once
// Analysis type "forced": steady solution, then forced harmonic plunge and/or pitch at each
// reduced frequency of the case, generalized aerodynamic forces A_ij(k) (docs/gaf.md), written to
// gaf.csv, history_<mode>_k<k>.csv and summary.json ("gaf").
#include "analysis/SteadyAnalysis.hpp"
#include "io/Case.hpp"

namespace aeromol::analysis {

template <int Dim>
RunOutcome runForcedAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                             bool verbose, const RunControl& control = {});

}  // namespace aeromol::analysis
