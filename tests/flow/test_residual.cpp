#define BOOST_TEST_MODULE residual
#include <boost/test/unit_test.hpp>

// Discrete properties of the Euler residual (flow/EulerResidual.hpp) on a small generated C-mesh:
// free-stream preservation (2-D, curved perturbed mesh, 3-D extruded mesh), discrete conservation,
// mirror symmetry, agreement of the extruded 3-D residual with the 2-D one, and Galilean
// invariance on a translating mesh.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "analysis/Setup.hpp"
#include "flow/Boundary.hpp"
#include "flow/EulerResidual.hpp"
#include "flow/Gas.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "mesh/Metrics.hpp"
#include "mesh/WingMeshGenerator.hpp"
#include "SmallWing.hpp"
#include "time/Threads.hpp"

using namespace aeromol;
using flow::BoundaryKind;
using flow::FluxScheme;
using flow::Limiter;

namespace {

constexpr double kGamma = 1.4;

mesh::CMeshSpec smallSpec() {
  mesh::CMeshSpec s;
  s.ni = 41;
  s.nj = 11;
  s.airfoil_points = 25;
  s.smoothing_iterations = 50;
  return s;
}

mesh::StructuredBlock smallMesh() {
  static const mesh::StructuredBlock b =
      mesh::generateCMesh(mesh::Airfoil::byName("naca0012", analysis::airfoilDataDirectory()), smallSpec());
  return b;
}

// Random node displacements of up to `fraction` of the shortest edge at each node. Wake-cut node
// pairs move together (the cut stays closed); the outer boundary and the i = 0 / i = ni-1 lines
// stay in place.
mesh::StructuredBlock perturbedMesh(double fraction, unsigned seed) {
  const mesh::StructuredBlock base = smallMesh();
  mesh::StructuredBlock b = base;
  const int ni = b.ni(), nj = b.nj();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto shortest = [&](int i, int j) {
    double h = 1e300;
    const auto& p = base.at(i, j);
    const int di[] = {1, -1, 0, 0}, dj[] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int a = i + di[k], c = j + dj[k];
      if (a < 0 || a >= ni || c < 0 || c >= nj) continue;
      const auto& q = base.at(a, c);
      const double d = std::hypot(q[0] - p[0], q[1] - p[1]);
      if (d > 0.0) h = std::min(h, d);
    }
    return h;
  };
  const int te = mesh::trailingEdgeIndex(smallSpec());
  for (int j = 0; j < nj - 1; ++j)
    for (int i = 1; i < ni - 1; ++i) {
      if (j == 0 && (i == te || i == ni - 1 - te)) continue;  // keep the trailing edge closed
      if (j == 0 && i > ni - 1 - te) continue;                // upper wake: set from its lower twin
      const double h = fraction * std::min(shortest(i, j), j == 0 && i < te ? shortest(ni - 1 - i, j) : 1e300);
      const double dx = h * u(rng), dy = h * u(rng);
      b.at(i, j)[0] += dx;
      b.at(i, j)[1] += dy;
      if (j == 0 && i < te) b.at(ni - 1 - i, j) = b.at(i, j);
    }
  return b;
}

mesh::StructuredBlock extrude(const mesh::StructuredBlock& b2, const std::vector<double>& z) {
  mesh::StructuredBlock b(b2.ni(), b2.nj(), static_cast<int>(z.size()));
  for (int k = 0; k < b.nk(); ++k)
    for (int j = 0; j < b.nj(); ++j)
      for (int i = 0; i < b.ni(); ++i) b.at(i, j, k) = {b2.at(i, j)[0], b2.at(i, j)[1], z[k]};
  return b;
}

// A 2-D state copied to every k-layer of its extruded mesh, with z-momentum
// spanwise * (x-momentum) * (k + 1) (0: the z-independent state with w = 0).
std::vector<double> extrudedState(const mesh::BlockMetrics& geom2, const std::vector<double>& U2,
                                  const mesh::BlockMetrics& geom3, double spanwise) {
  std::vector<double> U3(geom3.cellCount() * 5);
  for (int k = 0; k < geom3.cells[2]; ++k)
    for (int j = 0; j < geom3.cells[1]; ++j)
      for (int i = 0; i < geom3.cells[0]; ++i) {
        const double* u = &U2[geom2.cell(i, j) * 4];
        double* v = &U3[geom3.cell(i, j, k) * 5];
        v[0] = u[0];
        v[1] = u[1];
        v[2] = u[2];
        v[3] = spanwise == 0.0 ? 0.0 : spanwise * u[1] * (k + 1);
        v[4] = u[3];
      }
  return U3;
}

// The C-mesh layout with the wall replaced by far field: a uniform free stream is then a solution.
flow::BoundaryLayout withoutWall(flow::BoundaryLayout L) {
  for (auto& s : L.segments)
    if (s.kind == BoundaryKind::Wall) s.kind = BoundaryKind::FarField;
  return L;
}

flow::FreeStream freeStream(double mach, double alpha_deg) {
  flow::FreeStream fs;
  fs.mach = mach;
  fs.alpha_deg = alpha_deg;
  fs.gamma = kGamma;
  return fs;
}

flow::SpatialScheme scheme(FluxScheme flux, int order, Limiter lim) {
  flow::SpatialScheme s;
  s.flux = flux;
  s.reconstruction.order = order;
  s.reconstruction.kappa = 1.0 / 3.0;
  s.reconstruction.limiter = lim;
  return s;
}

struct Config {
  FluxScheme flux;
  int order;
  Limiter limiter;
};

std::vector<Config> allConfigs() {
  std::vector<Config> c;
  for (FluxScheme f : {FluxScheme::VanLeer, FluxScheme::Roe}) {
    c.push_back({f, 1, Limiter::None});
    for (Limiter l : {Limiter::None, Limiter::MinMod, Limiter::VanAlbada}) c.push_back({f, 2, l});
  }
  return c;
}

