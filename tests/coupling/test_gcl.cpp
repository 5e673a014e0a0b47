#define BOOST_TEST_MODULE gcl
#include <boost/test/unit_test.hpp>

// Discrete geometric conservation law: a uniform flow on a mesh whose interior deforms (every
// interior node on its own sinusoid with a random phase, boundary nodes fixed) stays uniform to
// round-off over 100 steps, for every integrator offered.
#include "analysis/Setup.hpp"
#include "coupling/AleFlowSystem.hpp"
#include "SmallWing.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "time/FiniteDifference.hpp"
#include "time/Integrator.hpp"

#include <cmath>
#include <random>

using namespace aeromol;

namespace {

struct Fixture {
  mesh::StructuredBlock block;
  mesh::BlockMetrics metrics;
  flow::BoundaryLayout layout;
  std::unique_ptr<motion::NodalHarmonicMotion> motion;

  Fixture() {
    mesh::CMeshSpec s;
    s.ni = 41;
    s.nj = 11;
    s.airfoil_points = 25;
    s.smoothing_iterations = 50;
    block = mesh::generateCMesh(mesh::Airfoil::byName("naca0012", analysis::airfoilDataDirectory()), s);
    metrics = mesh::computeMetrics(block);
    layout = flow::detectCMesh(block, "gcl");
    // A uniform stream is a solution only without the body: the wall becomes far field.
    for (auto& seg : layout.segments)
      if (seg.kind == flow::BoundaryKind::Wall) seg.kind = flow::BoundaryKind::FarField;
    motion = std::make_unique<motion::NodalHarmonicMotion>(motion::randomInteriorMotion(block, 0.15, 3, 2.0 * M_PI));
  }
};

// Runs 100 steps to t = 1 (one motion period) and returns max |U - U_inf| and the largest
// difference between integrated and geometric cell volumes (shows the mesh really deformed).
// With reset_each_step, every step starts with rightHandSideChanged, as the coupling schemes do
// (and the stage extrapolation needs).
std::pair<double, double> run(const Fixture& f, time::IntegratorOptions opt, flow::FluxScheme flux,
                              coupling::FlowPreconditionerOptions pk = coupling::PreconditionerKind::Klu,
                              bool reset_each_step = false) {
  flow::FreeStream fs;
  fs.mach = 0.8;
  fs.alpha_deg = 3.0;
  flow::SpatialScheme scheme;
  scheme.flux = flux;
  flow::SpatialScheme first = scheme;
  first.reconstruction.order = 1;
  flow::EulerResidual<2> r2(f.metrics, f.layout, fs, scheme), r1(f.metrics, f.layout, fs, first);
  coupling::AleFlowSystem<2> sys(r2, r1, *f.motion, pk);
  const auto Uinf = r2.freeStreamState();
  auto y = sys.initialState(0.0, Uinf);
  auto integrator = time::makeIntegrator(sys, 0.0, y.data(), opt);
  double worst = 0.0, volume_change = 0.0;
  for (int n = 1; n <= 100; ++n) {
    const double t = 0.01 * n;
    if (reset_each_step) integrator->rightHandSideChanged(0.01 * (n - 1), y.data());
    integrator->advance(t, y.data());
    const auto U = sys.conserved(y.data());
    for (std::size_t i = 0; i < U.size(); ++i) worst = std::max(worst, std::fabs(U[i] - Uinf[i]));
    const auto& g = sys.geometry(t);
    for (std::size_t c = 0; c < sys.cellCount(); ++c)
      volume_change = std::max(volume_change, std::fabs(g.volume[c] - f.metrics.volume[c]) / f.metrics.volume[c]);
  }
  BOOST_TEST_MESSAGE(integrator->description()
                     << ": max |U - U_inf| = " << worst << ", steps " << integrator->statistics().steps);
  return {worst, volume_change};
}

}  // namespace

BOOST_FIXTURE_TEST_SUITE(uniform_flow_stays_uniform, Fixture)

BOOST_AUTO_TEST_CASE(arkode_esdirk_fixed_step) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::ArkodeDirk;
  o.dt = 0.01;
  const auto [err, dv] = run(*this, o, flow::FluxScheme::VanLeer);
  BOOST_TEST(err <= 1e-12);
  BOOST_TEST(dv > 1e-3);  // the cells really change size (up to tens of percent)
}

