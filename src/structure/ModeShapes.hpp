#pragma once
// Mode shapes as displacement fields: S_j(x) per unit generalized coordinate q_j at a fixed set of
// points (the mesh nodes, or the wall faces' centres where the generalized forces are integrated),
// for any number of modes. Every modal superposition of the code, x = x0 + Σ_j q_j S_j (paper
// eq. 6's coordinates mapped onto the surface), goes through superpose(), which sums in mode
// order from zero, so a 2-mode and an n-mode case take the same path.
// The typical section's coupled modes are rigid motions of the section (sectionDisplacement);
// finite-element modes interpolated onto the wall are the other source.
#include "structure/ModalModel.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace aeromol::structure {

using Vec3 = std::array<double, 3>;
using PointField = std::vector<Vec3>;  // one displacement per point

class ModeShapes {
public:
  ModeShapes() = default;
  // shapes[j][p]: displacement of point p per unit q_j; every mode has the same point count.
  explicit ModeShapes(std::vector<PointField> shapes);

  std::size_t modeCount() const { return shapes_.size(); }
  std::size_t pointCount() const { return shapes_.empty() ? 0 : shapes_.front().size(); }
  const PointField& operator[](std::size_t j) const { return shapes_[j]; }
  const std::vector<PointField>& fields() const { return shapes_; }

  // Σ_j q[j] S_j at point p (q: modeCount() values).
  Vec3 at(std::size_t p, const double* q) const {
    Vec3 s{0.0, 0.0, 0.0};
    for (std::size_t j = 0; j < shapes_.size(); ++j)
      for (int a = 0; a < 3; ++a) s[a] += q[j] * shapes_[j][p][a];
    return s;
  }
  // Σ_j q[j] S_j at every point.
  PointField superpose(const double* q) const;
  PointField superpose(const Eigen::VectorXd& q) const;  // reads the first modeCount() entries

private:
  std::vector<PointField> shapes_;
};

// Linearized rigid motion of a typical section per unit q of `mode` at x: plunge h (down, in
// semichords) and pitch alpha (nose up) about the elastic axis at x_ea (chords from the leading edge).
Vec3 sectionDisplacement(const Vec3& x, const SectionMode& mode, double x_ea);

// The section's modes at `points`; points whose `moves` flag is false get zero displacement (empty
// `moves`: every point moves).
ModeShapes sectionModeShapes(const std::vector<Vec3>& points, const std::vector<SectionMode>& modes, double x_ea,
                             const std::vector<bool>& moves = {});

}  // namespace aeromol::structure
