#define BOOST_TEST_MODULE spring_mesh
#include <boost/test/unit_test.hpp>

#include "analysis/Setup.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "mesh/Metrics.hpp"
#include "motion/MeshMotion.hpp"
#include "motion/SpringMesh.hpp"

#include <cmath>

using namespace aeromol;
using motion::Displacements;
using motion::NodeRole;

namespace {

mesh::StructuredBlock cartesian(int ni, int nj, double h = 1.0) {
  mesh::StructuredBlock b(ni, nj);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) b.at(i, j) = {h * i, h * j, 0.0};
  return b;
}

motion::SpringMesh boxWithFreeInterior(const mesh::StructuredBlock& b, motion::SpringOptions o) {
  std::vector<NodeRole> role(b.nodeCount(), NodeRole::Prescribed);
  std::vector<std::size_t> rep(b.nodeCount());
  for (std::size_t c = 0; c < rep.size(); ++c) rep[c] = c;
  for (int j = 1; j < b.nj() - 1; ++j)
    for (int i = 1; i < b.ni() - 1; ++i) role[b.index(i, j)] = NodeRole::Free;
  return motion::SpringMesh(b, role, rep, o);
}

mesh::StructuredBlock smallCMesh() {
  mesh::CMeshSpec s;
  s.ni = 43;
  s.nj = 11;
  s.airfoil_points = 29;
  s.smoothing_iterations = 100;
  return mesh::generateCMesh(mesh::Airfoil::byName("naca0012", analysis::airfoilDataDirectory()), s);
}

}  // namespace

BOOST_AUTO_TEST_CASE(one_cell_has_four_edges_and_two_diagonals_with_eq2_stiffness) {
  const auto b = cartesian(2, 2, 0.5);
  for (double p : {2.0, 3.0}) {
    motion::SpringOptions o;
    o.stiffness_power = p;
    const auto sm = boxWithFreeInterior(b, o);
    BOOST_TEST(sm.springs().size() == 6u);
    const auto k = sm.stiffness(Displacements(4, {0, 0, 0}));
    int edges = 0, diagonals = 0;
    for (std::size_t s = 0; s < k.size(); ++s) {
      if (std::fabs(k[s] - std::pow(0.5, -p)) < 1e-12) ++edges;
      if (std::fabs(k[s] - std::pow(0.5 * std::sqrt(2.0), -p)) < 1e-12) ++diagonals;
    }
    BOOST_TEST(edges == 4);
    BOOST_TEST(diagonals == 2);
  }
}

BOOST_AUTO_TEST_CASE(jacobi_sweep_matches_hand_computation) {
  // 3x3 nodes, unit spacing, centre free. Neighbours: 4 at distance 1 (k = 1), 4 diagonal at
  // sqrt(2) (k = 1/2 for p = 2). New centre = (Σ_edges d + 0.5 Σ_diag d) / (4 + 2).
  const auto b = cartesian(3, 3);
  motion::SpringOptions o;
  const auto sm = boxWithFreeInterior(b, o);
  Displacements d(9, {0, 0, 0});
  d[b.index(1, 0)] = {0.3, 0.0, 0};  // edge neighbours
  d[b.index(2, 1)] = {0.0, 0.6, 0};
  d[b.index(0, 0)] = {1.2, 0.0, 0};  // diagonal neighbours
  d[b.index(2, 2)] = {0.0, -0.6, 0};
  const auto k = sm.stiffness(Displacements(9, {0, 0, 0}));
  const auto out = sm.jacobiSweep(d, k);
  const mesh::Vec3 expect{(0.3 + 0.5 * 1.2) / 6.0, (0.6 - 0.5 * 0.6) / 6.0, 0.0};
  BOOST_TEST(std::fabs(out[b.index(1, 1)][0] - expect[0]) < 1e-15);
  BOOST_TEST(std::fabs(out[b.index(1, 1)][1] - expect[1]) < 1e-15);
  // Prescribed nodes keep their values.
  BOOST_TEST(out[b.index(0, 0)][0] == 1.2);
}

