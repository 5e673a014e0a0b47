#include "mesh/CMeshGenerator.hpp"

#include "mesh/Metrics.hpp"
#include "mesh/Stretching.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace aeromol::mesh {

namespace {

// The x of n + 1 points along one surface from the leading edge (x 0) to the trailing edge (x 1),
// equally spaced in Vinokur's two-sided stretching of its arc length between the steps h_le and
// h_te (where 0: the default distribution's, whose points next to the edges are at x_le, x_te).
std::vector<double> arcLengthSurface(const Airfoil& af, bool upper, int n, double h_le, double h_te, double x_le,
                                     double x_te) {
  // The arc length tabulated in theta, x = (1 - cos theta) / 2, which resolves the nose.
  constexpr int kSamples = 20000;
  std::vector<double> xs(kSamples + 1), arc(kSamples + 1, 0.0);
  auto y = [&](double x) { return upper ? af.upper(x) : af.lower(x); };
  for (int q = 0; q <= kSamples; ++q) {
    xs[q] = 0.5 * (1.0 - std::cos(M_PI * q / kSamples));
    if (q > 0) arc[q] = arc[q - 1] + std::hypot(xs[q] - xs[q - 1], y(xs[q]) - y(xs[q - 1]));
  }
  const double S = arc[kSamples];
  // Piecewise linear between the samples, both ways.
  auto arcAt = [&](double x) {
    const auto q = std::min<std::ptrdiff_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin(), kSamples) - 1;
    return arc[q] + (x - xs[q]) / (xs[q + 1] - xs[q]) * (arc[q + 1] - arc[q]);
  };
  const std::vector<double> s =
      twoSidedDistribution(h_le > 0.0 ? h_le : arcAt(x_le), h_te > 0.0 ? h_te : S - arcAt(x_te), n, S);
  std::vector<double> x(s.size());
  int q = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    while (q < kSamples - 1 && arc[q + 1] < s[k]) ++q;
    const double f = std::clamp((s[k] - arc[q]) / (arc[q + 1] - arc[q]), 0.0, 1.0);
    x[k] = xs[q] + f * (xs[q + 1] - xs[q]);
  }
  x.front() = 0.0;
  x.back() = 1.0;
  return x;
}

}  // namespace

