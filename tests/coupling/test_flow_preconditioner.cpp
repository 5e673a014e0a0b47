#define BOOST_TEST_MODULE flow_preconditioner
#include <boost/test/unit_test.hpp>

// The stage preconditioner's block ILU(k) against the exact (KLU) solve of the same first-order
// system, on a small C-H wing: fill must bring the solve closer to the exact one, level by level.
// With fill the cells are eliminated in another order (j fastest), so a wrong permutation of the
// pattern, the values or the right-hand side would show as an error of order one.
#include "coupling/AleFlowSystem.hpp"
#include "SmallWing.hpp"

#include <cmath>
#include <random>

using namespace aeromol;

namespace {

double norm(const std::vector<double>& a, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += a[i] * a[i];
  return std::sqrt(s);
}

// z = P^-1 r for one random r, P the preconditioner of a stage with gamma = 0.3 (the wing's Δt).
std::vector<double> stageSolve(const testing::StillSmallWing& wing, coupling::FlowPreconditionerOptions o) {
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  coupling::AleFlowSystem<3> sys(wing.second_order, wing.first_order, wing.still, o);
  const auto y = sys.initialState(0.0, wing.state);
  std::vector<double> r(y.size()), z(y.size());
  std::mt19937 g(17);
  for (double& x : r) x = u(g);
  BOOST_REQUIRE(sys.preconditionerSetup(0.0, y.data(), 0.3, false));
  sys.preconditionerSolve(r.data(), z.data());
  return z;
}

}  // namespace

BOOST_AUTO_TEST_CASE(fill_brings_the_ilu_solve_towards_the_exact_one) {
  const testing::StillSmallWing wing(testing::smallWingSpec(41, 25, 9, 8, 4, 15.0, 0.3, 0.02), 5);

  auto solve = [&](coupling::FlowPreconditionerOptions o) { return stageSolve(wing, o); };
  const auto exact = solve(coupling::PreconditionerKind::Klu);
  const std::size_t nw = wing.first_order.cellCount() * 5;
  double previous = 1e300;
  for (int k = 0; k <= 3; ++k) {
    auto z = solve({coupling::PreconditionerKind::BlockIlu0, k});
    for (std::size_t i = nw; i < z.size(); ++i) BOOST_TEST(z[i] == exact[i]);  // z_V = r_V, exactly
    for (std::size_t i = 0; i < nw; ++i) z[i] -= exact[i];
    const double error = norm(z, nw) / norm(exact, nw);
    BOOST_TEST_MESSAGE("ILU(" << k << "): |z - z_exact| / |z_exact| = " << error);
    BOOST_TEST(error < 0.5);
    BOOST_TEST(error < previous);
    previous = error;
  }
}

BOOST_AUTO_TEST_CASE(multigrid_cycle_is_closer_to_the_exact_solve_than_ilu0) {
  // The same stage system as above; the V-cycle (ILU(0) smoothing before and after a coarse
  // correction over 2 x 2 x 2 aggregates) must land nearer the exact solve than ILU(0) alone, keep
  // z_V = r_V, and refuse the combinations it does not support.
  const testing::StillSmallWing wing(testing::smallWingSpec(41, 25, 9, 8, 4, 15.0, 0.3, 0.02), 5);
  auto solve = [&](coupling::FlowPreconditionerOptions o) { return stageSolve(wing, o); };
  const auto exact = solve(coupling::PreconditionerKind::Klu);
  const std::size_t nw = wing.first_order.cellCount() * 5;
  auto error = [&](std::vector<double> z) {
    for (std::size_t i = nw; i < z.size(); ++i) BOOST_TEST(z[i] == exact[i]);
    for (std::size_t i = 0; i < nw; ++i) z[i] -= exact[i];
    return norm(z, nw) / norm(exact, nw);
  };
  const double ilu0 = error(solve({coupling::PreconditionerKind::BlockIlu0, 0}));
  coupling::FlowPreconditionerOptions mg{coupling::PreconditionerKind::BlockIlu0, 0};
  mg.multigrid_levels = 3;
  const double cycle = error(solve(mg));
  BOOST_TEST_MESSAGE("ILU(0) " << ilu0 << ", 3-level V-cycle " << cycle);
  BOOST_TEST(cycle < 0.5 * ilu0);
  coupling::FlowPreconditionerOptions bad{coupling::PreconditionerKind::BlockIlu0, 1};
  bad.multigrid_levels = 2;
  BOOST_CHECK_THROW(coupling::AleFlowSystem<3>(wing.second_order, wing.first_order, wing.still, bad),
                    std::invalid_argument);
}