std::string describe(const Config& c) {
  const char* lim[] = {"none", "minmod", "van-albada"};
  return std::string(c.flux == FluxScheme::VanLeer ? "van-leer" : "roe") + " order " + std::to_string(c.order) +
         " limiter " + lim[static_cast<int>(c.limiter)];
}

double maxFaceArea(const mesh::BlockMetrics& g) {
  double m = 0.0;
  for (int d = 0; d < g.dim; ++d)
    for (const auto& S : g.face_area[d]) m = std::max(m, std::sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2]));
  return m;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

// Conserved state from a primitive field given per cell centre.
template <int Dim, class F> std::vector<double> stateFrom(const mesh::BlockMetrics& g, F primitive) {
  constexpr int Nv = Dim + 2;
  std::vector<double> U(g.cellCount() * Nv);
  for (std::size_t c = 0; c < g.cellCount(); ++c) {
    const std::array<double, Nv> W = primitive(c, g.cell_center[c]);
    flow::primToCons<Dim>(W.data(), kGamma, &U[c * Nv]);
  }
  return U;
}

// A smooth, clearly non-uniform state around the free stream (2-D).
std::vector<double> smoothState(const mesh::BlockMetrics& g, const flow::FreeStream& fs, double amp = 0.1) {
  const auto w = fs.primitive<2>();
  return stateFrom<2>(g, [&](std::size_t, const mesh::Vec3& x) {
    const double a = std::sin(0.7 * x[0] + 0.3) * std::cos(0.5 * x[1]);
    const double b = std::cos(0.4 * x[0] - 0.9 * x[1] + 1.1);
    const double r = std::exp(-0.05 * (x[0] * x[0] + x[1] * x[1]));
    return std::array<double, 4>{w[0] * (1.0 + amp * a), w[1] + amp * b + 0.2 * r, w[2] + amp * a * b - 0.1 * r,
                                 w[3] * (1.0 + amp * b * r)};
  });
}

// A natural magnitude of the residual: max face area times the largest flux density of the state.
double fluxScale(const mesh::BlockMetrics& g, const std::vector<double>& U, int dim) {
  const int nv = dim + 2;
  double m = 0.0;
  for (std::size_t c = 0; c < g.cellCount(); ++c) {
    const double* u = &U[c * nv];
    double q2 = 0.0;
    for (int d = 0; d < dim; ++d) q2 += (u[1 + d] / u[0]) * (u[1 + d] / u[0]);
    const double p = (kGamma - 1.0) * (u[dim + 1] - 0.5 * u[0] * q2);
    const double s = std::sqrt(q2) + std::sqrt(kGamma * p / u[0]);
    m = std::max(m, (u[0] * s * s + p) * (1.0 + s));
  }
  return m * maxFaceArea(g);
}

// A uniform stream (M 0.8, alpha 3 degrees, in the x-y plane) gives a zero residual, for every
// flux, order and limiter, to round-off against the largest face.
template <int Dim>
void requireFreeStreamPreserved(const mesh::BlockMetrics& geom, const flow::BoundaryLayout& layout,
                                const std::string& what) {
  const double area = maxFaceArea(geom);
  for (const Config& c : allConfigs()) {
    flow::EulerResidual<Dim> res(geom, layout, freeStream(0.8, 3.0), scheme(c.flux, c.order, c.limiter));
    BOOST_REQUIRE_EQUAL(res.cellCount(), geom.cellCount());
    const auto U = res.freeStreamState();
    std::vector<double> R(res.size());
    res.evaluate(geom, U.data(), R.data());
    BOOST_TEST_CONTEXT(what << " " << describe(c)) { BOOST_TEST(maxAbs(R) / area < 1e-12); }
  }
}

}  // namespace

// --------------------------------------------------------------------------------------------
// (a) free-stream preservation

BOOST_AUTO_TEST_CASE(free_stream_preserved_on_generated_mesh) {
  const auto block = smallMesh();
  const auto geom = mesh::computeMetrics(block);
  mesh::requirePositiveVolumes(geom, "small C-mesh");
  requireFreeStreamPreserved<2>(geom, withoutWall(flow::detectCMesh(block, "small C-mesh")), "generated");
}

BOOST_AUTO_TEST_CASE(free_stream_preserved_on_perturbed_curved_mesh) {
  for (unsigned seed : {1u, 2u}) {
    const auto block = perturbedMesh(0.25, seed);
    const auto geom = mesh::computeMetrics(block);
    mesh::requirePositiveVolumes(geom, "perturbed C-mesh");
    // The perturbation really changed the mesh.
    const auto base = smallMesh();
    double moved = 0.0;
    for (std::size_t n = 0; n < block.nodeCount(); ++n)
      moved = std::max(moved,
                       std::hypot(block.nodes()[n][0] - base.nodes()[n][0], block.nodes()[n][1] - base.nodes()[n][1]));
    BOOST_TEST(moved > 1e-3);
    requireFreeStreamPreserved<2>(geom, withoutWall(flow::detectCMesh(block, "perturbed C-mesh")),
                                  "seed " + std::to_string(seed));
  }
}

BOOST_AUTO_TEST_CASE(free_stream_with_wall_disturbs_only_the_cells_next_to_the_wall) {
  // With the real slip wall, a uniform stream through the airfoil is not a solution; the residual
  // must then be confined to the cells the wall ghosts reach: j = 0 (first order) or j <= 1 (MUSCL),
  // and only along the airfoil (not along the wake cut).
  const auto block = smallMesh();
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "small C-mesh");
  const int te = layout.te_lower_node, nci = geom.cells[0];
  BOOST_TEST(te == mesh::trailingEdgeIndex(smallSpec()));
  const double area = maxFaceArea(geom);
  for (const Config& c : allConfigs()) {
    flow::EulerResidual<2> res(geom, layout, freeStream(0.8, 3.0), scheme(c.flux, c.order, c.limiter));
    const auto U = res.freeStreamState();
    std::vector<double> R(res.size());
    res.evaluate(geom, U.data(), R.data());
    double outside = 0.0, inside = 0.0;
    for (std::size_t cell = 0; cell < res.cellCount(); ++cell) {
      const auto ijk = geom.cellIjk(cell);
      const bool reached = ijk.i >= te && ijk.i < nci - te && ijk.j < c.order;
      const double r = std::max(
          {std::fabs(R[cell * 4]), std::fabs(R[cell * 4 + 1]), std::fabs(R[cell * 4 + 2]), std::fabs(R[cell * 4 + 3])});
      (reached ? inside : outside) = std::max(reached ? inside : outside, r);
    }
    BOOST_TEST_CONTEXT(describe(c)) {
      BOOST_TEST(outside / area < 1e-12);
      BOOST_TEST(inside / area > 1e-4);
    }
  }
}

