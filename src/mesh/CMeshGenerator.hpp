#pragma once
// Built-in C-mesh generator for airfoil sections (2-D, unit span).
//   i: wrap-around, from the lower wake outflow (i = 0) along the lower wake, around the airfoil
//      from the lower trailing edge through the leading edge to the upper trailing edge, and along
//      the upper wake (i = ni-1); j: outward. The block is right-handed (positive cell areas).
// Construction: cosine clustering on the surface (fine at leading and trailing edges), geometric
// stretching along the wake and away from the wall; wall-orthogonal Hermite lines to a C-shaped
// outer boundary (semicircle about the trailing edge plus straight downstream lines); then
// elliptic smoothing (Winslow equations with control functions taken from the algebraic grid and
// smoothed along i), which keeps the wall spacing but removes the algebraic grid's kinks.
#include "mesh/Airfoil.hpp"
#include "mesh/StructuredBlock.hpp"

namespace aeromol::mesh {

struct CMeshSpec {
  int ni = 159;
  int nj = 49;
  int airfoil_points = 111;     // nodes on the airfoil surface (trailing edge counted twice)
  double far_field = 15.0;      // outer boundary distance in chords
  double wall_spacing = 0.004;  // first cell height at the wall, chords
  int smoothing_iterations = 300;
  double wake_max_spacing = 0.0;  // largest step along the wake cut, chords (0: plain geometric)
  // Largest step along the outward (j) lines, chords (0: plain geometric to the far field). With a
  // cap the nodes are placed by arc length along each line, geometric from the wall spacing.
  double normal_max_spacing = 0.0;
  // First cell height across the wake cut, chords (0: wall_spacing). Reached geometrically over
  // the first kWakeSpacingBlend wake nodes behind the trailing edge, from the trailing edge's own
  // first cell (trailing_edge_spacing, else wall_spacing). It sets the cross-stream resolution of
  // the shed vortex sheet separately from the wall's (docs/linear-flutter.md: the flutter point
  // depends on the first cells' height).
  double wake_cut_spacing = 0.0;
  // First cell height at the trailing edge, chords (0: wall_spacing), reached geometrically in x
  // from wall_spacing over the last kEdgeRegion chords of both surfaces (and the start of the
  // wake's blend): the trailing edge's cells separately from the rest of the wall's.
  double trailing_edge_spacing = 0.0;
  // The same at the leading edge, over the first kEdgeRegion chords of both surfaces.
  double leading_edge_spacing = 0.0;
  // Surface steps (arc length, chords) of the first interval at the leading and at the trailing
  // edge. With either set (> 0), each surface's points are placed by arc length with Vinokur's
  // two-sided tanh stretching between these steps; an unset one takes the step the default
  // distribution has there for this airfoil_points. Both 0: the default, cosine in x blended with
  // a half-cosine. It sets the chordwise resolution at the edges independently of the count.
  double leading_edge_surface_step = 0.0;
  double trailing_edge_surface_step = 0.0;
};
constexpr int kWakeSpacingBlend = 4;
constexpr double kEdgeRegion = 0.1;

StructuredBlock generateCMesh(const Airfoil& airfoil, const CMeshSpec& spec);

// First-node index of the trailing edge on the lower surface: (ni - airfoil_points) / 2.
inline int trailingEdgeIndex(const CMeshSpec& s) { return (s.ni - s.airfoil_points) / 2; }

}  // namespace aeromol::mesh