BOOST_AUTO_TEST_CASE(arkode_esdirk_fixed_step_ilu0_preconditioner) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::ArkodeDirk;
  o.dt = 0.01;
  const auto [err, dv] = run(*this, o, flow::FluxScheme::VanLeer, coupling::PreconditionerKind::BlockIlu0);
  BOOST_TEST(err <= 1e-12);
}

// time.stage_extrapolation with the coupling schemes' reset at every step. The trivial predictor
// keeps the invariant W - U_inf V to round-off: its first iterate is the last step's state, and
// the stage solves map uniform-consistent vectors onto such vectors. The extrapolated iterate
// combines the last boundaries with weights up to 3 in size, so their round-off differences enter
// it amplified, and the inexact stage solves remove that part only to their tolerance: the GCL
// then holds to the stage tolerance (measured 1.2e-8 against rtol 1e-6, bounded over 1000 steps,
// docs/unsteady.md), not to round-off.
// The same for TRBDF2, the partitioned schemes' default flow table (coupling::defaultFlowTable):
// an ESDIRK too (explicit first stage, stiffly accurate), unlike SDIRK2 below.
BOOST_AUTO_TEST_CASE(arkode_esdirk_fixed_step_stage_extrapolation) {
  for (const char* table : {"", "ARKODE_TRBDF2_3_3_2"}) {
    for (const auto& [order, weight] : std::vector<std::pair<int, double>>{{0, 1.0}, {1, 1.0}, {2, 1.0}, {1, 0.7}}) {
      BOOST_TEST_CONTEXT("table '" << table << "', order " << order << ", weight " << weight) {
        time::IntegratorOptions o;
        o.kind = time::IntegratorKind::ArkodeDirk;
        o.table = table;
        o.dt = 0.01;
        o.stage_extrapolation_order = order;
        o.stage_extrapolation_weight = weight;
        const auto [err, dv] = run(*this, o, flow::FluxScheme::VanLeer, coupling::PreconditionerKind::BlockIlu0, true);
        BOOST_TEST(err <= (order == 0 ? 1e-12 : 0.1 * o.rtol));
        BOOST_TEST(dv > 1e-3);
      }
    }
  }
}

// Per-unknown absolute tolerances (time.atol_scaling = per-unknown): the GCL holds the same way,
// and each cell's W and V get the tolerance atol times the cell's volume in the undeformed mesh
// (not the moving one, so that a restart has the same tolerances).
BOOST_AUTO_TEST_CASE(arkode_esdirk_fixed_step_per_unknown_atol) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::ArkodeDirk;
  o.dt = 0.01;
  o.atol_per_unknown = true;
  const auto [err, dv] = run(*this, o, flow::FluxScheme::VanLeer, coupling::PreconditionerKind::BlockIlu0);
  BOOST_TEST(err <= 1e-12);
  flow::FreeStream fs;
  flow::SpatialScheme scheme;
  flow::EulerResidual<2> r(metrics, layout, fs, scheme);
  coupling::AleFlowSystem<2> sys(r, r, *motion);
  std::vector<double> scale(sys.size());
  BOOST_TEST_REQUIRE(sys.unknownScales(scale.data()));
  const std::size_t nw = sys.cellCount() * 4;
  for (std::size_t c = 0; c < sys.cellCount(); c += 37) {
    BOOST_TEST(scale[c * 4 + 3] == metrics.volume[c]);
    BOOST_TEST(scale[nw + c] == metrics.volume[c]);
  }
}

// With fill the preconditioner is still inexact, and the form z_W = U z_V + w keeps the GCL whatever
// its accuracy (coupling/FlowPreconditioner.hpp).
BOOST_AUTO_TEST_CASE(arkode_esdirk_fixed_step_ilu2_preconditioner) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::ArkodeDirk;
  o.dt = 0.01;
  const auto [err, dv] = run(*this, o, flow::FluxScheme::VanLeer, {coupling::PreconditionerKind::BlockIlu0, 2});
  BOOST_TEST(err <= 1e-12);
  BOOST_TEST(dv > 1e-3);
}