// --------------------------------------------------------------------------------------------
// (b) discrete conservation

BOOST_AUTO_TEST_CASE(sum_of_residuals_equals_boundary_flux) {
  for (int mesh_kind = 0; mesh_kind < 2; ++mesh_kind) {
    const auto block = mesh_kind == 0 ? smallMesh() : perturbedMesh(0.25, 3);
    const auto geom = mesh::computeMetrics(block);
    const auto layout = flow::detectCMesh(block, "C-mesh");
    const auto fs = freeStream(0.7, 1.5);
    const auto U = smoothState(geom, fs);
    const double scale = fluxScale(geom, U, 2);
    for (const Config& c : allConfigs()) {
      flow::EulerResidual<2> res(geom, layout, fs, scheme(c.flux, c.order, c.limiter));
      std::vector<double> R(res.size());
      res.evaluate(geom, U.data(), R.data());
      const auto boundary = res.boundaryFluxSum(geom, U.data());
      BOOST_REQUIRE_EQUAL(boundary.size(), 4u);
      double sum[4] = {0, 0, 0, 0};
      for (std::size_t cell = 0; cell < res.cellCount(); ++cell)
        for (int v = 0; v < 4; ++v) sum[v] += R[cell * 4 + v];
      BOOST_TEST_CONTEXT((mesh_kind ? "perturbed " : "generated ") << describe(c)) {
        // The state is far from steady: the boundary flux is not small, so the check is not void.
        BOOST_TEST(std::max({std::fabs(boundary[0]), std::fabs(boundary[1]), std::fabs(boundary[2]),
                             std::fabs(boundary[3])}) > 1e-3 * scale);
        for (int v = 0; v < 4; ++v) BOOST_TEST(std::fabs(sum[v] - boundary[v]) <= 1e-12 * scale);
      }
    }
  }
}

// --------------------------------------------------------------------------------------------
// (c) mirror symmetry

BOOST_AUTO_TEST_CASE(mirrored_state_gives_mirrored_residual) {
  const auto block = smallMesh();
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "small C-mesh");
  const int nci = geom.cells[0], ncj = geom.cells[1];
  BOOST_REQUIRE(nci % 2 == 0);
  // The generated NACA 0012 mesh is itself mirror-symmetric: node (i, j) <-> (ni-1-i, j), y -> -y.
  double asym = 0.0;
  for (int j = 0; j < block.nj(); ++j)
    for (int i = 0; i < block.ni(); ++i) {
      const auto& a = block.at(i, j);
      const auto& b = block.at(block.ni() - 1 - i, j);
      asym = std::max({asym, std::fabs(a[0] - b[0]), std::fabs(a[1] + b[1])});
    }
  BOOST_TEST(asym <= 1e-12);

  const auto fs = freeStream(0.8, 0.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pert(-0.1, 0.1);
  const auto winf = fs.primitive<2>();
  std::vector<std::array<double, 4>> W(geom.cellCount());
  for (int j = 0; j < ncj; ++j)
    for (int i = 0; i < nci / 2; ++i) {
      std::array<double, 4> w{winf[0] * (1 + pert(rng)), winf[1] + pert(rng), winf[2] + pert(rng),
                              winf[3] * (1 + pert(rng))};
      W[geom.cell(i, j)] = w;
      w[2] = -w[2];
      W[geom.cell(nci - 1 - i, j)] = w;
    }
  std::vector<double> U(geom.cellCount() * 4);
  for (std::size_t c = 0; c < geom.cellCount(); ++c) flow::primToCons<2>(W[c].data(), kGamma, &U[c * 4]);
  const double scale = fluxScale(geom, U, 2);
  for (const Config& c : allConfigs())
    for (auto far_field : {flow::FarFieldState::FreeStream, flow::FarFieldState::PointVortex}) {
      // With the point vortex the mirrored state has no circulation, so the far field stays mirrored.
      auto sc = scheme(c.flux, c.order, c.limiter);
      sc.far_field = far_field;
      flow::EulerResidual<2> res(geom, layout, fs, sc);
      std::vector<double> R(res.size());
      res.evaluate(geom, U.data(), R.data());
      if (far_field == flow::FarFieldState::PointVortex)
        BOOST_TEST(std::fabs(res.circulation(geom, U.data())) <= 1e-14);
      double err = 0.0;
      for (int j = 0; j < ncj; ++j)
        for (int i = 0; i < nci; ++i) {
          const double* a = &R[geom.cell(i, j) * 4];
          const double* b = &R[geom.cell(nci - 1 - i, j) * 4];
          err = std::max(
              {err, std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]), std::fabs(a[2] + b[2]), std::fabs(a[3] - b[3])});
        }
      BOOST_TEST_CONTEXT(describe(c) << (far_field == flow::FarFieldState::PointVortex ? ", point vortex" : "")) {
        BOOST_TEST(maxAbs(R) > 1e-3 * scale);  // not trivially zero
        BOOST_TEST(err <= 1e-12 * scale);
      }
    }
}

// --------------------------------------------------------------------------------------------
// (d) 3-D: the 2-D mesh extruded to three k-planes (two cell layers), symmetry planes at both k faces

