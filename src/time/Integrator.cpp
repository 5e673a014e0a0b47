#include "time/Integrator.hpp"

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <fmt/format.h>

namespace aeromol::time {
namespace {

struct Bridge {
  OdeSystem* system = nullptr;
  long preconditioner_solves = 0;
};

// Right-hand-side callbacks: f, or the explicit or implicit part of an IMEX split.
template <void (OdeSystem::*Part)(double, const double*, double*)>
int partFn(double t, N_Vector y, N_Vector ydot, void* data) {
  auto* b = static_cast<Bridge*>(data);
  try {
    (b->system->*Part)(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (...) {
    return -1;  // unrecoverable: SUNDIALS reports it, and the exception text is lost only here
  }
  return 0;
}
constexpr auto rhsFn = partFn<&OdeSystem::rhs>;
constexpr auto explicitFn = partFn<&OdeSystem::explicitPart>;
constexpr auto implicitFn = partFn<&OdeSystem::implicitPart>;

// The ERK partner of an ARK pair's DIRK table: ARKODE_ARK324L2SA_DIRK_4_2_3 -> ARKODE_ARK324L2SA_ERK_4_2_3.
std::string erkPartner(const std::string& dirk) {
  const auto p = dirk.find("_DIRK_");
  if (dirk.rfind("ARKODE_ARK", 0) != 0 || p == std::string::npos)
    throw std::invalid_argument("IMEX needs the DIRK table of an ARK pair (ARKODE_ARK..._DIRK_...), not " + dirk);
  return dirk.substr(0, p) + "_ERK_" + dirk.substr(p + 6);
}

int jtimesFn(N_Vector v, N_Vector Jv, double t, N_Vector y, N_Vector fy, void* data, N_Vector) {
  auto* b = static_cast<Bridge*>(data);
  b->system->jacobianTimes(t, N_VGetArrayPointer(y), fy ? N_VGetArrayPointer(fy) : nullptr, N_VGetArrayPointer(v),
                           N_VGetArrayPointer(Jv));
  return 0;
}

// Sparse Jacobian callback (ARKODE and CVODE share the signature): pattern and values of df_I/dy.
int jacFn(double t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  auto* b = static_cast<Bridge*>(data);
  try {
    SparseMatrix::setPattern(J, *b->system->jacobianPattern());
    b->system->jacobianMatrix(t, N_VGetArrayPointer(y), SM_DATA_S(J));
  } catch (...) {
    return -1;
  }
  return 0;
}

// Linear solver of the implicit stages: GMRES with the system's preconditioner, or KLU on the
// system's assembled Jacobian. Owns the SUNDIALS objects.
struct StageLinearSolver {
  LinearSolver ls;
  std::unique_ptr<SparseMatrix> matrix;
  bool direct = false;

  StageLinearSolver(OdeSystem& system, const Vector& y, const IntegratorOptions& o, const Context& ctx) {
    if (o.linear_solver == LinearSolverKind::KluDirect) {
      const CsrPattern* p = system.jacobianPattern();
      if (!p) throw std::invalid_argument("linear solver klu: this system does not assemble its Jacobian");
      matrix = std::make_unique<SparseMatrix>(*p, ctx);
      ls = LinearSolver(SUNLinSol_KLU(y.get(), matrix->get(), ctx.get()));
      if (!ls.get()) throw SundialsError("SUNLinSol_KLU failed");
      direct = true;
    } else {
      ls = LinearSolver(SUNLinSol_SPGMR(y.get(), SUN_PREC_RIGHT, o.krylov_dimension, ctx.get()));
      if (!ls.get()) throw SundialsError("SUNLinSol_SPGMR failed");
      if (SUNLinSol_SPGMRSetMaxRestarts(ls.get(), o.krylov_restarts) != 0) throw SundialsError("SUNLinSol_SPGMRSetMaxRestarts failed");
    }
  }
  SUNMatrix a() const { return matrix ? matrix->get() : nullptr; }
  // The direct solver reuses the Jacobian of the step start, so Newton is a modified Newton method
  // with linear convergence (~0.3 per iteration measured on the coarse aeroelastic test case,
  // where the smooth limiter's slope ratio varies fast with the state): it gets at least 30
  // (cheap) iterations per stage.
  int newtonIterations(const IntegratorOptions& o) const {
    return direct ? std::max(o.max_nonlinear_iterations, 30) : o.max_nonlinear_iterations;
  }
};

int psetupFn(double t, N_Vector y, N_Vector, sunbooleantype jok, sunbooleantype* jcur, double gamma, void* data) {
  auto* b = static_cast<Bridge*>(data);
  try {
    *jcur = b->system->preconditionerSetup(t, N_VGetArrayPointer(y), gamma, jok) ? SUNTRUE : SUNFALSE;
  } catch (...) {
    return 1;  // recoverable: the integrator retries with a smaller step
  }
  return 0;
}

int psolveFn(double, N_Vector, N_Vector, N_Vector r, N_Vector z, double, double, int, void* data) {
  auto* b = static_cast<Bridge*>(data);
  b->system->preconditionerSolve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  b->preconditioner_solves++;
  return 0;
}

std::string arkFlag(int flag) {
  char* name = ARKStepGetReturnFlagName(flag);
  std::string s = name ? name : "unknown";
  std::free(name);
  return s;
}
std::string cvFlag(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "unknown";
  std::free(name);
  return s;
}

class ArkodeIntegrator final : public Integrator {
public:
  ArkodeIntegrator(OdeSystem& system, double t0, const double* y0, const IntegratorOptions& o)
      : opt_(o), y_(static_cast<sunindextype>(system.size()), ctx_) {
    bridge_.system = &system;
    std::copy(y0, y0 + system.size(), y_.data());
    const bool imex = o.kind == IntegratorKind::ArkodeImex;
    const bool implicit = o.kind == IntegratorKind::ArkodeDirk || imex;
    if (imex)
      mem_ = ARKStepCreate(explicitFn, implicitFn, t0, y_.get(), ctx_.get());
    else
      mem_ = ARKStepCreate(implicit ? nullptr : rhsFn, implicit ? rhsFn : nullptr, t0, y_.get(), ctx_.get());
    if (!mem_) throw SundialsError("ARKStepCreate failed");
    t_ = t0;
    check(ARKStepSetUserData(mem_, &bridge_), "ARKStepSetUserData");
    if (imex) {
      table_ = o.table.empty() ? "ARKODE_ARK324L2SA_DIRK_4_2_3" : o.table;
      const std::string erk = erkPartner(table_);
      check(ARKStepSetTableName(mem_, table_.c_str(), erk.c_str()), ("ARKStepSetTableName(" + table_ + ", " + erk + ")").c_str());
    } else {
      table_ = o.table.empty() ? (implicit ? "ARKODE_ESDIRK324L2SA_4_2_3" : "ARKODE_BOGACKI_SHAMPINE_4_2_3") : o.table;
      check(implicit ? ARKStepSetTableName(mem_, table_.c_str(), "ARKODE_ERK_NONE")
                     : ARKStepSetTableName(mem_, "ARKODE_DIRK_NONE", table_.c_str()),
            ("ARKStepSetTableName(" + table_ + ")").c_str());
    }
    check(ARKStepSStolerances(mem_, o.rtol, o.atol), "ARKStepSStolerances");
    check(ARKStepSetMaxNumSteps(mem_, o.max_steps), "ARKStepSetMaxNumSteps");
    if (o.fixed_step) check(ARKStepSetFixedStep(mem_, o.dt), "ARKStepSetFixedStep");
    else {
      if (o.dt > 0) check(ARKStepSetInitStep(mem_, o.dt), "ARKStepSetInitStep");
      if (o.max_step > 0) check(ARKStepSetMaxStep(mem_, o.max_step), "ARKStepSetMaxStep");
    }
    if (implicit) {
      ls_ = std::make_unique<StageLinearSolver>(system, y_, o, ctx_);
      check(ARKStepSetLinearSolver(mem_, ls_->ls.get(), ls_->a()), "ARKStepSetLinearSolver");
      if (ls_->direct) {
        check(ARKStepSetJacFn(mem_, jacFn), "ARKStepSetJacFn");
        if (o.jacobian_eval_frequency > 0)
          check(ARKStepSetJacEvalFrequency(mem_, o.jacobian_eval_frequency), "ARKStepSetJacEvalFrequency");
      } else {
        check(ARKStepSetPreconditioner(mem_, psetupFn, psolveFn), "ARKStepSetPreconditioner");
        check(ARKStepSetJacTimes(mem_, nullptr, jtimesFn), "ARKStepSetJacTimes");
        check(ARKStepSetEpsLin(mem_, o.linear_tolerance_factor > 0 ? o.linear_tolerance_factor : 0.5), "ARKStepSetEpsLin");
      }
      check(ARKStepSetMaxNonlinIters(mem_, ls_->newtonIterations(o)), "ARKStepSetMaxNonlinIters");
      check(ARKStepSetPredictorMethod(mem_, o.stage_predictor), "ARKStepSetPredictorMethod");
    }
  }
  ~ArkodeIntegrator() override { ARKStepFree(&mem_); }

  void advance(double t_out, double* y) override {
    check(ARKStepSetStopTime(mem_, t_out), "ARKStepSetStopTime");
    double tret = t_;
    const int flag = ARKStepEvolve(mem_, t_out, y_.get(), &tret, ARK_NORMAL);
    if (flag < 0) {
      long steps = 0;
      ARKStepGetNumSteps(mem_, &steps);
      // A fixed step cannot be cut, and the direct solver's Newton keeps the Jacobian of the step
      // start (modified Newton), which a fast transient such as an impulsive start can defeat.
      const bool hint = flag == ARK_CONV_FAILURE && opt_.fixed_step && ls_ && ls_->direct;
      throw SundialsError(fmt::format("ARKStepEvolve ({}) failed: {} at t = {:.9g} after step {}{}", table_,
                                      arkFlag(flag), tret, steps,
                                      hint ? " (KLU direct reuses the Jacobian of the step start; try time.adaptive "
                                             "= true, a smaller step or time.linear_solver = gmres)"
                                           : ""));
    }
    t_ = tret;
    std::copy(y_.data(), y_.data() + y_.size(), y);
  }
  void rightHandSideChanged(double t, const double* y) override {
    std::copy(y, y + y_.size(), y_.data());
    check(ARKStepReset(mem_, t, y_.get()), "ARKStepReset");
    t_ = t;
  }
  double time() const override { return t_; }
  IntegratorStatistics statistics() const override {
    IntegratorStatistics s;
    ARKStepGetNumSteps(mem_, &s.steps);
    ARKStepGetNumRhsEvals(mem_, &s.rhs_explicit, &s.rhs_implicit);
    ARKStepGetNumErrTestFails(mem_, &s.error_test_failures);
    if (opt_.kind == IntegratorKind::ArkodeDirk || opt_.kind == IntegratorKind::ArkodeImex) {
      ARKStepGetNumNonlinSolvIters(mem_, &s.nonlinear_iterations);
      ARKStepGetNumNonlinSolvConvFails(mem_, &s.nonlinear_failures);
      ARKStepGetNumLinIters(mem_, &s.linear_iterations);
      ARKStepGetNumLinConvFails(mem_, &s.linear_failures);
      ARKStepGetNumPrecEvals(mem_, &s.preconditioner_setups);
      ARKStepGetNumJtimesEvals(mem_, &s.jacobian_times);
      ARKStepGetNumJacEvals(mem_, &s.jacobian_evaluations);
    }
    s.preconditioner_solves = bridge_.preconditioner_solves;
    return s;
  }
  std::string description() const override {
    return fmt::format("ARKODE ARKStep {} ({}{}{})", table_, opt_.fixed_step ? "fixed dt = " : "adaptive, rtol = ",
                       opt_.fixed_step ? opt_.dt : opt_.rtol,
                       ls_ && ls_->direct ? ", Newton with KLU on the assembled Jacobian" : "");
  }

private:
  static void check(int flag, const char* call) {
    if (flag < 0) throw SundialsError(fmt::format("{} failed: {}", call, arkFlag(flag)));
  }
  IntegratorOptions opt_;
  Context ctx_;
  Vector y_;
  std::unique_ptr<StageLinearSolver> ls_;
  Bridge bridge_;
  void* mem_ = nullptr;
  double t_ = 0.0;
  std::string table_;
};

class CvodeIntegrator final : public Integrator {
public:
  CvodeIntegrator(OdeSystem& system, double t0, const double* y0, const IntegratorOptions& o)
      : opt_(o), y_(static_cast<sunindextype>(system.size()), ctx_) {
    bridge_.system = &system;
    std::copy(y0, y0 + system.size(), y_.data());
    mem_ = CVodeCreate(CV_BDF, ctx_.get());
    if (!mem_) throw SundialsError("CVodeCreate failed");
    t_ = t0;
    check(CVodeInit(mem_, rhsFn, t0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(mem_, &bridge_), "CVodeSetUserData");
    check(CVodeSStolerances(mem_, o.rtol, o.atol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(mem_, o.max_steps), "CVodeSetMaxNumSteps");
    if (o.dt > 0) check(CVodeSetInitStep(mem_, o.dt), "CVodeSetInitStep");
    if (o.max_step > 0) check(CVodeSetMaxStep(mem_, o.max_step), "CVodeSetMaxStep");
    ls_ = std::make_unique<StageLinearSolver>(system, y_, o, ctx_);
    check(CVodeSetLinearSolver(mem_, ls_->ls.get(), ls_->a()), "CVodeSetLinearSolver");
    if (ls_->direct) {
      check(CVodeSetJacFn(mem_, jacFn), "CVodeSetJacFn");
      if (o.jacobian_eval_frequency > 0)
        check(CVodeSetJacEvalFrequency(mem_, o.jacobian_eval_frequency), "CVodeSetJacEvalFrequency");
    } else {
      check(CVodeSetPreconditioner(mem_, psetupFn, psolveFn), "CVodeSetPreconditioner");
      check(CVodeSetJacTimes(mem_, nullptr, jtimesFn), "CVodeSetJacTimes");
      check(CVodeSetEpsLin(mem_, o.linear_tolerance_factor > 0 ? o.linear_tolerance_factor : 0.05), "CVodeSetEpsLin");
    }
    check(CVodeSetMaxNonlinIters(mem_, ls_->newtonIterations(o)), "CVodeSetMaxNonlinIters");
    if (o.max_order > 0) check(CVodeSetMaxOrd(mem_, o.max_order), "CVodeSetMaxOrd");
  }
  ~CvodeIntegrator() override { CVodeFree(&mem_); }

  void advance(double t_out, double* y) override {
    check(CVodeSetStopTime(mem_, t_out), "CVodeSetStopTime");
    double tret = t_;
    const int flag = CVode(mem_, t_out, y_.get(), &tret, CV_NORMAL);
    if (flag < 0) {
      long steps = 0;
      CVodeGetNumSteps(mem_, &steps);
      throw SundialsError(fmt::format("CVode (BDF) failed: {} at t = {:.9g} after step {}", cvFlag(flag), tret, steps));
    }
    t_ = tret;
    std::copy(y_.data(), y_.data() + y_.size(), y);
  }
  void rightHandSideChanged(double t, const double*) override {
    if (t != t_) throw SundialsError(fmt::format("CVODE: right-hand side changed at t = {} but the solution is at {}", t, t_));
  }
  double time() const override { return t_; }
  IntegratorStatistics statistics() const override {
    IntegratorStatistics s;
    CVodeGetNumSteps(mem_, &s.steps);
    CVodeGetNumRhsEvals(mem_, &s.rhs_implicit);
    CVodeGetNumErrTestFails(mem_, &s.error_test_failures);
    CVodeGetNumNonlinSolvIters(mem_, &s.nonlinear_iterations);
    CVodeGetNumNonlinSolvConvFails(mem_, &s.nonlinear_failures);
    CVodeGetNumLinIters(mem_, &s.linear_iterations);
    CVodeGetNumLinConvFails(mem_, &s.linear_failures);
    CVodeGetNumPrecEvals(mem_, &s.preconditioner_setups);
    CVodeGetNumJtimesEvals(mem_, &s.jacobian_times);
    CVodeGetNumJacEvals(mem_, &s.jacobian_evaluations);
    s.preconditioner_solves = bridge_.preconditioner_solves;
    return s;
  }
  std::string description() const override {
    return fmt::format("CVODE BDF (adaptive, rtol = {}, max order {}{})", opt_.rtol, opt_.max_order > 0 ? opt_.max_order : 5,
                       ls_->direct ? ", Newton with KLU on the assembled Jacobian" : "");
  }

private:
  static void check(int flag, const char* call) {
    if (flag < 0) throw SundialsError(fmt::format("{} failed: {}", call, cvFlag(flag)));
  }
  IntegratorOptions opt_;
  Context ctx_;
  Vector y_;
  std::unique_ptr<StageLinearSolver> ls_;
  Bridge bridge_;
  void* mem_ = nullptr;
  double t_ = 0.0;
};

}  // namespace

const char* toString(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::ArkodeDirk: return "arkode-dirk";
    case IntegratorKind::ArkodeErk: return "arkode-erk";
    case IntegratorKind::ArkodeImex: return "arkode-imex";
    case IntegratorKind::CvodeBdf: return "cvode-bdf";
  }
  return "?";
}

const char* toString(LinearSolverKind k) { return k == LinearSolverKind::KluDirect ? "klu" : "gmres"; }

std::unique_ptr<Integrator> makeIntegrator(OdeSystem& system, double t0, const double* y0,
                                           const IntegratorOptions& options) {
  if (options.kind == IntegratorKind::CvodeBdf) return std::make_unique<CvodeIntegrator>(system, t0, y0, options);
  return std::make_unique<ArkodeIntegrator>(system, t0, y0, options);
}

}  // namespace aeromol::time
