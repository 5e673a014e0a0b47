#include "motion/MeshMotion.hpp"

#include <algorithm>
#include <cmath>
#include <random>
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

PiecewiseLinearMotion::PiecewiseLinearMotion(mesh::StructuredBlock reference)
    : reference_(std::move(reference)), x0_(reference_.nodes()), x1_(reference_.nodes()) {}

void PiecewiseLinearMotion::set(double t0, std::vector<Vec3> x0, double t1, std::vector<Vec3> x1) {
  if (!(t1 > t0)) throw std::invalid_argument("PiecewiseLinearMotion: segment must have t1 > t0");
  if (x0.size() != reference_.nodeCount() || x1.size() != reference_.nodeCount())
    throw std::invalid_argument("PiecewiseLinearMotion: node count differs from the mesh");
  t0_ = t0;
  t1_ = t1;
  x0_ = std::move(x0);
  x1_ = std::move(x1);
  v0_.clear();
  v1_.clear();
}

void PiecewiseLinearMotion::setHermite(double t0, std::vector<Vec3> x0, std::vector<Vec3> v0, double t1,
                                       std::vector<Vec3> x1, std::vector<Vec3> v1) {
  if (v0.size() != reference_.nodeCount() || v1.size() != reference_.nodeCount())
    throw std::invalid_argument("PiecewiseLinearMotion: node velocity count differs from the mesh");
  set(t0, std::move(x0), t1, std::move(x1));
  v0_ = std::move(v0);
  v1_ = std::move(v1);
}

void PiecewiseLinearMotion::evaluate(double t, std::vector<Vec3>& x, std::vector<Vec3>& xdot) const {
  const double h = t1_ - t0_, s = (t - t0_) / h, rate = 1.0 / h;
  x.resize(x0_.size());
  xdot.resize(x0_.size());
  if (!v0_.empty()) {
    // Cubic Hermite basis on s in [0, 1] and its derivatives.
    const double h00 = (2 * s - 3) * s * s + 1, h10 = ((s - 2) * s + 1) * s, h01 = (3 - 2 * s) * s * s,
                 h11 = (s - 1) * s * s;
    const double d00 = 6 * s * (s - 1), d10 = (3 * s - 4) * s + 1, d01 = 6 * s * (1 - s), d11 = (3 * s - 2) * s;
    for (std::size_t n = 0; n < x0_.size(); ++n)
      for (int q = 0; q < 3; ++q) {
        x[n][q] = h00 * x0_[n][q] + h * h10 * v0_[n][q] + h01 * x1_[n][q] + h * h11 * v1_[n][q];
        xdot[n][q] = rate * (d00 * x0_[n][q] + d01 * x1_[n][q]) + d10 * v0_[n][q] + d11 * v1_[n][q];
      }
    return;
  }
  for (std::size_t n = 0; n < x0_.size(); ++n)
    for (int q = 0; q < 3; ++q) {
      const double d = x1_[n][q] - x0_[n][q];
      x[n][q] = x0_[n][q] + s * d;
      xdot[n][q] = rate * d;
    }
}

NodalHarmonicMotion randomInteriorMotion(const mesh::StructuredBlock& block, double fraction, unsigned seed,
                                         double omega) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ph(0.0, 2.0 * M_PI);
  std::vector<Vec3> amp(block.nodeCount(), {0, 0, 0});
  std::vector<double> phase(block.nodeCount(), 0.0);
  for (int j = 1; j < block.nj() - 1; ++j)
    for (int i = 1; i < block.ni() - 1; ++i) {
      double h = 1e300;
      for (auto [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
        h = std::min(h, std::hypot(block.at(i + di, j + dj)[0] - block.at(i, j)[0],
                                   block.at(i + di, j + dj)[1] - block.at(i, j)[1]));
      const double ax = fraction * h * u(rng), ay = fraction * h * u(rng);
      amp[block.index(i, j)] = {ax, ay, 0.0};
      phase[block.index(i, j)] = ph(rng);
    }
  return NodalHarmonicMotion(block, amp, phase, omega);
}

}  // namespace aeromol::motion
