#pragma once
// Studies over coupling schemes and time steps, each run a child process (app/ChildRuns):
//   `aeromol convergence CASE --dt 0.2,0.1,0.05`: every method at every step;
//   `aeromol coupling CASE`: every coupling scheme at the case's step (or --dt).
// Both measure against one reference run (monolithic, fully implicit ESDIRK3 at a small step with
// tight stage tolerances, time.rtol = time.atol = --reference-rtol; tighter atol than ~1e-10 stalls
// Newton, whose finite-difference Jacobian products carry ~1e-5 relative error): the error of the generalized displacements (max over t and modes of
// |q_i - q_i,ref| / max |q_i,ref|, at the common output times) and of the identified sigma/omega_alpha
// and omega/omega_alpha of both modes; observed orders between successive steps, Richardson
// estimates of sigma and omega from the two finest steps; CSV, JSON and SVG plots
// (error vs step, error vs wall time).
#include <atomic>
#include <string>
#include <vector>

namespace aeromol::app {

struct StudyRequest {
  std::string kind;  // "convergence" or "coupling" (names the outputs)
  std::string case_path, out_dir, executable;
  std::vector<std::string> overrides;
  std::vector<std::string> methods;  // see methodOverrides()
  std::vector<double> dt;            // empty: the case's aeroelastic.dt
  double case_dt = 0.1;
  double reference_dt = 0.0;  // 0: min(dt) / 4
  double reference_rtol = 1e-10;
  int jobs = 0;        // 0: the number of cores
  bool reuse = false;  // keep runs whose summary.json shows success
  std::string signal = "q2";
  int fit_modes = 2;
  double fit_start = 5.0;
  const std::atomic<int>* stop = nullptr;  // a signal: forwarded to the running runs, exit 130
};

// Known methods and the case keys that select them: staggered, stm, stm-hermite (the STM scheme
// with the cubic Hermite mesh path, coupling.mesh_trajectory), subiterated-aitken,
// subiterated-iqn-ils, monolithic-imex, monolithic-implicit (ESDIRK3), monolithic-sdirk2,
// monolithic-trbdf2, monolithic-bdf (CVODE, adaptive), monolithic-erk (explicit, small steps only).
std::vector<std::string> methodOverrides(const std::string& method);
// Order of accuracy each method is designed for (0: none, e.g. adaptive BDF).
int designOrder(const std::string& method);
std::vector<std::string> knownMethods();

int runStudy(const StudyRequest& r);

}  // namespace aeromol::app
