#pragma once
// RAII owners of the SUNDIALS objects aeromol uses (context, serial vectors, sparse matrices,
// linear solvers), and one place that turns SUNDIALS return codes into exceptions that name the
// call and the flag, so no failure is ignored.
#include "time/CsrPattern.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace aeromol::time {

class SundialsError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Name of a SUNLinearSolver return code (e.g. "SUNLS_CONV_FAIL").
const char* linearSolverFlagName(int flag);
// Throws SundialsError "<call> failed: <FLAG> (<code>)" when flag < 0.
void checkLinearSolver(int flag, const char* call);

class Context {
public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  SUNContext get() const { return ctx_; }

private:
  SUNContext ctx_ = nullptr;
};

class Vector {
public:
  Vector(sunindextype n, const Context& ctx);
  ~Vector();
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  Vector(Vector&& o) noexcept : v_(o.v_) { o.v_ = nullptr; }
  N_Vector get() const { return v_; }
  double* data() { return N_VGetArrayPointer(v_); }
  const double* data() const { return N_VGetArrayPointer(v_); }
  sunindextype size() const { return N_VGetLength(v_); }

private:
  N_Vector v_ = nullptr;
};

// Compressed sparse row matrix (SUNDIALS CSR_MAT).
class SparseMatrix {
public:
  SparseMatrix(sunindextype rows, sunindextype cols, sunindextype nnz, const Context& ctx);
  // A square matrix with the pattern's structure (values zero).
  SparseMatrix(const CsrPattern& pattern, const Context& ctx);
  ~SparseMatrix();
  SparseMatrix(const SparseMatrix&) = delete;
  SparseMatrix& operator=(const SparseMatrix&) = delete;
  SUNMatrix get() const { return A_; }
  sunindextype rows() const { return SM_ROWS_S(A_); }
  sunindextype nnz() const { return SM_NNZ_S(A_); }
  double* values() { return SM_DATA_S(A_); }
  const double* values() const { return SM_DATA_S(A_); }
  sunindextype* rowPointers() { return SM_INDEXPTRS_S(A_); }
  sunindextype* columnIndices() { return SM_INDEXVALS_S(A_); }
  const sunindextype* rowPointers() const { return SM_INDEXPTRS_S(A_); }
  const sunindextype* columnIndices() const { return SM_INDEXVALS_S(A_); }
  // y = A x
  void multiply(const double* x, double* y) const;
  // Writes the pattern's row pointers and column indices (which must fit the allocation).
  void setPattern(const CsrPattern& pattern);
  static void setPattern(SUNMatrix A, const CsrPattern& pattern);

private:
  SUNMatrix A_ = nullptr;
};

class LinearSolver {
public:
  explicit LinearSolver(SUNLinearSolver s = nullptr) : s_(s) {}
  ~LinearSolver();
  LinearSolver(const LinearSolver&) = delete;
  LinearSolver& operator=(const LinearSolver&) = delete;
  LinearSolver(LinearSolver&& o) noexcept : s_(o.s_) { o.s_ = nullptr; }
  LinearSolver& operator=(LinearSolver&& o) noexcept {
    std::swap(s_, o.s_);
    return *this;
  }
  SUNLinearSolver get() const { return s_; }

private:
  SUNLinearSolver s_ = nullptr;
};

}  // namespace aeromol::time
