#pragma once
// Built-in C-H mesh generator for a semispan wing mounted on a wall (the paper's Fig. 12 topology).
//   i, j: as the 2-D C-mesh (CMeshGenerator.hpp): i wraps from the lower wake outflow around the
//         section to the upper wake outflow, j runs outward;
//   k:    spanwise, from the root plane z = 0 (a symmetry plane: the tunnel wall) through the tip
//         plane k = tip_plane (z = semispan) to the outer span boundary at z = semispan + far field.
// Each spanwise plane is the 2-D C-mesh of the section, drawn once about a unit-chord section and
// placed per plane: scaled to the local chord and moved to the local leading edge near the wall,
// blended smoothly into the fixed outer mesh (the root section's), so the outer boundary is one
// shape for all planes. Beyond the tip the section is collapsed to zero thickness (the wall nodes
// are moved onto the chord line and the move fades out along j), so the j = 0 surface there is a
// cut between its upper and lower halves (the H continuation); the cell layer between the tip plane
// and the first collapsed plane closes the tip. Lengths are in root chords.
#include "mesh/Airfoil.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "mesh/StructuredBlock.hpp"

#include <vector>

namespace aeromol::mesh {

// Trapezoidal planform, lengths in root chords; x streamwise, z spanwise.
struct WingPlanform {
  double semispan = 0.762 / 0.5587;  // AGARD 445.6: 0.762 m semispan, 0.5587 m root chord
  double taper = 0.3682 / 0.5587;    // tip chord / root chord
  double sweep_quarter_chord_deg = 45.0;

  double chord(double z) const;        // local chord at span station z (tip chord beyond the tip)
  double leadingEdge(double z) const;  // x of the local leading edge (the tip's beyond the tip)
  double area() const { return 0.5 * semispan * (1.0 + taper); }
};

struct CHMeshSpec {
  CMeshSpec section;           // ni, nj, airfoil_points, far_field (root chords), wall_spacing, smoothing
  int nk = 41;                 // spanwise planes in all
  int tip_plane = 24;          // index of the plane at the tip (planes 0..tip_plane carry the wing)
  double root_spacing = 0.04;  // spanwise step at the root, root chords
  double tip_spacing = 0.015;  // spanwise step at the tip, on both sides of it, root chords
};

// The spanwise node positions z_k, k = 0 .. nk-1.
std::vector<double> spanStations(const WingPlanform& p, const CHMeshSpec& s);

StructuredBlock generateCHMesh(const Airfoil& airfoil, const WingPlanform& planform, const CHMeshSpec& spec);

}  // namespace aeromol::mesh
