#include "time/Sundials.hpp"

#include "time/VectorKernels.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace aeromol::time {

const char* linearSolverFlagName(int flag) {
  switch (flag) {
    case SUNLS_SUCCESS:
      return "SUNLS_SUCCESS";
    case SUNLS_MEM_NULL:
      return "SUNLS_MEM_NULL";
    case SUNLS_ILL_INPUT:
      return "SUNLS_ILL_INPUT";
    case SUNLS_MEM_FAIL:
      return "SUNLS_MEM_FAIL";
    case SUNLS_ATIMES_NULL:
      return "SUNLS_ATIMES_NULL";
    case SUNLS_ATIMES_FAIL_UNREC:
      return "SUNLS_ATIMES_FAIL_UNREC";
    case SUNLS_PSET_FAIL_UNREC:
      return "SUNLS_PSET_FAIL_UNREC";
    case SUNLS_PSOLVE_NULL:
      return "SUNLS_PSOLVE_NULL";
    case SUNLS_PSOLVE_FAIL_UNREC:
      return "SUNLS_PSOLVE_FAIL_UNREC";
    case SUNLS_PACKAGE_FAIL_UNREC:
      return "SUNLS_PACKAGE_FAIL_UNREC";
    case SUNLS_GS_FAIL:
      return "SUNLS_GS_FAIL";
    case SUNLS_QRSOL_FAIL:
      return "SUNLS_QRSOL_FAIL";
    case SUNLS_VECTOROP_ERR:
      return "SUNLS_VECTOROP_ERR";
    case SUNLS_RES_REDUCED:
      return "SUNLS_RES_REDUCED";
    case SUNLS_CONV_FAIL:
      return "SUNLS_CONV_FAIL";
    case SUNLS_ATIMES_FAIL_REC:
      return "SUNLS_ATIMES_FAIL_REC";
    case SUNLS_PSET_FAIL_REC:
      return "SUNLS_PSET_FAIL_REC";
    case SUNLS_PSOLVE_FAIL_REC:
      return "SUNLS_PSOLVE_FAIL_REC";
    case SUNLS_PACKAGE_FAIL_REC:
      return "SUNLS_PACKAGE_FAIL_REC";
    case SUNLS_QRFACT_FAIL:
      return "SUNLS_QRFACT_FAIL";
    case SUNLS_LUFACT_FAIL:
      return "SUNLS_LUFACT_FAIL";
  }
  return "unknown SUNLinearSolver flag";
}

void checkLinearSolver(int flag, const char* call) {
  if (flag < 0) throw SundialsError(fmt::format("{} failed: {} ({})", call, linearSolverFlagName(flag), flag));
}

Context::Context() {
  if (SUNContext_Create(nullptr, &ctx_) != 0 || !ctx_) throw SundialsError("SUNContext_Create failed");
}
Context::~Context() {
  if (ctx_) SUNContext_Free(&ctx_);
}

Vector::Vector(sunindextype n, const Context& ctx) : v_(N_VNew_Serial(n, ctx.get())) {
  if (!v_) throw SundialsError(fmt::format("N_VNew_Serial({}) failed", n));
  installVectorKernels(v_);
}
Vector::~Vector() {
  if (v_) N_VDestroy(v_);
}

SparseMatrix::SparseMatrix(sunindextype rows, sunindextype cols, sunindextype nnz, const Context& ctx)
    : A_(SUNSparseMatrix(rows, cols, nnz, CSR_MAT, ctx.get())) {
  if (!A_) throw SundialsError(fmt::format("SUNSparseMatrix({}x{}, nnz {}) failed", rows, cols, nnz));
}
SparseMatrix::SparseMatrix(const CsrPattern& pattern, const Context& ctx)
    : SparseMatrix(static_cast<sunindextype>(pattern.rows()), static_cast<sunindextype>(pattern.rows()),
                   static_cast<sunindextype>(pattern.nonzeros()), ctx) {
  setPattern(pattern);
  std::fill(values(), values() + nnz(), 0.0);
}
void SparseMatrix::setPattern(const CsrPattern& pattern) { setPattern(A_, pattern); }
void SparseMatrix::setPattern(SUNMatrix A, const CsrPattern& pattern) {
  static_assert(sizeof(sunindextype) == sizeof(std::int64_t), "CsrPattern assumes 64-bit SUNDIALS indices");
  if (SM_ROWS_S(A) != static_cast<sunindextype>(pattern.rows()) ||
      SM_NNZ_S(A) < static_cast<sunindextype>(pattern.nonzeros()))
    throw SundialsError(
        fmt::format("sparse matrix {}x{} with room for {} entries cannot hold a pattern of {} rows and {} entries",
                    SM_ROWS_S(A), SM_COLUMNS_S(A), SM_NNZ_S(A), pattern.rows(), pattern.nonzeros()));
  std::copy(pattern.row_start.begin(), pattern.row_start.end(), SM_INDEXPTRS_S(A));
  std::copy(pattern.column.begin(), pattern.column.end(), SM_INDEXVALS_S(A));
}
SparseMatrix::~SparseMatrix() {
  if (A_) SUNMatDestroy(A_);
}

void SparseMatrix::multiply(const double* x, double* y) const {
  const sunindextype n = rows();
  const sunindextype* rp = rowPointers();
  const sunindextype* ci = columnIndices();
  const double* v = values();
  for (sunindextype r = 0; r < n; ++r) {
    double s = 0.0;
    for (sunindextype k = rp[r]; k < rp[r + 1]; ++k) s += v[k] * x[ci[k]];
    y[r] = s;
  }
}

LinearSolver::~LinearSolver() {
  if (s_) SUNLinSolFree(s_);
}

}  // namespace aeromol::time