StructuredBlock generateCMesh(const Airfoil& af, const CMeshSpec& spec) {
  const int ni = spec.ni, nj = spec.nj, naf = spec.airfoil_points;
  if (ni % 2 == 0 || naf % 2 == 0 || naf >= ni || naf < 11 || nj < 3)
    throw std::runtime_error(
        fmt::format("mesh: need odd ni > airfoil_points >= 11 (odd) and nj >= 3, got ni={}, "
                    "airfoil_points={}, nj={}",
                    ni, naf, nj));
  const int ite = (ni - naf) / 2;   // lower trailing-edge node
  const int imid = (ni - 1) / 2;    // leading-edge node
  const int nhalf = (naf - 1) / 2;  // intervals per surface
  const double R = spec.far_field;
  StructuredBlock b(ni, nj);

  // Inner boundary j = 0: surface with cosine clustering, then the wake along y = 0.
  for (int m = 0; m <= nhalf; ++m) {
    // u: 0 at the leading edge, 1 at the trailing edge. Mostly cosine (clusters both edges), blended
    // with a half-cosine (leading edge only) so that the trailing-edge cells are not needlessly small.
    const double u = 1.0 - double(m) / nhalf;
    const double x = 0.8 * 0.5 * (1.0 - std::cos(M_PI * u)) + 0.2 * (1.0 - std::cos(0.5 * M_PI * u));
    b.at(ite + m, 0) = {x, af.lower(x), 0.0};
    b.at(ni - 1 - ite - m, 0) = {x, af.upper(x), 0.0};
  }
  b.at(imid, 0) = {0.0, af.lower(0.0), 0.0};
  if (spec.leading_edge_surface_step > 0.0 || spec.trailing_edge_surface_step > 0.0)
    for (const bool upper : {false, true}) {
      auto node = [&](int m) -> Vec3& { return upper ? b.at(ni - 1 - ite - m, 0) : b.at(ite + m, 0); };
      const auto x = arcLengthSurface(af, upper, nhalf, spec.leading_edge_surface_step, spec.trailing_edge_surface_step,
                                      node(nhalf - 1)[0], node(1)[0]);
      // x runs from the leading edge (m = nhalf) to the trailing edge (m = 0).
      for (int m = 0; m < nhalf; ++m) {
        const double xm = x[static_cast<std::size_t>(nhalf - m)];
        node(m) = {xm, upper ? af.upper(xm) : af.lower(xm), 0.0};
      }
    }
  const double te_step = 1.0 - b.at(ite + 1, 0)[0];
  if (ite > 0 && spec.wake_max_spacing > 0.0) {
    const double cap = spec.wake_max_spacing;
    if (cap < te_step || ite < cappedStepsNeeded(te_step, R, cap))
      throw std::runtime_error(fmt::format(
          "mesh.wake_max_spacing = {}: {} wake intervals from the trailing-edge step {:.4g} cannot reach "
          "the far field at {} chords with steps of at most that; need mesh.wake_max_spacing >= {:.4g} and "
          "mesh.ni >= {} (mesh.airfoil_points = {})",
          cap, ite, te_step, R, te_step, naf + 2 * cappedStepsNeeded(te_step, R, cap), naf));
    const std::vector<double> x = cappedGeometricDistribution(te_step, ite, R, cap);
    for (int m = 1; m <= ite; ++m) {
      b.at(ite - m, 0) = {1.0 + x[m], 0.0, 0.0};
      b.at(ni - 1 - ite + m, 0) = {1.0 + x[m], 0.0, 0.0};
    }
  } else if (ite > 0) {
    const double r = geometricRatio(te_step, ite, R);
    double x = 1.0, h = te_step;
    for (int m = 1; m <= ite; ++m) {
      x += h;
      h *= r;
      const double xm = (m == ite) ? 1.0 + R : x;
      b.at(ite - m, 0) = {xm, 0.0, 0.0};
      b.at(ni - 1 - ite + m, 0) = {xm, 0.0, 0.0};
    }
  }

  // Outer boundary j = nj-1: semicircle of radius R about the trailing edge, mapped by the
  // normalized arc length of the surface; straight lines y = -/+R above the wake.
  std::vector<double> arc(ni, 0.0);
  for (int i = ite + 1; i <= ni - 1 - ite; ++i)
    arc[i] = arc[i - 1] + std::hypot(b.at(i, 0)[0] - b.at(i - 1, 0)[0], b.at(i, 0)[1] - b.at(i - 1, 0)[1]);
  const double total = arc[ni - 1 - ite];
  std::vector<Vec3> outer(ni);
  for (int i = 0; i < ni; ++i) {
    // Above the wake, the outer points are spread more evenly than the geometrically stretched
    // wake nodes so that the lines leaving the trailing-edge region fan out.
    if (i < ite || i > ni - 1 - ite) {
      const int m = i < ite ? ite - i : i - (ni - 1 - ite);
      const double x = 0.5 * b.at(i, 0)[0] + 0.5 * (1.0 + R * double(m) / ite);
      outer[i] = {x, i < ite ? -R : R, 0.0};
    } else {
      // Blend of arc length and index fraction: follows the surface clustering without piling
      // the outer points up at the trailing edge.
      const double f = 0.5 * (arc[i] - arc[ite]) / total + 0.5 * double(i - ite) / double(ni - 1 - 2 * ite);
      const double phi = -0.5 * M_PI - M_PI * f;
      outer[i] = {1.0 + R * std::cos(phi), R * std::sin(phi), 0.0};
    }
  }

  // Wall-normal directions at j = 0 (for the wake: -/+y; at the trailing edge, the bisector).
  std::vector<Vec3> normal(ni);
  for (int i = 0; i < ni; ++i) {
    if (i < ite) {
      normal[i] = {0.0, -1.0, 0.0};
      continue;
    }
    if (i > ni - 1 - ite) {
      normal[i] = {0.0, 1.0, 0.0};
      continue;
    }
    const Vec3& a = b.at(std::max(i - 1, 0), 0);
    const Vec3& c = b.at(std::min(i + 1, ni - 1), 0);
    double tx = c[0] - a[0], ty = c[1] - a[1];
    const double l = std::hypot(tx, ty);
    tx /= l;
    ty /= l;
    normal[i] = {-ty, tx, 0.0};  // outward: the wall tangent rotated by +90 degrees (right-handed block)
  }
  for (int i : {ite, ni - 1 - ite}) {
    const double sgn = (i == ite) ? -1.0 : 1.0;
    const Vec3 n = normal[i];
    double nx = 0.5 * (n[0] + 0.0), ny = 0.5 * (n[1] + sgn);
    const double l = std::hypot(nx, ny);
    normal[i] = {nx / l, ny / l, 0.0};
  }

  // First cell height of outward line i: the wall's on the airfoil, the trailing (leading) edge's
  // within kEdgeRegion chords of it (geometric in x, to the wall's), the wake cut's behind it
  // (reached geometrically from the trailing edge's over the first kWakeSpacingBlend wake nodes).
  const double te_h = spec.trailing_edge_spacing > 0.0 ? spec.trailing_edge_spacing : spec.wall_spacing;
  const double wake_h = spec.wake_cut_spacing > 0.0 ? spec.wake_cut_spacing : spec.wall_spacing;
  const double le_h = spec.leading_edge_spacing > 0.0 ? spec.leading_edge_spacing : spec.wall_spacing;
  auto firstSpacing = [&](int i) {
    const int n = i < ite ? ite - i : (i > ni - 1 - ite ? i - (ni - 1 - ite) : 0);
    if (n > 0) return te_h * std::pow(wake_h / te_h, std::min(1.0, double(n) / kWakeSpacingBlend));
    const double x = b.at(i, 0)[0];  // chordwise position on the airfoil
    if (spec.trailing_edge_spacing > 0.0 && 1.0 - x < kEdgeRegion)
      return te_h * std::pow(spec.wall_spacing / te_h, (1.0 - x) / kEdgeRegion);
    if (spec.leading_edge_spacing > 0.0 && x < kEdgeRegion)
      return le_h * std::pow(spec.wall_spacing / le_h, x / kEdgeRegion);
    return spec.wall_spacing;
  };
  const double smallest_first = std::min({spec.wall_spacing, te_h, wake_h, le_h});
  const double largest_first = std::max({spec.wall_spacing, te_h, wake_h, le_h});
  // Normalized geometric distribution from the wall spacing: sets the smoothing weights.
  std::vector<double> s(nj, 0.0);
  const double normal_cap = spec.normal_max_spacing;
  if (normal_cap > 0.0) {
    // The longest outward line runs from the leading edge to the far field, about R + 1 chords.
    const int needed = cappedStepsNeeded(smallest_first, R + 1.0, normal_cap) + 1;
    if (normal_cap < largest_first || nj < needed)
      throw std::runtime_error(fmt::format(
          "mesh.normal_max_spacing = {}: {} outward intervals from a first cell of {} cannot reach the far "
          "field at {} chords with steps of at most that; need mesh.normal_max_spacing >= {} and mesh.nj >= {}",
          normal_cap, nj - 1, smallest_first, R, largest_first, needed));
    const std::vector<double> x = cappedGeometricDistribution(spec.wall_spacing, nj - 1, R, normal_cap);
    for (int j = 1; j < nj; ++j) s[j] = x[j] / R;
  } else {
    const double r = geometricRatio(spec.wall_spacing, nj - 1, R);
    double h = spec.wall_spacing, acc = 0.0;
    for (int j = 1; j < nj; ++j) {
      acc += h;
      h *= r;
      s[j] = acc / R;
    }
    for (int j = 1; j < nj; ++j) s[j] /= s[nj - 1];
  }
  for (int i = 0; i < ni; ++i) {
    const Vec3 p0 = b.at(i, 0), p1 = outer[i];
    const double L = std::hypot(p1[0] - p0[0], p1[1] - p0[1]);
    const Vec3 t0{normal[i][0] * 0.25 * L, normal[i][1] * 0.25 * L, 0.0};  // leaves the wall orthogonally
    const Vec3 t1{p1[0] - p0[0], p1[1] - p0[1], 0.0};
    // Near the wall the Hermite line advances |t0| per unit of its parameter, so the parameter's
    // first step is wall_spacing / |t0| (geometric growth to 1 over the line).
    std::vector<double> u_line(nj, 0.0);
    auto hermite = [&](double u) {
      const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
      const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
      return Vec3{h00 * p0[0] + h10 * t0[0] + h01 * p1[0] + h11 * t1[0],
                  h00 * p0[1] + h10 * t0[1] + h01 * p1[1] + h11 * t1[1], 0.0};
    };
    if (normal_cap > 0.0) {
      // Capped steps are physical lengths, so the nodes follow the line's arc length (tabulated
      // finely and inverted piecewise linearly): the Hermite parameter's speed varies 5-fold.
      constexpr int kSamples = 4000;
      std::vector<double> arc_u(kSamples + 1, 0.0);
      Vec3 prev = hermite(0.0);
      for (int q = 1; q <= kSamples; ++q) {
        const Vec3 x = hermite(double(q) / kSamples);
        arc_u[q] = arc_u[q - 1] + std::hypot(x[0] - prev[0], x[1] - prev[1]);
        prev = x;
      }
      const std::vector<double> d = cappedGeometricDistribution(firstSpacing(i), nj - 1, arc_u[kSamples], normal_cap);
      int q = 0;
      for (int j = 1; j < nj; ++j) {
        while (q < kSamples - 1 && arc_u[q + 1] < d[j]) ++q;
        const double f = (d[j] - arc_u[q]) / (arc_u[q + 1] - arc_u[q]);
        u_line[j] = (q + f) / kSamples;
      }
      u_line[nj - 1] = 1.0;
    } else {
      const double first = firstSpacing(i) / (0.25 * L);
      const double r = geometricRatio(first, nj - 1, 1.0);
      double h = first, acc = 0.0;
      for (int j = 1; j < nj; ++j) {
        acc += h;
        h *= r;
        u_line[j] = acc;
      }
      for (int j = 1; j < nj; ++j) u_line[j] /= u_line[nj - 1];
    }
    for (int j = 1; j < nj; ++j) b.at(i, j) = hermite(u_line[j]);
  }

  if (spec.smoothing_iterations > 0 && nj > 2) {
    // Winslow (harmonic-map) smoothing, relaxed with a weight that vanishes at the wall: the far
    // field becomes smooth while the wall spacing and orthogonality of the algebraic grid survive.
    // Jacobi sweeps (not Gauss-Seidel): the result stays exactly mirror-symmetric for a symmetric
    // section, so a symmetric flow gives CL = 0 to round-off.
    StructuredBlock old = b;
    auto X = [&](int i, int j) -> const Vec3& { return old.at(i, j); };
    std::vector<double> weight(nj);
    for (int j = 0; j < nj; ++j) weight[j] = 0.5 * std::sqrt(s[j]);
    auto sweep = [&]() {
      old.nodes() = b.nodes();
      for (int j = 1; j < nj - 1; ++j)
        for (int i = 1; i < ni - 1; ++i) {
          Vec3& x = b.at(i, j);
          const double xe = 0.5 * (X(i + 1, j)[0] - X(i - 1, j)[0]), ye = 0.5 * (X(i + 1, j)[1] - X(i - 1, j)[1]);
          const double xn = 0.5 * (X(i, j + 1)[0] - X(i, j - 1)[0]), yn = 0.5 * (X(i, j + 1)[1] - X(i, j - 1)[1]);
          const double xen = 0.25 * (X(i + 1, j + 1)[0] - X(i - 1, j + 1)[0] - X(i + 1, j - 1)[0] + X(i - 1, j - 1)[0]);
          const double yen = 0.25 * (X(i + 1, j + 1)[1] - X(i - 1, j + 1)[1] - X(i + 1, j - 1)[1] + X(i - 1, j - 1)[1]);
          const double al = xn * xn + yn * yn, be = xe * xn + ye * yn, ga = xe * xe + ye * ye;
          const double denom = 2.0 * (al + ga);
          const double xnew =
              (al * (X(i + 1, j)[0] + X(i - 1, j)[0]) + ga * (X(i, j + 1)[0] + X(i, j - 1)[0]) - 2 * be * xen) / denom;
          const double ynew =
              (al * (X(i + 1, j)[1] + X(i - 1, j)[1]) + ga * (X(i, j + 1)[1] + X(i, j - 1)[1]) - 2 * be * yen) / denom;
          x[0] = X(i, j)[0] + weight[j] * (xnew - X(i, j)[0]);
          x[1] = X(i, j)[1] + weight[j] * (ynew - X(i, j)[1]);
        }
    };
    for (int it = 0; it < spec.smoothing_iterations; ++it) sweep();
    // Fine meshes need more sweeps to untangle the algebraic grid at the trailing edge: keep
    // smoothing (in batches) until every cell is valid, within a generous bound.
    auto valid = [&]() {
      const auto m = computeMetrics(b);
      return std::all_of(m.volume.begin(), m.volume.end(), [](double v) { return v > 0.0; });
    };
    for (int extra = 0; !valid() && extra < 40 * (ni + nj); extra += 100)
      for (int it = 0; it < 100; ++it) sweep();
  }
  return b;
}

}  // namespace aeromol::mesh
