#pragma once
// A small C-H wing mesh for unit tests (the AGARD 445.6 planform and section): `section` points
// around each section with `airfoil` on it, `nj` outward, `nk` spanwise planes with the tip at
// plane `tip`, the far field `far_field` root chords away.
#include "analysis/Setup.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/WingMeshGenerator.hpp"

namespace aeromol::testing {

inline mesh::CHMeshSpec smallWingSpec(int section, int airfoil, int nj, int nk, int tip, double far_field,
                                      double root_spacing, double tip_spacing) {
  mesh::CHMeshSpec s;
  s.section.ni = section;
  s.section.nj = nj;
  s.section.airfoil_points = airfoil;
  s.section.smoothing_iterations = 50;
  s.section.far_field = far_field;
  s.nk = nk;
  s.tip_plane = tip;
  s.root_spacing = root_spacing;
  s.tip_spacing = tip_spacing;
  return s;
}

inline const mesh::Airfoil& agardSection() {
  static const mesh::Airfoil a = mesh::Airfoil::byName("naca65a004-agard765", analysis::airfoilDataDirectory());
  return a;
}

inline mesh::StructuredBlock smallWing(const mesh::CHMeshSpec& spec) {
  return mesh::generateCHMesh(agardSection(), mesh::WingPlanform{}, spec);
}

}  // namespace aeromol::testing
