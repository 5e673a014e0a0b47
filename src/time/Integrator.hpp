#pragma once
// Time integrators from SUNDIALS behind one interface: ARKODE ARKStep with a diagonally implicit
// (DIRK/ESDIRK/SDIRK) or an explicit (ERK) Butcher table, fixed step or adaptive; CVODE BDF
// (adaptive, variable order). Implicit methods use Newton's method with SUNDIALS' GMRES on the
// system's exact Jacobian-vector product, preconditioned by the system's own preconditioner, or
// (KluDirect) with the system's assembled sparse Jacobian, I - gamma J factored by KLU.
// Every SUNDIALS failure becomes an exception naming the flag, the time and the step.
#include "base/NameTable.hpp"
#include "time/OdeSystem.hpp"
#include "time/Sundials.hpp"

#include <memory>
#include <string>
#include <vector>

namespace aeromol::time {

// ArkodeImex: additive Runge-Kutta (ARK) pair on the system's explicitPart/implicitPart split.
enum class IntegratorKind { ArkodeDirk, ArkodeErk, ArkodeImex, CvodeBdf };
enum class LinearSolverKind { Gmres, KluDirect };

struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::ArkodeDirk;
  std::string table;       // ARKODE Butcher table name; empty = a default per kind. IMEX: the
                           // DIRK table of an ARK pair (its ERK partner is found by name)
  bool fixed_step = true;  // ARKODE only (CVODE is always adaptive)
  double dt = 0.01;        // fixed step, or initial step if adaptive (0: let SUNDIALS choose)
  double rtol = 1e-6, atol = 1e-9;
  // Per-unknown absolute tolerances atol * s_i with the system's unknownScales
  // (time.atol_scaling); false, or a system without scales: one scalar atol.
  bool atol_per_unknown = false;
  long max_steps = 100000;  // per advance() call
  int krylov_dimension = 30;
  int krylov_restarts = 2;               // GMRES restarts before a linear solve counts as failed
  int max_nonlinear_iterations = 20;     // KluDirect: at least 30 (modified Newton, see Integrator.cpp)
  double linear_tolerance_factor = 0.0;  // GMRES tolerance / Newton tolerance (SUNDIALS' eplifac);
                                         // 0: 0.5 for ARKODE, 0.05 (SUNDIALS' default) for CVODE
  double max_step = 0.0;                 // adaptive: largest step (0: unlimited)
  int max_order = 0;                     // CVODE BDF: highest order 1..5 (0: CVODE's default, 5)
  LinearSolverKind linear_solver = LinearSolverKind::Gmres;
  int jacobian_eval_frequency = 0;  // KluDirect: steps between Jacobian evaluations (0: SUNDIALS' 51);
                                    // Newton convergence failures force one earlier
  // Fixed-step ARKODE: a step whose stage Newton fails (ARK_CONV_FAILURE) is redone from its start
  // as 2^k equal substeps, k = 1 .. max_step_halvings (0: fail at once). Reported in the statistics.
  int max_step_halvings = 3;
  // ARKODE: the implicit stages' first Newton iterate. 0: the step's start value (ARKODE's trivial
  // predictor, the only one it has after the reset at every step boundary). p = 1, 2: the
  // polynomial of degree p through the states at the last p + 1 step boundaries
  // (rightHandSideChanged), evaluated at the stage time; fewer boundaries known: a lower degree.
  // Of its change from the step's start the fraction stage_extrapolation_weight is taken.
  int stage_extrapolation_order = 0;
  double stage_extrapolation_weight = 1.0;
};

// The step-boundary states a stage extrapolation uses (oldest first): kept in checkpoints, so that
// a restart takes the same first Newton iterates as the uninterrupted run.
struct ExtrapolationHistory {
  std::vector<double> times;
  std::vector<std::vector<double>> states;
};

