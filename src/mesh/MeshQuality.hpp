#pragma once
// Mesh-quality summary of one structured block, computed from its BlockMetrics (volumes come from
// computeMetrics; they are not recomputed here). Works for 2-D (nk == 1) and 3-D blocks.
//
// Definitions (per cell):
//   aspect ratio  longest / shortest of the cell's mean edge lengths along the index directions
//                 (the mean of the 2 (2-D) or 4 (3-D) edges running in each direction);
//                 +inf if an edge direction has zero length.
//   skew          at every cell corner, the deviation |angle - 90 deg| of the angle between each
//                 pair of index-direction edges meeting there; the cell value is the maximum.
//   volume ratio  max(V_a, V_b) / min(V_a, V_b) over pairs of face neighbours; pairs involving a
//                 non-positive volume are skipped (those cells show up in min_volume).
#include "mesh/Metrics.hpp"
#include "mesh/StructuredBlock.hpp"

#include <cstddef>
#include <string>

namespace aeromol::mesh {

struct MeshQualityReport {
  double min_volume = 0.0, max_volume = 0.0;
  CellIndex min_volume_cell;
  double max_aspect_ratio = 1.0;
  CellIndex max_aspect_cell;
  double max_skew_deg = 0.0;  // max deviation of the angle between index-direction cell edges from 90 degrees
  CellIndex max_skew_cell;
  double max_volume_ratio = 1.0;  // max ratio of volumes of neighbouring cells
  std::size_t cells = 0;
  int dim = 2;

  // Multi-line human-readable summary (cell indices 0-based, as in requirePositiveVolumes).
  std::string toText() const;
};

// Throws std::invalid_argument if the metrics do not belong to the block.
MeshQualityReport assessMesh(const StructuredBlock& block, const BlockMetrics& metrics);

// Refuses (one line naming `what` and both nodes) a grid edge of zero length: two neighbouring
// nodes at the same place make a face of zero area, whose normal is undefined (the residual would
// be non-finite later, far from the cause).
void requireDistinctNeighbours(const StructuredBlock& block, const std::string& what);

}  // namespace aeromol::mesh
