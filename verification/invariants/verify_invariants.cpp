// Verification (c) free-stream preservation on curved meshes and (d) discrete conservation of the
// Euler residual, on the 159x49 NACA 0012 C-mesh and on a randomly distorted copy of it.
// Prints one CSV row per (mesh, flux, limiter) combination:
//   mesh,flux,limiter,freestream_max_rate,conservation_rel_error
// freestream_max_rate = max over cells and equations of |R/V| for the uniform free stream
// (alpha = 3 deg) with the wall replaced by far field, i.e. the largest rate of change of a uniform flow; conservation_rel_error =
// |sum_cells R - sum_boundary_faces F| / sum_cells |R| for a random smooth non-uniform state.
#include "flow/EulerResidual.hpp"
#include "mesh/CMeshGenerator.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#ifndef AEROMOL_DEFAULT_DATA_DIR
#define AEROMOL_DEFAULT_DATA_DIR "models/airfoils"
#endif

using namespace aeromol;

int main() {
  const char* env = std::getenv("AEROMOL_DATA_DIR");
  const auto airfoil = mesh::Airfoil::byName("naca0012", env ? env : AEROMOL_DEFAULT_DATA_DIR);
  mesh::CMeshSpec spec;
  auto smooth = mesh::generateCMesh(airfoil, spec);
  auto distorted = smooth;
  {
    // Move every interior node by up to 20 % of its shortest adjacent edge (cells stay valid).
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    for (int j = 1; j < smooth.nj() - 1; ++j)
      for (int i = 1; i < smooth.ni() - 1; ++i) {
        double h = 1e300;
        for (auto [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const auto& a = smooth.at(i, j);
          const auto& b = smooth.at(i + di, j + dj);
          h = std::min(h, std::hypot(b[0] - a[0], b[1] - a[1]));
        }
        distorted.at(i, j)[0] += u(rng) * h;
        distorted.at(i, j)[1] += u(rng) * h;
      }
  }
  std::printf("mesh,flux,limiter,freestream_max_rate,conservation_rel_error\n");
  int bad = 0;
  for (int m = 0; m < 2; ++m) {
    const auto& block = m == 0 ? smooth : distorted;
    const auto geom = mesh::computeMetrics(block);
    mesh::requirePositiveVolumes(geom, "verify_invariants");
    const auto layout = flow::detectCMesh(block, "verify_invariants");
    for (auto flux : {flow::FluxScheme::VanLeer, flow::FluxScheme::Roe})
      for (auto lim : {flow::Limiter::None, flow::Limiter::MinMod, flow::Limiter::VanAlbada}) {
        flow::FreeStream fs;
        fs.mach = 0.8;
        fs.alpha_deg = 3.0;
        flow::SpatialScheme s;
        s.flux = flux;
        s.reconstruction.limiter = lim;
        flow::EulerResidual<2> res(geom, layout, fs, s);
        // Uniform flow is a solution only without the body: the free-stream check turns the wall
        // into far field (curved cells, wake cut and far field stay as they are).
        flow::BoundaryLayout open_layout = layout;
        for (auto& seg : open_layout.segments)
          if (seg.kind == flow::BoundaryKind::Wall) seg.kind = flow::BoundaryKind::FarField;
        flow::EulerResidual<2> open(geom, open_layout, fs, s);
        auto U = open.freeStreamState();
        std::vector<double> R(U.size());
        open.evaluate(geom, U.data(), R.data());
        double rate = 0.0;
        for (std::size_t c = 0; c < res.cellCount(); ++c)
          for (int a = 0; a < 4; ++a) rate = std::max(rate, std::fabs(R[c * 4 + a] / geom.volume[c]));
        // Smooth non-uniform state: density and velocity waves over the domain.
        for (std::size_t c = 0; c < res.cellCount(); ++c) {
          const auto& x = geom.cell_center[c];
          const double rho = 1.0 + 0.1 * std::sin(0.7 * x[0]) * std::cos(0.5 * x[1]);
          const double uu = 0.8 + 0.1 * std::cos(0.3 * x[1]), vv = 0.05 * std::sin(0.4 * x[0]);
          const double p = 1.0 / 1.4 * (1.0 + 0.05 * std::cos(0.6 * x[0] + 0.2 * x[1]));
          U[c * 4] = rho;
          U[c * 4 + 1] = rho * uu;
          U[c * 4 + 2] = rho * vv;
          U[c * 4 + 3] = p / 0.4 + 0.5 * rho * (uu * uu + vv * vv);
        }
        res.evaluate(geom, U.data(), R.data());
        const auto boundary = res.boundaryFluxSum(geom, U.data());
        double err = 0.0, scale = 0.0;
        for (int a = 0; a < 4; ++a) {
          double sum = 0.0;
          for (std::size_t c = 0; c < res.cellCount(); ++c) {
            sum += R[c * 4 + a];
            scale += std::fabs(R[c * 4 + a]);
          }
          err = std::max(err, std::fabs(sum - boundary[a]));
        }
        const double rel = err / scale;
        const char* ln = lim == flow::Limiter::None ? "none" : lim == flow::Limiter::MinMod ? "minmod" : "van-albada";
        std::printf("%s,%s,%s,%.3e,%.3e\n", m == 0 ? "smooth" : "distorted",
                    flux == flow::FluxScheme::VanLeer ? "van-leer" : "roe", ln, rate, rel);
        if (rate > 1e-10 || rel > 1e-12) ++bad;
      }
  }
  return bad == 0 ? 0 : 1;
}
