// Block ILU(0): exact LU where the pattern has no fill (block tridiagonal), a good approximation
// otherwise, and clear errors for malformed patterns.
#define BOOST_TEST_MODULE block_ilu
#include <boost/test/unit_test.hpp>

#include "time/BlockIlu.hpp"

#include <cmath>
#include <random>
#include <vector>

using namespace aeromol;

namespace {
constexpr int B = 4;

// CSR matrix of dense BxB blocks at the given block positions (row -> sorted block columns),
// random entries, diagonal blocks made dominant.
std::unique_ptr<time::SparseMatrix> blockMatrix(const std::vector<std::vector<std::size_t>>& pattern,
                                                const time::Context& ctx, unsigned seed) {
  std::size_t nnz = 0;
  for (const auto& r : pattern) nnz += r.size() * B * B;
  const std::size_t n = pattern.size() * B;
  auto A = std::make_unique<time::SparseMatrix>(n, n, nnz, ctx);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sunindextype k = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i)
    for (int a = 0; a < B; ++a) {
      A->rowPointers()[i * B + a] = k;
      for (std::size_t j : pattern[i])
        for (int b = 0; b < B; ++b) {
          A->columnIndices()[k] = static_cast<sunindextype>(j * B + b);
          A->values()[k] = u(rng) + (i == j && a == b ? 12.0 : 0.0);
          ++k;
        }
    }
  A->rowPointers()[n] = k;
  return A;
}

double solveError(const time::SparseMatrix& A, const time::BlockIlu0<B>& ilu, std::size_t n) {
  std::vector<double> x(n), b(n), z(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(1.0 + i);
  A.multiply(x.data(), b.data());
  ilu.solve(b.data(), z.data());
  double e = 0.0;
  for (std::size_t i = 0; i < n; ++i) e = std::max(e, std::fabs(z[i] - x[i]));
  return e;
}
}  // namespace

BOOST_AUTO_TEST_CASE(block_tridiagonal_factor_is_exact) {
  time::Context ctx;
  const std::size_t nb = 40;
  std::vector<std::vector<std::size_t>> pattern(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    if (i > 0) pattern[i].push_back(i - 1);
    pattern[i].push_back(i);
    if (i + 1 < nb) pattern[i].push_back(i + 1);
  }
  auto A = blockMatrix(pattern, ctx, 1);
  time::BlockIlu0<B> ilu(*A, nb);
  ilu.factorize(*A);
  BOOST_TEST(solveError(*A, ilu, nb * B) < 1e-12);
  // In place (z aliases r) gives the same.
  std::vector<double> x(nb * B, 1.0), r(nb * B);
  A->multiply(x.data(), r.data());
  ilu.solve(r.data(), r.data());
  for (double v : r) BOOST_TEST(std::fabs(v - 1.0) < 1e-12);
}

BOOST_AUTO_TEST_CASE(five_point_pattern_is_approximate_but_close) {
  // 2-D 5-point block pattern (fill is dropped): the ILU(0) solve is not exact, but for a
  // diagonally dominant matrix it reduces the error of the zero guess by a large factor.
  time::Context ctx;
  const std::size_t ni = 12, nj = 9, nb = ni * nj;
  std::vector<std::vector<std::size_t>> pattern(nb);
  for (std::size_t j = 0; j < nj; ++j)
    for (std::size_t i = 0; i < ni; ++i) {
      auto& p = pattern[j * ni + i];
      if (j > 0) p.push_back((j - 1) * ni + i);
      if (i > 0) p.push_back(j * ni + i - 1);
      p.push_back(j * ni + i);
      if (i + 1 < ni) p.push_back(j * ni + i + 1);
      if (j + 1 < nj) p.push_back((j + 1) * ni + i);
    }
  auto A = blockMatrix(pattern, ctx, 2);
  time::BlockIlu0<B> ilu(*A, nb);
  ilu.factorize(*A);
  const double e = solveError(*A, ilu, nb * B);
  BOOST_TEST(e > 1e-10);  // not exact: fill was dropped
  BOOST_TEST(e < 0.05);   // |x| ~ 1
}

BOOST_AUTO_TEST_CASE(malformed_patterns_are_rejected) {
  time::Context ctx;
  // Missing diagonal block.
  auto A = blockMatrix({{1}, {0, 1}}, ctx, 3);
  BOOST_CHECK_THROW(time::BlockIlu0<B>(*A, 2), std::invalid_argument);
  // A row that is not made of whole blocks.
  auto C = blockMatrix({{0}, {1}}, ctx, 4);
  C->rowPointers()[1] -= 1;  // row 0 loses its last entry... and row 1 gains it
  BOOST_CHECK_THROW(time::BlockIlu0<B>(*C, 2), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(singular_pivot_names_the_block_row) {
  time::Context ctx;
  auto A = blockMatrix({{0}, {1}}, ctx, 5);
  for (int k = B * B; k < 2 * B * B; ++k) A->values()[k] = 0.0;  // block row 1 all zero
  time::BlockIlu0<B> ilu(*A, 2);
  try {
    ilu.factorize(*A);
    BOOST_FAIL("expected an exception");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()).find("block row 1") != std::string::npos);
  }
}
