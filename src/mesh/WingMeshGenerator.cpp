#include "mesh/WingMeshGenerator.hpp"

#include "mesh/Stretching.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

namespace aeromol::mesh {

double WingPlanform::chord(double z) const {
  const double eta = std::min(std::max(z / semispan, 0.0), 1.0);
  return 1.0 - (1.0 - taper) * eta;
}

double WingPlanform::leadingEdge(double z) const {
  const double zz = std::min(std::max(z, 0.0), semispan);
  // The quarter-chord line is swept: x_qc(z) = 1/4 + z tan(sweep); the leading edge is a quarter
  // of the local chord ahead of it.
  return 0.25 + zz * std::tan(sweep_quarter_chord_deg * M_PI / 180.0) - 0.25 * chord(zz);
}

std::vector<double> spanStations(const WingPlanform& p, const CHMeshSpec& s) {
  if (s.tip_plane < 2 || s.tip_plane > s.nk - 3)
    throw std::runtime_error(fmt::format("mesh: the tip plane {} must leave at least 2 intervals on the wing and 2 "
                                         "beyond the tip (nk = {})", s.tip_plane, s.nk));
  std::vector<double> z = twoSidedDistribution(s.root_spacing, s.tip_spacing, s.tip_plane, p.semispan);
  const std::vector<double> beyond = geometricDistribution(s.tip_spacing, s.nk - 1 - s.tip_plane, s.section.far_field);
  for (std::size_t m = 1; m < beyond.size(); ++m) z.push_back(p.semispan + beyond[m]);
  return z;
}

StructuredBlock generateCHMesh(const Airfoil& airfoil, const WingPlanform& planform, const CHMeshSpec& spec) {
  if (!(planform.semispan > 0.0 && planform.taper > 0.0 && planform.taper <= 1.0 &&
        std::fabs(planform.sweep_quarter_chord_deg) < 80.0))
    throw std::runtime_error(fmt::format("mesh: wing planform needs semispan > 0, 0 < taper <= 1 and |sweep| < 80 "
                                         "degrees (got {}, {}, {})", planform.semispan, planform.taper,
                                         planform.sweep_quarter_chord_deg));
  const std::vector<double> z = spanStations(planform, spec);
  const StructuredBlock section = generateCMesh(airfoil, spec.section);
  const int ni = section.ni(), nj = section.nj(), nk = spec.nk;

  // s(i, j): normalized arc length along each j line of the section mesh, and the blend weight
  // w = 1 - smoothstep(s): 1 with zero slope at the wall (the wall spacing and the wall-normal
  // direction are kept), 0 with zero slope at the outer boundary.
  std::vector<double> weight(static_cast<std::size_t>(ni) * nj);
  for (int i = 0; i < ni; ++i) {
    std::vector<double> arc(nj, 0.0);
    for (int j = 1; j < nj; ++j) {
      const Vec3& a = section.at(i, j - 1);
      const Vec3& b = section.at(i, j);
      arc[j] = arc[j - 1] + std::hypot(b[0] - a[0], b[1] - a[1]);
    }
    // Along the wake the placement fades out too, so the outflow faces stay where the section
    // mesh has them (t: distance from the trailing edge over the wake's length).
    const double t = std::min(std::max((section.at(i, 0)[0] - 1.0) / spec.section.far_field, 0.0), 1.0);
    const double wake_weight = 1.0 - t * t * (3.0 - 2.0 * t);
    for (int j = 0; j < nj; ++j) {
      const double s = arc[j] / arc[nj - 1];
      weight[static_cast<std::size_t>(j) * ni + i] = wake_weight * (1.0 - s * s * (3.0 - 2.0 * s));
    }
  }
  auto w = [&](int i, int j) { return weight[static_cast<std::size_t>(j) * ni + i]; };

  StructuredBlock b(ni, nj, nk);
  for (int k = 0; k < nk; ++k) {
    const bool collapsed = k > spec.tip_plane;
    // Beyond the tip the sections keep the planform's slopes at the tip and level off over a
    // length of half a root chord, so the grid surfaces have no kink at the tip.
    double c = planform.chord(z[k]), xle = planform.leadingEdge(z[k]);
    if (collapsed) {
      const double h = planform.semispan * 1e-6, L = 0.5;
      const double dc = (planform.chord(planform.semispan) - planform.chord(planform.semispan - h)) / h;
      const double dx = (planform.leadingEdge(planform.semispan) - planform.leadingEdge(planform.semispan - h)) / h;
      const double reach = L * (1.0 - std::exp(-(z[k] - planform.semispan) / L));
      c += dc * reach;
      xle += dx * reach;
    }
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const Vec3& p = section.at(i, j);
        const double wij = w(i, j);
        // Beyond the tip: the wall's thickness offset is removed at j = 0 (exactly, so the upper
        // and lower nodes coincide) and fades out with the same weight.
        const double y = collapsed ? p[1] - wij * section.at(i, 0)[1] : p[1];
        const double x_near = xle + c * p[0], y_near = c * y;
        b.at(i, j, k) = {wij * x_near + (1.0 - wij) * p[0], wij * y_near + (1.0 - wij) * y, z[k]};
      }
  }
  return b;
}

}  // namespace aeromol::mesh
