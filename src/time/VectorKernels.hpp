#pragma once
// Reductions of the serial N_Vector, replacing SUNDIALS' own: its dot product is one dependent
// chain of additions (the compiler may not reorder them), so GMRES orthogonalization ran at the
// latency of one addition per entry and took 44 % of a steady solve (perf, 159 x 49). These use
// eight independent partial sums over fixed chunks, summed in a fixed order: deterministic, the
// same bits for any number of threads, and 4-8x faster.
#include <nvector/nvector_serial.h>

#include <cstddef>

namespace aeromol::time {

double dotProduct(const double* x, const double* y, std::size_t n);
double weightedSquareSum(const double* x, const double* w, std::size_t n);  // sum (x_i w_i)^2

// Points the vector's linear sum, dot product, multi-dot product and weighted RMS norm at the kernels above
// (its clones inherit them).
void installVectorKernels(N_Vector v);

}  // namespace aeromol::time