// Known gap (see docs/unsteady.md): SDIRK2 keeps the flow uniform to round-off only when its stage
// equations are solved tightly (deviation 2e-7 at rtol 1e-6, 2e-10 at 1e-9, 2e-14 at 1e-12), and
// CVODE BDF only up to order 2 (order 5, CVODE's default: 7e-6 at rtol 1e-6, 7e-11 at 1e-12).
// ESDIRK3 (the default DIRK) and ERK are at round-off for any tolerance.
BOOST_AUTO_TEST_CASE(arkode_sdirk2_fixed_step_roe) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::ArkodeDirk;
  o.table = "ARKODE_SDIRK_2_1_2";
  o.dt = 0.01;
  o.rtol = 1e-12;
  o.atol = 1e-15;
  BOOST_TEST(run(*this, o, flow::FluxScheme::Roe).first <= 1e-12);
}

BOOST_AUTO_TEST_CASE(arkode_esdirk_adaptive) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::ArkodeDirk;
  o.fixed_step = false;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  o.dt = 0.001;
  BOOST_TEST(run(*this, o, flow::FluxScheme::VanLeer).first <= 1e-12);
}

BOOST_AUTO_TEST_CASE(arkode_erk_fixed_step) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::ArkodeErk;
  o.dt = 0.01 / 64.0;  // explicit: within the stability limit of the smallest cells
  BOOST_TEST(run(*this, o, flow::FluxScheme::VanLeer).first <= 1e-12);
}

BOOST_AUTO_TEST_CASE(cvode_bdf_order2_adaptive) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::CvodeBdf;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  o.dt = 0.001;
  o.max_step = 0.01;
  o.max_order = 2;
  BOOST_TEST(run(*this, o, flow::FluxScheme::VanLeer).first <= 1e-12);
}

BOOST_AUTO_TEST_CASE(cvode_bdf_order5_adaptive, *boost::unit_test::expected_failures(1)) {
  time::IntegratorOptions o;
  o.kind = time::IntegratorKind::CvodeBdf;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  o.dt = 0.001;
  o.max_step = 0.01;
  BOOST_TEST(run(*this, o, flow::FluxScheme::VanLeer).first <= 1e-12);  // known gap: 7e-6
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_FIXTURE_TEST_CASE(ale_jacobian_times_matches_finite_differences, Fixture) {
  flow::FreeStream fs;
  fs.mach = 0.8;
  fs.alpha_deg = 1.0;
  flow::SpatialScheme scheme;
  flow::SpatialScheme first = scheme;
  first.reconstruction.order = 1;
  flow::EulerResidual<2> r2(metrics, layout, fs, scheme), r1(metrics, layout, fs, first);
  coupling::AleFlowSystem<2> sys(r2, r1, *motion);
  auto U = r2.freeStreamState();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (double& x : U) x *= 1.0 + u(rng);
  const double t = 0.37;  // a deformed mesh with nonzero grid speeds
  auto y = sys.initialState(t, U);
  for (std::size_t c = 0; c < sys.cellCount(); ++c) y[sys.cellCount() * 4 + c] *= 1.0 + u(rng);  // V != geometry
  std::vector<double> v(y.size()), Jv(y.size()), fp(y.size()), fm(y.size()), yp = y, ym = y;
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = u(rng) * std::fabs(y[i]);
  sys.setExactJacobianProducts(true);
  sys.jacobianTimes(t, y.data(), nullptr, v.data(), Jv.data());
  const double h = 1e-6;
  for (std::size_t i = 0; i < y.size(); ++i) {
    yp[i] = y[i] + h * v[i];
    ym[i] = y[i] - h * v[i];
  }
  sys.rhs(t, yp.data(), fp.data());
  sys.rhs(t, ym.data(), fm.data());
  double err = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    err = std::max(err, std::fabs(Jv[i] - (fp[i] - fm[i]) / (2 * h)));
    scale = std::max(scale, std::fabs(Jv[i]));
  }
  BOOST_TEST(err / scale < 1e-6);
  // The one-sided real difference used by default agrees with the exact product.
  std::vector<double> fy(y.size()), Jv_fd(y.size());
  sys.rhs(t, y.data(), fy.data());
  sys.setExactJacobianProducts(false);
  sys.jacobianTimes(t, y.data(), fy.data(), v.data(), Jv_fd.data());
  double err_fd = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) err_fd = std::max(err_fd, std::fabs(Jv_fd[i] - Jv[i]));
  BOOST_TEST(err_fd / scale < 1e-5);
}

