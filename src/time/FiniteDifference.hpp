#pragma once
// Jacobian-vector product by a one-sided difference of a right-hand side f:
//   J v ~= (f(y + sigma v) - f(y)) / sigma,  sigma = sqrt(eps) (1 + rms(y / s)) / rms(v / s),
// so that the perturbation sits ~8 digits below the state (one evaluation of f when f(y) is known).
// s_i > 0 is a typical magnitude of unknown i (the cell volume for W = V U): one increment sized
// by the plain RMS of y is set by the largest unknowns, and where the state spans many decades
// (the wing's cell volumes span 5e8) it is far too large for the small ones, which then see a
// relative perturbation of order one (docs/wing.md, "Transients").
#include <cmath>
#include <cstddef>
#include <vector>

namespace aeromol::time {

// Every unknown at the scale 1.
struct UnitScale {
  double operator()(std::size_t) const { return 1.0; }
};

// f(y, out) evaluates the right-hand side; fy = f(y) or nullptr (then it is evaluated too);
// scale(i) = s_i. yp, fp: scratch of any size (resized).
template <class F, class Scale = UnitScale>
void finiteDifferenceProduct(std::size_t n, const double* y, const double* fy, const double* v, double* Jv, F&& f,
                             std::vector<double>& yp, std::vector<double>& fp, Scale&& scale = Scale{}) {
  double yy = 0.0, vv = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double inv = 1.0 / scale(i);
    yy += (y[i] * inv) * (y[i] * inv);
    vv += (v[i] * inv) * (v[i] * inv);
  }
  if (vv == 0.0) {
    for (std::size_t i = 0; i < n; ++i) Jv[i] = 0.0;
    return;
  }
  const double sigma = 1.4901161193847656e-8 * (1.0 + std::sqrt(yy / n)) / std::sqrt(vv / n);
  yp.resize(n);
  fp.resize(n);
  for (std::size_t i = 0; i < n; ++i) yp[i] = y[i] + sigma * v[i];
  f(yp.data(), fp.data());
  if (fy) {
    for (std::size_t i = 0; i < n; ++i) Jv[i] = (fp[i] - fy[i]) / sigma;
    return;
  }
  std::vector<double> f0(n);
  f(y, f0.data());
  for (std::size_t i = 0; i < n; ++i) Jv[i] = (fp[i] - f0[i]) / sigma;
}

}  // namespace aeromol::time
