#pragma once
// Flutter point from a damping sweep, as the paper does it: quadratic interpolation of the
// dominant mode's damping sigma(Qbar) through zero, using the two sweep points that bracket the
// sign change and the next nearest one.
#include <optional>
#include <vector>

namespace aeromol::analysis {

struct FlutterPoint {
  double qbar = 0.0;
  double lo = 0.0, hi = 0.0;  // the bracketing sweep points
  std::vector<double> used;   // Qbar of the points of the quadratic
};

// qbar need not be sorted; non-finite sigma values are ignored. Empty if no sign change from
// negative (stable) to positive (unstable) exists.
std::optional<FlutterPoint> flutterByQuadraticInterpolation(std::vector<double> qbar, std::vector<double> sigma);

// Next Qbar to compute when bracketing and refining automatically: outside the range in the
// direction of the crossing when unbracketed (one sweep spacing, at most), the bracket's midpoint
// while the bracket is wider than `resolution`; empty when done.
std::optional<double> nextSweepPoint(std::vector<double> qbar, std::vector<double> sigma, double resolution);

}  // namespace aeromol::analysis