BOOST_AUTO_TEST_CASE(free_stream_preserved_3d_extruded) {
  const auto block = extrude(smallMesh(), {0.0, 0.5, 1.0});
  BOOST_REQUIRE_EQUAL(block.dimension(), 3);
  const auto geom = mesh::computeMetrics(block);
  BOOST_REQUIRE_EQUAL(geom.dim, 3);
  mesh::requirePositiveVolumes(geom, "extruded C-mesh");
  const auto full = flow::detectCMesh(block, "extruded C-mesh");
  int symmetry = 0;
  for (const auto& s : full.segments)
    if (s.kind == BoundaryKind::Symmetry) {
      ++symmetry;
      BOOST_TEST(s.dir == 2);
    }
  BOOST_TEST(symmetry == 2);
  requireFreeStreamPreserved<3>(geom, withoutWall(full), "extruded");
}

BOOST_AUTO_TEST_CASE(extruded_3d_residual_matches_2d) {
  // A z-independent state with w = 0 on the extruded mesh (walls included): every k-layer of
  // thickness 0.5 sees the 2-D residual times 0.5, and the z-momentum residual vanishes (the
  // pressure on the two k faces of a cell cancels; the symmetry ghosts mirror w = 0).
  const auto block2 = smallMesh();
  const auto geom2 = mesh::computeMetrics(block2);
  const auto block3 = extrude(block2, {0.0, 0.5, 1.0});
  const auto geom3 = mesh::computeMetrics(block3);
  const auto fs = freeStream(0.75, 2.0);
  const auto U2 = smoothState(geom2, fs);
  const auto U3 = extrudedState(geom2, U2, geom3, 0.0);
  const double scale = fluxScale(geom2, U2, 2);
  for (const Config& c : allConfigs())
    for (flow::WallCondition wall : {flow::WallCondition::Mirror, flow::WallCondition::CurvatureCorrected}) {
      // The corrected wall's spanwise neighbours have the same normal: the 2-D curvature remains.
      auto sch = scheme(c.flux, c.order, c.limiter);
      sch.wall = wall;
      flow::EulerResidual<2> r2(geom2, flow::detectCMesh(block2, "2-D"), fs, sch);
      flow::EulerResidual<3> r3(geom3, flow::detectCMesh(block3, "3-D"), fs, sch);
      std::vector<double> R2(r2.size()), R3(r3.size());
      r2.evaluate(geom2, U2.data(), R2.data());
      r3.evaluate(geom3, U3.data(), R3.data());
      double err = 0.0, wmom = 0.0;
      for (int k = 0; k < geom3.cells[2]; ++k)
        for (int j = 0; j < geom3.cells[1]; ++j)
          for (int i = 0; i < geom3.cells[0]; ++i) {
            const double* a = &R2[geom2.cell(i, j) * 4];
            const double* b = &R3[geom3.cell(i, j, k) * 5];
            err = std::max({err, std::fabs(b[0] - 0.5 * a[0]), std::fabs(b[1] - 0.5 * a[1]), std::fabs(b[2] - 0.5 * a[2]),
                            std::fabs(b[4] - 0.5 * a[3])});
            wmom = std::max(wmom, std::fabs(b[3]));
          }
      BOOST_TEST_CONTEXT(describe(c) << " wall " << flow::wallConditionNames().name(wall)) {
        BOOST_TEST(maxAbs(R2) > 1e-3 * scale);
        BOOST_TEST(err <= 1e-12 * scale);
        BOOST_TEST(wmom <= 1e-12 * scale);
      }
    }
}

// --------------------------------------------------------------------------------------------
// (d2) a curved slip wall: the compressible free vortex about a circular cylinder

namespace {

// Sector of the annulus 1 <= r <= 1.25, 60 <= theta <= 120 degrees; i runs clockwise so that the
// block is right-handed with the wall (r = 1) at j = 0.
mesh::StructuredBlock arcMesh(int nci, int ncj) {
  mesh::StructuredBlock b(nci + 1, ncj + 1);
  for (int j = 0; j <= ncj; ++j)
    for (int i = 0; i <= nci; ++i) {
      const double theta = (120.0 - 60.0 * i / nci) * M_PI / 180.0, r = 1.0 + 0.25 * j / ncj;
      b.at(i, j) = {r * std::cos(theta), r * std::sin(theta), 0.0};
    }
  return b;
}

flow::BoundaryLayout arcLayout(int nci, int ncj) {
  flow::BoundaryLayout L;
  L.segments.push_back({1, 0, {0, 0, 0}, {nci, 1, 1}, BoundaryKind::Wall});
  L.segments.push_back({1, 1, {0, 0, 0}, {nci, 1, 1}, BoundaryKind::FarField});
  L.segments.push_back({0, 0, {0, 0, 0}, {1, ncj, 1}, BoundaryKind::FarField});
  L.segments.push_back({0, 1, {0, 0, 0}, {1, ncj, 1}, BoundaryKind::FarField});
  return L;
}

// Largest truncation error |R| / V of the momentum equations over the wall row's cells that are
// at least three cells from the sector's ends (their stencils see only the wall and exact data),
// for the isentropic free vortex u_theta = 0.4 / r (a_0 = 1: a^2 = 1 - 0.2 u^2, M 0.41 at the
// wall), an exact steady solution whose pressure rises away from the wall as dp/dr = rho u^2 / r.
double vortexWallTruncation(int nci, int ncj, flow::WallCondition wall) {
  const auto block = arcMesh(nci, ncj);
  const auto geom = mesh::computeMetrics(block);
  auto sch = scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada);
  sch.wall = wall;
  flow::EulerResidual<2> res(geom, arcLayout(nci, ncj), freeStream(0.4, 0.0), sch);
  const auto U = stateFrom<2>(geom, [](std::size_t, const mesh::Vec3& x) {
    const double r = std::hypot(x[0], x[1]), u = 0.4 / r;
    const double a2 = 1.0 - 0.2 * u * u, rho = std::pow(a2, 2.5);
    return std::array<double, 4>{rho, -u * x[1] / r, u * x[0] / r, rho * a2 / kGamma};
  });
  std::vector<double> R(res.size());
  res.evaluate(geom, U.data(), R.data());
  double err = 0.0;
  for (int i = 3; i < nci - 3; ++i) {
    const std::size_t c = geom.cell(i, 0);
    err = std::max(err, std::hypot(R[c * 4 + 1], R[c * 4 + 2]) / geom.volume[c]);
  }
  return err;
}

}  // namespace

