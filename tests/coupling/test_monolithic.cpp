#define BOOST_TEST_MODULE monolithic
#include <boost/test/unit_test.hpp>

// The monolithic aeroelastic system on the coarse case: its split adds up to the full right-hand
// side; the finite-difference Jacobian product agrees with central differences of the right-hand
// side; the mesh stays on its spring equilibrium X = X0 + Σ S_j q_j; restarts are bitwise; it agrees
// with the partitioned STM scheme at a small step; the strongly coupled (subiterated) scheme
// converges to the same interface state whatever the acceleration.
#include "CoarseCase.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "coupling/MonolithicAeroelasticSystem.hpp"
#include "coupling/MonolithicScheme.hpp"
#include "flow/Surface.hpp"
#include "motion/SpringMesh.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

using namespace aeromol;
using aeromol::testing::CoarseCase;

namespace {
analysis::SectionAeroelasticOptions options(coupling::CouplingSchemeKind scheme) {
  analysis::SectionAeroelasticOptions o;  // Isogai Case A
  o.qbar = 0.5;
  o.march.dt = 0.2;
  o.march.jacobian_refresh_steps = 3;
  o.scheme = scheme;
  return o;
}
double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}
}  // namespace

BOOST_FIXTURE_TEST_CASE(split_and_jacobian_product, CoarseCase) {
  for (auto scheme : {coupling::CouplingSchemeKind::MonolithicImex, coupling::CouplingSchemeKind::MonolithicImplicit}) {
    auto march = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, options(scheme));
    for (int n = 0; n < 3; ++n) march->step();  // a moving, deformed state
    auto& sys = (*coupling::monolithicSystemOf(*march));
    const std::vector<double> y = march->state();
    const std::size_t n = sys.size();
    std::vector<double> f(n), fe(n), fi(n);
    sys.rhs(0.0, y.data(), f.data());
    sys.explicitPart(0.0, y.data(), fe.data());
    sys.implicitPart(0.0, y.data(), fi.data());
    double split_error = 0.0;
    for (std::size_t i = 0; i < n; ++i) split_error = std::max(split_error, std::fabs(fe[i] + fi[i] - f[i]));
    BOOST_TEST(split_error <= 1e-13 * maxAbs(f));
    // A direction that moves every block of the state: flow, volumes, mesh, structure.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = u(rng) * (i < sys.meshOffset() ? std::fabs(y[i]) * 1e-2 : 1e-3);
    std::vector<double> Jv(n), yp(n), ym(n), fp(n), fm(n);
    sys.jacobianTimes(0.0, y.data(), fi.data(), v.data(), Jv.data());
    // Central differences at several steps (the limiter makes f only piecewise smooth); the best
    // agreement is the product's error.
    double best = 1e300, ref = 0.0;
    for (double h : {1e-3, 1e-4, 1e-5, 1e-6}) {
      for (std::size_t i = 0; i < n; ++i) {
        yp[i] = y[i] + h * v[i];
        ym[i] = y[i] - h * v[i];
      }
      sys.implicitPart(0.0, yp.data(), fp.data());
      sys.implicitPart(0.0, ym.data(), fm.data());
      double err = 0.0;
      ref = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double c = (fp[i] - fm[i]) / (2 * h);
        err = std::max(err, std::fabs(Jv[i] - c));
        ref = std::max(ref, std::fabs(c));
      }
      BOOST_TEST_MESSAGE(coupling::toString(scheme) << ": h " << h << ": |Jv - central| / |Jv| = " << err / ref);
      best = std::min(best, err / ref);
    }
    BOOST_TEST(ref > 0.0);
    // The one-sided product perturbs node coordinates of size ~10 chords by ~1e-10, so their
    // round-off (eps |X|) limits its accuracy to ~1e-5; a wrong or missing coupling block would be O(1).
    BOOST_TEST(best <= 2e-5);
  }
}

