// Complex sparse LU (KLU, klu_zl_*): solves with the CSR matrix itself (not its transpose), several
// right-hand sides at once, and a singular matrix is an error naming the matrix.
#define BOOST_TEST_MODULE complex_klu
#include <boost/test/unit_test.hpp>

#include "time/ComplexKluSolver.hpp"

#include <Eigen/Dense>

#include <random>
#include <vector>

using namespace aeromol;
using C = std::complex<double>;

namespace {
// A random unsymmetric sparse matrix (about 4 entries per row plus a dominant diagonal), as CSR
// and dense.
std::pair<time::CsrPattern, std::vector<C>> randomMatrix(int n, Eigen::MatrixXcd& dense, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1);
  dense = Eigen::MatrixXcd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    dense(i, i) = C(4.0 + u(rng), u(rng));
    for (int k = 0; k < 4; ++k) dense(i, col(rng)) = C(u(rng), u(rng));
  }
  time::CsrPattern p;
  std::vector<C> v;
  p.row_start.push_back(0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      if (dense(i, j) != C(0.0)) {
        p.column.push_back(j);
        v.push_back(dense(i, j));
      }
    p.row_start.push_back(static_cast<std::int64_t>(p.column.size()));
  }
  return {p, v};
}
}  // namespace

BOOST_AUTO_TEST_CASE(solves_the_csr_matrix_not_its_transpose) {
  Eigen::MatrixXcd A;
  auto [p, v] = randomMatrix(60, A, 7);
  time::ComplexKluSolver lu(p, "test matrix");
  lu.factor(v);
  Eigen::MatrixXcd B = Eigen::MatrixXcd::Random(60, 3);
  Eigen::MatrixXcd X = B;
  lu.solve(X.data(), 3);
  BOOST_TEST((A * X - B).norm() / B.norm() < 1e-13);
  // The transpose would be a different answer: the test can fail.
  const Eigen::MatrixXcd Xt = A.transpose().partialPivLu().solve(B);
  BOOST_TEST((Xt - X).norm() / X.norm() > 1e-3);
  BOOST_TEST(lu.luNonzeros() >= static_cast<long>(p.nonzeros()) - 60);
  BOOST_TEST(lu.reciprocalConditionEstimate() > 0.0);
  // Refactoring new values on the same pattern.
  for (auto& x : v) x *= C(0.0, 2.0);
  lu.factor(v);
  X = B;
  lu.solve(X.data(), 3);
  BOOST_TEST((C(0.0, 2.0) * A * X - B).norm() / B.norm() < 1e-13);
}

BOOST_AUTO_TEST_CASE(singular_matrix_is_an_error_naming_it) {
  Eigen::MatrixXcd A;
  auto [p, v] = randomMatrix(20, A, 3);
  // Zero every entry of row 5.
  for (auto k = p.row_start[5]; k < p.row_start[6]; ++k) v[static_cast<std::size_t>(k)] = 0.0;
  time::ComplexKluSolver lu(p, "shifted flow block");
  try {
    lu.factor(v);
    BOOST_FAIL("a singular matrix was factored");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()).find("shifted flow block") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("singular") != std::string::npos);
  }
  BOOST_CHECK_THROW(lu.factor(std::vector<C>(3)), std::invalid_argument);
}
