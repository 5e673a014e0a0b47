#include "flow/Surface.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace aeromol::flow {

template <int Dim>
std::vector<SurfacePoint> surfacePressure(const EulerResidual<Dim>& residual, const mesh::BlockMetrics& geom,
                                          const double* U) {
  constexpr int Nv = Dim + 2;
  const FreeStream& fs = residual.freeStream();
  std::vector<SurfacePoint> out;
  out.reserve(residual.wallFaces().size());
  std::vector<double> flux;
  residual.wallFluxes(geom, U, flux);
  auto pressureOf = [&](std::size_t c) {
    double W[Nv];
    consToPrim<Dim>(U + c * Nv, fs.gamma, W);
    return W[Dim + 1];
  };
  auto dist = [](const mesh::Vec3& a, const mesh::Vec3& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  };
  for (std::size_t w = 0; w < residual.wallFaces().size(); ++w) {
    const WallFace& wf = residual.wallFaces()[w];
    SurfacePoint sp;
    sp.cell = wf.cell;
    sp.x = geom.face_center[wf.dir][wf.face];
    const mesh::Vec3& S = geom.face_area[wf.dir][wf.face];
    const double outward = wf.side == 0 ? -1.0 : 1.0;
    sp.area = std::sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2]);
    for (int d = 0; d < 3; ++d) sp.normal[d] = -outward * S[d] / sp.area;
    // Second cell off the wall along the same index line.
    auto ijk = geom.cellIjk(wf.cell);
    std::array<int, 3> n{ijk.i, ijk.j, ijk.k};
    n[wf.dir] += wf.side == 0 ? 1 : -1;
    const std::size_t c1 = geom.cell(n[0], n[1], n[2]);
    const double p0 = pressureOf(wf.cell), p1 = pressureOf(c1);
    const double d0 = dist(geom.cell_center[wf.cell], sp.x), d1 = dist(geom.cell_center[c1], sp.x);
    sp.pressure_extrapolated = d1 > d0 ? p0 + (p0 - p1) * d0 / (d1 - d0) : p0;
    sp.cp_extrapolated = (sp.pressure_extrapolated - fs.pressure()) / fs.dynamicPressure();
    // Momentum flux out of the fluid through the wall face = p_w * (area vector into the body).
    double pn = 0.0;
    for (int d = 0; d < Dim; ++d) pn -= flux[w * Nv + 1 + d] * sp.normal[d];
    sp.pressure = pn / sp.area;
    sp.cp = (sp.pressure - fs.pressure()) / fs.dynamicPressure();
    out.push_back(sp);
  }
  return out;
}

ForceCoefficients integrateForces(const std::vector<SurfacePoint>& surface, const FreeStream& fs, double x_ref,
                                  double y_ref, double reference_area) {
  ForceCoefficients c;
  double mz = 0.0;
  for (const auto& sp : surface) {
    // Pressure pushes on the body against its outward normal.
    const double dp = sp.pressure - fs.pressure();
    const mesh::Vec3 f{-dp * sp.normal[0] * sp.area, -dp * sp.normal[1] * sp.area, -dp * sp.normal[2] * sp.area};
    for (int d = 0; d < 3; ++d) c.force[d] += f[d];
    mz += (sp.x[0] - x_ref) * f[1] - (sp.x[1] - y_ref) * f[0];
  }
  const double a = fs.alpha_deg * M_PI / 180.0;
  const double q = fs.dynamicPressure() * reference_area;
  c.cl = (-c.force[0] * std::sin(a) + c.force[1] * std::cos(a)) / q;
  c.cd = (c.force[0] * std::cos(a) + c.force[1] * std::sin(a)) / q;
  c.cm = -mz / q;  // counter-clockwise moment is nose down for flow in +x
  return c;
}

template std::vector<SurfacePoint> surfacePressure<2>(const EulerResidual<2>&, const mesh::BlockMetrics&,
                                                      const double*);
template std::vector<SurfacePoint> surfacePressure<3>(const EulerResidual<3>&, const mesh::BlockMetrics&,
                                                      const double*);

namespace {
// n_k . d_ik: the normal component of mode i's displacement at wall face k (C_Q's projection).
double normalComponent(const SurfacePoint& p, const mesh::Vec3& d) {
  return p.normal[0] * d[0] + p.normal[1] * d[1] + p.normal[2] * d[2];
}
void requireFaceShapes(const std::vector<SurfacePoint>& surface,
                       const std::vector<std::vector<mesh::Vec3>>& face_shapes, const char* who) {
  for (const auto& f : face_shapes)
    if (f.size() != surface.size())
      throw std::invalid_argument(std::string(who) + ": a mode shape does not match the wall faces");
}
}  // namespace

std::vector<double> modalForceCoefficients(const std::vector<SurfacePoint>& surface,
                                           const std::vector<std::vector<mesh::Vec3>>& face_shapes,
                                           double reference_area) {
  requireFaceShapes(surface, face_shapes, "modalForceCoefficients");
  std::vector<double> cq(face_shapes.size(), 0.0);
  for (std::size_t i = 0; i < face_shapes.size(); ++i) {
    for (std::size_t k = 0; k < surface.size(); ++k)
      cq[i] -= surface[k].cp * normalComponent(surface[k], face_shapes[i][k]) * surface[k].area;
    cq[i] /= reference_area;
  }
  return cq;
}

std::vector<std::vector<double>> modalForcePressureWeights(const std::vector<SurfacePoint>& surface,
                                                           const std::vector<std::vector<mesh::Vec3>>& face_shapes,
                                                           const FreeStream& fs, double reference_area) {
  requireFaceShapes(surface, face_shapes, "modalForcePressureWeights");
  std::vector<std::vector<double>> w(face_shapes.size(), std::vector<double>(surface.size(), 0.0));
  for (std::size_t i = 0; i < face_shapes.size(); ++i)
    for (std::size_t k = 0; k < surface.size(); ++k)
      w[i][k] =
          -normalComponent(surface[k], face_shapes[i][k]) * surface[k].area / fs.dynamicPressure() / reference_area;
  return w;
}

}  // namespace aeromol::flow
