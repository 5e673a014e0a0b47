#include "motion/MeshMotion.hpp"

#include <cmath>
#include <stdexcept>

namespace aeromol::motion {

ShapeMotion::ShapeMotion(mesh::StructuredBlock reference, std::vector<Vec3> shape, TimeFunction amplitude)
    : reference_(std::move(reference)), shape_(std::move(shape)), amplitude_(std::move(amplitude)) {
  if (shape_.size() != reference_.nodeCount()) throw std::invalid_argument("ShapeMotion: shape size");
}

void ShapeMotion::evaluate(double t, std::vector<Vec3>& x, std::vector<Vec3>& xdot) const {
  const auto [a, adot] = amplitude_(t);
  x.resize(shape_.size());
  xdot.resize(shape_.size());
  for (std::size_t n = 0; n < shape_.size(); ++n)
    for (int q = 0; q < 3; ++q) {
      x[n][q] = reference_.nodes()[n][q] + a * shape_[n][q];
      xdot[n][q] = adot * shape_[n][q];
    }
}

NodalHarmonicMotion::NodalHarmonicMotion(mesh::StructuredBlock reference, std::vector<Vec3> amplitude,
                                         std::vector<double> phase, double omega)
    : reference_(std::move(reference)), amplitude_(std::move(amplitude)), phase_(std::move(phase)), omega_(omega) {
  if (amplitude_.size() != reference_.nodeCount() || phase_.size() != reference_.nodeCount())
    throw std::invalid_argument("NodalHarmonicMotion: sizes");
}

void NodalHarmonicMotion::evaluate(double t, std::vector<Vec3>& x, std::vector<Vec3>& xdot) const {
  x.resize(phase_.size());
  xdot.resize(phase_.size());
  for (std::size_t n = 0; n < phase_.size(); ++n) {
    const double s = std::sin(omega_ * t + phase_[n]), c = std::cos(omega_ * t + phase_[n]);
    for (int q = 0; q < 3; ++q) {
      x[n][q] = reference_.nodes()[n][q] + amplitude_[n][q] * s;
      xdot[n][q] = amplitude_[n][q] * omega_ * c;
    }
  }
}

}  // namespace aeromol::motion
