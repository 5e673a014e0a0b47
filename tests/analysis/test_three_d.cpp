#define BOOST_TEST_MODULE three_d
#include <boost/test/unit_test.hpp>

// The analysis layer at Dim = 3, end to end through the library: a 2-D case extruded to a 3-D
// block with symmetry planes at both ends (mesh.span_planes) is a spanwise-uniform flow, so the
// steady forces and the aeroelastic transients of every scheme kind must equal the 2-D ones to
// the solver tolerances; a 3-D restart from a checkpoint reproduces the uninterrupted run.
#include "analysis/AeroelasticAnalysis.hpp"
#include "analysis/CaseKeys.hpp"
#include "analysis/Discretization.hpp"
#include "analysis/SteadyAnalysis.hpp"
#include "io/Case.hpp"
#include "io/Output.hpp"

#include <nlohmann/json.hpp>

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

std::vector<std::string> coarse(std::vector<std::string> extra, int planes) {
  std::vector<std::string> o{"mesh.ni=41", "mesh.nj=13"};
  if (planes > 1) {
    o.push_back("mesh.span_planes=" + std::to_string(planes));
    o.push_back("mesh.span=0.5");
  }
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

// Runs the case's analysis at the mesh's dimension into dir; returns the exit code.
int run(const std::string& model, const std::vector<std::string>& overrides, const std::string& dir, int expected_dim,
        const std::string& restart = "") {
  const auto c = aeromol::analysis::readCase(source() + "/models/" + model, overrides);
  return analysis::withDiscretization(c, [&](const auto& disc) {
    constexpr int Dim = std::decay_t<decltype(disc.residual)>::Nv - 2;
    BOOST_TEST(Dim == expected_dim);
    if (c.text("analysis.type") == "steady") return analysis::runSteadyAnalysis(c, disc, dir, false).exit_code;
    analysis::RunControl control;
    control.restart_dir = restart;
    return analysis::runAeroelasticAnalysis(c, disc, dir, false, control).exit_code;
  });
}

nlohmann::json summary(const std::string& dir) {
  std::ifstream f(dir + "/summary.json");
  return nlohmann::json::parse(f);
}

std::string tmp(const std::string& name) {
  const auto p = fs::temp_directory_path() / ("aeromol_three_d_" + name);
  fs::remove_all(p);
  return p.string();
}

}  // namespace

BOOST_AUTO_TEST_CASE(steady_extruded_equals_2d) {
  const std::vector<std::string> flow{"flow.mach=0.5", "flow.alpha_deg=1.25"};
  const auto d2 = tmp("steady2"), d3 = tmp("steady3");
  BOOST_REQUIRE(run("naca0012_steady.toml", coarse(flow, 1), d2, 2) == 0);
  BOOST_REQUIRE(run("naca0012_steady.toml", coarse(flow, 3), d3, 3) == 0);
  const auto a = summary(d2), b = summary(d3);
  BOOST_TEST(b["mesh"]["nk"].get<int>() == 3);
  BOOST_TEST(std::abs(a["cl"].get<double>()) > 0.1);
  // Both converged 10 orders: the coefficients (per unit span) agree far below their size.
  for (const char* k : {"cl", "cd", "cm"})
    BOOST_TEST(std::abs(a[k].get<double>() - b[k].get<double>()) < 1e-8, k << ": " << a[k] << " vs " << b[k]);
}

BOOST_AUTO_TEST_CASE(aeroelastic_extruded_equals_2d_for_each_scheme_kind) {
  // The wall moves identically on every plane, but the 3-D spring network has face diagonals
  // across the planes, so the interior mesh (static-mode equilibrium) differs from the 2-D one at
  // second order: the loads drift apart by ~1e-7 per step even at time.rtol 1e-8.
  for (const std::string scheme : {"stm", "subiterated", "monolithic-imex"}) {
    const std::vector<std::string> o{"aeroelastic.duration=1.0", "coupling.scheme=" + scheme,
                                     "aeroelastic.mesh_motion=static-modes"};
    const auto d2 = tmp("ae2_" + scheme), d3 = tmp("ae3_" + scheme);
    BOOST_REQUIRE(run("isogai_case_a.toml", coarse(o, 1), d2, 2) == 0);
    BOOST_REQUIRE(run("isogai_case_a.toml", coarse(o, 3), d3, 3) == 0);
    const auto h2 = io::readCsvColumns(d2 + "/history.csv", {"q1", "q2", "CQ1"});
    const auto h3 = io::readCsvColumns(d3 + "/history.csv", {"q1", "q2", "CQ1"});
    BOOST_REQUIRE(h2[0].size() == 11);
    BOOST_REQUIRE(h3[0].size() == 11);
    double scale = 0.0, worst = 0.0, worst_load = 0.0, load_scale = 0.0;
    for (std::size_t k = 0; k < h2[0].size(); ++k) {
      scale = std::max(scale, std::abs(h2[0][k]));
      load_scale = std::max(load_scale, std::abs(h2[2][k]));
      for (int i = 0; i < 2; ++i) worst = std::max(worst, std::abs(h2[i][k] - h3[i][k]));
      worst_load = std::max(worst_load, std::abs(h2[2][k] - h3[2][k]));
    }
    // Measured (default tolerances): |dq| 1.6e-6 and |dC_Q1| 2.4e-4 of the largest values, mostly
    // from the first step's Newton tolerance. With C_Q not per unit span (a defect this test
    // found) q1 differed by 1 % and C_Q1 by 50 %.
    BOOST_TEST_MESSAGE(scheme << ": |dq| / max|q1| = " << worst / scale
                              << ", |dC_Q1| / max|C_Q1| = " << worst_load / load_scale);
    BOOST_TEST(scale > 1e-3);
    BOOST_TEST(worst < 1e-5 * scale, scheme << ": q differs by " << worst << " (largest q1 " << scale << ")");
    BOOST_TEST(worst_load < 1e-3 * load_scale, scheme << ": C_Q1 differs by " << worst_load);
  }
}

BOOST_AUTO_TEST_CASE(restart_3d_is_bitwise) {
  const std::vector<std::string> o{"aeroelastic.checkpoint_every=3", "coupling.scheme=monolithic-imex"};
  auto with = [&](const char* duration) {
    auto v = coarse(o, 3);
    v.push_back(std::string("aeroelastic.duration=") + duration);
    return v;
  };
  const auto whole = tmp("whole"), part = tmp("part");
  BOOST_REQUIRE(run("isogai_case_a.toml", with("0.6"), whole, 3) == 0);
  BOOST_REQUIRE(run("isogai_case_a.toml", with("0.3"), part, 3) == 0);
  BOOST_REQUIRE(run("isogai_case_a.toml", with("0.6"), part, 3, part) == 0);
  std::ifstream a(whole + "/history.csv"), b(part + "/history.csv");
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  BOOST_TEST(!sa.empty());
  BOOST_TEST((sa == sb));
}
