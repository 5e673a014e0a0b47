#define BOOST_TEST_MODULE jacobian
#include <boost/test/unit_test.hpp>

// The complex-step sparse Jacobian (flow/Jacobian.hpp) against central finite differences of the
// residual, against its own matrix-free product, against exact complex-step columns (which checks
// the colouring and the sparsity pattern), and the pseudo-time diagonal term. With the point-vortex
// far field: the local part plus the rank-one circulation term against exact columns of the whole
// residual, and the circulation against the integrated lift.

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "analysis/Setup.hpp"
#include "flow/EulerResidual.hpp"
#include "flow/Jacobian.hpp"
#include "flow/Surface.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "mesh/Metrics.hpp"
#include "mesh/WingMeshGenerator.hpp"
#include "SmallWing.hpp"
#include "time/Sundials.hpp"

using namespace aeromol;
using flow::FluxScheme;
using flow::Limiter;

namespace {

constexpr double kGamma = 1.4;
constexpr int Nv = 4;

struct Problem {
  mesh::StructuredBlock block;
  mesh::BlockMetrics geom;
  flow::BoundaryLayout layout;
  flow::FreeStream fs;
  std::vector<double> U;  // perturbed free stream
};

const Problem& problem() {
  static const Problem p = [] {
    Problem q;
    mesh::CMeshSpec spec;
    spec.ni = 41;
    spec.nj = 11;
    spec.airfoil_points = 25;
    spec.smoothing_iterations = 50;
    q.block = mesh::generateCMesh(mesh::Airfoil::byName("naca0012", analysis::airfoilDataDirectory()), spec);
    q.geom = mesh::computeMetrics(q.block);
    q.layout = flow::detectCMesh(q.block, "small C-mesh");
    q.fs.mach = 0.8;
    q.fs.alpha_deg = 1.25;  // nonzero: no far-field face has a free-stream normal velocity of exactly zero
    q.fs.gamma = kGamma;
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    const auto w = q.fs.primitive<2>();
    q.U.resize(q.geom.cellCount() * Nv);
    for (std::size_t c = 0; c < q.geom.cellCount(); ++c) {
      const double W[4] = {w[0] * (1 + u(rng)), w[1] + q.fs.mach * u(rng), w[2] + q.fs.mach * u(rng),
                           w[3] * (1 + u(rng))};
      flow::primToCons<2>(W, kGamma, &q.U[c * Nv]);
    }
    return q;
  }();
  return p;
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
  const char* name;
  double sponge_length = 0.0;  // chords; the small mesh's far field is 15 chords away
  flow::WallCondition wall = flow::WallCondition::Mirror;
  double far_field_blend = 0.0;  // 0.5: most far-field faces inside the band, its ramp exercised
};

const Config kConfigs[] = {{FluxScheme::VanLeer, 2, Limiter::VanAlbada, "van-leer order 2 van-albada"},
                           {FluxScheme::VanLeer, 1, Limiter::VanAlbada, "van-leer order 1"},
                           {FluxScheme::Roe, 2, Limiter::VanAlbada, "roe order 2 van-albada"},
                           {FluxScheme::VanLeer, 2, Limiter::VanAlbada, "van-leer order 2, 8-chord sponge layer", 8.0},
                           {FluxScheme::VanLeer, 2, Limiter::VanAlbada, "van-leer order 2, curvature-corrected wall",
                            0.0, flow::WallCondition::CurvatureCorrected},
                           {FluxScheme::VanLeer, 2, Limiter::VanAlbada, "van-leer order 2, far-field blend 0.5", 0.0,
                            flow::WallCondition::Mirror, 0.5}};

flow::SpatialScheme schemeOf(const Config& cfg) {
  flow::SpatialScheme s = scheme(cfg.flux, cfg.order, cfg.limiter);
  s.sponge.length = cfg.sponge_length;
  s.sponge.strength = 2.0;  // large, so that the term is well above the finite differences' error
  s.wall = cfg.wall;
  s.far_field_blend = cfg.far_field_blend;
  return s;
}

// Dense copy of a CSR matrix (small problem: 1760 x 1760).
std::vector<double> dense(const time::SparseMatrix& J) {
  const auto n = static_cast<std::size_t>(J.rows());
  std::vector<double> A(n * n, 0.0);
  const sunindextype* rp = J.rowPointers();
  const sunindextype* ci = J.columnIndices();
  for (std::size_t r = 0; r < n; ++r)
    for (sunindextype k = rp[r]; k < rp[r + 1]; ++k) A[r * n + static_cast<std::size_t>(ci[k])] += J.values()[k];
  return A;
}

}  // namespace

