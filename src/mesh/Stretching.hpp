#pragma once
// One-dimensional node distributions shared by the mesh generators.
#include <vector>

namespace aeromol::mesh {

// Ratio r of a geometric series with first step h and n steps summing to L (throws if h n >= L).
double geometricRatio(double h, int n, double L);

// n + 1 node positions from 0 to L, geometric from the first step h.
std::vector<double> geometricDistribution(double h, int n, double L);

// n + 1 node positions from 0 to L whose steps grow geometrically from h and then stay at hmax:
// steps min(h r^k, hmax), with r chosen so that they sum to L. Throws unless h <= hmax and the
// n steps can reach L (h + (n - 1) hmax > L). A shed wake keeps its resolution this way far
// downstream, where a plain geometric series makes cells of several chords.
std::vector<double> cappedGeometricDistribution(double h, int n, double L, double hmax);

// Fewest steps with which cappedGeometricDistribution(h, n, L, hmax) reaches L: the smallest n with
// h + (n - 1) hmax > L.
int cappedStepsNeeded(double h, double L, double hmax);

// n + 1 node positions from 0 to L with the first step h0 and the last h1 (to round-off, where
// reachable): Vinokur's two-sided tanh stretching (J. Comput. Phys. 50, 1983), which varies the
// step smoothly, with its inputs corrected so that the end steps are the requested ones. The
// sine form is used when the requested steps are coarser than uniform.
std::vector<double> twoSidedDistribution(double h0, double h1, int n, double L);

}  // namespace aeromol::mesh
