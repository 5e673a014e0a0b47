#define BOOST_TEST_MODULE wing
#include <boost/test/unit_test.hpp>

// The wing's modal model (analysis/WingAeroelastic.hpp): its dimensional scales against the
// AGARD 445.6 experiment's own figures, the structural equations in flow units, the mesh roles of
// the C-H springs, the mode shapes carried onto the wall, and the coarse wing case end to end (a
// steady start and a few aeroelastic steps of two schemes, and a restart that reproduces the
// uninterrupted run bit for bit).

#include "analysis/AeroelasticAnalysis.hpp"
#include "analysis/CaseKeys.hpp"
#include "analysis/Discretization.hpp"
#include "analysis/SteadySolver.hpp"
#include "analysis/WingAeroelastic.hpp"
#include "coupling/MonolithicAeroelasticSystem.hpp"
#include "io/Case.hpp"
#include "io/Output.hpp"
#include "motion/SpringMesh.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace aeromol;
namespace fs = std::filesystem;

namespace {

std::string source() {
  const char* s = std::getenv("AEROMOL_SOURCE");
  return s ? s : ".";
}

// The coarse wing model nested once more: 49 x 9 x 11 (3840 cells).
io::Case coarseWing(std::vector<std::string> extra = {}) {
  std::vector<std::string> o{"mesh.coarsening=4"};
  o.insert(o.end(), extra.begin(), extra.end());
  return analysis::readCase(source() + "/models/agard445_6.toml", o);
}

std::string tmp(const std::string& name) {
  const auto p = fs::temp_directory_path() / ("aeromol_wing_" + name);
  fs::remove_all(p);
  return p.string();
}

}  // namespace

BOOST_AUTO_TEST_CASE(scales_match_the_experiment) {
  const auto c = coarseWing();
  const auto o = analysis::wingOptionsFromCase(c, {});
  const double area = 0.5 * c.real("wing.semispan") * (1.0 + c.real("wing.taper"));
  const auto s = analysis::wingScales(o.wing, c.real("flow.mach"), area);
  // Yates (AGARD R-765) at M 0.901: V = 973.4 ft/s, rho = 1.93e-4 slug/ft^3, V* = 0.3700.
  BOOST_TEST(std::fabs(s.velocity - 973.4 * 0.3048) < 1e-3);
  BOOST_TEST(std::fabs(s.speed_index - 0.3700) < 1e-4);
  BOOST_TEST(std::fabs(s.dynamic_pressure - 0.5 * 0.0994681084 * std::pow(973.4 * 0.3048, 2)) < 1e-9 * s.dynamic_pressure);
  BOOST_TEST(std::fabs(s.omega[0] / (2 * M_PI) - 9.545) < 1e-3);  // the README's FE frequencies
  BOOST_TEST(std::fabs(s.omega[3] / (2 * M_PI) - 97.67) < 1e-2);
  // Twice the dynamic pressure: the density doubles, the mass ratio halves.
  auto o2 = o;
  o2.wing.q_ratio = 2.0;
  const auto s2 = analysis::wingScales(o2.wing, c.real("flow.mach"), area);
  BOOST_TEST(std::fabs(s2.load_scale / s.load_scale - 2.0) < 1e-12);
  BOOST_TEST(std::fabs(s2.speed_index / s.speed_index - std::sqrt(2.0)) < 1e-12);
}

BOOST_AUTO_TEST_CASE(structural_equations_in_flow_units) {
  const auto c = coarseWing({"wing.damping_ratios=0,0.02,0,0"});
  const auto o = analysis::wingOptionsFromCase(c, {});
  const auto s = analysis::wingScales(o.wing, c.real("flow.mach"), 1.0);
  const auto ss = analysis::wingStateSpace(o.wing, s);
  Eigen::EigenSolver<Eigen::MatrixXd> es(ss.A);
  std::vector<double> im, re;
  for (int i = 0; i < es.eigenvalues().size(); ++i)
    if (es.eigenvalues()(i).imag() > 0) {
      im.push_back(es.eigenvalues()(i).imag());
      re.push_back(es.eigenvalues()(i).real());
    }
  std::vector<std::size_t> order(im.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return im[a] < im[b]; });
  BOOST_REQUIRE(im.size() == 4u);
  for (std::size_t m = 0; m < 4; ++m) {
    const double w = s.omega[m] * s.seconds_per_flow_time, zeta = m == 1 ? 0.02 : 0.0;
    BOOST_TEST(std::fabs(std::hypot(im[order[m]], re[order[m]]) - w) < 1e-10 * w);
    BOOST_TEST(std::fabs(re[order[m]] + zeta * w) < 1e-10 * w);
  }
  // u = load_scale C_Q enters as M^-1: B's lower block is diag(1 / M_i).
  for (int m = 0; m < 4; ++m) BOOST_TEST(std::fabs(ss.B(4 + m, m) * o.wing.mass[m] - 1.0) < 1e-12);
}