BOOST_AUTO_TEST_CASE(predictor_is_exact_for_linear_motion) {
  const auto b = smallCMesh();
  motion::SpringOptions o;
  o.jacobi_sweeps = 0;  // predictor only
  const auto sm = motion::SpringMesh::forCMesh(b, (43 - 29) / 2, o);
  // d(t) = (a + v t) with a random-ish field: levels t = -1, 0 predict t = 1 exactly.
  Displacements d0(b.nodeCount()), d1(b.nodeCount()), d2(b.nodeCount());
  for (std::size_t c = 0; c < d0.size(); ++c) {
    const double a = std::sin(0.37 * c), v = std::cos(0.11 * c);
    d0[c] = {1e-3 * (a - v), 2e-3 * (a - v), 0};
    d1[c] = {1e-3 * a, 2e-3 * a, 0};
    d2[c] = {1e-3 * (a + v), 2e-3 * (a + v), 0};
  }
  sm.synchronize(d0);
  sm.synchronize(d1);
  sm.synchronize(d2);
  const auto out = sm.advance(d1, d0, d2);
  double worst = 0.0;
  for (std::size_t c = 0; c < out.size(); ++c) {
    if (sm.roles()[c] == NodeRole::Fixed) continue;
    worst = std::max(worst, std::hypot(out[c][0] - d2[c][0], out[c][1] - d2[c][1]));
  }
  BOOST_TEST(worst < 1e-15);
}

BOOST_AUTO_TEST_CASE(jacobi_sweeps_converge_to_the_exact_equilibrium) {
  const auto b = smallCMesh();
  motion::SpringOptions o;
  const auto sm = motion::SpringMesh::forCMesh(b, (43 - 29) / 2, o);
  // Wall plunged by 0.1 chord, everything else at rest.
  Displacements d(b.nodeCount(), {0, 0, 0});
  for (std::size_t c = 0; c < d.size(); ++c)
    if (sm.roles()[c] == NodeRole::Prescribed) d[c] = {0.0, 0.1, 0.0};
  const Displacements zero(b.nodeCount(), {0, 0, 0});
  const auto exact = sm.solveEquilibrium(d, zero);
  const auto k = sm.stiffness(zero);
  BOOST_TEST(sm.equilibriumDefect(exact, k) < 1e-13);
  // Jacobi sweeps (eqs. 4) reduce the force imbalance of the wall motion's first guess.
  Displacements j = d;
  const double defect0 = sm.equilibriumDefect(j, k);
  for (int s = 0; s < 50; ++s) j = sm.jacobiSweep(j, k);
  BOOST_TEST(sm.equilibriumDefect(j, k) < 0.2 * defect0);
  // The wake-cut nodes move as one.
  for (int i = 1; i < (43 - 29) / 2; ++i) {
    BOOST_TEST(exact[b.index(i, 0)][1] == exact[b.index(42 - i, 0)][1]);
    BOOST_TEST(exact[b.index(i, 0)][1] > 0.0);
  }
}

BOOST_AUTO_TEST_CASE(jacobi_iteration_converges_to_the_direct_solution_on_a_box) {
  const auto b = cartesian(8, 6, 0.25);
  motion::SpringOptions o;
  o.stiffness_power = 3.0;
  const auto sm = boxWithFreeInterior(b, o);
  Displacements d(b.nodeCount(), {0, 0, 0});
  for (int i = 0; i < 8; ++i) d[b.index(i, 5)] = {0.02 * i, -0.03, 0.0};  // move the top boundary
  const Displacements zero(b.nodeCount(), {0, 0, 0});
  const auto exact = sm.solveEquilibrium(d, zero);
  const auto k = sm.stiffness(zero);
  for (int s = 0; s < 3000; ++s) d = sm.jacobiSweep(d, k);
  double err = 0.0;
  for (std::size_t c = 0; c < d.size(); ++c)
    err = std::max(err, std::hypot(d[c][0] - exact[c][0], d[c][1] - exact[c][1]));
  BOOST_TEST(err < 1e-12);
}

