#include "structure/ModeShapes.hpp"

#include <stdexcept>

namespace aeromol::structure {

ModeShapes::ModeShapes(std::vector<PointField> shapes) : shapes_(std::move(shapes)) {
  for (const auto& s : shapes_)
    if (s.size() != shapes_.front().size())
      throw std::invalid_argument("mode shapes: every mode needs one displacement per point");
}

PointField ModeShapes::superpose(const double* q) const {
  PointField d(pointCount(), {0.0, 0.0, 0.0});
  for (std::size_t j = 0; j < shapes_.size(); ++j)
    for (std::size_t p = 0; p < d.size(); ++p)
      for (int a = 0; a < 3; ++a) d[p][a] += q[j] * shapes_[j][p][a];
  return d;
}

PointField ModeShapes::superpose(const Eigen::VectorXd& q) const {
  if (static_cast<std::size_t>(q.size()) < modeCount())
    throw std::invalid_argument("mode shapes: fewer generalized coordinates than modes");
  return superpose(q.data());
}

Vec3 sectionDisplacement(const Vec3& x, const SectionMode& m, double x_ea) {
  return {m.alpha * x[1], -0.5 * m.h_over_b - m.alpha * (x[0] - x_ea), 0.0};
}

ModeShapes sectionModeShapes(const std::vector<Vec3>& points, const std::vector<SectionMode>& modes, double x_ea,
                             const std::vector<bool>& moves) {
  if (!moves.empty() && moves.size() != points.size())
    throw std::invalid_argument("section mode shapes: one moving flag per point");
  std::vector<PointField> shapes(modes.size(), PointField(points.size(), {0.0, 0.0, 0.0}));
  for (std::size_t j = 0; j < modes.size(); ++j)
    for (std::size_t p = 0; p < points.size(); ++p)
      if (moves.empty() || moves[p]) shapes[j][p] = sectionDisplacement(points[p], modes[j], x_ea);
  return ModeShapes(std::move(shapes));
}

}  // namespace aeromol::structure