BOOST_AUTO_TEST_CASE(wing_springs_and_modes_on_the_wall) {
  const auto c = coarseWing();
  const auto mesh = analysis::buildMesh(c);
  const auto& b = mesh.block;
  const int te = mesh.layout.te_lower_node, tip = 24 / 4, ni = b.ni(), nj = b.nj(), nk = b.nk();
  const auto springs = motion::SpringMesh::forWing(b, te, tip + 2, {});
  const auto& role = springs.roles();
  std::size_t prescribed = 0;
  for (auto r : role) prescribed += r == motion::NodeRole::Prescribed;
  BOOST_TEST(prescribed == static_cast<std::size_t>((ni - 2 * te) * (tip + 2)));
  for (int j = 1; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      BOOST_TEST((role[b.index(i, j, 0)] == motion::NodeRole::Fixed));       // the root plane stays flat
      BOOST_TEST((role[b.index(i, j, nk - 1)] == motion::NodeRole::Fixed));  // the far span plane
    }
  // The tip cut: upper nodes stand for by their lower mirror, like the wake cut.
  const int k = tip + 3, i = (ni - 1) / 2 + 3;
  BOOST_TEST(springs.representatives()[b.index(i, 0, k)] == b.index(ni - 1 - i, 0, k));
  BOOST_TEST((role[b.index(i, 0, k)] == motion::NodeRole::Free));

  // The problem: shapes at the wall nodes and faces, the first bending mode's tip deflection is
  // the table's (0.0376 m per unit q = 0.0673 root chords), and the root barely moves.
  analysis::withDiscretization(c, [&](const auto& disc) {
    constexpr int Dim = std::decay_t<decltype(disc.residual)>::Nv - 2;
    BOOST_REQUIRE(Dim == 3);
    const auto U = disc.residual.freeStreamState();
    const auto o = analysis::wingOptionsFromCase(c, {});
    const auto p = analysis::wingProblem<Dim>(disc.residual, disc.first_order, disc.mesh, U, o);
    BOOST_TEST(p.modeCount() == 4u);
    double tip_y = 0.0, root_y = 0.0;
    for (int ii = te; ii < ni - te; ++ii) {
      tip_y = std::max(tip_y, std::fabs(p.node_shapes[0][b.index(ii, 0, tip)][1]));
      root_y = std::max(root_y, std::fabs(p.node_shapes[0][b.index(ii, 0, 0)][1]));
    }
    BOOST_TEST(std::fabs(tip_y - 0.0376 / 0.5587) < 0.03 * tip_y);
    BOOST_TEST(root_y < 1e-3 * tip_y);
    BOOST_TEST(p.face_shapes.pointCount() == static_cast<std::size_t>((ni - 1 - 2 * te) * (tip + 1)));
    BOOST_TEST(std::fabs(p.force_reference_area - 0.5 * c.real("wing.semispan") * (1 + c.real("wing.taper"))) < 1e-12);
    return 0;
  });
}