BOOST_AUTO_TEST_CASE(curvature_corrected_wall_converges_where_the_mirror_wall_does_not) {
  // The mirror ghost has the donor's pressure, so the wall pressure is off by rho u^2 h / 2 and the
  // wall row's momentum truncation error (that over the cell height h) stays O(1) as the mesh is
  // refined. The curvature-corrected ghost carries dp/dn: its error is O(h^2) at the wall, O(h) in
  // the truncation.
  const double m1 = vortexWallTruncation(32, 8, flow::WallCondition::Mirror);
  const double m2 = vortexWallTruncation(64, 16, flow::WallCondition::Mirror);
  const double m3 = vortexWallTruncation(128, 32, flow::WallCondition::Mirror);
  const double c1 = vortexWallTruncation(32, 8, flow::WallCondition::CurvatureCorrected);
  const double c2 = vortexWallTruncation(64, 16, flow::WallCondition::CurvatureCorrected);
  const double c3 = vortexWallTruncation(128, 32, flow::WallCondition::CurvatureCorrected);
  BOOST_TEST_MESSAGE("mirror " << m1 << " " << m2 << " " << m3 << "; corrected " << c1 << " " << c2 << " " << c3);
  BOOST_TEST(m2 / m3 < 1.3);  // no convergence
  BOOST_TEST(c2 / c3 > 1.6);  // at least first order
  BOOST_TEST(c3 < 0.25 * m3);
}

// The far field takes entropy and tangential velocity from outside where the flow enters and from
// inside where it leaves. A uniform interior stream with the free stream's speed, 10 % more density
// and pressure (other entropy) and a small vertical velocity v through zero makes the upper and lower
// far-field faces, along which the flow runs, pass from inflow to outflow (the same pressure/density
// ratio, so the same sound speed: the switch is at zero normal velocity). With the sharp switch the
// residual jumps there: the largest change between neighbouring angles does not shrink with their
// spacing. With the blend (scheme.far_field_blend) it is continuous: the largest change shrinks
// with the spacing. The blend keeps the free stream exact.
BOOST_AUTO_TEST_CASE(far_field_blend_makes_the_residual_continuous_where_the_flow_runs_along_the_boundary) {
  const auto block = smallMesh();
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "small C-mesh");
  const auto fs = freeStream(0.8, 0.0);
  auto largestJump = [&](double blend, double dv) {
    auto sc = scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada);
    sc.far_field_blend = blend;
    const flow::EulerResidual<2> res(geom, layout, fs, sc);
    auto residualAt = [&](double v) {
      const auto U = stateFrom<2>(geom, [&](std::size_t, const mesh::Vec3&) {
        return std::array<double, 4>{1.1, 0.8, v, 1.1 / kGamma};
      });
      std::vector<double> R(res.size());
      res.evaluate(geom, U.data(), R.data());
      return R;
    };
    double jump = 0.0;
    std::vector<double> prev = residualAt(-0.01);
    for (int step = 1; step * dv <= 0.02 + 1e-12; ++step) {
      std::vector<double> R = residualAt(-0.01 + step * dv);
      for (std::size_t k = 0; k < R.size(); ++k) jump = std::max(jump, std::fabs(R[k] - prev[k]));
      prev = std::move(R);
    }
    return jump;
  };
  const double sharp_coarse = largestJump(0.0, 1e-3), sharp_fine = largestJump(0.0, 1e-4);
  const double blend_coarse = largestJump(0.05, 1e-3), blend_fine = largestJump(0.05, 1e-4);
  BOOST_TEST_MESSAGE("largest residual change between v 1e-3 / 1e-4 apart: sharp "
                     << sharp_coarse << " / " << sharp_fine << ", blend 0.05 " << blend_coarse << " / " << blend_fine);
  BOOST_TEST(sharp_fine > 0.5 * sharp_coarse);  // a jump
  BOOST_TEST(blend_fine < 0.2 * blend_coarse);  // continuous
  // Outside the band the blend is the sharp switch, bit for bit, on each side: with a band far
  // narrower than any face's normal velocity, a non-uniform state gives the sharp residual exactly
  // (a ramp running the wrong way, or a clamp to the wrong side, would not).
  {
    auto narrow = scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada);
    narrow.far_field_blend = 1e-9;
    const flow::EulerResidual<2> blended(geom, layout, fs, narrow);
    const flow::EulerResidual<2> sharp(geom, layout, fs, scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada));
    const auto U = smoothState(geom, fs);
    std::vector<double> Rb(blended.size()), Rs(sharp.size());
    blended.evaluate(geom, U.data(), Rb.data());
    sharp.evaluate(geom, U.data(), Rs.data());
    BOOST_TEST(std::memcmp(Rb.data(), Rs.data(), Rb.size() * sizeof(double)) == 0);
  }
  // The free stream stays a solution with the blend.
  auto sc = scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada);
  sc.far_field_blend = 0.05;
  const flow::EulerResidual<2> res(geom, withoutWall(layout), freeStream(0.8, 3.0), sc);
  const auto U = res.freeStreamState();
  std::vector<double> R(res.size());
  res.evaluate(geom, U.data(), R.data());
  BOOST_TEST(maxAbs(R) / maxFaceArea(geom) < 1e-12);
}

// --------------------------------------------------------------------------------------------
// (e) moving mesh: uniform translation V of every node (wall included)

namespace {

std::vector<mesh::Vec3> uniformVelocity(const mesh::StructuredBlock& b, const mesh::Vec3& V) {
  return std::vector<mesh::Vec3>(b.nodeCount(), V);
}

flow::FreeStream freeStreamWithVelocity(double ux, double uy) {
  return freeStream(std::hypot(ux, uy), std::atan2(uy, ux) * 180.0 / M_PI);
}

}  // namespace