BOOST_AUTO_TEST_CASE(rigid_motion_leaves_cell_volumes_unchanged) {
  const auto b = smallCMesh();
  const auto v0 = mesh::computeMetrics(b).volume;
  const auto d = motion::rigidMotion(b, {0.3, -1.0, 0.0}, 0.4, {0.25, 0.0, 0.0});
  motion::SpringOptions o;
  const auto sm = motion::SpringMesh::forCMesh(b, (43 - 29) / 2, o);
  const auto v1 = mesh::computeMetrics(sm.displaced(d)).volume;
  double worst = 0.0;
  for (std::size_t c = 0; c < v0.size(); ++c) worst = std::max(worst, std::fabs(v1[c] - v0[c]) / v0[c]);
  BOOST_TEST(worst < 1e-11);
}

// The cubic Hermite step path of the partitioned schemes: it interpolates positions and node
// velocities at both ends, its velocity is the derivative of its position, and with end
// velocities equal to the mean speed it is the linear path.
BOOST_AUTO_TEST_CASE(hermite_segment_interpolates_positions_and_velocities) {
  const auto b = cartesian(3, 3);
  motion::PiecewiseLinearMotion linear(b), hermite(b);
  std::vector<mesh::Vec3> x0 = b.nodes(), x1 = b.nodes(), v0(b.nodeCount()), v1(b.nodeCount());
  for (std::size_t n = 0; n < x1.size(); ++n) {
    x1[n] = {x0[n][0] + 0.1 * n, x0[n][1] - 0.05, 0.0};
    v0[n] = {0.3, -0.2 * n, 0.0};
    v1[n] = {-0.1 * n, 0.4, 0.0};
  }
  const double t0 = 2.0, t1 = 2.5;
  hermite.setHermite(t0, x0, v0, t1, x1, v1);
  std::vector<mesh::Vec3> x, xd, xp, xdp, xm, xdm;
  hermite.evaluate(t0, x, xd);
  for (std::size_t n = 0; n < x.size(); ++n)
    for (int q = 0; q < 2; ++q) {
      BOOST_TEST(std::fabs(x[n][q] - x0[n][q]) < 1e-14);
      BOOST_TEST(std::fabs(xd[n][q] - v0[n][q]) < 1e-13);
    }
  hermite.evaluate(t1, x, xd);
  for (std::size_t n = 0; n < x.size(); ++n)
    for (int q = 0; q < 2; ++q) {
      BOOST_TEST(std::fabs(x[n][q] - x1[n][q]) < 1e-14);
      BOOST_TEST(std::fabs(xd[n][q] - v1[n][q]) < 1e-13);
    }
  const double t = 2.17, h = 1e-6;
  hermite.evaluate(t, x, xd);
  hermite.evaluate(t + h, xp, xdp);
  hermite.evaluate(t - h, xm, xdm);
  for (std::size_t n = 0; n < x.size(); ++n)
    for (int q = 0; q < 2; ++q) BOOST_TEST(std::fabs((xp[n][q] - xm[n][q]) / (2 * h) - xd[n][q]) < 1e-8);
  // Mean-speed end velocities: the linear path.
  for (std::size_t n = 0; n < x.size(); ++n)
    for (int q = 0; q < 3; ++q) v0[n][q] = v1[n][q] = (x1[n][q] - x0[n][q]) / (t1 - t0);
  hermite.setHermite(t0, x0, v0, t1, x1, v1);
  linear.set(t0, x0, t1, x1);
  hermite.evaluate(t, x, xd);
  linear.evaluate(t, xp, xdp);
  for (std::size_t n = 0; n < x.size(); ++n)
    for (int q = 0; q < 2; ++q) {
      BOOST_TEST(std::fabs(x[n][q] - xp[n][q]) < 1e-14);
      BOOST_TEST(std::fabs(xd[n][q] - xdp[n][q]) < 1e-13);
    }
}
