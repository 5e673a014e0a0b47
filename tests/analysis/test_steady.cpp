// The steady solver's linear-solver options all reach the same discrete solution: Newton-Krylov
// with block ILU(0) or KLU preconditioning and finite-difference or complex-step products,
// direct KLU Newton and defect correction, on the coarse NACA 0012 C-mesh at M 0.8, alpha 1.25
// (a shock on each surface, so the limiter is active).
#define BOOST_TEST_MODULE steady
#include "analysis/Setup.hpp"
#include "analysis/SteadySolver.hpp"
#include "mesh/CMeshGenerator.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <memory>

using namespace aeromol;
using analysis::SteadyLinearSolver;
using analysis::SteadyPreconditioner;

namespace {

struct TransonicCase {
  mesh::StructuredBlock block;
  mesh::BlockMetrics geom;
  std::unique_ptr<flow::EulerResidual<2>> r2, r1;
  TransonicCase() {
    mesh::CMeshSpec s;
    s.ni = 81;
    s.nj = 25;
    s.airfoil_points = 57;  // as the case files' automatic choice, 2 (0.35 ni) + 1
    block = mesh::generateCMesh(mesh::Airfoil::byName("naca0012", analysis::airfoilDataDirectory()), s);
    geom = mesh::computeMetrics(block);
    const auto layout = flow::detectCMesh(block, "81x25");
    flow::FreeStream fs;
    fs.mach = 0.8;
    fs.alpha_deg = 1.25;
    flow::SpatialScheme scheme, first;
    first.reconstruction.order = 1;
    r2 = std::make_unique<flow::EulerResidual<2>>(geom, layout, fs, scheme);
    r1 = std::make_unique<flow::EulerResidual<2>>(geom, layout, fs, first);
  }
  analysis::SteadyResult solve(const analysis::SteadyOptions& o) const {
    return analysis::solveSteady<2>(*r2, *r1, geom, r2->freeStreamState(), o);
  }
};

const TransonicCase& transonic() {
  static const TransonicCase c;
  return c;
}

double maxRelativeDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(a[i] - b[i]) / (1.0 + std::fabs(b[i])));
  return m;
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_linear_solver_reaches_the_same_solution) {
  const auto& c = transonic();
  analysis::SteadyOptions base;  // defaults: Newton-Krylov, ILU(0), finite-difference products
  const auto ref = c.solve(base);
  BOOST_REQUIRE(ref.converged);
  BOOST_TEST(ref.drop_orders >= 10.0);
  struct Variant {
    const char* name;
    SteadyLinearSolver solver;
    SteadyPreconditioner pre;
    bool exact;
    int fill = 0;
    int levels = 1;
  };
  for (const Variant& v : {Variant{"ilu0, complex step", SteadyLinearSolver::NewtonKrylov,
                                   SteadyPreconditioner::BlockIlu0, true},
                           Variant{"ilu(1), finite difference", SteadyLinearSolver::NewtonKrylov,
                                   SteadyPreconditioner::BlockIlu0, false, 1},
                           Variant{"multigrid, 3 levels", SteadyLinearSolver::NewtonKrylov,
                                   SteadyPreconditioner::BlockIlu0, false, 0, 3},
                           Variant{"klu, finite difference", SteadyLinearSolver::NewtonKrylov,
                                   SteadyPreconditioner::Klu, false},
                           Variant{"klu, complex step", SteadyLinearSolver::NewtonKrylov, SteadyPreconditioner::Klu,
                                   true},
                           Variant{"klu-direct", SteadyLinearSolver::KluDirect, SteadyPreconditioner::Klu, true}}) {
    analysis::SteadyOptions o = base;
    o.linear_solver = v.solver;
    o.preconditioner = v.pre;
    o.exact_jacobian_products = v.exact;
    o.ilu_fill_level = v.fill;
    o.multigrid_levels = v.levels;
    const auto r = c.solve(o);
    BOOST_TEST_CONTEXT(v.name) {
      BOOST_TEST(r.converged);
      // A 10-order drop of the residual leaves the state ~1e-9 from the discrete solution.
      BOOST_TEST(maxRelativeDifference(r.state, ref.state) < 1e-7);
    }
  }
}

