#pragma once
// One owner of a SUNDIALS KLU sparse direct solver (compare MFEM's KLUSolver): created on a
// square CSR matrix, factored with SUNLinSolSetup (symbolic analysis on the first call, numeric
// refactorization on the same pattern after that, as SUNDIALS does), solved with SUNLinSolSolve.
// Every SUNDIALS flag goes through checkLinearSolver with the call and `what` (the site) in the
// message. The solver can instead be handed to ARKODE/CVODE through get(); they then initialize,
// factor and solve it themselves.
#include "time/Sundials.hpp"

#include <string>

namespace aeromol::time {

// KLU's fill-reducing orderings (SUNLinSol_KLUSetOrdering's codes); Colamd is SUNDIALS' default.
enum class KluOrdering { Amd = 0, Colamd = 1, Natural = 2 };

class KluSolver {
public:
  // A is the matrix whose pattern will be factored, y any vector of the system's length. An
  // ordering other than SUNDIALS' default is set with SUNLinSol_KLUSetOrdering (only then).
  KluSolver(const SparseMatrix& A, const Vector& y, std::string what, KluOrdering ordering = KluOrdering::Colamd);
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  // LU factorization of A (same pattern on every call). Throws on a negative (unrecoverable)
  // flag; returns the flag otherwise (0, or positive: SUNDIALS' recoverable failure).
  int factor(const SparseMatrix& A);
  // x = A^{-1} b with the last factorization of A. Flags as for factor().
  int solve(const SparseMatrix& A, N_Vector x, N_Vector b);
  int solve(const SparseMatrix& A, Vector& x, const Vector& b) { return solve(A, x.get(), b.get()); }
  // Nonzeros of the factors L + U of the last factorization (0 before the first).
  long luNonzeros() const;

  SUNLinearSolver get() const { return ls_.get(); }

private:
  void check(int flag, const char* call) const;

  LinearSolver ls_;
  std::string what_;
  // SUNLinSolInitialize is called before the first factor(), not at construction, so that a
  // solver handed to an integrator through get() sees only the integrator's own calls.
  bool initialized_ = false;
};

}  // namespace aeromol::time
