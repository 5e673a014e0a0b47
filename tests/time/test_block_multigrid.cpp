// Agglomeration multigrid: one level is block ILU(0); the coarse operator is the Galerkin sum of
// the fine blocks; the V-cycle is linear in r; and as a stationary iteration on a 2-D diffusion
// problem its convergence rate is nearly independent of the mesh where ILU(0)'s degrades.
#define BOOST_TEST_MODULE block_multigrid
#include <boost/test/unit_test.hpp>

#include "coupling/FlowPreconditioner.hpp"
#include "time/BlockIlu.hpp"
#include "time/BlockMultigrid.hpp"

#include <cmath>
#include <random>
#include <vector>

using namespace aeromol;

namespace {
constexpr int B = 4;

// A = shift I + 5-point Laplacian on n x n cells (Dirichlet), one scalar equation per cell
// coupled into a B x B block by a small dense random perturbation (so the blocks are not
// diagonal and the block structure matters).
std::unique_ptr<time::SparseMatrix> diffusion(int n, double shift, const time::Context& ctx) {
  std::vector<std::vector<std::size_t>> pattern(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      auto& row = pattern[static_cast<std::size_t>(i + n * j)];
      if (j > 0) row.push_back(static_cast<std::size_t>(i + n * (j - 1)));
      if (i > 0) row.push_back(static_cast<std::size_t>(i - 1 + n * j));
      row.push_back(static_cast<std::size_t>(i + n * j));
      if (i + 1 < n) row.push_back(static_cast<std::size_t>(i + 1 + n * j));
      if (j + 1 < n) row.push_back(static_cast<std::size_t>(i + n * (j + 1)));
    }
  std::size_t nnz = 0;
  for (const auto& r : pattern) nnz += r.size() * B * B;
  const std::size_t rows = pattern.size() * B;
  auto A = std::make_unique<time::SparseMatrix>(rows, rows, nnz, ctx);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  sunindextype k = 0;
  for (std::size_t c = 0; c < pattern.size(); ++c)
    for (int a = 0; a < B; ++a) {
      A->rowPointers()[c * B + a] = k;
      for (std::size_t d : pattern[c])
        for (int b = 0; b < B; ++b) {
          A->columnIndices()[k] = static_cast<sunindextype>(d * B + b);
          const double scalar = c == d ? 4.0 + shift : -1.0;
          A->values()[k] = (a == b ? scalar : 0.0) + (c == d ? u(rng) : 0.0);
          ++k;
        }
    }
  A->rowPointers()[rows] = k;
  return A;
}

// Iterations of x += M^{-1} (b - A x) to cut the error by 1e-6.
template <class Apply> int stationaryIterations(const time::SparseMatrix& A, const Apply& apply) {
  const std::size_t n = static_cast<std::size_t>(A.rows());
  std::vector<double> x(n, 0.0), b(n), r(n), z(n), exact(n);
  for (std::size_t i = 0; i < n; ++i) exact[i] = std::sin(0.37 * static_cast<double>(i)) + 1.0;
  A.multiply(exact.data(), b.data());
  auto error = [&]() {
    double e = 0.0;
    for (std::size_t i = 0; i < n; ++i) e = std::max(e, std::fabs(x[i] - exact[i]));
    return e;
  };
  const double e0 = error();
  for (int it = 1; it <= 2000; ++it) {
    A.multiply(x.data(), r.data());
    for (std::size_t i = 0; i < n; ++i) r[i] = b[i] - r[i];
    apply(r.data(), z.data());
    for (std::size_t i = 0; i < n; ++i) x[i] += z[i];
    if (error() < 1e-6 * e0) return it;
  }
  return 2001;
}
}  // namespace

