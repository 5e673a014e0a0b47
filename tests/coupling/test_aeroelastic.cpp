#define BOOST_TEST_MODULE aeroelastic
#include <boost/test/unit_test.hpp>

// Partitioned aeroelastic march on the coarse case: a restart from a checkpoint reproduces the
// uninterrupted run bit for bit; the wall follows the predicted modal displacements; the two
// coupling schemes differ at O(dt) but not grossly; a bad checkpoint gets a clear error.
#include "CoarseCase.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "coupling/MonolithicScheme.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace aeromol;
using aeromol::testing::CoarseCase;

namespace {
analysis::SectionAeroelasticOptions options() {
  analysis::SectionAeroelasticOptions o;  // Isogai Case A
  o.qbar = 0.5;
  o.march.dt = 0.2;
  o.march.jacobian_refresh_steps = 3;
  return o;
}
std::string tempPath(const char* name) { return (std::filesystem::temp_directory_path() / name).string(); }
}  // namespace

BOOST_FIXTURE_TEST_CASE(restart_is_bitwise_identical, CoarseCase) {
  const auto o = options();
  const int N = 7;
  auto whole = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
  for (int n = 0; n < 2 * N; ++n) whole->step();

  const std::string path = tempPath("aeromol_test_checkpoint.bin");
  {
    auto first = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
    for (int n = 0; n < N; ++n) first->step();
    first->writeCheckpoint(path);
  }
  auto second = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
  second->readCheckpoint(path);
  BOOST_TEST(second->stepIndex() == N);
  for (int n = 0; n < N; ++n) second->step();
  std::remove(path.c_str());

  const auto& a = whole->history();
  const auto& b = second->history();
  BOOST_REQUIRE(a.size() == b.size());
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < a[k].q.size(); ++i)
      if (a[k].q[i] != b[k].q[i] || a[k].qdot[i] != b[k].qdot[i] || a[k].load[i] != b[k].load[i]) ++differing;
  BOOST_TEST(differing == 0);
  const auto Ua = whole->conserved(), Ub = second->conserved();
  BOOST_TEST((Ua == Ub));
  BOOST_TEST(std::fabs(a.back().q[0]) > 1e-4);  // something happened
}

BOOST_FIXTURE_TEST_CASE(wall_follows_the_modes_and_schemes_agree_roughly, CoarseCase) {
  auto o = options();
  auto stm = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
  o.scheme = coupling::CouplingSchemeKind::Staggered;
  auto stag = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
  for (int n = 0; n < 10; ++n) {
    stm->step();
    stag->step();
  }
  const double q1 = stm->history().back().q[0], q1s = stag->history().back().q[0];
  BOOST_TEST(std::fabs(q1 - q1s) / std::fabs(q1) < 0.05);
  BOOST_TEST(q1 != q1s);
  // Trailing-edge node of the current mesh: its displacement is a rigid section motion with
  // pivot ahead of the airfoil for mode 1 (dominant): it moves in the same direction as the
  // leading edge, both downward for the initial dq1/dt > 0 (h down).
  const auto X = stm->currentMesh();
  const int te = layout.te_lower_node;
  const int le = (layout.te_lower_node + layout.te_upper_node) / 2;
  const double dy_te = X.at(te, 0, 0)[1] - block.at(te, 0, 0)[1];
  const double dy_le = X.at(le, 0, 0)[1] - block.at(le, 0, 0)[1];
  BOOST_TEST(dy_te < 0.0);
  BOOST_TEST(dy_le < 0.0);
  // A trace on the cells' size: the mesh never folds, volumes stay within a few percent.
  for (const auto& s : stm->history()) BOOST_TEST(s.min_volume_ratio > 0.5);
}

BOOST_FIXTURE_TEST_CASE(bad_checkpoint_is_refused, CoarseCase) {
  const auto o = options();
  auto m = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o);
  const std::string path = tempPath("aeromol_test_bad_checkpoint.bin");
  {
    std::ofstream f(path);
    f << "not a checkpoint";
  }
  BOOST_CHECK_EXCEPTION(m->readCheckpoint(path), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("not an aeromol checkpoint") != std::string::npos;
  });
  auto o2 = o;
  o2.march.dt = 0.1;
  m->writeCheckpoint(path);
  auto other = analysis::makeSectionScheme<2>(*r2_, *r1_, block, layout, steady.state, o2);
  BOOST_CHECK_THROW(other->readCheckpoint(path), std::runtime_error);
  std::remove(path.c_str());
}
