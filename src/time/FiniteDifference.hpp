#pragma once
// Jacobian-vector product by a one-sided difference of a right-hand side f:
//   J v ~= (f(y + sigma v) - f(y)) / sigma,  sigma = sqrt(eps) (1 + rms y) / rms v,
// so that the perturbation sits ~8 digits below the state (one evaluation of f when f(y) is known).
#include <cmath>
#include <cstddef>
#include <vector>

namespace aeromol::time {

// f(y, out) evaluates the right-hand side; fy = f(y) or nullptr (then it is evaluated too).
// work: scratch of any size (resized).
template <class F>
void finiteDifferenceProduct(std::size_t n, const double* y, const double* fy, const double* v, double* Jv, F&& f,
                             std::vector<double>& yp, std::vector<double>& fp) {
  double yy = 0.0, vv = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    yy += y[i] * y[i];
    vv += v[i] * v[i];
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
