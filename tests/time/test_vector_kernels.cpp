// The vector kernels that replace SUNDIALS' serial reductions: accurate, installed on every
// time::Vector (and its clones), and bitwise independent of the number of threads.
#define BOOST_TEST_MODULE vector_kernels
#include "time/Sundials.hpp"
#include "time/Threads.hpp"
#include "time/VectorKernels.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace aeromol;

namespace {
std::vector<double> randomVector(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (auto& x : v) x = u(gen);
  return v;
}
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

BOOST_AUTO_TEST_CASE(dot_product_matches_an_extended_precision_sum) {
  for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 4095u, 4096u, 4097u, 50000u}) {
    const auto x = randomVector(n, 1), y = randomVector(n, 2);
    long double ref = 0.0L, mag = 0.0L;
    for (std::size_t i = 0; i < n; ++i) {
      ref += static_cast<long double>(x[i]) * y[i];
      mag += std::fabs(static_cast<long double>(x[i]) * y[i]);
    }
    const double d = time::dotProduct(x.data(), y.data(), n);
    BOOST_TEST(std::fabs(d - static_cast<double>(ref)) <= 1e-15 * static_cast<double>(mag) + 1e-300,
               "n = " << n << ": " << d << " vs " << static_cast<double>(ref));
    long double w = 0.0L;
    for (std::size_t i = 0; i < n; ++i) w += static_cast<long double>(x[i] * y[i]) * (x[i] * y[i]);
    const double ws = time::weightedSquareSum(x.data(), y.data(), n);
    BOOST_TEST(std::fabs(ws - static_cast<double>(w)) <= 1e-15 * static_cast<double>(w) + 1e-300);
  }
}

BOOST_AUTO_TEST_CASE(reductions_do_not_depend_on_the_thread_count) {
  const std::size_t n = 123457;  // many chunks and a ragged tail
  const auto x = randomVector(n, 3), y = randomVector(n, 4);
  const int saved = time::threadCount();
  time::setThreadCount(1);
  const double d1 = time::dotProduct(x.data(), y.data(), n);
  const double w1 = time::weightedSquareSum(x.data(), y.data(), n);
  for (int t : {2, 3, 4}) {
    if (!time::threadsAvailable()) break;
    time::setThreadCount(t);
    BOOST_TEST(sameBits(time::dotProduct(x.data(), y.data(), n), d1), "dot, " << t << " threads");
    BOOST_TEST(sameBits(time::weightedSquareSum(x.data(), y.data(), n), w1), "weighted sum, " << t << " threads");
  }
  time::setThreadCount(saved);
}

BOOST_AUTO_TEST_CASE(kernels_are_installed_on_vectors_and_their_clones) {
  const std::size_t n = 10001;
  time::Context ctx;
  time::Vector a(static_cast<sunindextype>(n), ctx), b(static_cast<sunindextype>(n), ctx);
  const auto x = randomVector(n, 5), y = randomVector(n, 6);
  std::copy(x.begin(), x.end(), a.data());
  std::copy(y.begin(), y.end(), b.data());
  BOOST_TEST(sameBits(N_VDotProd(a.get(), b.get()), time::dotProduct(x.data(), y.data(), n)));
  N_Vector c = N_VClone(a.get());
  BOOST_REQUIRE(c);
  N_VScale(1.0, a.get(), c);
  BOOST_TEST(sameBits(N_VDotProd(c, b.get()), time::dotProduct(x.data(), y.data(), n)));
  BOOST_TEST(sameBits(N_VWrmsNorm(c, b.get()),
                      std::sqrt(time::weightedSquareSum(x.data(), y.data(), n) / static_cast<double>(n))));
  // z = 2 x - 3 y, written over x (aliasing as GMRES does).
  N_VLinearSum(2.0, c, -3.0, b.get(), c);
  for (std::size_t i = 0; i < n; i += 997) BOOST_TEST(NV_Ith_S(c, i) == 2.0 * x[i] - 3.0 * y[i]);
  N_VDestroy(c);
}