struct IntegratorStatistics {
  long steps = 0, rhs_explicit = 0, rhs_implicit = 0, nonlinear_iterations = 0, nonlinear_failures = 0;
  long linear_iterations = 0, linear_failures = 0, preconditioner_setups = 0, preconditioner_solves = 0;
  long jacobian_times = 0, jacobian_evaluations = 0, error_test_failures = 0;
  // Fixed-step ARKODE: steps whose stage Newton failed and that were redone as 2, 4 or 8 equal
  // substeps (IntegratorOptions::max_step_halvings), and the substeps that took.
  long halved_steps = 0, substeps = 0;
  // Counts of consecutive integrator objects (e.g. before and after a restart) add up.
  IntegratorStatistics& operator+=(const IntegratorStatistics& o) {
    steps += o.steps;
    rhs_explicit += o.rhs_explicit;
    rhs_implicit += o.rhs_implicit;
    nonlinear_iterations += o.nonlinear_iterations;
    nonlinear_failures += o.nonlinear_failures;
    linear_iterations += o.linear_iterations;
    linear_failures += o.linear_failures;
    preconditioner_setups += o.preconditioner_setups;
    preconditioner_solves += o.preconditioner_solves;
    jacobian_times += o.jacobian_times;
    halved_steps += o.halved_steps;
    substeps += o.substeps;
    jacobian_evaluations += o.jacobian_evaluations;
    error_test_failures += o.error_test_failures;
    return *this;
  }
};

class Integrator {
public:
  virtual ~Integrator() = default;
  // Integrates from the current time to t_out; y holds the state at t_out afterwards.
  virtual void advance(double t_out, double* y) = 0;
  // The right-hand side changes from t on (e.g. the partitioned scheme's next mesh-motion segment;
  // its past is unchanged). One-step methods start afresh from (t, y), so that no stage value of
  // the old right-hand side (ESDIRK's first stage) is reused; multistep methods keep their history.
  virtual void rightHandSideChanged(double t, const double* y) = 0;
  virtual double time() const = 0;
  // The stage extrapolation's step-boundary states (empty without it), and restoring them.
  virtual ExtrapolationHistory extrapolationHistory() const { return {}; }
  virtual void setExtrapolationHistory(ExtrapolationHistory /*history*/) {}
  virtual IntegratorStatistics statistics() const = 0;
  virtual std::string description() const = 0;
};

std::unique_ptr<Integrator> makeIntegrator(OdeSystem& system, double t0, const double* y0,
                                           const IntegratorOptions& options);

const char* toString(IntegratorKind k);
const char* toString(LinearSolverKind k);
// The Butcher table names ARKODE knows (SUNDIALS 6.4, arkode_butcher_dirk.h and _erk.h): the
// case is checked against them, because ARKODE reports an unknown name only when the first
// transient starts, and on stderr.
const std::vector<std::string>& arkodeDirkTableNames();
const std::vector<std::string>& arkodeErkTableNames();

// The name tables (time.integrator: every kind but arkode-imex, which coupling.scheme =
// monolithic-imex selects; time.linear_solver).
inline const NameTable<IntegratorKind>& integratorNames() {
  static const NameTable<IntegratorKind> t{{IntegratorKind::ArkodeDirk, "arkode-dirk"},
                                           {IntegratorKind::ArkodeErk, "arkode-erk"},
                                           {IntegratorKind::CvodeBdf, "cvode-bdf"},
                                           {IntegratorKind::ArkodeImex, "arkode-imex"}};
  return t;
}
// time.atol_scaling: one absolute tolerance for every unknown, or atol times each unknown's size.
inline const NameTable<bool>& atolScalingNames() {
  static const NameTable<bool> t{{false, "none"}, {true, "per-unknown"}};
  return t;
}
inline const NameTable<LinearSolverKind>& linearSolverNames() {
  static const NameTable<LinearSolverKind> t{{LinearSolverKind::Gmres, "gmres"}, {LinearSolverKind::KluDirect, "klu"}};
  return t;
}

}  // namespace aeromol::time