// Every block column of the assembled df_I/dy (flow, volumes, mesh, q, q') against central
// differences of the full implicit right-hand side, Richardson-extrapolated, at the state y.
// Returns the largest relative error of the fluid rows in the W and V columns. `low_rank` false
// leaves out the terms outside the pattern (to show that the check sees them) and expects nothing.
template <int Dim>
double checkAssembledJacobian(coupling::MonolithicAeroelasticSystem<Dim>& sys, const std::vector<double>& y,
                              const std::string& label, bool low_rank = true) {
  const std::size_t n = sys.size();
  const time::CsrPattern& p = *sys.jacobianPattern();
  BOOST_TEST(p.rows() == n);
  for (std::size_t i = 0; i < n; ++i)  // every diagonal entry present (SUNDIALS forms I - gamma J in place)
    BOOST_TEST(std::binary_search(p.column.begin() + p.row_start[i], p.column.begin() + p.row_start[i + 1],
                                  static_cast<std::int64_t>(i)));
  std::vector<double> J(p.nonzeros());
  sys.jacobianMatrix(0.0, y.data(), J.data());
  const std::size_t so = sys.structureOffset(), m = sys.modeCount();
  const std::vector<std::pair<std::size_t, std::size_t>> blocks{{0, sys.volumeOffset()},
                                                                {sys.volumeOffset(), sys.meshOffset()},
                                                                {sys.meshOffset(), so},
                                                                {so, so + m},
                                                                {so + m, n}};
  const char* names[] = {"W", "V", "d", "q", "q'"};
  double worst_fluid = 0.0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    std::vector<double> v(n, 0.0), Jv(n, 0.0), fp(n), fm(n), yp(n), ym(n);
    for (std::size_t i = blocks[b].first; i < blocks[b].second; ++i)
      v[i] = u(rng) * (i < sys.meshOffset() ? std::fabs(y[i]) : 1.0);
    for (std::size_t i = 0; i < n; ++i)
      for (auto k = p.row_start[i]; k < p.row_start[i + 1]; ++k) Jv[i] += J[k] * v[p.column[k]];
    if (low_rank)
      for (const auto& term : sys.jacobianLowRankTerms(0.0, y.data())) {
        double rv = 0.0;
        for (const auto& [i, x] : term.row) rv += x * v[i];
        for (std::size_t i = 0; i < n; ++i) Jv[i] += term.column[i] * rv;
      }
    auto central = [&](double h) {
      for (std::size_t i = 0; i < n; ++i) {
        yp[i] = y[i] + h * v[i];
        ym[i] = y[i] - h * v[i];
      }
      sys.implicitPart(0.0, yp.data(), fp.data());
      sys.implicitPart(0.0, ym.data(), fm.data());
      std::vector<double> d(n);
      for (std::size_t i = 0; i < n; ++i) d[i] = (fp[i] - fm[i]) / (2 * h);
      return d;
    };
    // Error per row block relative to that row block's own magnitude, so that a small block (the
    // loads' rows) is checked as strictly as the flow rows; the best step wins per block (the
    // limiter makes f only piecewise smooth at the largest steps).
    std::vector<double> best(blocks.size(), 1e300);
    double scale = 0.0;
    for (double h : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
      const auto d1 = central(h), d2 = central(h / 2);
      for (std::size_t rb = 0; rb < blocks.size(); ++rb) {
        double err = 0.0, ref = 0.0;
        for (std::size_t i = blocks[rb].first; i < blocks[rb].second; ++i) {
          const double r = (4.0 * d2[i] - d1[i]) / 3.0;
          err = std::max(err, std::fabs(Jv[i] - r));
          ref = std::max(ref, std::fabs(r));
        }
        scale = std::max(scale, ref);
        best[rb] = std::min(best[rb], ref > 0 ? err / ref : err);
      }
    }
    BOOST_TEST_REQUIRE(scale > 0.0);
    if (b < 2) worst_fluid = std::max(worst_fluid, best[0]);  // the W and V columns (where the circulation enters)
    for (std::size_t rb = 0; rb < blocks.size(); ++rb) {
      BOOST_TEST_MESSAGE(label << ": rows " << names[rb] << ", columns " << names[b]
                               << ": |J v - FD| / |FD| = " << best[rb]);
      if (low_rank)
        BOOST_TEST(best[rb] <= 1e-6, label << ", rows " << names[rb] << ", columns " << names[b] << ": " << best[rb]);
    }
  }
  return worst_fluid;
}