BOOST_AUTO_TEST_CASE(defect_correction_converges_linearly_to_the_same_solution) {
  const auto& c = transonic();
  analysis::SteadyOptions o;
  o.linear_solver = SteadyLinearSolver::DefectCorrection;
  o.residual_drop = 6.0;
  o.max_iterations = 400;
  const auto r = c.solve(o);
  BOOST_REQUIRE(r.converged);
  analysis::SteadyOptions n;
  n.residual_drop = 6.0;
  const auto ref = c.solve(n);
  BOOST_REQUIRE(ref.converged);
  BOOST_TEST(maxRelativeDifference(r.state, ref.state) < 1e-4);
  // First-order Jacobian only: many more iterations than Newton-Krylov.
  BOOST_TEST(r.history.size() > 2 * ref.history.size());
}

BOOST_AUTO_TEST_CASE(ilu0_preconditioner_stores_only_the_matrix_pattern) {
  // The cost that grows with the mesh: ILU(0) keeps the first-order pattern (5 blocks per row in
  // 2-D), where KLU's factors fill in.
  const auto& c = transonic();
  analysis::SteadyOptions o;
  o.residual_drop = 2.0;
  const auto ilu = c.solve(o);
  o.preconditioner = SteadyPreconditioner::Klu;
  const auto klu = c.solve(o);
  BOOST_REQUIRE(ilu.converged);
  BOOST_REQUIRE(klu.converged);
  const long ncell = static_cast<long>(c.geom.cellCount());
  BOOST_TEST(ilu.stats.lu_nonzeros <= 5 * 16 * ncell);
  BOOST_TEST(klu.stats.lu_nonzeros > 2 * ilu.stats.lu_nonzeros);
}

BOOST_AUTO_TEST_CASE(fill_in_the_ilu_preconditioner_saves_krylov_iterations) {
  // ILU(1) keeps the two diagonals of level-1 fill of the 5-point stencil (7 blocks per row), a
  // closer factorization of the same first-order system: fewer GMRES iterations to the same state.
  const auto& c = transonic();
  analysis::SteadyOptions o;
  const auto ilu0 = c.solve(o);
  o.ilu_fill_level = 1;
  const auto ilu1 = c.solve(o);
  BOOST_REQUIRE(ilu0.converged);
  BOOST_REQUIRE(ilu1.converged);
  const long ncell = static_cast<long>(c.geom.cellCount());
  BOOST_TEST(ilu1.stats.lu_nonzeros > ilu0.stats.lu_nonzeros);
  BOOST_TEST(ilu1.stats.lu_nonzeros <= 7 * 16 * ncell);
  BOOST_TEST(ilu1.stats.linear_iterations < ilu0.stats.linear_iterations);
}

BOOST_AUTO_TEST_CASE(multigrid_around_ilu0_saves_krylov_iterations) {
  // The agglomeration V-cycle corrects the smooth error that ILU(0) leaves: the same state in
  // fewer GMRES iterations (on 159x49 at M 0.8: 239 against 573, docs/performance.md).
  const auto& c = transonic();
  analysis::SteadyOptions o;
  const auto ilu0 = c.solve(o);
  o.multigrid_levels = 2;
  const auto two = c.solve(o);
  BOOST_REQUIRE(ilu0.converged);
  BOOST_REQUIRE(two.converged);
  BOOST_TEST_MESSAGE("GMRES: ILU(0) " << ilu0.stats.linear_iterations << ", two-level " << two.stats.linear_iterations);
  BOOST_TEST(2 * two.stats.linear_iterations < 3 * ilu0.stats.linear_iterations);
  BOOST_TEST(maxRelativeDifference(two.state, ilu0.state) < 1e-7);
}
