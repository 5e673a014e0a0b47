#include "analysis/Flutter.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace aeromol::analysis {
namespace {
struct Point {
  double q, s;
};
std::vector<Point> sortedFinite(const std::vector<double>& qbar, const std::vector<double>& sigma) {
  std::vector<Point> p;
  for (std::size_t i = 0; i < qbar.size() && i < sigma.size(); ++i)
    if (std::isfinite(qbar[i]) && std::isfinite(sigma[i])) p.push_back({qbar[i], sigma[i]});
  std::sort(p.begin(), p.end(), [](const Point& a, const Point& b) { return a.q < b.q; });
  return p;
}
// First stable-to-unstable crossing: index i with s[i] <= 0 < s[i+1].
std::optional<std::size_t> crossing(const std::vector<Point>& p) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if (p[i].s <= 0.0 && p[i + 1].s > 0.0) return i;
  return std::nullopt;
}
}  // namespace

std::optional<FlutterPoint> flutterByQuadraticInterpolation(std::vector<double> qbar, std::vector<double> sigma) {
  const auto p = sortedFinite(qbar, sigma);
  const auto i = crossing(p);
  if (!i) return std::nullopt;
  FlutterPoint f;
  f.lo = p[*i].q;
  f.hi = p[*i + 1].q;
  // Linear root as the fallback (two points only).
  f.qbar = f.lo - p[*i].s * (f.hi - f.lo) / (p[*i + 1].s - p[*i].s);
  if (p.size() < 3) {
    f.used = {f.lo, f.hi};
    return f;
  }
  // Third point: the nearer neighbour of the bracket.
  std::size_t k;
  if (*i == 0)
    k = 2;
  else if (*i + 2 >= p.size())
    k = *i - 1;
  else
    k = (f.lo - p[*i - 1].q) <= (p[*i + 2].q - f.hi) ? *i - 1 : *i + 2;
  // Lagrange quadratic through the three points, root inside [lo, hi] by bisection (it is there:
  // the quadratic interpolates the bracketing signs).
  std::vector<Point> pts{p[*i], p[*i + 1], p[k]};
  auto quad = [&](double x) {
    double v = 0.0;
    for (std::size_t r = 0; r < 3; ++r) {
      double l = 1.0;
      for (std::size_t s = 0; s < 3; ++s)
        if (s != r) l *= (x - pts[s].q) / (pts[r].q - pts[s].q);
      v += pts[r].s * l;
    }
    return v;
  };
  double lo = f.lo, hi = f.hi;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (quad(mid) <= 0.0 ? lo : hi) = mid;
  }
  f.qbar = 0.5 * (lo + hi);
  f.used = {pts[0].q, pts[1].q, pts[2].q};
  std::sort(f.used.begin(), f.used.end());
  return f;
}

std::optional<double> nextSweepPoint(std::vector<double> qbar, std::vector<double> sigma, double resolution) {
  const auto p = sortedFinite(qbar, sigma);
  if (p.empty()) return std::nullopt;
  if (const auto i = crossing(p)) {
    const double w = p[*i + 1].q - p[*i].q;
    if (w <= resolution) return std::nullopt;
    return 0.5 * (p[*i].q + p[*i + 1].q);
  }
  const double spacing = p.size() > 1 ? (p.back().q - p.front().q) / static_cast<double>(p.size() - 1) : 0.1 * p[0].q;
  if (p.back().s <= 0.0) {  // all stable: go up, by the linear extrapolation of the last two points if closer
    double step = spacing;
    if (p.size() > 1) {
      const auto& a = p[p.size() - 2];
      const auto& b = p.back();
      if (b.s > a.s) step = std::min(spacing, (0.0 - b.s) * (b.q - a.q) / (b.s - a.s) * 1.1);
    }
    return p.back().q + std::max(step, 0.25 * spacing);
  }
  // all unstable: go down (not below half the lowest point)
  return std::max(0.5 * p.front().q, p.front().q - spacing);
}

}  // namespace aeromol::analysis