BOOST_AUTO_TEST_CASE(grid_fluxes_of_a_translation) {
  const auto block = smallMesh();
  const mesh::Vec3 V{0.45, -0.2, 0.0};
  const auto vel = uniformVelocity(block, V);
  const auto geom = mesh::computeMetrics(block, &vel);
  for (int d = 0; d < 2; ++d)
    for (std::size_t f = 0; f < geom.face_area[d].size(); ++f) {
      const auto& S = geom.face_area[d][f];
      BOOST_TEST(std::fabs(geom.face_grid_flux[d][f] - (V[0] * S[0] + V[1] * S[1])) <=
                 1e-15 * (std::fabs(S[0]) + std::fabs(S[1])) * 4);
    }
}

BOOST_AUTO_TEST_CASE(translating_mesh_in_a_stream_moving_with_it_has_zero_residual) {
  // The air moves with the mesh (free stream = V): no relative motion anywhere, so the slip wall
  // reflects nothing and the residual vanishes, walls included.
  for (int mesh_kind = 0; mesh_kind < 2; ++mesh_kind) {
    const auto block = mesh_kind == 0 ? smallMesh() : perturbedMesh(0.25, 4);
    const mesh::Vec3 V{0.6, 0.25, 0.0};
    const auto vel = uniformVelocity(block, V);
    const auto geom = mesh::computeMetrics(block, &vel);
    const auto layout = flow::detectCMesh(block, "moving C-mesh");
    const double area = maxFaceArea(geom);
    for (const Config& c : allConfigs()) {
      flow::EulerResidual<2> res(geom, layout, freeStreamWithVelocity(V[0], V[1]), scheme(c.flux, c.order, c.limiter));
      const auto U = res.freeStreamState();
      std::vector<double> R(res.size());
      res.evaluate(geom, U.data(), R.data());
      BOOST_TEST_CONTEXT((mesh_kind ? "perturbed " : "generated ") << describe(c)) {
        BOOST_TEST(maxAbs(R) / area < 1e-12);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(galilean_invariance_of_the_residual) {
  // State W on the fixed mesh with free stream u_inf, versus W + V (velocity shifted) on the mesh
  // translating with V and free stream u_inf + V: the fluxes relative to the moving faces are the
  // same, so R' = (R_mass, R_mom + V R_mass, R_E + V.R_mom + |V|^2/2 R_mass).
  const auto block = perturbedMesh(0.2, 5);
  const mesh::Vec3 V{-0.3, 0.2, 0.0};
  const auto vel = uniformVelocity(block, V);
  const auto fixed = mesh::computeMetrics(block);
  const auto moving = mesh::computeMetrics(block, &vel);
  const auto layout = flow::detectCMesh(block, "C-mesh");
  const auto fs0 = freeStream(0.6, 2.0);
  const auto u0 = fs0.velocity();
  const auto fs1 = freeStreamWithVelocity(u0[0] + V[0], u0[1] + V[1]);
  const auto U0 = smoothState(fixed, fs0);
  std::vector<double> U1(U0.size());
  for (std::size_t c = 0; c < fixed.cellCount(); ++c) {
    double W[4];
    flow::consToPrim<2>(&U0[c * 4], kGamma, W);
    W[1] += V[0];
    W[2] += V[1];
    flow::primToCons<2>(W, kGamma, &U1[c * 4]);
  }
  const double scale = fluxScale(moving, U1, 2);
  for (const Config& c : allConfigs()) {
    flow::EulerResidual<2> r0(fixed, layout, fs0, scheme(c.flux, c.order, c.limiter));
    flow::EulerResidual<2> r1(moving, layout, fs1, scheme(c.flux, c.order, c.limiter));
    std::vector<double> R0(r0.size()), R1(r1.size());
    r0.evaluate(fixed, U0.data(), R0.data());
    r1.evaluate(moving, U1.data(), R1.data());
    double err = 0.0;
    for (std::size_t cell = 0; cell < fixed.cellCount(); ++cell) {
      const double* a = &R0[cell * 4];
      const double* b = &R1[cell * 4];
      const double e[4] = {a[0], a[1] + V[0] * a[0], a[2] + V[1] * a[0],
                           a[3] + V[0] * a[1] + V[1] * a[2] + 0.5 * (V[0] * V[0] + V[1] * V[1]) * a[0]};
      for (int v = 0; v < 4; ++v) err = std::max(err, std::fabs(b[v] - e[v]));
    }
    BOOST_TEST_CONTEXT(describe(c)) {
      BOOST_TEST(maxAbs(R0) > 1e-3 * scale);
      BOOST_TEST(err <= 1e-12 * scale);
    }
  }
}

// --------------------------------------------------------------------------------------------
// (f) threads: the face sweeps are shared among threads line by line, and each cell must receive
// its fluxes in the serial order, so the residual (real and complex) is bitwise the same for any
// number of threads, in 2-D and 3-D.

namespace {
template <class T> bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
}  // namespace

BOOST_AUTO_TEST_CASE(residual_is_bitwise_independent_of_the_thread_count) {
  if (!time::threadsAvailable()) return;
  const int saved = time::threadCount();
  const auto block2 = smallMesh();
  const auto geom2 = mesh::computeMetrics(block2);
  const auto block3 = extrude(block2, {0.0, 0.3, 0.7, 1.0});
  const auto geom3 = mesh::computeMetrics(block3);
  const auto fs = freeStream(0.8, 1.25);
  const auto U2 = smoothState(geom2, fs);
  const auto U3 = extrudedState(geom2, U2, geom3, 0.01);  // a spanwise velocity: the k faces carry flux
  for (const Config& c : allConfigs()) {
    flow::EulerResidual<2> r2(geom2, flow::detectCMesh(block2, "2-D"), fs, scheme(c.flux, c.order, c.limiter));
    flow::EulerResidual<3> r3(geom3, flow::detectCMesh(block3, "3-D"), fs, scheme(c.flux, c.order, c.limiter));
    std::vector<flow::Complex> U2c(U2.size());
    for (std::size_t i = 0; i < U2.size(); ++i) U2c[i] = {U2[i], 1e-30 * std::sin(0.1 * i)};
    auto evaluateAll = [&] {
      std::vector<double> R2(r2.size()), R3(r3.size());
      std::vector<flow::Complex> R2c(r2.size());
      r2.evaluate(geom2, U2.data(), R2.data());
      r3.evaluate(geom3, U3.data(), R3.data());
      flow::ResidualWorkspace<flow::Complex> ws;
      r2.evaluate(geom2, U2c.data(), R2c.data(), ws);
      return std::make_tuple(R2, R3, R2c);
    };
    time::setThreadCount(1);
    const auto [a2, a3, a2c] = evaluateAll();
    for (int t : {2, 3}) {
      time::setThreadCount(t);
      const auto [b2, b3, b2c] = evaluateAll();
      BOOST_TEST_CONTEXT(describe(c) << ", " << t << " threads") {
        BOOST_TEST(sameBits(a2, b2));
        BOOST_TEST(sameBits(a3, b3));
        BOOST_TEST(sameBits(a2c, b2c));
      }
    }
  }
  time::setThreadCount(saved);
}

// --------------------------------------------------------------------------------------------
// (e) the C-H wing mesh: symmetry root, wall with its tip cap, tip cut, far field beyond the tip

namespace {

const mesh::StructuredBlock& smallWing() {
  static const mesh::StructuredBlock b = testing::smallWing(testing::smallWingSpec(41, 25, 11, 9, 4, 6.0, 0.3, 0.1));
  return b;
}

}  // namespace

BOOST_AUTO_TEST_CASE(free_stream_preserved_on_the_wing_mesh) {
  const auto& block = smallWing();
  const auto geom = mesh::computeMetrics(block);
  mesh::requirePositiveVolumes(geom, "small wing");
  // The stream is in the x-y plane: the symmetry root admits no spanwise velocity.
  requireFreeStreamPreserved<3>(geom, withoutWall(flow::detectCMesh(block, "small wing")), "wing");
}

BOOST_AUTO_TEST_CASE(wing_wall_disturbs_only_the_cells_on_the_wing_and_its_tip) {
  const auto& block = smallWing();
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "small wing");
  const int te = layout.te_lower_node, nci = geom.cells[0], tip = 4;
  const double area = maxFaceArea(geom);
  for (const Config& c : allConfigs()) {
    flow::EulerResidual<3> res(geom, layout, freeStream(0.9, 3.0), scheme(c.flux, c.order, c.limiter));
    const auto U = res.freeStreamState();
    std::vector<double> R(res.size());
    res.evaluate(geom, U.data(), R.data());
    double outside = 0.0, inside = 0.0, cap = 0.0;
    for (std::size_t cell = 0; cell < res.cellCount(); ++cell) {
      const auto ijk = geom.cellIjk(cell);
      // The wall's ghosts: the wing's cell layers and the one that closes the tip (k = tip).
      const bool reached = ijk.i >= te && ijk.i < nci - te && ijk.j < c.order && ijk.k <= tip;
      double r = 0.0;
      for (int v = 0; v < 5; ++v) r = std::max(r, std::fabs(R[cell * 5 + v]));
      (reached ? inside : outside) = std::max(reached ? inside : outside, r);
      if (reached && ijk.k == tip) cap = std::max(cap, r);
    }
    BOOST_TEST_CONTEXT(describe(c)) {
      BOOST_TEST(outside / area < 1e-12);
      BOOST_TEST(inside / area > 1e-4);
      BOOST_TEST(cap / area > 1e-6);  // the cap faces are small: 1.4e-3 against a largest face of 17
    }
  }
}

BOOST_AUTO_TEST_CASE(wing_residuals_sum_to_the_boundary_flux) {
  const auto& block = smallWing();
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "small wing");
  const auto fs = freeStream(0.9, 1.5);
  const auto w = fs.primitive<3>();
  // Smooth and fully 3-D, with spanwise velocity.
  const auto U = stateFrom<3>(geom, [&](std::size_t, const mesh::Vec3& x) {
    const double a = std::sin(0.7 * x[0] + 0.3) * std::cos(0.5 * x[1]) * std::cos(0.4 * x[2]);
    const double b = std::cos(0.4 * x[0] - 0.9 * x[1] + 0.6 * x[2] + 1.1);
    return std::array<double, 5>{w[0] * (1.0 + 0.1 * a), w[1] + 0.1 * b, w[2] + 0.1 * a * b, 0.1 * std::sin(x[2]),
                                 w[4] * (1.0 + 0.1 * b)};
  });
  const double scale = fluxScale(geom, U, 3);
  for (const Config& c : allConfigs()) {
    flow::EulerResidual<3> res(geom, layout, fs, scheme(c.flux, c.order, c.limiter));
    std::vector<double> R(res.size());
    res.evaluate(geom, U.data(), R.data());
    const auto boundary = res.boundaryFluxSum(geom, U.data());
    BOOST_REQUIRE_EQUAL(boundary.size(), 5u);
    double sum[5] = {0, 0, 0, 0, 0};
    for (std::size_t cell = 0; cell < res.cellCount(); ++cell)
      for (int v = 0; v < 5; ++v) sum[v] += R[cell * 5 + v];
    BOOST_TEST_CONTEXT(describe(c)) {
      BOOST_TEST(maxAbs(std::vector<double>(boundary.begin(), boundary.end())) > 1e-3 * scale);
      for (int v = 0; v < 5; ++v) BOOST_TEST(std::fabs(sum[v] - boundary[v]) <= 1e-12 * scale);
    }
  }
}

// --------------------------------------------------------------------------------------------
// (g) the sponge layer in front of the far field (flow::SpongeLayer)

BOOST_AUTO_TEST_CASE(sponge_layer_relaxes_only_its_own_cells_towards_the_free_stream) {
  const auto block = smallMesh();
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "small C-mesh");
  const auto fs = freeStream(0.8, 1.25);
  const auto plain = scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada);
  auto with_layer = plain;
  with_layer.sponge.length = 6.0;
  with_layer.sponge.strength = 0.5;
  // The free stream stays an exact solution (without the wall, whose faces then carry a layer too):
  // the layer adds exactly zero.
  {
    const flow::EulerResidual<2> r0(geom, withoutWall(layout), fs, plain), r1(geom, withoutWall(layout), fs, with_layer);
    const auto U = r0.freeStreamState();
    std::vector<double> R0(r0.size()), R1(r1.size());
    r0.evaluate(geom, U.data(), R0.data());
    r1.evaluate(geom, U.data(), R1.data());
    BOOST_TEST(maxAbs(R0) / maxFaceArea(geom) < 1e-12);
    BOOST_TEST(R0 == R1);
  }
  const flow::EulerResidual<2> r0(geom, layout, fs, plain), r1(geom, layout, fs, with_layer);
  const auto& cells = r1.spongeCells();
  BOOST_REQUIRE(!cells.empty());
  BOOST_TEST(r0.spongeCells().empty());
  const int nci = geom.cells[0], ncj = geom.cells[1];
  std::vector<double> sigma(geom.cellCount(), 0.0);
  for (const auto& [c, k] : cells) {
    sigma[c] = k / geom.volume[c];
    BOOST_TEST(sigma[c] > 0.0);
    BOOST_TEST(sigma[c] <= with_layer.sponge.strength);
  }
  // Every cell on the outer boundary and on both outflow faces is in the layer; the cells at the
  // wall are not (the far field is 15 chords away).
  for (int i = 0; i < nci; ++i) BOOST_TEST(sigma[geom.cell(i, ncj - 1)] > 0.0);
  for (int j = 0; j < ncj; ++j) {
    BOOST_TEST(sigma[geom.cell(0, j)] > 0.0);
    BOOST_TEST(sigma[geom.cell(nci - 1, j)] > 0.0);
  }
  for (int i = 0; i < nci; ++i) {
    const mesh::Vec3& x = geom.cell_center[geom.cell(i, 0)];
    if (std::hypot(x[0] - 0.5, x[1]) < 5.0) BOOST_TEST(sigma[geom.cell(i, 0)] == 0.0);
  }
  // Along each j-line that does not end on an outflow face the rate grows towards the far field,
  // and follows the ramp: sigma(d) = strength ((L - d) / L)^2 with d the arc length from the face.
  for (int i = nci / 4; i < 3 * nci / 4; ++i) {
    double along = 0.0;
    mesh::Vec3 previous = geom.face_center[1][geom.face(1, i, ncj, 0)];
    for (int j = ncj - 1; j >= 0; --j) {
      const mesh::Vec3& x = geom.cell_center[geom.cell(i, j)];
      along += std::hypot(x[0] - previous[0], x[1] - previous[1]);
      previous = x;
      const double expected = along < 6.0 ? 0.5 * std::pow((6.0 - along) / 6.0, 2) : 0.0;
      BOOST_TEST_CONTEXT("cell (" << i << ", " << j << ")") { BOOST_TEST(sigma[geom.cell(i, j)] == expected, boost::test_tools::tolerance(1e-12)); }
    }
  }
  // For any state the layer adds sigma V0 (U - U_inf) in its cells and nothing elsewhere, and it
  // damps: (U - U_inf) . (R1 - R0) >= 0.
  const auto U = smoothState(geom, fs);
  std::vector<double> R0(r0.size()), R1(r1.size());
  r0.evaluate(geom, U.data(), R0.data());
  r1.evaluate(geom, U.data(), R1.data());
  const auto Uinf = r0.freeStreamState();
  double work = 0.0, worst = 0.0;
  for (std::size_t c = 0; c < geom.cellCount(); ++c)
    for (int v = 0; v < 4; ++v) {
      const std::size_t n = c * 4 + v;
      const double expected = sigma[c] * geom.volume[c] * (U[n] - Uinf[n]);
      worst = std::max(worst, std::fabs((R1[n] - R0[n]) - expected) / (std::fabs(R0[n]) + std::fabs(expected) + 1e-300));
      if (sigma[c] == 0.0) BOOST_TEST(R1[n] == R0[n]);
      work += (U[n] - Uinf[n]) * (R1[n] - R0[n]);
    }
  BOOST_TEST(worst < 1e-12);
  BOOST_TEST(work > 0.0);
}

