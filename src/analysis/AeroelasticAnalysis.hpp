#pragma once
// Analysis type "aeroelastic": steady start, time marching of the coupled problem by the case's
// coupling scheme (coupling/AeroelasticScheme.hpp; the typical section of analysis/SectionAeroelastic.hpp
// or, on a C-H wing mesh, the wing of analysis/WingAeroelastic.hpp),
// modal identification of the generalized displacements (eq. 9), and the outputs: history.csv,
// summary.json (modes, identified damping and frequency per signal, SUNDIALS statistics),
// checkpoint.bin (every N steps, on failure and on SIGINT/SIGTERM).
#include "analysis/Discretization.hpp"
#include "analysis/ModalIdentification.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "analysis/WingAeroelastic.hpp"
#include "analysis/SteadyAnalysis.hpp"
#include "io/Case.hpp"

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aeromol::analysis {


// [structure], [aeroelastic], [coupling], [motion] and [time] of the case.
SectionAeroelasticOptions sectionOptionsFromCase(const io::Case& c);
// [wing] and the initial conditions, with the march options taken from `march`.
WingAeroelasticOptions wingOptionsFromCase(const io::Case& c, const AeroelasticMarchOptions& march);

// What the outputs say about the structural model of an aeroelastic run (section or wing): the
// reference frequency that damping and frequency are reported in, the wind-off modes, and the
// parameters of the run (Qbar, or Q/Q_ref with the dimensional free stream and V*).
struct ModalDescription {
  double omega_alpha_flow = 0.0;       // reference frequency omega_alpha c / a_inf
  double seconds_per_flow_time = 0.0;  // c / a_inf in seconds
  std::vector<double> wind_off_flow;   // wind-off frequency of each mode, flow units
  std::string modes_text;              // one line for the console
  std::string label;                   // "Qbar = 0.5", "Q/Q_ref = 1 (V* = 0.37)"
  nlohmann::json parameters, wind_off_modes;
};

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
