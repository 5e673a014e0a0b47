#pragma once
// A structured curvilinear block of grid nodes. Nodes are always stored with three coordinates so
// that 2-D and 3-D meshes share the same container: a 2-D block has nk == 1 and z == 0, and the
// solver is instantiated with a dimension template (Dim = 2 or 3) that reads only the first Dim
// coordinates and index directions (see docs/layout.md).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace aeromol::mesh {

using Vec3 = std::array<double, 3>;

class StructuredBlock {
public:
  StructuredBlock() = default;
  StructuredBlock(int ni, int nj, int nk = 1);

  int ni() const { return dims_[0]; }
  int nj() const { return dims_[1]; }
  int nk() const { return dims_[2]; }
  const std::array<int, 3>& dims() const { return dims_; }
  // Spatial dimension: 2 when the block is one node plane thick, otherwise 3.
  int dimension() const { return dims_[2] == 1 ? 2 : 3; }
  std::size_t nodeCount() const { return xyz_.size(); }

  std::size_t index(int i, int j, int k = 0) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims_[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims_[1]) * static_cast<std::size_t>(k));
  }
  Vec3& at(int i, int j, int k = 0) { return xyz_[index(i, j, k)]; }
  const Vec3& at(int i, int j, int k = 0) const { return xyz_[index(i, j, k)]; }

  std::vector<Vec3>& nodes() { return xyz_; }
  const std::vector<Vec3>& nodes() const { return xyz_; }

private:
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<Vec3> xyz_;
};

}  // namespace aeromol::mesh