BOOST_AUTO_TEST_CASE(assembled_columns_match_central_differences) {
  const Problem& P = problem();
  time::Context ctx;
  for (const Config& cfg : kConfigs) {
    flow::EulerResidual<2> res(P.geom, P.layout, P.fs, schemeOf(cfg));
    flow::JacobianAssembler<2> jac(res);
    auto J = jac.createMatrix(ctx);
    BOOST_REQUIRE_EQUAL(static_cast<std::size_t>(J->nnz()), jac.nonzeros());
    jac.assemble(P.geom, P.U.data(), nullptr, *J);
    const std::size_t N = res.size();
    const auto A = dense(*J);

    std::mt19937 rng(99);
    std::uniform_int_distribution<std::size_t> pick(0, N - 1);
    std::set<std::size_t> columns;
    // Random columns, plus columns of cells next to the wall, the wake cut and the far field.
    while (columns.size() < 30) columns.insert(pick(rng));
    const int te = P.layout.te_lower_node, nci = P.geom.cells[0], ncj = P.geom.cells[1];
    for (std::size_t c : {P.geom.cell(nci / 2, 0), P.geom.cell(te, 0), P.geom.cell(te - 1, 0), P.geom.cell(1, 1),
                          P.geom.cell(nci / 3, ncj - 1), P.geom.cell(0, ncj / 2)})
      for (int v = 0; v < Nv; ++v) columns.insert(c * Nv + v);

    double worst = 0.0;
    std::vector<double> Up(P.U), Rp(N), Rm(N);
    for (std::size_t col : columns) {
      const double h = 1e-7 * std::max(1.0, std::fabs(P.U[col]));
      Up[col] = P.U[col] + h;
      res.evaluate(P.geom, Up.data(), Rp.data());
      Up[col] = P.U[col] - h;
      res.evaluate(P.geom, Up.data(), Rm.data());
      Up[col] = P.U[col];
      double err = 0.0, norm = 0.0;
      for (std::size_t r = 0; r < N; ++r) {
        const double fd = (Rp[r] - Rm[r]) / (2.0 * h);
        const double cs = A[r * N + col];
        err = std::max(err, std::fabs(fd - cs));
        norm = std::max(norm, std::fabs(cs));
      }
      worst = std::max(worst, err / norm);
      BOOST_TEST_CONTEXT(cfg.name << " column " << col << " (cell " << col / Nv << ", variable " << col % Nv << ")") {
        BOOST_TEST(norm > 0.0);
        BOOST_TEST(err <= 1e-6 * norm);
      }
    }
    BOOST_TEST_MESSAGE(cfg.name << ": " << jac.colorCount() << " colours, " << jac.nonzeros()
                                << " nonzeros, worst column error vs finite differences " << worst);
  }
}

