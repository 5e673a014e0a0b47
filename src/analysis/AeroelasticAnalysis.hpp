#pragma once
// Analysis type "aeroelastic": steady start, time marching of the coupled problem by the case's
// coupling scheme (coupling/AeroelasticScheme.hpp; the typical section of analysis/SectionAeroelastic.hpp),
// modal identification of the generalized displacements (eq. 9), and the outputs: history.csv,
// summary.json (modes, identified damping and frequency per signal, SUNDIALS statistics),
// checkpoint.bin (every N steps, on failure and on SIGINT/SIGTERM).
#include "analysis/Discretization.hpp"
#include "analysis/ModalIdentification.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "analysis/SteadyAnalysis.hpp"
#include "io/Case.hpp"

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aeromol::analysis {


// [structure], [aeroelastic], [coupling], [motion] and [time] of the case.
SectionAeroelasticOptions sectionOptionsFromCase(const io::Case& c);

template <int Dim>
RunOutcome runAeroelasticAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                                  bool verbose, const RunControl& control);

// Identification of q(t) sampled at t (flow time) with time measured in 1/omega_alpha
// (tau = omega_alpha_flow t), so that sigma and omega come out as sigma/omega_alpha and
// omega/omega_alpha. Samples before tau = fit_start are skipped.
ModalFit identifyInOmegaAlphaUnits(const std::vector<double>& t, const std::vector<double>& q, double omega_alpha_flow,
                                   double fit_start, int modes);
nlohmann::json toJson(const ModalFit& f);

}  // namespace aeromol::analysis
