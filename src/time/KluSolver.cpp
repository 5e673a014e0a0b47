#include "time/KluSolver.hpp"

#include <sunlinsol/sunlinsol_klu.h>

#include <fmt/format.h>

#include <utility>

namespace aeromol::time {

static_assert(static_cast<int>(KluOrdering::Colamd) == SUNKLU_ORDERING_DEFAULT, "KluOrdering's default is SUNDIALS'");

KluSolver::KluSolver(const SparseMatrix& A, const Vector& y, std::string what, KluOrdering ordering)
    : ls_(SUNLinSol_KLU(y.get(), A.get(), y.get()->sunctx)),  // the vector's context (6.4 has no getter)
      what_(std::move(what)) {
  if (!ls_.get()) throw SundialsError(fmt::format("SUNLinSol_KLU({}) failed", what_));
  if (ordering != KluOrdering::Colamd)
    check(SUNLinSol_KLUSetOrdering(ls_.get(), static_cast<int>(ordering)), "SUNLinSol_KLUSetOrdering");
}

int KluSolver::factor(const SparseMatrix& A) {
  if (!initialized_) {
    check(SUNLinSolInitialize(ls_.get()), "SUNLinSolInitialize");
    initialized_ = true;
  }
  const int flag = SUNLinSolSetup(ls_.get(), A.get());
  check(flag, "SUNLinSolSetup");
  return flag;
}

int KluSolver::solve(const SparseMatrix& A, N_Vector x, N_Vector b) {
  const int flag = SUNLinSolSolve(ls_.get(), A.get(), x, b, 0.0);
  check(flag, "SUNLinSolSolve");
  return flag;
}

long KluSolver::luNonzeros() const {
  const auto* num = SUNLinSol_KLUGetNumeric(ls_.get());
  return num ? static_cast<long>(num->lnz + num->unz) : 0;
}

void KluSolver::check(int flag, const char* call) const {
  // The message is formatted only on failure: solve() runs once per Krylov iteration.
  if (flag < 0) checkLinearSolver(flag, fmt::format("{}({})", call, what_).c_str());
}

}  // namespace aeromol::time