// time.atol_scaling = per-unknown: each unknown's size is its cell's volume (W, V) or its node's
// shortest grid edge (d) in the undeformed mesh, or 1 (q, q'); marching with those tolerances
// gives the same motion as the scalar atol to the tolerances' level.
BOOST_FIXTURE_TEST_CASE(per_unknown_tolerance_sizes, CoarseCase) {
  std::vector<double> q1[2];
  for (int scaled = 0; scaled < 2; ++scaled) {
    auto o = options(coupling::CouplingSchemeKind::MonolithicImex);
    o.march.integrator.atol_per_unknown = scaled == 1;
    auto march = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
    for (int n = 0; n < 3; ++n) {
      march->step();
      q1[scaled].push_back(march->state()[coupling::monolithicSystemOf(*march)->structureOffset()]);
    }
    if (!scaled) continue;
    auto& sys = (*coupling::monolithicSystemOf(*march));
    std::vector<double> size(sys.size());
    BOOST_TEST_REQUIRE(sys.unknownScales(size.data()));
    const std::size_t nv = sys.volumeOffset(), nd = sys.meshOffset(), ns = sys.structureOffset();
    const auto& volume = mesh::computeMetrics(block).volume;  // the undeformed mesh
    for (std::size_t i = 0; i < nv; i += 17) BOOST_TEST(size[i] == volume[i / 4]);
    for (std::size_t i = nv; i < nd; i += 7) BOOST_TEST(size[i] == volume[i - nv]);
    double hmin = 1e300, hmax = 0.0;
    for (std::size_t i = nd; i < ns; ++i) hmin = std::min(hmin, size[i]), hmax = std::max(hmax, size[i]);
    BOOST_TEST(hmin > 0.0);
    BOOST_TEST(hmax < 30.0);  // grid edges, in chords (the far field is 15 chords away)
    for (std::size_t i = ns; i < sys.size(); ++i) BOOST_TEST(size[i] == 1.0);
  }
  for (std::size_t n = 0; n < q1[0].size(); ++n) {
    BOOST_TEST_MESSAGE("q1 " << q1[0][n] << " (scalar atol), " << q1[1][n] << " (per unknown)");
    BOOST_TEST(std::fabs(q1[1][n] - q1[0][n]) <= 1e-5 * std::fabs(q1[0][n]) + 1e-12);
  }
}

BOOST_FIXTURE_TEST_CASE(assembled_jacobian_matches_finite_differences, CoarseCase) {
  // On a moving state of the coarse case, both splits.
  for (auto scheme : {coupling::CouplingSchemeKind::MonolithicImplicit, coupling::CouplingSchemeKind::MonolithicImex}) {
    auto march = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, options(scheme));
    for (int n = 0; n < 3; ++n) march->step();
    auto& sys = (*coupling::monolithicSystemOf(*march));
    checkAssembledJacobian(sys, march->state(), coupling::toString(scheme));
  }
}

