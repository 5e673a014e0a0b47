#pragma once
// The infinite-plate spline (Harder & Desmarais, J. Aircraft 9, 1972): the deflection of an
// infinite thin plate that passes through given values at given points of its plane, which is the
// thin-plate spline w(p) = a0 + a1 u + a2 v + Σ_i c_i r_i^2 ln r_i (r_i = |p - p_i| in the plane)
// with Σ c_i = Σ c_i u_i = Σ c_i v_i = 0. It is how aeroelasticians carry structural mode shapes
// from a finite-element model's points to an aerodynamic surface: it interpolates the data,
// reproduces any linear field exactly and has the least bending energy of all interpolants.
// Several fields (displacement components, modes) at the same points share one factorization.
#include <Eigen/Dense>

#include <array>
#include <vector>

namespace aeromol::structure {

using PlanePoint = std::array<double, 2>;

class SurfaceSpline {
public:
  // points: the data sites in the plane (distinct; at least 3, not all on one line).
  // values: one row per point, one column per field. Throws std::invalid_argument otherwise.
  SurfaceSpline(std::vector<PlanePoint> points, const Eigen::MatrixXd& values);

  std::size_t fieldCount() const { return static_cast<std::size_t>(weights_.cols()); }
  // All fields at p.
  Eigen::VectorXd operator()(const PlanePoint& p) const;

private:
  std::vector<PlanePoint> points_;
  double scale_ = 1.0;       // length scale of the sites (the kernel is evaluated in r / scale)
  Eigen::MatrixXd weights_;  // (n + 3) x fields: the c_i, then a0, a1, a2
};

}  // namespace aeromol::structure