BOOST_AUTO_TEST_CASE(coarse_wing_transient_and_restart) {
  // A few steps of STM and monolithic IMEX, then STM interrupted and continued from its
  // checkpoint: the history equals the uninterrupted run's, byte for byte.
  auto run = [&](std::vector<std::string> o, const std::string& dir, const std::string& restart = "") {
    const auto c = coarseWing(o);
    return analysis::withDiscretization(c, [&](const auto& disc) {
      analysis::RunControl control;
      control.restart_dir = restart;
      return analysis::runAeroelasticAnalysis(c, disc, dir, false, control).exit_code;
    });
  };
  const auto imex = tmp("imex");
  BOOST_REQUIRE(run({"aeroelastic.duration=0.9", "coupling.scheme=monolithic-imex"}, imex) == 0);
  const auto whole = tmp("whole"), part = tmp("part");
  BOOST_REQUIRE(run({"aeroelastic.duration=1.8", "aeroelastic.checkpoint_every=3"}, whole) == 0);
  BOOST_REQUIRE(run({"aeroelastic.duration=0.9", "aeroelastic.checkpoint_every=3"}, part) == 0);
  BOOST_REQUIRE(run({"aeroelastic.duration=1.8", "aeroelastic.checkpoint_every=3"}, part, part) == 0);
  std::ifstream a(whole + "/history.csv"), b(part + "/history.csv");
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  BOOST_TEST(!sa.empty());
  BOOST_TEST((sa == sb));
  // STM and IMEX agree on q1 after 3 steps to the time discretization's error.
  const auto h1 = io::readCsvColumns(whole + "/history.csv", {"q1"});
  const auto h2 = io::readCsvColumns(imex + "/history.csv", {"q1"});
  BOOST_REQUIRE(h2[0].size() == 4u);
  BOOST_TEST(h1[0][3] > 0.0);
  BOOST_TEST(std::fabs(h1[0][3] - h2[0][3]) < 0.02 * h1[0][3]);
  std::ifstream f(whole + "/summary.json");
  const auto s = nlohmann::json::parse(f);
  BOOST_TEST(std::fabs(s["speed_index"].get<double>() - 0.3700) < 1e-4);
  BOOST_TEST(s["wind_off_modes"].size() == 4u);
}