BOOST_FIXTURE_TEST_CASE(assembled_jacobian_with_point_vortex_far_field, CoarseCase) {
  // The point vortex's circulation couples every far-field cell to the wall cells' W and V: the
  // pattern's local part plus the rank-one term match differences of the whole right-hand side,
  // and without the term the fluid rows do not (at incidence, on a moving state).
  fs.alpha_deg = 2.0;
  flow::SpatialScheme scheme, first;
  scheme.far_field = first.far_field = flow::FarFieldState::PointVortex;
  first.reconstruction.order = 1;
  flow::EulerResidual<2> r2(geom, layout, fs, scheme), r1(geom, layout, fs, first);
  const auto start = analysis::solveSteady<2>(r2, r1, geom, r2.freeStreamState(), analysis::SteadyOptions{});
  BOOST_REQUIRE(start.converged);
  BOOST_TEST(std::fabs(r2.circulation(geom, start.state.data())) > 0.01);
  auto march = analysis::makeSectionScheme<2>(r2, r1, block, layout, start.state,
                                              options(coupling::CouplingSchemeKind::MonolithicImplicit));
  for (int n = 0; n < 3; ++n) march->step();
  auto& sys = (*coupling::monolithicSystemOf(*march));
  BOOST_REQUIRE_EQUAL(sys.jacobianLowRankTerms(0.0, march->state().data()).size(), 1u);
  const double with = checkAssembledJacobian(sys, march->state(), "point vortex");
  const double without = checkAssembledJacobian(sys, march->state(), "point vortex, rank-one term left out", false);
  BOOST_TEST(without > 1e3 * with);  // measured: 1.0e-4 against 1.4e-9
}

BOOST_FIXTURE_TEST_CASE(assembled_jacobian_with_curvature_corrected_wall, CoarseCase) {
  // The corrected wall ghost reads its donor and the wall's own faces (the modal columns) and the
  // donor's depth as built: every block still matches differences of the whole right-hand side.
  flow::SpatialScheme scheme, first;
  scheme.wall = flow::WallCondition::CurvatureCorrected;
  first.reconstruction.order = 1;
  flow::EulerResidual<2> r2(geom, layout, fs, scheme), r1(geom, layout, fs, first);
  const auto start = analysis::solveSteady<2>(r2, r1, geom, r2.freeStreamState(), analysis::SteadyOptions{});
  BOOST_REQUIRE(start.converged);
  auto march = analysis::makeSectionScheme<2>(r2, r1, block, layout, start.state,
                                              options(coupling::CouplingSchemeKind::MonolithicImplicit));
  for (int n = 0; n < 3; ++n) march->step();
  checkAssembledJacobian(*coupling::monolithicSystemOf(*march), march->state(), "curvature-corrected wall");
}

BOOST_FIXTURE_TEST_CASE(assembled_jacobian_3d_extruded, CoarseCase) {
  // The same check in 3-D: the coarse C-mesh extruded to four k-planes with symmetry planes at both
  // ends, whose free nodes move the mirror ghosts' normals. Two made-up modes (plunge, and pitch
  // about the quarter chord varying along the span), a non-uniform flow state and a mesh off its
  // equilibrium, so that every block is exercised.
  const std::vector<double> z{0.0, 0.3, 0.6, 0.9};
  mesh::StructuredBlock b3(block.ni(), block.nj(), static_cast<int>(z.size()));
  for (int k = 0; k < b3.nk(); ++k)
    for (int j = 0; j < b3.nj(); ++j)
      for (int i = 0; i < b3.ni(); ++i) b3.at(i, j, k) = {block.at(i, j)[0], block.at(i, j)[1], z[k]};
  const auto g3 = mesh::computeMetrics(b3);
  const auto l3 = flow::detectCMesh(b3, "extruded coarse case");
  flow::SpatialScheme scheme, first;
  first.reconstruction.order = 1;
  flow::EulerResidual<3> r3(g3, l3, fs, scheme), r3first(g3, l3, fs, first);
  const auto springs = motion::SpringMesh::forCMesh(b3, l3.te_lower_node, motion::SpringOptions{});
  auto shape = [](const mesh::Vec3& x, int mode) -> mesh::Vec3 {
    if (mode == 0) return {0.0, 0.1, 0.0};
    const double theta = 0.1 * (1.0 + x[2]);
    return {theta * x[1], -theta * (x[0] - 0.25), 0.0};
  };
  std::vector<motion::Displacements> wall(2, motion::Displacements(b3.nodeCount(), {0.0, 0.0, 0.0}));
  for (std::size_t nd = 0; nd < b3.nodeCount(); ++nd)
    if (springs.roles()[nd] == motion::NodeRole::Prescribed)
      for (int mode = 0; mode < 2; ++mode) wall[mode][nd] = shape(b3.nodes()[nd], mode);
  std::vector<double> U = r3.freeStreamState();
  for (std::size_t c = 0; c < r3.cellCount(); ++c) {
    const auto& x = g3.cell_center[c];
    U[c * 5 + 0] *= 1.0 + 0.02 * std::sin(3.0 * x[0] + x[1]);
    U[c * 5 + 2] += 0.01 * std::cos(2.0 * x[1]);
    U[c * 5 + 3] += 0.01 * std::sin(2.0 * x[2] + x[0]);
    U[c * 5 + 4] *= 1.0 + 0.01 * std::cos(x[0] - x[1]);
  }
  const auto surface = flow::surfacePressure<3>(r3, g3, U.data());
  std::vector<std::vector<mesh::Vec3>> faces(2);
  for (const auto& sp : surface)
    for (int mode = 0; mode < 2; ++mode) faces[mode].push_back(shape(sp.x, mode));
  structure::StateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(4, 4);
  ss.A.topRightCorner(2, 2).setIdentity();
  ss.A(2, 0) = -1.0;
  ss.A(3, 1) = -4.0;
  ss.A(2, 2) = ss.A(3, 3) = -0.1;
  ss.B = Eigen::MatrixXd::Zero(4, 2);
  ss.B.bottomRows(2).setIdentity();
  coupling::MonolithicOptions mo;
  mo.split = coupling::MonolithicSplit::FullyImplicit;
  coupling::MonolithicAeroelasticSystem<3> sys(r3, r3first, springs, structure::ModeShapes(wall),
                                               structure::ModeShapes(faces), ss, 0.1, mo);
  Eigen::VectorXd x(4);
  x << 0.01, -0.02, 0.03, 0.01;
  std::vector<double> y = sys.initialState(U, x);
  for (std::size_t i = sys.meshOffset(); i < sys.structureOffset(); ++i) y[i] *= 1.1;  // off the equilibrium
  checkAssembledJacobian(sys, y, "3-D extruded, fully implicit");
}