BOOST_AUTO_TEST_CASE(sponge_layer_in_3d_covers_the_far_field_and_keeps_the_free_stream) {
  const auto& block = smallWing();
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "small wing");
  auto s = scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada);
  s.sponge.length = 3.0;
  s.sponge.strength = 1.0;
  const flow::EulerResidual<3> res(geom, layout, freeStream(0.9, 0.0), s);
  BOOST_TEST(!res.spongeCells().empty());
  BOOST_TEST(res.spongeCells().size() < geom.cellCount());
  const auto U = res.freeStreamState();
  std::vector<double> R(res.size());
  res.evaluate(geom, U.data(), R.data());
  flow::EulerResidual<3> plain(geom, layout, freeStream(0.9, 0.0), scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada));
  std::vector<double> R0(plain.size());
  plain.evaluate(geom, U.data(), R0.data());
  BOOST_TEST(R == R0);
}

BOOST_AUTO_TEST_CASE(sponge_layer_refuses_the_point_vortex_far_field) {
  const auto block = smallMesh();
  const auto geom = mesh::computeMetrics(block);
  auto s = scheme(FluxScheme::VanLeer, 2, Limiter::VanAlbada);
  s.far_field = flow::FarFieldState::PointVortex;
  s.sponge.length = 3.0;
  s.sponge.strength = 1.0;
  BOOST_CHECK_THROW(flow::EulerResidual<2>(geom, flow::detectCMesh(block, "small C-mesh"), freeStream(0.5, 1.0), s),
                    std::invalid_argument);
}
