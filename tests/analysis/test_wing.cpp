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
#include "analysis/WingAeroelastic.hpp"
#include "io/Case.hpp"
#include "io/Output.hpp"
#include "motion/SpringMesh.hpp"

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
