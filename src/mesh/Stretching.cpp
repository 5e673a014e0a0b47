#include "mesh/Stretching.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aeromol::mesh {

double geometricRatio(double h, int n, double L) {
  if (h * n >= L)
    throw std::runtime_error(fmt::format("mesh: first spacing {} too large for {} cells over {}", h, n, L));
  double lo = 1.0 + 1e-12, hi = 2.0;
  auto sum = [&](double r) { return h * (std::pow(r, n) - 1.0) / (r - 1.0); };
  while (sum(hi) < L) hi *= 1.5;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (sum(mid) < L ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<double> geometricDistribution(double h, int n, double L) {
  const double r = geometricRatio(h, n, L);
  std::vector<double> x(n + 1, 0.0);
  double step = h;
  for (int m = 1; m <= n; ++m) {
    x[m] = x[m - 1] + step;
    step *= r;
  }
  for (int m = 1; m < n; ++m) x[m] *= L / x[n];
  x[n] = L;
  return x;
}

int cappedStepsNeeded(double h, double L, double hmax) {
  return static_cast<int>(std::floor((L - h) / hmax)) + 2;
}

std::vector<double> cappedGeometricDistribution(double h, int n, double L, double hmax) {
  if (!(h > 0.0 && hmax >= h && n >= 1 && L > 0.0))
    throw std::runtime_error(fmt::format("mesh: a capped stretching needs 0 < first step {} <= cap {}", h, hmax));
  if (h * n >= L) throw std::runtime_error(fmt::format("mesh: first spacing {} too large for {} cells over {}", h, n, L));
  if (n < cappedStepsNeeded(h, L, hmax))
    throw std::runtime_error(fmt::format("mesh: {} cells of at most {} cannot reach {} (need at least {})", n, hmax, L,
                                         cappedStepsNeeded(h, L, hmax)));
  auto steps = [&](double r, std::vector<double>* x) {
    double step = h, sum = 0.0;
    for (int m = 1; m <= n; ++m) {
      sum += step;
      if (x) (*x)[m] = sum;
      step = std::min(step * r, hmax);
    }
    return sum;
  };
  // The sum grows monotonically with r, from n h (r = 1) towards h + (n - 1) hmax.
  double lo = 1.0, hi = 2.0;
  while (steps(hi, nullptr) < L) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (steps(mid, nullptr) < L ? lo : hi) = mid;
  }
  std::vector<double> x(n + 1, 0.0);
  steps(0.5 * (lo + hi), &x);
  for (int m = 1; m < n; ++m) x[m] *= L / x[n];
  x[n] = L;
  return x;
}

namespace {

std::vector<double> vinokur(double h0, double h1, int n, double L) {
  if (!(h0 > 0.0 && h1 > 0.0 && n >= 2 && L > 0.0))
    throw std::runtime_error(fmt::format("mesh: two-sided stretching needs positive steps and n >= 2 (h0 {}, h1 {}, n {})",
                                         h0, h1, n));
  const double s0 = h0 / L, s1 = h1 / L;
  const double A = std::sqrt(s1 / s0);
  const double B = 1.0 / (n * std::sqrt(s0 * s1));
  // Solve sinh(d)/d = B (B > 1: clustered ends) or sin(d)/d = B (B < 1: coarse ends) for d > 0
  // by bisection; both left sides are monotone in d.
  auto bisect = [&](auto f, double lo, double hi) {
    const bool increasing = f(hi) > f(lo);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((f(mid) < B) == increasing ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  std::vector<double> x(n + 1, 0.0);
  const bool uniform = std::fabs(B - 1.0) < 1e-12;
  const bool hyperbolic = B > 1.0;
  double d = 0.0;
  if (!uniform)
    d = hyperbolic ? bisect([](double v) { return std::sinh(v) / v; }, 1e-9, 60.0)
                   : bisect([](double v) { return std::sin(v) / v; }, 1e-9, M_PI - 1e-9);
  for (int m = 0; m <= n; ++m) {
    const double xi = double(m) / n;
    double u = xi;
    if (!uniform)
      u = hyperbolic ? 0.5 * (1.0 + std::tanh(d * (xi - 0.5)) / std::tanh(0.5 * d))
                     : 0.5 * (1.0 + std::tan(d * (xi - 0.5)) / std::tan(0.5 * d));
    x[m] = L * u / (A + (1.0 - A) * u);
  }
  x[0] = 0.0;
  x[n] = L;
  return x;
}

}  // namespace

std::vector<double> twoSidedDistribution(double h0, double h1, int n, double L) {
  // Vinokur's formula matches the slope of the mapping, not the first and last steps; a few
  // fixed-point corrections of its inputs make the steps the requested ones.
  double a = h0, b = h1;
  std::vector<double> x = vinokur(a, b, n, L);
  for (int it = 0; it < 100; ++it) {
    const double e0 = h0 / (x[1] - x[0]), e1 = h1 / (x[n] - x[n - 1]);
    if (std::fabs(e0 - 1.0) < 1e-13 && std::fabs(e1 - 1.0) < 1e-13) break;
    a *= e0;
    b *= e1;
    x = vinokur(a, b, n, L);
  }
  return x;
}

}  // namespace aeromol::mesh
