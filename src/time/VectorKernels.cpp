#include "time/VectorKernels.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace aeromol::time {

namespace {

// Sums are formed over fixed chunks of kChunk entries (eight partial sums each, in a fixed order),
// then the chunk sums in chunk order: the same bits for any number of threads.
constexpr std::size_t kChunk = 4096;

template <class Term> double chunkSum(std::size_t lo, std::size_t hi, Term term) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::size_t i = lo;
  for (; i + 8 <= hi; i += 8)
    for (int k = 0; k < 8; ++k) s[k] += term(i + k);
  for (int k = 0; i < hi; ++i, ++k) s[k] += term(i);
  return ((s[0] + s[4]) + (s[1] + s[5])) + ((s[2] + s[6]) + (s[3] + s[7]));
}

template <class Term> double reduce(std::size_t n, Term term) {
  const long nchunks = static_cast<long>((n + kChunk - 1) / kChunk);
  if (nchunks <= 1) return chunkSum(0, n, term);
  std::vector<double> part(static_cast<std::size_t>(nchunks));
#pragma omp parallel for schedule(static) if (nchunks >= 4)
  for (long c = 0; c < nchunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    part[static_cast<std::size_t>(c)] = chunkSum(lo, std::min(n, lo + kChunk), term);
  }
  double total = 0.0;
  for (double p : part) total += p;
  return total;
}

}  // namespace

double dotProduct(const double* x, const double* y, std::size_t n) {
  return reduce(n, [x, y](std::size_t i) { return x[i] * y[i]; });
}

double weightedSquareSum(const double* x, const double* w, std::size_t n) {
  return reduce(n, [x, w](std::size_t i) {
    const double p = x[i] * w[i];
    return p * p;
  });
}

namespace {

std::size_t length(N_Vector v) { return static_cast<std::size_t>(NV_LENGTH_S(v)); }

sunrealtype dot(N_Vector x, N_Vector y) { return dotProduct(NV_DATA_S(x), NV_DATA_S(y), length(x)); }

int dotMulti(int nvec, N_Vector x, N_Vector* Y, sunrealtype* d) {
  for (int k = 0; k < nvec; ++k) d[k] = dotProduct(NV_DATA_S(x), NV_DATA_S(Y[k]), length(x));
  return 0;
}

// z = a x + b y (z may alias x or y): one loop the compiler vectorizes, where SUNDIALS' serial
// version (built -O2) runs scalar; a or b = +-1 give the same bits as its special cases.
void linearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const double* xd = NV_DATA_S(x);
  const double* yd = NV_DATA_S(y);
  double* zd = NV_DATA_S(z);
  const long n = static_cast<long>(length(x));
#pragma omp parallel for schedule(static) if (n >= 16384)
  for (long i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

sunrealtype wrmsNorm(N_Vector x, N_Vector w) {
  const std::size_t n = length(x);
  return std::sqrt(weightedSquareSum(NV_DATA_S(x), NV_DATA_S(w), n) / static_cast<double>(n));
}

}  // namespace

void installVectorKernels(N_Vector v) {
  v->ops->nvdotprod = dot;
  v->ops->nvdotprodmulti = dotMulti;
  v->ops->nvwrmsnorm = wrmsNorm;
  v->ops->nvlinearsum = linearSum;
}

}  // namespace aeromol::time
