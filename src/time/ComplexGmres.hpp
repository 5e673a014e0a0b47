#pragma once
// Restarted GMRES for complex linear systems A x = b with a right preconditioner M (A M^-1 u = b,
// x = M^-1 u), so that the residual it monitors is the true one of A x = b. The shifted systems
// lambda I - J of the linear flutter analysis (analysis/LinearFlutter.hpp) on meshes whose sparse
// LU does not fit (every 3-D mesh) go through it.
#include <complex>
#include <cstddef>
#include <functional>

namespace aeromol::time {

struct ComplexGmresOptions {
  double tolerance = 1e-9;  // on |b - A x| / |b|
  int restart = 80;         // Krylov vectors per cycle
  int max_iterations = 3000;
  // GMRES-DR (Morgan 2002): each restart keeps this many harmonic Ritz vectors of the cycle's
  // Hessenberg matrix (the approximate eigenvectors of the smallest eigenvalues of A M^-1), so the
  // slowly converging components are not lost at every restart. 0: plain restarted GMRES.
  int deflation = 0;
  // Polled every iteration: true ends the solve at once (`interrupted`), e.g. on a stop signal.
  std::function<bool()> interrupt;
};

struct ComplexGmresResult {
  int iterations = 0;
  double relative_residual = 0.0;  // |b - A x| / |b| at the end (recomputed, not the recurrence)
  bool converged = false;
  bool interrupted = false;
};

using ComplexOperator = std::function<void(const std::complex<double>* in, std::complex<double>* out)>;

// x holds the initial guess on entry and the solution on return; n unknowns.
ComplexGmresResult complexGmres(std::size_t n, const ComplexOperator& A, const ComplexOperator& preconditioner,
                                const std::complex<double>* b, std::complex<double>* x,
                                const ComplexGmresOptions& options = {});

}  // namespace aeromol::time