BOOST_FIXTURE_TEST_CASE(direct_klu_and_coupled_preconditioner_reproduce_gmres, CoarseCase) {
  // Newton with KLU on the assembled Jacobian, and GMRES preconditioned by the KLU-factored coupled
  // Jacobian, solve the same stage equations as the default block Gauss-Seidel GMRES: the states
  // agree to the Newton tolerance.
  for (auto scheme : {coupling::CouplingSchemeKind::MonolithicImplicit, coupling::CouplingSchemeKind::MonolithicImex}) {
    std::vector<std::vector<double>> q;
    std::vector<long> linear;
    for (int variant = 0; variant < 3; ++variant) {
      auto o = options(scheme);
      o.march.integrator.rtol = o.march.integrator.atol = 1e-8;
      if (variant == 1) o.march.integrator.linear_solver = time::LinearSolverKind::KluDirect;
      if (variant == 2) o.monolithic.coupled_preconditioner = true;
      auto m = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
      for (int k = 0; k < 5; ++k) m->step();
      q.push_back(m->history().back().q);
      const auto st = m->statistics();
      BOOST_TEST_MESSAGE(coupling::toString(scheme) << " variant " << variant << ": Newton " << st.nonlinear_iterations
                                                    << ", linear " << st.linear_iterations << ", Jacobians "
                                                    << st.jacobian_evaluations << " / " << m->jacobianEvaluations());
      if (variant == 1) BOOST_TEST(st.jacobian_evaluations >= 1);
      linear.push_back(st.linear_iterations);
    }
    // The coupled preconditioner is in use and is the better one (measured 387 vs 412 GMRES iterations).
    BOOST_TEST(linear[2] < linear[0]);
    for (int variant = 1; variant < 3; ++variant)
      for (std::size_t j = 0; j < q[0].size(); ++j) {
        BOOST_TEST_MESSAGE("  q" << j + 1 << ": " << q[0][j] << " vs " << q[variant][j]);
        BOOST_TEST(std::fabs(q[variant][j] - q[0][j]) <= 1e-6 * maxAbs(q[0]));
      }
  }
}

