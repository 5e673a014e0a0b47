#pragma once
// Sparse LU of a complex square matrix by SuiteSparse KLU (klu_zl_*, 64-bit indices), the complex
// counterpart of KluSolver. SUNDIALS has no complex matrices, so this owns KLU's own objects
// (RAII around the symbolic analysis, the numeric factors and the Common block). Used for the
// shifted systems (lambda I - J) of the linearized aeroelastic problem (analysis/LinearFlutter).
//
// The matrix is given in CSR (time::CsrPattern, the layout of every assembled Jacobian here). KLU
// reads compressed columns, so it sees the transpose, and solve() calls klu_zl_tsolve
// (transpose, not conjugate) to solve with the matrix itself.
#include "time/CsrPattern.hpp"

#include <complex>
#include <memory>
#include <string>
#include <vector>

namespace aeromol::time {

class ComplexKluSolver {
public:
  // Symbolic analysis of the pattern (AMD ordering, block triangular form); `what` names the
  // matrix in error messages.
  ComplexKluSolver(CsrPattern pattern, std::string what);
  ~ComplexKluSolver();
  ComplexKluSolver(const ComplexKluSolver&) = delete;
  ComplexKluSolver& operator=(const ComplexKluSolver&) = delete;

  const CsrPattern& pattern() const { return pattern_; }
  // LU of the matrix with these values (pattern order). Throws, naming `what`, if KLU finds it
  // singular or fails.
  void factor(const std::vector<std::complex<double>>& values);
  // Solves A X = B in place for `columns` right-hand sides stored one after the other.
  void solve(std::complex<double>* b, std::size_t columns = 1) const;
  // Nonzeros of L + U (off-diagonal blocks included) of the last factorization.
  long luNonzeros() const;
  // Estimated reciprocal condition number (klu_zl_rcond: cheap, from the diagonal of U).
  double reciprocalConditionEstimate() const;

private:
  struct Klu;
  CsrPattern pattern_;
  std::string what_;
  std::unique_ptr<Klu> klu_;
};

}  // namespace aeromol::time
