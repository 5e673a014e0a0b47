#pragma once
// Boundary segments of a structured block and the automatic recognition of a C-mesh's topology
// (wall, wake cut, far field) from its coordinates, for generated and for Plot3D grids alike.
#include "mesh/StructuredBlock.hpp"

#include <array>
#include <string>
#include <vector>

namespace aeromol::flow {

enum class BoundaryKind {
  Wall,      // slip wall, moving with the grid (ghost state mirrored about the relative normal velocity)
  FarField,  // characteristic far field (Riemann invariants normal to the boundary)
  CMeshCut,  // wake cut of a C-mesh: cell (i, j=0) faces cell (nci-1-i, j=0)
  Symmetry   // symmetry plane (a wall that does not move)
};

const char* toString(BoundaryKind k);

struct BoundarySegment {
  int dir = 1;                                  // index direction normal to the block face
  int side = 0;                                 // 0: min face, 1: max face
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};  // half-open cell ranges in the tangential directions
  BoundaryKind kind = BoundaryKind::FarField;
};

struct BoundaryLayout {
  std::vector<BoundarySegment> segments;
  // C-mesh description (node indices of the trailing edge on the lower and upper surface).
  int te_lower_node = -1, te_upper_node = -1;
  std::string describe() const;
};

// Recognises a C-mesh: j = 0 nodes that coincide with their mirror (ni-1-i) form the wake cut, the
// rest of j = 0 is the wall, all other block faces are far field. Throws (one line naming `what`)
// if the grid is not of that type.
BoundaryLayout detectCMesh(const mesh::StructuredBlock& block, const std::string& what);

}  // namespace aeromol::flow