// The assembled Jacobian of the monolithic wing system (what `aeromol flutter` linearizes) against
// central differences of the implicit right-hand side, each column block (W, V, d, q, q') and each
// row block separately, at the steady state of the nested coarse wing: the C-H topology (tip cut,
// collapsed layers, far field beyond the tip) and the finite-element modes, which the extruded
// test in test_monolithic.cpp does not have. The far field's cells are excluded from the fluid
// block's check (see the bound below).
namespace {

template <int Dim> int checkWingJacobian(const io::Case& c, const analysis::FlowDiscretization<Dim>& disc) {
    BOOST_REQUIRE(Dim == 3);
    if constexpr (Dim == 3) {
      const auto steady = analysis::solveSteady<3>(disc.residual, disc.first_order, disc.mesh.metrics,
                                                   disc.residual.freeStreamState(), analysis::steadyOptionsFromCase(c));
      BOOST_REQUIRE(steady.converged);
      const auto so = analysis::sectionOptionsFromCase(c);
      auto wo = analysis::wingOptionsFromCase(c, so);
      auto problem = analysis::wingProblem<3>(disc.residual, disc.first_order, disc.mesh, steady.state, wo);
      coupling::MonolithicOptions mo;
      mo.split = coupling::MonolithicSplit::FullyImplicit;
      mo.force_reference_area = problem.force_reference_area;
      coupling::MonolithicAeroelasticSystem<3> sys(*problem.residual, *problem.first_order, problem.springs,
                                                   problem.node_shapes, problem.face_shapes, problem.structure,
                                                   problem.load_scale, mo);
      const std::size_t n = sys.size(), m = sys.modeCount();
      const auto y = sys.initialState(steady.state, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * m)));
      const time::CsrPattern& p = *sys.jacobianPattern();
      std::vector<double> J(p.nonzeros());
      sys.jacobianMatrix(0.0, y.data(), J.data());
      const std::size_t so_ = sys.structureOffset();
      const std::vector<std::pair<std::size_t, std::size_t>> blocks{
          {0, sys.volumeOffset()}, {sys.volumeOffset(), sys.meshOffset()}, {sys.meshOffset(), so_},
          {so_, so_ + m}, {so_ + m, n}};
      const char* names[] = {"W", "V", "d", "q", "q'"};
      std::mt19937 rng(5);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        std::vector<double> v(n, 0.0), Jv(n, 0.0), fp(n), fm(n), yp(n), ym(n);
        for (std::size_t i = blocks[b].first; i < blocks[b].second; ++i)
          v[i] = u(rng) * (i < sys.meshOffset() ? std::fabs(y[i]) : 1.0);
        if (b == 2)  // mesh displacements: a fraction of the node's scale, chords
          for (std::size_t i = blocks[b].first; i < blocks[b].second; ++i) v[i] *= 1e-3;
        for (std::size_t i = 0; i < n; ++i)
          for (auto k = p.row_start[i]; k < p.row_start[i + 1]; ++k) Jv[i] += J[k] * v[p.column[k]];
        std::vector<double> best(blocks.size(), 1e300);
        std::vector<std::size_t> where(blocks.size(), 0);
        for (double h : {1e-3, 1e-4, 1e-5}) {
          for (std::size_t i = 0; i < n; ++i) {
            yp[i] = y[i] + h * v[i];
            ym[i] = y[i] - h * v[i];
          }
          sys.implicitPart(0.0, yp.data(), fp.data());
          sys.implicitPart(0.0, ym.data(), fm.data());
          for (std::size_t r = 0; r < blocks.size(); ++r) {
            double err = 0.0, size = 0.0;
            std::size_t at = 0;
            for (std::size_t i = blocks[r].first; i < blocks[r].second; ++i) {
              const double d = (fp[i] - fm[i]) / (2 * h);
              // The fluid rows in the fluid and volume columns: only away from the far field (see below).
              if (r == 0 && b <= 1) {
                const auto q = disc.mesh.metrics.cellIjk(i / 5);
                const auto& nc = disc.mesh.metrics.cells;
                const int w = 3;
                if (q.i < w || q.i >= nc[0] - w || q.j >= nc[1] - w || q.k >= nc[2] - w) continue;
              }
              if (std::fabs(d - Jv[i]) > err) {
                err = std::fabs(d - Jv[i]);
                at = i;
              }
              size = std::max(size, std::fabs(d));
            }
            const double rel = size > 0 ? err / size : err;
            if (rel < best[r]) {
              best[r] = rel;
              where[r] = at;
            }
          }
        }
        for (std::size_t r = 0; r < blocks.size(); ++r) {
          std::string cell;
          if (where[r] < sys.volumeOffset()) {
            const auto ijk = disc.mesh.metrics.cellIjk(where[r] / 5);
            cell = fmt::format(" at cell ({}, {}, {}) of {} x {} x {}", ijk.i, ijk.j, ijk.k,
                               disc.mesh.metrics.cells[0], disc.mesh.metrics.cells[1], disc.mesh.metrics.cells[2]);
          }
          BOOST_TEST_MESSAGE("rows " << names[r] << ", columns " << names[b] << ": relative error " << best[r] << cell);
          BOOST_TEST_INFO("rows " << names[r] << ", columns " << names[b]);
          // Measured: 2.5e-4 for the fluid rows in the fluid and volume columns three layers away
          // from the far-field faces, at most 9.3e-6 for every other block. Within those layers the
          // difference reaches 5.8e-2: the characteristic far field switches between inflow and
          // outflow on the sign of the normal velocity, which is zero at the steady state on faces
          // along the stream (the spanwise far field, the C's lateral boundary), so the residual
          // is not differentiable there (a smoothed switch brings it to 7e-4; docs/linear-flutter.md).
          BOOST_TEST(best[r] < (r == 0 && b <= 1 ? 1e-3 : 3e-5));
        }
      }
    }
    return 0;
}

}  // namespace

BOOST_AUTO_TEST_CASE(assembled_wing_jacobian_against_differences) {
  const auto c = coarseWing();
  analysis::withDiscretization(c, [&](const auto& disc) { return checkWingJacobian(c, disc); });
}

BOOST_AUTO_TEST_CASE(assembled_wing_jacobian_with_the_curvature_corrected_wall) {
  // The corrected wall ghosts difference the normals of neighbouring wall faces in both surface
  // directions (chordwise and spanwise) and skip the tip's collapsed faces.
  const auto c = coarseWing({"scheme.wall_condition=curvature-corrected"});
  analysis::withDiscretization(c, [&](const auto& disc) { return checkWingJacobian(c, disc); });
}
