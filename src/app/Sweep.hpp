#pragma once
// `aeromol sweep CASE --qbar ...`: aeroelastic transients at several Qbar, run as parallel child
// processes of this executable (one per core; each isolated, each with its own checkpoint), then
// damping and frequency vs Qbar (sweep.csv, sweep.json, sweep.svg) and the flutter Qbar by
// quadratic interpolation of the dominant mode's damping through zero.
#include <atomic>
#include <string>
#include <vector>

namespace aeromol::app {

struct SweepRequest {
  std::string case_path, out_dir, executable;
  std::vector<std::string> overrides;
  std::vector<double> qbar;  // the swept values: Qbar, or Q/Q_ref with q_ratio
  // --q-ratio: the wing's dynamic pressure as a multiple of its reference (wing.q_ratio) instead
  // of the typical section's Qbar; the flutter object then adds V* and omega_f/omega_alpha.
  bool q_ratio = false;
  int jobs = 0;              // 0: the number of cores
  bool auto_refine = false;  // add points until the crossing is bracketed and refined
  double resolution = 0.05;  // refine until the bracket is at most this wide
  int max_points = 12;
  std::string signal = "q2";  // generalized displacement whose fit gives the damping
  int fit_modes = 2;
  double fit_start = 5.0;     // identification window start, tau = omega_alpha t
  bool collect_only = false;  // do not run: re-identify the histories already in out_dir
  const std::atomic<int>* stop = nullptr;  // a signal: forwarded to the running points, exit 130
};

// "0.2,0.3,0.5" or "0.2:0.8:0.1" (inclusive range). Throws std::invalid_argument naming the text.
std::vector<double> parseQbarList(const std::string& text);
// The same syntax for any option (the message names `option`); positive: refuse values <= 0.
std::vector<double> parseNumberList(const std::string& text, const std::string& option, bool positive = true);

int runSweep(const SweepRequest& r);

}  // namespace aeromol::app
