#pragma once
// `aeromol flutter CASE [--mach LIST]`: the linear flutter analysis (analysis/FlutterAnalysis.hpp)
// at the case's Mach number, or at each Mach number of the list (one steady state and one
// linearization each, in DIR/mach_<M>/), and the boundary: flutter Qbar, speed index and
// frequency vs Mach (DIR/flutter.json `points`, boundary.csv, boundary.svg).
#include <atomic>
#include <string>
#include <vector>

namespace aeromol::app {

struct FlutterRequest {
  std::string case_path, out_dir;
  std::vector<std::string> overrides;
  std::vector<double> mach;  // empty: the case's flow.mach only
  std::string restart_dir;   // continue the greedy basis of DIR/flutter_checkpoint.bin (one Mach number only)
  bool verbose = true;
  const std::atomic<int>* stop = nullptr;
};

int runFlutter(const FlutterRequest& r);

}  // namespace aeromol::app