// The one-sided difference product on a mesh whose cell volumes span many decades (a C-H wing:
// small cells at the wall and the tip, large ones in the far field), for the vectors GMRES
// actually multiplies: preconditioned residuals. Its increment is sized per cell (relative to
// U = W/V), so it agrees with the exact complex-step product; one increment sized by the RMS of
// W = V U, as before 2026-12-17, is far too large for the small cells (docs/wing.md).
BOOST_AUTO_TEST_CASE(difference_products_hold_on_a_wing_volume_range) {
  const testing::StillSmallWing wing(testing::smallWingSpec(41, 25, 9, 8, 4, 15.0, 0.3, 0.02), 11);
  double vmin = 1e300, vmax = 0.0;
  for (double v : wing.geometry.volume) {
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  BOOST_TEST_REQUIRE(vmax / vmin > 1e5);  // the case this test is about
  coupling::AleFlowSystem<3> sys(wing.second_order, wing.first_order, wing.still, coupling::PreconditionerKind::BlockIlu0);
  const auto& U = wing.state;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  const auto y = sys.initialState(0.0, U);
  const std::size_t n = y.size(), nw = sys.cellCount() * 5;
  // v = P^-1 r for a random residual r, with P the stage preconditioner of a step of 0.3.
  std::vector<double> r(n, 0.0), v(n), fy(n), exact(n), scaled(n), unscaled(n), yp, fp;
  for (std::size_t i = 0; i < nw; ++i) r[i] = u(rng);
  BOOST_REQUIRE(sys.preconditionerSetup(0.0, y.data(), 0.3, false));
  sys.preconditionerSolve(r.data(), v.data());
  sys.rhs(0.0, y.data(), fy.data());
  sys.setExactJacobianProducts(true);
  sys.jacobianTimes(0.0, y.data(), fy.data(), v.data(), exact.data());
  sys.setExactJacobianProducts(false);
  sys.jacobianTimes(0.0, y.data(), fy.data(), v.data(), scaled.data());
  time::finiteDifferenceProduct(
      n, y.data(), fy.data(), v.data(), unscaled.data(), [&](const double* a, double* f) { sys.rhs(0.0, a, f); }, yp,
      fp);
  // Error per cell relative to the cell's own exact product (W rows).
  auto worst = [&](const std::vector<double>& p) {
    double e = 0.0;
    for (std::size_t c = 0; c < sys.cellCount(); ++c) {
      double d = 0.0, s = 0.0;
      for (int a = 0; a < 5; ++a) {
        d = std::max(d, std::fabs(p[c * 5 + a] - exact[c * 5 + a]));
        s = std::max(s, std::fabs(exact[c * 5 + a]));
      }
      e = std::max(e, d / s);
    }
    return e;
  };
  // In the norm ARKODE's Newton iteration measures: weights 1/(rtol |y| + atol).
  auto weighted = [&](const std::vector<double>& p) {
    double d = 0.0, s = 0.0;
    for (std::size_t i = 0; i < nw; ++i) {
      const double w = 1.0 / (1e-6 * std::fabs(y[i]) + 1e-9);
      d += (p[i] - exact[i]) * (p[i] - exact[i]) * w * w;
      s += exact[i] * exact[i] * w * w;
    }
    return std::sqrt(d / s);
  };
  const double w_scaled = weighted(scaled), w_unscaled = weighted(unscaled);
  const double e_scaled = worst(scaled), e_unscaled = worst(unscaled);
  BOOST_TEST_MESSAGE("volume range " << vmax / vmin << "; weighted error: scaled " << w_scaled << ", unscaled "
                                     << w_unscaled << "; worst cell: scaled " << e_scaled << ", unscaled " << e_unscaled);
  // Measured: 8e-5 and 0.31 weighted, 0.017 and 5.2 in the worst cell.
  BOOST_TEST(w_scaled < 1e-3);
  BOOST_TEST(e_scaled < 0.05);
  BOOST_TEST(w_unscaled > 100 * w_scaled);  // the old increment was the problem
  BOOST_TEST(e_unscaled > 1.0);
}