BOOST_FIXTURE_TEST_CASE(mesh_stays_on_the_spring_equilibrium, CoarseCase) {
  auto implicit = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state,
                                                 options(coupling::CouplingSchemeKind::MonolithicImplicit));
  auto imex = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state,
                                             options(coupling::CouplingSchemeKind::MonolithicImex));
  for (int n = 0; n < 8; ++n) {
    implicit->step();
    imex->step();
  }
  const auto* a = coupling::monolithicSystemOf(*implicit);
  const auto* b = coupling::monolithicSystemOf(*imex);
  // Scale: the largest interior displacement S q.
  double scale = 0.0;
  const auto& q = implicit->history().back().q;
  for (std::size_t k = 0; k < block.nodeCount(); ++k)
    for (int c = 0; c < 2; ++c)
      scale = std::max(scale, std::fabs(a->staticShape(0)[k][c] * q[0] + a->staticShape(1)[k][c] * q[1]));
  BOOST_TEST(scale > 1e-5);
  BOOST_TEST_MESSAGE("mesh defect: implicit " << a->meshEquilibriumDefect(implicit->state().data()) / scale << ", imex "
                                              << b->meshEquilibriumDefect(imex->state().data()) / scale);
  // Fully implicit: d and q advance with the same Runge-Kutta weights, so d - S q = 0 is kept exactly.
  BOOST_TEST(a->meshEquilibriumDefect(implicit->state().data()) <= 1e-12 * scale);
  // IMEX: the mesh rows (implicit) and q (explicit) use different stage weights; the defect is
  // of the order of the stage error and decays with rate lambda.
  BOOST_TEST(b->meshEquilibriumDefect(imex->state().data()) <= 1e-4 * scale);  // measured 1.7e-5
  // The wall follows the modes: trailing edge down for the initial dq1/dt > 0, as the STM scheme.
  const auto X = implicit->currentMesh();
  BOOST_TEST(X.at(layout.te_lower_node, 0, 0)[1] - block.at(layout.te_lower_node, 0, 0)[1] < 0.0);
}

BOOST_FIXTURE_TEST_CASE(monolithic_restart_is_bitwise_identical, CoarseCase) {
  for (bool coupled : {false, true}) {  // block Gauss-Seidel, coupled-KLU preconditioner
    auto o = options(coupling::CouplingSchemeKind::MonolithicImex);
    o.monolithic.coupled_preconditioner = coupled;
    const int N = 5;
    auto whole = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
    for (int n = 0; n < 2 * N; ++n) whole->step();
    const std::string path = (std::filesystem::temp_directory_path() / "aeromol_test_mono_checkpoint.bin").string();
    {
      auto first = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
      for (int n = 0; n < N; ++n) first->step();
      first->writeCheckpoint(path);
    }
    auto second = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
    second->readCheckpoint(path);
    for (int n = 0; n < N; ++n) second->step();
    std::remove(path.c_str());
    BOOST_TEST((whole->state() == second->state()), "coupled preconditioner: " << coupled);
  }
}

BOOST_FIXTURE_TEST_CASE(monolithic_and_partitioned_agree_at_small_steps, CoarseCase) {
  // dt 0.05 over t = 2: the schemes differ by their splitting errors and by the mesh (exact
  // equilibrium with frozen stiffness vs the paper's Jacobi sweeps), all small.
  std::vector<double> q1;
  for (auto scheme : {coupling::CouplingSchemeKind::Stm, coupling::CouplingSchemeKind::Subiterated,
                      coupling::CouplingSchemeKind::MonolithicImex, coupling::CouplingSchemeKind::MonolithicImplicit}) {
    auto o = options(scheme);
    o.march.dt = 0.05;
    auto m = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
    for (int n = 0; n < 40; ++n) m->step();
    q1.push_back(m->history().back().q[0]);
    BOOST_TEST_MESSAGE(coupling::toString(scheme) << ": q1(2) = " << q1.back() << ", flow steps " << m->flowSteps());
  }
  BOOST_TEST(std::fabs(q1[0]) > 1e-3);
  // Measured: 2.6e-5 (monolithic vs STM), 1.4e-6 (IMEX vs fully implicit).
  for (std::size_t k = 1; k < q1.size(); ++k) BOOST_TEST(std::fabs(q1[k] - q1[0]) <= 2e-4 * std::fabs(q1[0]));
  BOOST_TEST(std::fabs(q1[3] - q1[2]) <= 1e-5 * std::fabs(q1[0]));  // IMEX vs fully implicit
}