BOOST_AUTO_TEST_CASE(one_level_is_block_ilu0) {
  time::Context ctx;
  auto A = diffusion(12, 0.1, ctx);
  time::BlockMultigrid<B> mg(*A, {}, {1, 1, 1});  // one level: coarse_sweeps ILU iterations
  mg.factorize(*A);
  time::BlockIlu<B> ilu(*A, 144);
  ilu.factorize(*A);
  const std::size_t n = 144 * B;
  std::vector<double> r(n), z1(n), z2(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = std::cos(0.3 * static_cast<double>(i));
  mg.solve(r.data(), z1.data());
  ilu.solve(r.data(), z2.data());
  for (std::size_t i = 0; i < n; ++i) BOOST_TEST(z1[i] == z2[i]);
}

BOOST_AUTO_TEST_CASE(structured_aggregates_lump_two_cells_per_direction) {
  const auto maps = coupling::structuredAggregates({5, 4, 1}, 4);
  BOOST_TEST_REQUIRE(maps.size() == 2u);  // 5x4 -> 2x2 -> 1x1, where the sequence stops
  BOOST_TEST(maps[0].size() == 20u);
  BOOST_TEST(maps[1].size() == 4u);
  // The odd last column (i = 4) joins the aggregate of i = 2, 3.
  BOOST_TEST(maps[0][0] == 0u);
  BOOST_TEST(maps[0][1] == 0u);
  BOOST_TEST(maps[0][4] == 1u);
  BOOST_TEST(maps[0][5 + 4] == 1u);
  BOOST_TEST(maps[0][10] == 2u);
  const auto maps3 = coupling::structuredAggregates({4, 4, 4}, 2);
  BOOST_TEST_REQUIRE(maps3.size() == 1u);
  BOOST_TEST(maps3[0][1 + 4 * (1 + 4 * 1)] == 0u);
  BOOST_TEST(maps3[0][2 + 4 * (0 + 4 * 2)] == 1u + 2u * 2u * 1u);
}

BOOST_AUTO_TEST_CASE(cycle_is_linear_in_the_right_hand_side) {
  time::Context ctx;
  auto A = diffusion(16, 0.1, ctx);
  time::BlockMultigrid<B> mg(*A, coupling::structuredAggregates({16, 16, 1}, 4), {});
  mg.factorize(*A);
  BOOST_TEST(mg.levels() == 4);
  BOOST_TEST(mg.cells(3) == 4u);
  const std::size_t n = 256 * B;
  std::vector<double> r1(n), r2(n), r3(n), z1(n), z2(n), z3(n);
  for (std::size_t i = 0; i < n; ++i) {
    r1[i] = std::cos(0.3 * static_cast<double>(i));
    r2[i] = std::sin(1.7 * static_cast<double>(i));
    r3[i] = 2.0 * r1[i] - 3.0 * r2[i];
  }
  mg.solve(r1.data(), z1.data());
  mg.solve(r2.data(), z2.data());
  mg.solve(r3.data(), z3.data());
  for (std::size_t i = 0; i < n; ++i) BOOST_TEST(z3[i] == 2.0 * z1[i] - 3.0 * z2[i], boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(coarse_operator_is_the_galerkin_sum) {
  // On two levels with an exact coarse solve (one aggregate of 2 x 2 cells per coarse cell, the
  // coarse problem 1 x 1 after a second lumping), a residual that is constant on each aggregate and
  // lies in the range of A P is removed exactly by the coarse correction: check it through
  // R (b - A P x_c) = 0 for b = A P x_c, with no smoothing able to do it alone.
  time::Context ctx;
  auto A = diffusion(2, 0.0, ctx);  // 4 cells, one aggregate: the coarse matrix is the sum of all 16 blocks
  time::BlockMultigrid<B> mg(*A, coupling::structuredAggregates({2, 2, 1}, 2), {0, 1, 1});
  mg.factorize(*A);
  BOOST_TEST_REQUIRE(mg.levels() == 2);
  // b = A P x_c with x_c = e_a: the cycle must reproduce x = P x_c before the post-smoothing,
  // and the post-smoothing of an exact x leaves it unchanged.
  const std::size_t n = 4 * B;
  for (int a = 0; a < B; ++a) {
    std::vector<double> x(n, 0.0), b(n), z(n);
    for (int c = 0; c < 4; ++c) x[static_cast<std::size_t>(c * B + a)] = 1.0;
    A->multiply(x.data(), b.data());
    mg.solve(b.data(), z.data());
    // The coarsest level runs 2 ILU(0) sweeps of a single block: exact.
    for (std::size_t i = 0; i < n; ++i) BOOST_TEST(z[i] == x[i], boost::test_tools::tolerance(1e-12));
  }
}

BOOST_AUTO_TEST_CASE(convergence_rate_stays_flat_as_the_mesh_is_refined) {
  time::Context ctx;
  std::vector<int> ilu_its, mg_its;
  for (int n : {16, 32, 64}) {
    auto A = diffusion(n, 0.01, ctx);
    time::BlockIlu<B> ilu(*A, static_cast<std::size_t>(n) * n);
    ilu.factorize(*A);
    ilu_its.push_back(stationaryIterations(*A, [&](const double* r, double* z) { ilu.solve(r, z); }));
    time::BlockMultigrid<B> mg(*A, coupling::structuredAggregates({n, n, 1}, 8), {1, 1, 2});
    mg.factorize(*A);
    mg_its.push_back(stationaryIterations(*A, [&](const double* r, double* z) { mg.solve(r, z); }));
    BOOST_TEST_MESSAGE("n " << n << ": ILU(0) " << ilu_its.back() << " iterations, V-cycle " << mg_its.back());
  }
  // ILU(0) needs about twice the iterations per refinement (measured 113, 305, 603); the V-cycle
  // with piecewise-constant prolongation a slowly growing count (17, 25, 27).
  BOOST_TEST(ilu_its[2] > 4 * ilu_its[0]);
  BOOST_TEST(mg_its[2] < 3 * mg_its[0]);
  BOOST_TEST(mg_its[2] * 5 < ilu_its[2]);
}