BOOST_AUTO_TEST_CASE(matrix_free_product_matches_assembled_matrix) {
  const Problem& P = problem();
  time::Context ctx;
  for (const Config& cfg : kConfigs) {
    flow::EulerResidual<2> res(P.geom, P.layout, P.fs, schemeOf(cfg));
    flow::JacobianAssembler<2> jac(res);
    auto J = jac.createMatrix(ctx);
    jac.assemble(P.geom, P.U.data(), nullptr, *J);
    const std::size_t N = res.size();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<double> v(N), Jv(N), Av(N);
      for (double& x : v) x = u(rng);
      jac.multiply(P.geom, P.U.data(), v.data(), Jv.data());
      J->multiply(v.data(), Av.data());
      double err = 0.0, norm = 0.0;
      for (std::size_t i = 0; i < N; ++i) {
        err = std::max(err, std::fabs(Jv[i] - Av[i]));
        norm = std::max(norm, std::fabs(Av[i]));
      }
      BOOST_TEST_CONTEXT(cfg.name << " trial " << trial) {
        BOOST_TEST(norm > 0.0);
        BOOST_TEST(err <= 1e-10 * norm);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(colouring_and_pattern_are_valid) {
  // The colours themselves are private; what blockRows() and colorCount() expose is checked
  // directly, and the colouring is checked through its effect: every assembled column must equal
  // the exact complex-step column J e_j (multiply), which fails if two columns of one colour share
  // a row (their derivatives would be summed into both) or if the pattern misses a dependency.
  const Problem& P = problem();
  time::Context ctx;
  const Config& cfg = kConfigs[0];
  flow::EulerResidual<2> res(P.geom, P.layout, P.fs, scheme(cfg.flux, cfg.order, cfg.limiter));
  flow::JacobianAssembler<2> jac(res);
  const auto& rows = jac.blockRows();
  const std::size_t n = res.cellCount();
  BOOST_REQUIRE_EQUAL(rows.size(), n);
  std::size_t max_row = 0, blocks = 0;
  for (std::size_t r = 0; r < n; ++r) {
    BOOST_TEST(std::is_sorted(rows[r].begin(), rows[r].end()));
    BOOST_TEST((std::adjacent_find(rows[r].begin(), rows[r].end()) == rows[r].end()));
    BOOST_TEST(std::binary_search(rows[r].begin(), rows[r].end(), r));  // diagonal block present
    for (std::size_t c : rows[r]) BOOST_TEST(c < n);
    max_row = std::max(max_row, rows[r].size());
    blocks += rows[r].size();
    // MUSCL in 2-D: at most the cell and 2 neighbours in each of the 4 index directions (ghost
    // cells resolve to their donors: wake-cut twins, the wall's mirror cells, the far-field cell).
    BOOST_TEST(rows[r].size() <= 9u);
  }
  BOOST_TEST(jac.nonzeros() == blocks * Nv * Nv);
  // All columns of one row need distinct colours.
  BOOST_TEST(jac.colorCount() >= max_row);
  BOOST_TEST(jac.colorCount() < n / 4);  // and the colouring is actually useful

  auto J = jac.createMatrix(ctx);
  jac.assemble(P.geom, P.U.data(), nullptr, *J);
  const std::size_t N = res.size();
  const auto A = dense(*J);
  std::vector<double> e(N, 0.0), col(N);
  double worst = 0.0;
  std::size_t bad_columns = 0;
  for (std::size_t j = 0; j < N; ++j) {
    e[j] = 1.0;
    jac.multiply(P.geom, P.U.data(), e.data(), col.data());
    e[j] = 0.0;
    double err = 0.0, norm = 0.0;
    for (std::size_t r = 0; r < N; ++r) {
      err = std::max(err, std::fabs(col[r] - A[r * N + j]));
      norm = std::max(norm, std::fabs(col[r]));
    }
    worst = std::max(worst, err / std::max(norm, 1e-300));
    if (!(err <= 1e-12 * norm)) ++bad_columns;
  }
  BOOST_TEST_MESSAGE("exact columns: worst relative difference " << worst);
  BOOST_TEST(bad_columns == 0u);
}

BOOST_AUTO_TEST_CASE(diagonal_term_is_added_exactly) {
  const Problem& P = problem();
  time::Context ctx;
  const Config& cfg = kConfigs[0];
  flow::EulerResidual<2> res(P.geom, P.layout, P.fs, scheme(cfg.flux, cfg.order, cfg.limiter));
  flow::JacobianAssembler<2> jac(res);
  auto J0 = jac.createMatrix(ctx);
  auto Jd = jac.createMatrix(ctx);
  jac.assemble(P.geom, P.U.data(), nullptr, *J0);
  std::vector<double> diag(res.cellCount());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.1, 100.0);
  for (double& d : diag) d = u(rng);
  jac.assemble(P.geom, P.U.data(), diag.data(), *Jd);
  const sunindextype* rp = J0->rowPointers();
  const sunindextype* ci = J0->columnIndices();
  std::size_t diagonal_entries = 0, wrong = 0;
  for (sunindextype r = 0; r < J0->rows(); ++r)
    for (sunindextype k = rp[r]; k < rp[r + 1]; ++k) {
      BOOST_REQUIRE_EQUAL(ci[k], Jd->columnIndices()[k]);
      const double expected = ci[k] == r ? J0->values()[k] + diag[static_cast<std::size_t>(r) / Nv] : J0->values()[k];
      if (ci[k] == r) ++diagonal_entries;
      if (Jd->values()[k] != expected) ++wrong;
    }
  BOOST_TEST(diagonal_entries == res.size());
  BOOST_TEST(wrong == 0u);
  // Reassembling into the same matrix overwrites (does not accumulate).
  jac.assemble(P.geom, P.U.data(), nullptr, *Jd);
  BOOST_TEST(std::equal(J0->values(), J0->values() + J0->nnz(), Jd->values()));
}

namespace {
flow::SpatialScheme vortexScheme(const Config& cfg) {
  flow::SpatialScheme s = scheme(cfg.flux, cfg.order, cfg.limiter);
  s.far_field = flow::FarFieldState::PointVortex;
  return s;
}
}  // namespace

BOOST_AUTO_TEST_CASE(point_vortex_circulation_is_the_integrated_lift) {
  // Kutta-Joukowski: L = rho U Gamma, so Gamma = CL q c / (rho U) = CL M / 2 (rho 1, U = M, chord 1).
  const Problem& P = problem();
  flow::EulerResidual<2> res(P.geom, P.layout, P.fs, vortexScheme(kConfigs[0]));
  const auto cl = flow::integrateForces(flow::surfacePressure<2>(res, P.geom, P.U.data()), P.fs).cl;
  const double gamma = res.circulation(P.geom, P.U.data());
  BOOST_TEST_MESSAGE("CL " << cl << ", circulation " << gamma);
  BOOST_TEST(std::fabs(cl) > 1e-3);
  BOOST_TEST(gamma == 0.5 * cl * P.fs.mach, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(point_vortex_jacobian_is_local_part_plus_rank_one) {
  const Problem& P = problem();
  time::Context ctx;
  const int nci = P.geom.cells[0], ncj = P.geom.cells[1];
  for (const Config& cfg : kConfigs) {
    flow::EulerResidual<2> res(P.geom, P.layout, P.fs, vortexScheme(cfg));
    BOOST_REQUIRE(res.pointVortex());
    flow::JacobianAssembler<2> jac(res);
    auto J = jac.createMatrix(ctx);
    jac.assemble(P.geom, P.U.data(), nullptr, *J);
    const std::size_t N = res.size();
    const auto A = dense(*J);
    const auto column = res.circulationColumn(P.geom, P.U.data());
    std::vector<double> gradient(N, 0.0);
    for (const auto& [i, g] : res.circulationGradient(P.geom, P.U.data())) gradient[i] += g;
    // Columns of cells on the wall and one layer off it (the circulation's dependence), and of cells
    // elsewhere (none).
    std::set<std::size_t> columns;
    for (std::size_t c : {P.geom.cell(nci / 2, 0), P.geom.cell(nci / 2 + 3, 1), P.geom.cell(P.layout.te_lower_node, 0),
                          P.geom.cell(P.layout.te_upper_node - 1, 1), P.geom.cell(nci / 3, ncj - 1),
                          P.geom.cell(0, ncj / 2), P.geom.cell(nci / 2, 4)})
      for (int v = 0; v < Nv; ++v) columns.insert(c * Nv + v);
    // Exact columns of the whole derivative: complex step of the whole residual (no colouring, the
    // circulation recomputed from the perturbed state); finite differences are too noisy in the
    // far-field rows, whose large faces make R a difference of large fluxes.
    std::vector<double> e(N, 0.0), exact(N);
    double worst = 0.0, worst_local = 0.0;
    for (std::size_t col : columns) {
      e[col] = 1.0;
      jac.multiply(P.geom, P.U.data(), e.data(), exact.data());
      e[col] = 0.0;
      double err = 0.0, err_local = 0.0, norm = 0.0, far = 0.0;
      for (std::size_t r = 0; r < N; ++r) {
        err = std::max(err, std::fabs(exact[r] - A[r * N + col] - column[r] * gradient[col]));
        err_local = std::max(err_local, std::fabs(exact[r] - A[r * N + col]));
        norm = std::max(norm, std::fabs(exact[r]));
        far = std::max(far, std::fabs(column[r] * gradient[col]));
      }
      worst = std::max(worst, err / norm);
      if (far > 0.0) worst_local = std::max(worst_local, err_local / norm);
      BOOST_TEST_CONTEXT(cfg.name << " column " << col << " (cell " << col / Nv << ", variable " << col % Nv << ")") {
        BOOST_TEST(norm > 0.0);
        BOOST_TEST(err <= 1e-12 * norm);
      }
    }
    BOOST_TEST_MESSAGE(cfg.name << ": local part + rank one vs exact columns " << worst
                                << "; the local part alone " << worst_local);
    BOOST_TEST(worst_local > 1e-4);  // the rank-one term is not negligible: the check above can fail
    // The matrix-free product is the whole derivative.
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> v(N), Jv(N), Av(N);
    for (double& x : v) x = u(rng);
    jac.multiply(P.geom, P.U.data(), v.data(), Jv.data());
    J->multiply(v.data(), Av.data());
    double gv = 0.0;
    for (std::size_t i = 0; i < N; ++i) gv += gradient[i] * v[i];
    double err = 0.0, norm = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      err = std::max(err, std::fabs(Jv[i] - Av[i] - column[i] * gv));
      norm = std::max(norm, std::fabs(Jv[i]));
    }
    BOOST_TEST(err <= 1e-10 * norm, cfg.name << ": matrix-free product " << err / norm);
  }
}

BOOST_AUTO_TEST_CASE(wing_mesh_columns_match_central_differences) {
  // The C-H wing mesh in 3-D: columns of cells at the symmetry root, on the wall, in the cell
  // layer that closes the tip, on the tip cut beyond it, at the far field past the tip and at
  // random, against central differences; and the assembled matrix against the exact product.
  const auto spec = testing::smallWingSpec(41, 25, 9, 8, 4, 6.0, 0.3, 0.1);
  const auto block = testing::smallWing(spec);
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "small wing");
  flow::FreeStream fs;
  fs.mach = 0.9;
  fs.alpha_deg = 1.25;
  fs.gamma = kGamma;
  constexpr int Nv3 = 5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  const auto w = fs.primitive<3>();
  std::vector<double> U(geom.cellCount() * Nv3);
  for (std::size_t c = 0; c < geom.cellCount(); ++c) {
    const double W[5] = {w[0] * (1 + u(rng)), w[1] + fs.mach * u(rng), w[2] + fs.mach * u(rng), fs.mach * u(rng),
                         w[4] * (1 + u(rng))};
    flow::primToCons<3>(W, kGamma, &U[c * Nv3]);
  }
  time::Context ctx;
  const int te = layout.te_lower_node, nci = geom.cells[0], ncj = geom.cells[1], nck = geom.cells[2];
  const int tip = spec.tip_plane;
  for (const Config& cfg : {kConfigs[0], kConfigs[2]}) {
    flow::EulerResidual<3> res(geom, layout, fs, scheme(cfg.flux, cfg.order, cfg.limiter));
    flow::JacobianAssembler<3> jac(res);
    auto J = jac.createMatrix(ctx);
    jac.assemble(geom, U.data(), nullptr, *J);
    const std::size_t N = res.size();
    std::set<std::size_t> columns;
    std::uniform_int_distribution<std::size_t> pick(0, N - 1);
    while (columns.size() < 12) columns.insert(pick(rng));
    for (std::size_t c : {geom.cell(nci / 2, 0, 0), geom.cell(te + 3, 0, 0), geom.cell(nci / 2 + 2, 0, tip),
                          geom.cell(te, 0, tip), geom.cell(nci / 2, 0, tip + 1), geom.cell(te - 1, 0, tip + 1),
                          geom.cell(nci / 2, 1, nck - 1), geom.cell(nci / 3, ncj - 1, 0)})
      for (int v = 0; v < Nv3; ++v) columns.insert(c * Nv3 + v);
    const sunindextype* rp = J->rowPointers();
    const sunindextype* ci = J->columnIndices();
    std::vector<double> Up(U), Rp(N), Rm(N);
    double worst = 0.0;
    for (std::size_t col : columns) {
      std::vector<double> assembled(N, 0.0);
      for (std::size_t r = 0; r < N; ++r)
        for (sunindextype k = rp[r]; k < rp[r + 1]; ++k)
          if (static_cast<std::size_t>(ci[k]) == col) assembled[r] += J->values()[k];
      const double h = 1e-7 * std::max(1.0, std::fabs(U[col]));
      Up[col] = U[col] + h;
      res.evaluate(geom, Up.data(), Rp.data());
      Up[col] = U[col] - h;
      res.evaluate(geom, Up.data(), Rm.data());
      Up[col] = U[col];
      double err = 0.0, norm = 0.0;
      for (std::size_t r = 0; r < N; ++r) {
        err = std::max(err, std::fabs((Rp[r] - Rm[r]) / (2.0 * h) - assembled[r]));
        norm = std::max(norm, std::fabs(assembled[r]));
      }
      worst = std::max(worst, err / norm);
      BOOST_TEST_CONTEXT(cfg.name << " column " << col << " (cell " << col / Nv3 << ", variable " << col % Nv3 << ")") {
        BOOST_TEST(norm > 0.0);
        BOOST_TEST(err <= 1e-6 * norm);
      }
    }
    BOOST_TEST_MESSAGE(cfg.name << " on the wing: worst column error vs finite differences " << worst);
  }
}
