#pragma once
// Steady solver: pseudo-transient continuation with local time steps and switched evolution
// relaxation (SER) of the CFL number, each pseudo-step a Newton step on
//     (V/dt + dR/dU) dU = -R(U)
// solved by one of
//   newton-krylov      GMRES (SUNDIALS SPGMR) on the Jacobian-vector product (finite difference by
//                      default, or exact by complex step), right-preconditioned by block ILU(0)
//                      (default: cost linear in the cells) or KLU of the first-order Jacobian,
//                      refactorized only every `preconditioner_lag` iterations;
//   klu-direct         KLU on the full second-order Jacobian (exact Newton; costly refactorizations);
//   defect-correction  KLU on the first-order Jacobian alone.
#include "base/NameTable.hpp"
#include "flow/EulerResidual.hpp"
#include "time/BlockMultigrid.hpp"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace aeromol::analysis {

enum class SteadyLinearSolver { NewtonKrylov, KluDirect, DefectCorrection };
inline const NameTable<SteadyLinearSolver>& steadyLinearSolverNames() {
  static const NameTable<SteadyLinearSolver> t{{SteadyLinearSolver::NewtonKrylov, "newton-krylov"},
                                               {SteadyLinearSolver::KluDirect, "klu-direct"},
                                               {SteadyLinearSolver::DefectCorrection, "defect-correction"}};
  return t;
}
// Preconditioner of the Newton-Krylov solver: the first-order Jacobian system factored exactly by
// KLU (fill grows super-linearly with the mesh: 4.65 M non-zeros on 159 x 49, out of reach in 3-D)
// or incompletely by block ILU(0) (storage and cost linear in the cells).
enum class SteadyPreconditioner { Klu, BlockIlu0 };
inline const NameTable<SteadyPreconditioner>& steadyPreconditionerNames() {
  static const NameTable<SteadyPreconditioner> t{{SteadyPreconditioner::Klu, "klu"},
                                                 {SteadyPreconditioner::BlockIlu0, "ilu0"}};
  return t;
}
// steady.krylov_forcing: SteadyOptions::eisenstat_walker.
inline const NameTable<bool>& krylovForcingNames() {
  static const NameTable<bool> t{{false, "constant"}, {true, "eisenstat-walker"}};
  return t;
}

struct SteadyOptions {
  int max_iterations = 300;
  double residual_drop = 10.0;
  double cfl_initial = 5.0;
  double cfl_max = 1e12;
  double ser_exponent = 1.0;
  SteadyLinearSolver linear_solver = SteadyLinearSolver::NewtonKrylov;
  double krylov_tolerance = 0.01;
  bool eisenstat_walker = true;  // adaptive linear tolerance (krylov_tolerance/10 ... 0.5)
  int krylov_max_iterations = 60;
  int preconditioner_lag = 5;
  SteadyPreconditioner preconditioner = SteadyPreconditioner::BlockIlu0;
  int ilu_fill_level = 0;  // ILU(k) of the block ILU preconditioner
  // > 1: block ILU(0) smooths an agglomeration multigrid V-cycle of that many levels
  // (time/BlockMultigrid); needs ilu_fill_level = 0. The case key steady.multigrid_levels defaults
  // to 2; this struct keeps plain ILU(0) for the solver's own tests.
  int multigrid_levels = 1;
  time::MultigridCycle multigrid_cycle;
  // Jacobian-vector products of GMRES: exact by complex step (about 5 residual evaluations each)
  // or by a one-sided finite difference (one residual evaluation).
  bool exact_jacobian_products = false;
  // Residual the drop is measured against (0: the initial residual). A restart from a nearly
  // converged state (e.g. on a slightly displaced mesh) passes the original run's initial residual.
  double reference_residual = 0.0;
  // A start whose pseudo-time path reaches a non-physical state (an update that leaves rho or p
  // negative even when relaxed by 1/4096) is retried from the initial state with cfl_initial
  // divided by 5, up to this many times: the impulsive start of the unlimited Roe scheme with the
  // far field at 100 chords passes near vacuum at CFL 5 and converges at CFL 1.
  int positivity_restarts = 2;
  // Nonzero (set by a SIGINT/SIGTERM handler): stop after the current iteration, keeping the state.
  const std::atomic<int>* stop = nullptr;
};

struct SteadyIteration {
  int iteration = 0;
  double residual = 0.0;     // L2 norm of R/V over all cells and equations
  double drop_orders = 0.0;  // log10(R0 / R)
  double cfl = 0.0;
  int linear_iterations = 0;
  double relaxation = 1.0;
  double wall_seconds = 0.0;
};

struct SteadyStatistics {
  long residual_evaluations = 0;
  long jacobian_vector_products = 0;
  long jacobian_assemblies = 0;
  long factorizations = 0;
  long linear_iterations = 0;
  double seconds_residual = 0.0, seconds_assembly = 0.0, seconds_factor = 0.0;
  double seconds_linear = 0.0;  // whole linear solves, including the two below
  double seconds_jv = 0.0, seconds_psolve = 0.0;
  long preconditioner_solves = 0;
  long lu_nonzeros = 0;  // nonzeros of the KLU factors L + U (last factorization)
};

struct SteadyResult {
  std::vector<double> state;  // converged (or last good) conserved state
  std::vector<SteadyIteration> history;
  SteadyStatistics stats;
  bool converged = false;
  std::string failure;  // empty, or why the run stopped early (non-finite state, ...)
  bool stopped = false;  // by the stop flag (SteadyOptions::stop)
  bool non_physical = false;  // the failure is a non-physical update or a non-finite residual
  // One line per restart from the initial state (SteadyOptions::positivity_restarts): why, and the
  // CFL number it restarted with. The history and statistics are the last attempt's.
  std::vector<std::string> restarts;
  double drop_orders = 0.0;
  double wall_seconds = 0.0;
};

using SteadyProgress = std::function<void(const SteadyIteration&)>;

template <int Dim>
SteadyResult solveSteady(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                         const mesh::BlockMetrics& geometry, std::vector<double> initial_state,
                         const SteadyOptions& options, const SteadyProgress& progress = {});

}  // namespace aeromol::analysis