BOOST_FIXTURE_TEST_CASE(subiterations_converge_whatever_the_acceleration, CoarseCase) {
  std::vector<double> q1;
  std::vector<long> flow_steps;
  for (auto acc : {coupling::InterfaceAccelerationKind::None, coupling::InterfaceAccelerationKind::Aitken,
                   coupling::InterfaceAccelerationKind::IqnIls}) {
    auto o = options(coupling::CouplingSchemeKind::Subiterated);
    o.subiteration.acceleration = acc;
    o.subiteration.tolerance = 1e-8;
    auto m = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
    for (int n = 0; n < 10; ++n) m->step();
    q1.push_back(m->history().back().q[0]);
    flow_steps.push_back(m->flowSteps());
  }
  BOOST_TEST_MESSAGE("flow steps for 10 time steps: none " << flow_steps[0] << ", aitken " << flow_steps[1]
                                                           << ", iqn-ils " << flow_steps[2]);
  for (long f : flow_steps) BOOST_TEST(f > 10);  // the tolerance asks for more than one pass
  BOOST_TEST(std::fabs(q1[1] - q1[0]) <= 1e-6 * std::fabs(q1[0]));
  BOOST_TEST(std::fabs(q1[2] - q1[0]) <= 1e-6 * std::fabs(q1[0]));
}

// Observed orders on a smooth start (q'(0) = 0, a smooth external force pulse): the monolithic
// ESDIRK/ARK schemes are third order, the STM scheme with the cubic Hermite mesh path second
// order, the paper's linear path (constant grid speed over a step) only first order.
BOOST_FIXTURE_TEST_CASE(observed_orders_on_a_smooth_start, CoarseCase) {
  auto base = options(coupling::CouplingSchemeKind::MonolithicImplicit);
  base.initial_velocity = {0.0, 0.0};
  base.excitation_amplitude = {0.002, 0.0002};
  base.march.integrator.rtol = base.march.integrator.atol = 1e-10;
  base.march.integrator.max_nonlinear_iterations = 20;
  const double T = 6.0;
  auto q1At = [&](analysis::SectionAeroelasticOptions o, double dt) {
    o.march.dt = dt;
    auto m = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
    const long n = std::lround(T / dt);
    for (long k = 0; k < n; ++k) m->step();
    return m->history().back().q[0];
  };
  const double ref = q1At(base, 0.0125);
  auto order = [&](analysis::SectionAeroelasticOptions o, double dt) {
    const double e1 = std::fabs(q1At(o, 2 * dt) - ref), e2 = std::fabs(q1At(o, dt) - ref);
    return std::log2(e1 / e2);
  };
  auto imex = base;
  imex.scheme = coupling::CouplingSchemeKind::MonolithicImex;
  auto stm = base;
  stm.scheme = coupling::CouplingSchemeKind::Stm;
  auto hermite = stm;
  hermite.partitioned.hermite_mesh_motion = true;
  const double p_imex = order(imex, 0.1), p_stm = order(stm, 0.05), p_hermite = order(hermite, 0.05);
  BOOST_TEST_MESSAGE("observed orders: monolithic-imex " << p_imex << ", stm " << p_stm << ", stm-hermite "
                                                         << p_hermite);
  BOOST_TEST(std::fabs(p_imex - 3.0) < 0.3);  // the criterion: design order +- 0.3
  BOOST_TEST(std::fabs(p_hermite - 2.0) < 0.3);
  BOOST_TEST(p_stm < 1.6);
}
