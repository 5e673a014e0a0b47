#pragma once
// Finite-volume metrics of a structured block: cell volumes (areas in 2-D), face area vectors
// (the generalized-coordinate metrics S = |grad xi| / J of the paper's eq. (1), integrated over
// each face), face centres and face grid fluxes  ∫ x_t · n dS  for moving meshes.
//
// Index conventions. Cells of a block with node dims (ni, nj, nk) number (ni-1, nj-1, max(nk-1,1)).
// Faces normal to index direction d number cells[d]+1 along d and cells[e] along the others.
// A face's area vector points towards increasing index d; for a right-handed block all volumes are
// positive. In 2-D the face "area" is a length and the volume an area (unit span).
#include "mesh/StructuredBlock.hpp"

#include <array>
#include <string>
#include <vector>

namespace aeromol::mesh {

struct CellIndex {
  int i = 0, j = 0, k = 0;
};

class BlockMetrics {
public:
  int dim = 2;
  std::array<int, 3> cells{0, 0, 1};

  std::vector<double> volume;                         // per cell
  std::vector<Vec3> cell_center;                      // per cell
  std::array<std::vector<Vec3>, 3> face_area;         // per face of each direction
  std::array<std::vector<Vec3>, 3> face_center;       // per face of each direction
  std::array<std::vector<double>, 3> face_grid_flux;  // ∫ x_t·n dS per face (0 on a fixed mesh)

  std::size_t cellCount() const { return static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]; }
  std::size_t cell(int i, int j, int k = 0) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(cells[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(k));
  }
  CellIndex cellIjk(std::size_t c) const;
  // The cells with j (wall-normal) fastest, then i, then k: the elimination order of the block
  // ILU(k) preconditioners, whose fill then follows the stiff wall-normal lines.
  std::vector<std::size_t> wallNormalFirstOrder() const {
    std::vector<std::size_t> order;
    order.reserve(cellCount());
    for (int k = 0; k < cells[2]; ++k)
      for (int i = 0; i < cells[0]; ++i)
        for (int j = 0; j < cells[1]; ++j) order.push_back(cell(i, j, k));
    return order;
  }
  // Number of faces along each index direction for faces normal to direction d.
  std::array<int, 3> faceDims(int d) const {
    std::array<int, 3> n = cells;
    n[d] += 1;
    return n;
  }
  // (i, j, k) of face f normal to direction d: the inverse of face().
  std::array<int, 3> faceIjk(int d, std::size_t f) const {
    const auto n = faceDims(d);
    return {static_cast<int>(f % n[0]), static_cast<int>((f / n[0]) % n[1]),
            static_cast<int>(f / (static_cast<std::size_t>(n[0]) * n[1]))};
  }
  std::size_t face(int d, int i, int j, int k = 0) const {
    const auto n = faceDims(d);
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(n[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(k));
  }
};

// Computes all metrics. node_velocity (one per node, may be null for a fixed mesh) gives the face
// grid fluxes as the face-averaged node velocity dotted with the face area vector.
BlockMetrics computeMetrics(const StructuredBlock& block, const std::vector<Vec3>* node_velocity = nullptr);

// Swept-volume rate dV/dt of every cell: the sum of its outward face grid fluxes (the same fluxes
// that enter the ALE residual, so that the discrete GCL holds).
void cellVolumeRates(const BlockMetrics& metrics, double* rate);

// Throws std::runtime_error naming the first cell (i, j, k, 0-based) whose volume is not positive.
void requirePositiveVolumes(const BlockMetrics& metrics, const std::string& what);

}  // namespace aeromol::mesh
