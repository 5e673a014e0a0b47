#include "structure/SurfaceSpline.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

namespace aeromol::structure {
namespace {

// r^2 ln r in units of the site scale (ln r^2 / 2 avoids the square root); 0 at r = 0.
double kernel(double du, double dv) {
  const double r2 = du * du + dv * dv;
  return r2 > 0.0 ? 0.5 * r2 * std::log(r2) : 0.0;
}

}  // namespace

SurfaceSpline::SurfaceSpline(std::vector<PlanePoint> points, const Eigen::MatrixXd& values)
    : points_(std::move(points)) {
  const auto n = static_cast<Eigen::Index>(points_.size());
  if (n < 3 || values.rows() != n)
    throw std::invalid_argument(
        fmt::format("surface spline: need at least 3 points and one value row per point (got {} points, {} rows)", n,
                    values.rows()));
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const auto& p : points_) {
    umin = std::min(umin, p[0]);
    umax = std::max(umax, p[0]);
    vmin = std::min(vmin, p[1]);
    vmax = std::max(vmax, p[1]);
  }
  scale_ = std::max(umax - umin, vmax - vmin);
  if (!(scale_ > 0.0)) throw std::invalid_argument("surface spline: the points coincide");
  // The spline's linear system [K P; P^T 0] [c; a] = [f; 0] in scaled coordinates (the weights
  // then carry the scale; evaluation uses the same coordinates).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 3, n + 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& pi = points_[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto& pj = points_[static_cast<std::size_t>(j)];
      A(i, j) = kernel((pi[0] - pj[0]) / scale_, (pi[1] - pj[1]) / scale_);
    }
    A(i, n) = A(n, i) = 1.0;
    A(i, n + 1) = A(n + 1, i) = pi[0] / scale_;
    A(i, n + 2) = A(n + 2, i) = pi[1] / scale_;
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + 3, values.cols());
  rhs.topRows(n) = values;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.rank() < n + 3)
    throw std::invalid_argument(fmt::format(
        "surface spline: singular system (rank {} of {}): two points coincide or all lie on one line", lu.rank(),
        n + 3));
  weights_ = lu.solve(rhs);
}

Eigen::VectorXd SurfaceSpline::operator()(const PlanePoint& p) const {
  const auto n = static_cast<Eigen::Index>(points_.size());
  const double u = p[0] / scale_, v = p[1] / scale_;
  Eigen::VectorXd f = weights_.row(n) + u * weights_.row(n + 1) + v * weights_.row(n + 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& q = points_[static_cast<std::size_t>(i)];
    f += kernel(u - q[0] / scale_, v - q[1] / scale_) * weights_.row(i).transpose();
  }
  return f;
}

}  // namespace aeromol::structure
