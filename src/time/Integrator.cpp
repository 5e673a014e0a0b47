#include "time/Integrator.hpp"

#include "time/KluSolver.hpp"

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>

namespace aeromol::time {
namespace {

// The implicit stages' first Newton iterate by polynomial extrapolation of the states at the
// last step boundaries (IntegratorOptions::stage_extrapolation_order), of which the fraction
// `weight` of the change from the step's start is taken. ARKODE's own predictors need the
// previous step's interpolant, which the reset at every step boundary discards.
//
// Why a fraction: the inexact stage solves leave sub-tolerance error components that the next
// first iterate carries on. The trivial predictor passes them on unchanged; the full
// extrapolation's weights (2, -1 for degree 1 at the step's end) make their recurrence a double
// root at 1, and on the coarse wing they grew until the GMRES iterations per step had tripled.
// With weight theta < 1 the second root is theta and they stay bounded (docs/performance.md).
class StageExtrapolation {
public:
  StageExtrapolation(int order, double weight) : order_(order), weight_(weight) {}
  bool enabled() const { return order_ > 0; }
  // A step starts at (t, y): boundaries at or after t are a discarded past (a step redone from
  // its start, as the subiterated scheme does) and are replaced.
  void stepStart(double t, const double* y, std::size_t n) {
    while (!history_.times.empty() && history_.times.back() >= t) {
      history_.times.pop_back();
      history_.states.pop_back();
    }
    // Full: the oldest boundary's storage takes the new state (no allocation per step).
    std::vector<double> slot;
    if (history_.times.size() == static_cast<std::size_t>(order_ + 1)) {
      slot = std::move(history_.states.front());
      history_.times.erase(history_.times.begin());
      history_.states.erase(history_.states.begin());
    }
    slot.assign(y, y + n);
    history_.times.push_back(t);
    history_.states.push_back(std::move(slot));
  }
  // Writes y_n + weight (P(t) - y_n) into z, P the polynomial through the boundaries kept; false
  // (z untouched: ARKODE's trivial guess stays) with fewer than two boundaries or while suspended.
  bool predict(double t, double* z, std::size_t n) const {
    const std::size_t p = history_.times.size();
    if (suspended_ || p < 2) return false;
    const auto& ts = history_.times;
    double w[3];
    for (std::size_t k = 0; k < p; ++k) {
      w[k] = 1.0;
      for (std::size_t j = 0; j < p; ++j)
        if (j != k) w[k] *= (t - ts[j]) / (ts[k] - ts[j]);
    }
    const auto& start = history_.states.back();
    for (std::size_t i = 0; i < n; ++i) {
      double v = 0.0;
      for (std::size_t k = 0; k < p; ++k) v += w[k] * history_.states[k][i];
      z[i] = start[i] + weight_ * (v - start[i]);
    }
    return true;
  }
  // While a failed step is redone as substeps, the trivial predictor (the extrapolation may be
  // what failed, e.g. after an impulsive change).
  void suspend(bool s) { suspended_ = s; }
  const ExtrapolationHistory& history() const { return history_; }
  void setHistory(ExtrapolationHistory h) {
    history_ = std::move(h);
    const std::size_t keep = static_cast<std::size_t>(order_ + 1);
    if (history_.times.size() > keep) {
      const auto drop = static_cast<std::ptrdiff_t>(history_.times.size() - keep);
      history_.times.erase(history_.times.begin(), history_.times.begin() + drop);
      history_.states.erase(history_.states.begin(), history_.states.begin() + drop);
    }
  }

private:
  int order_;
  double weight_;
  bool suspended_ = false;
  ExtrapolationHistory history_;
};

struct Bridge {
  OdeSystem* system = nullptr;
  const StageExtrapolation* extrapolation = nullptr;
  long preconditioner_solves = 0;
  // Why a callback failed (its exception's text): SUNDIALS only sees the return code, and
  // advance() appends this to its error message.
  std::string failure;
  // SUNDIALS' own text of its last error: kept for the one-line message instead of printed.
  std::string sundials_message;
  // While a failed step is redone: the last two states the right-hand side was evaluated at (in a
  // failing Newton iteration, consecutive iterates), to name where it was working hardest.
  bool track_inputs = false;
  std::vector<double> last_input, previous_input;
};

// Newlines and runs of spaces folded: SUNDIALS' texts span lines.
std::string oneLine(const std::string& s) {
  std::string o;
  for (char ch : s) {
    const char c = ch == '\n' || ch == '\t' ? ' ' : ch;
    if (c == ' ' && !o.empty() && o.back() == ' ') continue;
    o += c;
  }
  while (!o.empty() && o.back() == ' ') o.pop_back();
  return o;
}

// SUNDIALS' error handler (ARKODE and CVODE share the signature): errors are kept for the
// exception's message; warnings (positive codes) are dropped, as they do not stop the run.
void keepSundialsMessage(int code, const char* module, const char* function, char* msg, void* data) {
  if (code >= 0) return;
  (void)function;
  static_cast<Bridge*>(data)->sundials_message = fmt::format("{}: {}", module, msg);
}

// Runs a callback's body for SUNDIALS: an exception becomes `code` (negative: unrecoverable,
// positive: recoverable, as SUNDIALS reads it) and its text is kept in the bridge. A recoverable
// callback that succeeds means SUNDIALS got past its earlier failure (an unrecoverable one ends
// the integration), so that reason is dropped.
template <class Body> int guarded(Bridge& b, const char* who, int code, Body&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    b.failure = fmt::format("{} threw: {}", who, e.what());
    return code;
  } catch (...) {
    b.failure = fmt::format("{} threw: unknown exception", who);
    return code;
  }
  if (code > 0) b.failure.clear();
  return 0;
}

// Right-hand-side callbacks: f, or the explicit or implicit part of an IMEX split.
constexpr char kRhsName[] = "the right-hand side";
constexpr char kExplicitName[] = "the explicit part";
constexpr char kImplicitName[] = "the implicit part";
template <void (OdeSystem::*Part)(double, const double*, double*), const char* Who>
int partFn(double t, N_Vector y, N_Vector ydot, void* data) {
  auto* b = static_cast<Bridge*>(data);
  if (b->track_inputs) {
    b->previous_input.swap(b->last_input);
    b->last_input.assign(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + N_VGetLength(y));
  }
  // Unrecoverable: SUNDIALS stops and reports it.
  return guarded(*b, Who, -1, [&] { (b->system->*Part)(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
}
constexpr auto rhsFn = partFn<&OdeSystem::rhs, kRhsName>;
constexpr auto explicitFn = partFn<&OdeSystem::explicitPart, kExplicitName>;
constexpr auto implicitFn = partFn<&OdeSystem::implicitPart, kImplicitName>;

// The ERK partner of an ARK pair's DIRK table: ARKODE_ARK324L2SA_DIRK_4_2_3 -> ARKODE_ARK324L2SA_ERK_4_2_3.
std::string erkPartner(const std::string& dirk) {
  const auto p = dirk.find("_DIRK_");
  if (dirk.rfind("ARKODE_ARK", 0) != 0 || p == std::string::npos)
    throw std::invalid_argument("IMEX needs the DIRK table of an ARK pair (ARKODE_ARK..._DIRK_...), not " + dirk);
  return dirk.substr(0, p) + "_ERK_" + dirk.substr(p + 6);
}

int stagePredictFn(double t, N_Vector z, void* data) {
  auto* b = static_cast<Bridge*>(data);
  if (b->extrapolation) b->extrapolation->predict(t, N_VGetArrayPointer(z), static_cast<std::size_t>(N_VGetLength(z)));
  return 0;
}

int jtimesFn(N_Vector v, N_Vector Jv, double t, N_Vector y, N_Vector fy, void* data, N_Vector) {
  auto* b = static_cast<Bridge*>(data);
  // No exception may cross SUNDIALS' C code: a failure is unrecoverable, with its text kept.
  return guarded(*b, "the Jacobian-vector product", -1, [&] {
    b->system->jacobianTimes(t, N_VGetArrayPointer(y), fy ? N_VGetArrayPointer(fy) : nullptr, N_VGetArrayPointer(v),
                             N_VGetArrayPointer(Jv));
  });
}

// Sparse Jacobian callback (ARKODE and CVODE share the signature): pattern and values of df_I/dy.
int jacFn(double t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  auto* b = static_cast<Bridge*>(data);
  return guarded(*b, "the Jacobian", -1, [&] {
    SparseMatrix::setPattern(J, *b->system->jacobianPattern());
    b->system->jacobianMatrix(t, N_VGetArrayPointer(y), SM_DATA_S(J));
  });
}

// Linear solver of the implicit stages: GMRES with the system's preconditioner, or KLU on the
// system's assembled Jacobian. Owns the SUNDIALS objects.
struct StageLinearSolver {
  std::unique_ptr<SparseMatrix> matrix;
  std::unique_ptr<KluSolver> klu;
  LinearSolver gmres;

  StageLinearSolver(OdeSystem& system, const Vector& y, const IntegratorOptions& o, const Context& ctx) {
    if (o.linear_solver == LinearSolverKind::KluDirect) {
      const CsrPattern* p = system.jacobianPattern();
      if (!p) throw std::invalid_argument("linear solver klu: this system does not assemble its Jacobian");
      matrix = std::make_unique<SparseMatrix>(*p, ctx);
      // Handed to the integrator, which initializes, factors and solves it.
      klu = std::make_unique<KluSolver>(*matrix, y, "KLU stage solver");
    } else {
      gmres = LinearSolver(SUNLinSol_SPGMR(y.get(), SUN_PREC_RIGHT, o.krylov_dimension, ctx.get()));
      if (!gmres.get()) throw SundialsError("SUNLinSol_SPGMR failed");
      if (SUNLinSol_SPGMRSetMaxRestarts(gmres.get(), o.krylov_restarts) != 0)
        throw SundialsError("SUNLinSol_SPGMRSetMaxRestarts failed");
    }
  }
  bool direct() const { return klu != nullptr; }
  SUNLinearSolver get() const { return klu ? klu->get() : gmres.get(); }
  SUNMatrix a() const { return matrix ? matrix->get() : nullptr; }
  // The direct solver reuses the Jacobian of the step start, so Newton is a modified Newton method
  // with linear convergence (~0.3 per iteration measured on the coarse aeroelastic test case,
  // where the smooth limiter's slope ratio varies fast with the state): it gets at least 30
  // (cheap) iterations per stage.
  int newtonIterations(const IntegratorOptions& o) const {
    return direct() ? std::max(o.max_nonlinear_iterations, 30) : o.max_nonlinear_iterations;
  }
};

int psetupFn(double t, N_Vector y, N_Vector, sunbooleantype jok, sunbooleantype* jcur, double gamma, void* data) {
  auto* b = static_cast<Bridge*>(data);
  // Recoverable: the integrator retries with a smaller step.
  return guarded(*b, "the preconditioner setup", 1, [&] {
    *jcur = b->system->preconditionerSetup(t, N_VGetArrayPointer(y), gamma, jok) ? SUNTRUE : SUNFALSE;
  });
}

int psolveFn(double, N_Vector, N_Vector, N_Vector r, N_Vector z, double, double, int, void* data) {
  auto* b = static_cast<Bridge*>(data);
  const int rc = guarded(*b, "the preconditioner solve", -1,
                         [&] { b->system->preconditionerSolve(N_VGetArrayPointer(r), N_VGetArrayPointer(z)); });
  if (rc == 0) b->preconditioner_solves++;
  return rc;
}

// The calls ARKStep and CVODE both have, by package: the base class below makes them in the
// same order for both, and names them "<prefix><suffix>" in its messages.
struct ArkStepApi {
  static constexpr const char* prefix = "ARKStep";
  static std::string flagName(int flag) {
    char* name = ARKStepGetReturnFlagName(flag);
    std::string s = name ? name : "unknown";
    std::free(name);
    return s;
  }
  static int evolve(void* mem, double t_out, N_Vector y, double* tret) {
    return ARKStepEvolve(mem, t_out, y, tret, ARK_NORMAL);
  }
  static void rhsEvaluations(void* mem, IntegratorStatistics& s) {
    ARKStepGetNumRhsEvals(mem, &s.rhs_explicit, &s.rhs_implicit);
  }
  static constexpr auto destroy = &ARKStepFree;
  static constexpr auto setUserData = &ARKStepSetUserData;
  static constexpr auto setErrHandlerFn = &ARKStepSetErrHandlerFn;
  static constexpr auto sStolerances = &ARKStepSStolerances;
  static constexpr auto sVtolerances = &ARKStepSVtolerances;
  static constexpr auto setMaxNumSteps = &ARKStepSetMaxNumSteps;
  static constexpr auto setInitStep = &ARKStepSetInitStep;
  static constexpr auto setMaxStep = &ARKStepSetMaxStep;
  static constexpr auto setStopTime = &ARKStepSetStopTime;
  static constexpr auto setLinearSolver = &ARKStepSetLinearSolver;
  static constexpr auto setJacFn = &ARKStepSetJacFn;
  static constexpr auto setJacEvalFrequency = &ARKStepSetJacEvalFrequency;
  static constexpr auto setPreconditioner = &ARKStepSetPreconditioner;
  static constexpr auto setJacTimes = &ARKStepSetJacTimes;
  static constexpr auto setEpsLin = &ARKStepSetEpsLin;
  static constexpr auto setMaxNonlinIters = &ARKStepSetMaxNonlinIters;
  static constexpr auto getNumSteps = &ARKStepGetNumSteps;
  static constexpr auto getNumErrTestFails = &ARKStepGetNumErrTestFails;
  static constexpr auto getNumNonlinSolvIters = &ARKStepGetNumNonlinSolvIters;
  static constexpr auto getNumNonlinSolvConvFails = &ARKStepGetNumNonlinSolvConvFails;
  static constexpr auto getNumLinIters = &ARKStepGetNumLinIters;
  static constexpr auto getNumLinConvFails = &ARKStepGetNumLinConvFails;
  static constexpr auto getNumPrecEvals = &ARKStepGetNumPrecEvals;
  static constexpr auto getNumJtimesEvals = &ARKStepGetNumJtimesEvals;
  static constexpr auto getNumJacEvals = &ARKStepGetNumJacEvals;
};

struct CvodeApi {
  static constexpr const char* prefix = "CVode";
  static std::string flagName(int flag) {
    char* name = CVodeGetReturnFlagName(flag);
    std::string s = name ? name : "unknown";
    std::free(name);
    return s;
  }
  static int evolve(void* mem, double t_out, N_Vector y, double* tret) { return CVode(mem, t_out, y, tret, CV_NORMAL); }
  static void rhsEvaluations(void* mem, IntegratorStatistics& s) { CVodeGetNumRhsEvals(mem, &s.rhs_implicit); }
  static constexpr auto destroy = &CVodeFree;
  static constexpr auto setUserData = &CVodeSetUserData;
  static constexpr auto setErrHandlerFn = &CVodeSetErrHandlerFn;
  static constexpr auto sStolerances = &CVodeSStolerances;
  static constexpr auto sVtolerances = &CVodeSVtolerances;
  static constexpr auto setMaxNumSteps = &CVodeSetMaxNumSteps;
  static constexpr auto setInitStep = &CVodeSetInitStep;
  static constexpr auto setMaxStep = &CVodeSetMaxStep;
  static constexpr auto setStopTime = &CVodeSetStopTime;
  static constexpr auto setLinearSolver = &CVodeSetLinearSolver;
  static constexpr auto setJacFn = &CVodeSetJacFn;
  static constexpr auto setJacEvalFrequency = &CVodeSetJacEvalFrequency;
  static constexpr auto setPreconditioner = &CVodeSetPreconditioner;
  static constexpr auto setJacTimes = &CVodeSetJacTimes;
  static constexpr auto setEpsLin = &CVodeSetEpsLin;
  static constexpr auto setMaxNonlinIters = &CVodeSetMaxNonlinIters;
  static constexpr auto getNumSteps = &CVodeGetNumSteps;
  static constexpr auto getNumErrTestFails = &CVodeGetNumErrTestFails;
  static constexpr auto getNumNonlinSolvIters = &CVodeGetNumNonlinSolvIters;
  static constexpr auto getNumNonlinSolvConvFails = &CVodeGetNumNonlinSolvConvFails;
  static constexpr auto getNumLinIters = &CVodeGetNumLinIters;
  static constexpr auto getNumLinConvFails = &CVodeGetNumLinConvFails;
  static constexpr auto getNumPrecEvals = &CVodeGetNumPrecEvals;
  static constexpr auto getNumJtimesEvals = &CVodeGetNumJtimesEvals;
  static constexpr auto getNumJacEvals = &CVodeGetNumJacEvals;
};

// What ARKODE and CVODE integrators share: the state vector and the callbacks' data, options,
// stage linear solver, stepping loop, statistics and error messages. The derived classes create
// the integrator memory and make the calls only their package has, in the order they always did.
template <class Api> class SundialsIntegrator : public Integrator {
public:
  ~SundialsIntegrator() override { Api::destroy(&mem_); }

  void advance(double t_out, double* y) final {
    bridge_.failure.clear();
    bridge_.sundials_message.clear();
    checkCommon(Api::setStopTime(mem_, t_out), "SetStopTime");
    double tret = t_;
    std::vector<double> y_start;
    if (canRetry()) y_start.assign(y_.data(), y_.data() + y_.size());
    const double t_start = t_;
    int flag = Api::evolve(mem_, t_out, y_.get(), &tret);
    if (flag < 0 && canRetry()) flag = retry(flag, t_start, y_start.data(), t_out, tret);
    if (flag < 0) {
      long steps = 0;
      Api::getNumSteps(mem_, &steps);
      throw SundialsError(fmt::format("{} failed: {} at t = {:.9g} after step {}{}{}{}{}", evolveName(),
                                      Api::flagName(flag), tret, steps, failureLocation(flag), failureHint(flag),
                                      bridge_.failure.empty() ? std::string() : "; " + bridge_.failure,
                                      bridge_.sundials_message.empty() ? std::string()
                                                                       : " (" + oneLine(bridge_.sundials_message) + ")"));
    }
    t_ = tret;
    std::copy(y_.data(), y_.data() + y_.size(), y);
  }
  double time() const final { return t_; }
  IntegratorStatistics statistics() const final {
    IntegratorStatistics s;
    Api::getNumSteps(mem_, &s.steps);
    Api::rhsEvaluations(mem_, s);
    Api::getNumErrTestFails(mem_, &s.error_test_failures);
    if (ls_) {  // implicit
      Api::getNumNonlinSolvIters(mem_, &s.nonlinear_iterations);
      Api::getNumNonlinSolvConvFails(mem_, &s.nonlinear_failures);
      Api::getNumLinIters(mem_, &s.linear_iterations);
      Api::getNumLinConvFails(mem_, &s.linear_failures);
      Api::getNumPrecEvals(mem_, &s.preconditioner_setups);
      Api::getNumJtimesEvals(mem_, &s.jacobian_times);
      Api::getNumJacEvals(mem_, &s.jacobian_evaluations);
    }
    s.preconditioner_solves = bridge_.preconditioner_solves;
    s.halved_steps = halved_steps_;
    s.substeps = substeps_;
    return s;
  }

protected:
  SundialsIntegrator(OdeSystem& system, double t0, const double* y0, const IntegratorOptions& o)
      : opt_(o), y_(static_cast<sunindextype>(system.size()), ctx_), t_(t0) {
    bridge_.system = &system;
    std::copy(y0, y0 + system.size(), y_.data());
  }

  // Throws "<call> failed: <FLAG>" on a negative flag.
  static void check(int flag, const char* call) {
    if (flag < 0) throw SundialsError(fmt::format("{} failed: {}", call, Api::flagName(flag)));
  }
  // The same for a call both packages have, named by what follows the package's prefix.
  static void checkCommon(int flag, const char* suffix) {
    if (flag < 0) throw SundialsError(fmt::format("{}{} failed: {}", Api::prefix, suffix, Api::flagName(flag)));
  }

  void setUserData() {
    checkCommon(Api::setUserData(mem_, &bridge_), "SetUserData");
    checkCommon(Api::setErrHandlerFn(mem_, keepSundialsMessage, &bridge_), "SetErrHandlerFn");
  }
  void setTolerances() {
    std::unique_ptr<Vector> scale;  // only for per-unknown tolerances (SUNDIALS copies it)
    if (opt_.atol_per_unknown) {
      scale = std::make_unique<Vector>(y_.size(), ctx_);
      if (!bridge_.system->unknownScales(scale->data())) scale.reset();
    }
    if (scale) {
      double* s = scale->data();
      for (sunindextype i = 0; i < scale->size(); ++i) s[i] *= opt_.atol;
      checkCommon(Api::sVtolerances(mem_, opt_.rtol, scale->get()), "SVtolerances");
    } else {
      checkCommon(Api::sStolerances(mem_, opt_.rtol, opt_.atol), "SStolerances");
    }
    checkCommon(Api::setMaxNumSteps(mem_, opt_.max_steps), "SetMaxNumSteps");
  }
  void setAdaptiveSteps() {
    if (opt_.dt > 0) checkCommon(Api::setInitStep(mem_, opt_.dt), "SetInitStep");
    if (opt_.max_step > 0) checkCommon(Api::setMaxStep(mem_, opt_.max_step), "SetMaxStep");
  }
  // Newton's linear solver: KLU with the system's Jacobian, or GMRES with its Jacobian products
  // and preconditioner (GMRES tolerance factor eps_lin unless the options give one).
  void attachLinearSolver(double eps_lin) {
    ls_ = std::make_unique<StageLinearSolver>(*bridge_.system, y_, opt_, ctx_);
    checkCommon(Api::setLinearSolver(mem_, ls_->get(), ls_->a()), "SetLinearSolver");
    if (ls_->direct()) {
      checkCommon(Api::setJacFn(mem_, jacFn), "SetJacFn");
      if (opt_.jacobian_eval_frequency > 0)
        checkCommon(Api::setJacEvalFrequency(mem_, opt_.jacobian_eval_frequency), "SetJacEvalFrequency");
    } else {
      checkCommon(Api::setPreconditioner(mem_, psetupFn, psolveFn), "SetPreconditioner");
      checkCommon(Api::setJacTimes(mem_, nullptr, jtimesFn), "SetJacTimes");
      checkCommon(Api::setEpsLin(mem_, opt_.linear_tolerance_factor > 0 ? opt_.linear_tolerance_factor : eps_lin),
                  "SetEpsLin");
    }
    checkCommon(Api::setMaxNonlinIters(mem_, ls_->newtonIterations(opt_)), "SetMaxNonlinIters");
  }
  const char* directDescription() const {
    return ls_ && ls_->direct() ? ", Newton with KLU on the assembled Jacobian" : "";
  }

  // Whether a failed advance() may be redone (fixed-step ARKODE), and redoing it from (t0, y0):
  // returns the new flag, tret the time reached.
  virtual bool canRetry() const { return false; }
  virtual int retry(int flag, double /*t0*/, const double* /*y0*/, double /*t_out*/, double& /*tret*/) {
    return flag;
  }

  IntegratorOptions opt_;
  Context ctx_;
  Vector y_;
  long halved_steps_ = 0, substeps_ = 0;
  std::unique_ptr<StageLinearSolver> ls_;
  Bridge bridge_;
  void* mem_ = nullptr;
  double t_ = 0.0;

private:
  // The failed call as advance()'s message names it, and a hint appended for some failures.
  virtual std::string evolveName() const = 0;
  virtual std::string failureHint(int /*flag*/) const { return ""; }
  virtual std::string failureLocation(int /*flag*/) const { return ""; }
};

class ArkodeIntegrator final : public SundialsIntegrator<ArkStepApi> {
public:
  ArkodeIntegrator(OdeSystem& system, double t0, const double* y0, const IntegratorOptions& o)
      : SundialsIntegrator(system, t0, y0, o) {
    const bool imex = o.kind == IntegratorKind::ArkodeImex;
    const bool implicit = o.kind == IntegratorKind::ArkodeDirk || imex;
    if (imex)
      mem_ = ARKStepCreate(explicitFn, implicitFn, t0, y_.get(), ctx_.get());
    else
      mem_ = ARKStepCreate(implicit ? nullptr : rhsFn, implicit ? rhsFn : nullptr, t0, y_.get(), ctx_.get());
    if (!mem_) throw SundialsError("ARKStepCreate failed");
    setUserData();
    if (imex) {
      table_ = o.table.empty() ? "ARKODE_ARK324L2SA_DIRK_4_2_3" : o.table;
      const std::string erk = erkPartner(table_);
      check(ARKStepSetTableName(mem_, table_.c_str(), erk.c_str()),
            ("ARKStepSetTableName(" + table_ + ", " + erk + ")").c_str());
    } else {
      table_ = o.table.empty() ? (implicit ? "ARKODE_ESDIRK324L2SA_4_2_3" : "ARKODE_BOGACKI_SHAMPINE_4_2_3") : o.table;
      check(implicit ? ARKStepSetTableName(mem_, table_.c_str(), "ARKODE_ERK_NONE")
                     : ARKStepSetTableName(mem_, "ARKODE_DIRK_NONE", table_.c_str()),
            ("ARKStepSetTableName(" + table_ + ")").c_str());
    }
    setTolerances();
    if (o.fixed_step)
      check(ARKStepSetFixedStep(mem_, o.dt), "ARKStepSetFixedStep");
    else
      setAdaptiveSteps();
    if (implicit) {
      attachLinearSolver(0.5);
      if (o.stage_extrapolation_order < 0 || o.stage_extrapolation_order > 2)
        throw std::invalid_argument("stage extrapolation order must be 0, 1 or 2");
      if (!(o.stage_extrapolation_weight > 0.0 && o.stage_extrapolation_weight <= 1.0))
        throw std::invalid_argument("stage extrapolation weight must be in (0, 1]");
      if (extrapolation_.enabled()) {
        bridge_.extrapolation = &extrapolation_;
        check(ARKStepSetStagePredictFn(mem_, stagePredictFn), "ARKStepSetStagePredictFn");
      }
    }
  }

  void rightHandSideChanged(double t, const double* y) override {
    if (extrapolation_.enabled()) extrapolation_.stepStart(t, y, static_cast<std::size_t>(y_.size()));
    std::copy(y, y + y_.size(), y_.data());
    check(ARKStepReset(mem_, t, y_.get()), "ARKStepReset");
    t_ = t;
  }
  ExtrapolationHistory extrapolationHistory() const override { return extrapolation_.history(); }
  void setExtrapolationHistory(ExtrapolationHistory h) override {
    if (extrapolation_.enabled()) extrapolation_.setHistory(std::move(h));
  }
  std::string description() const override {
    return fmt::format("ARKODE ARKStep {} ({}{}{})", table_,
                       opt_.fixed_step ? "fixed dt = " : "adaptive, rtol = ", opt_.fixed_step ? opt_.dt : opt_.rtol,
                       directDescription());
  }

private:
  bool canRetry() const override { return opt_.fixed_step && opt_.max_step_halvings > 0 && ls_ != nullptr; }
  // A fixed step cannot shrink inside ARKODE, so a stage Newton failure (a fast transient: the
  // impulsive start, the Roe flux's sharper Jacobian, large outer cells) would end the run. The
  // step is redone from its start as 2, 4, then 8 equal substeps; the coupling schemes see one
  // step from t0 to t_out either way (their mesh motion is a function of time).
  int retry(int flag, double t0, const double* y0, double t_out, double& tret) override {
    bridge_.track_inputs = true;
    struct Suspension {  // the trivial predictor for the substeps, restored however retry ends
      StageExtrapolation& e;
      explicit Suspension(StageExtrapolation& x) : e(x) { e.suspend(true); }
      ~Suspension() { e.suspend(false); }
    } suspension{extrapolation_};
    bridge_.last_input.clear();
    bridge_.previous_input.clear();
    for (int k = 1; k <= opt_.max_step_halvings && flag == ARK_CONV_FAILURE; ++k) {
      const int pieces = 1 << k;
      std::copy(y0, y0 + y_.size(), y_.data());
      check(ARKStepReset(mem_, t0, y_.get()), "ARKStepReset");
      check(ARKStepSetFixedStep(mem_, std::min(opt_.dt, t_out - t0) / pieces), "ARKStepSetFixedStep");
      check(ARKStepSetStopTime(mem_, t_out), "ARKStepSetStopTime");
      bridge_.failure.clear();
      bridge_.sundials_message.clear();
      flag = ARKStepEvolve(mem_, t_out, y_.get(), &tret, ARK_NORMAL);
      if (flag >= 0) {
        ++halved_steps_;
        substeps_ += pieces;
      }
    }
    bridge_.track_inputs = false;
    check(ARKStepSetFixedStep(mem_, opt_.dt), "ARKStepSetFixedStep");
    return flag;
  }
  std::string evolveName() const override { return "ARKStepEvolve (" + table_ + ")"; }
  // Where the last Newton iteration of a failed, redone step changed the state most (weighted as
  // ARKODE's tolerances weigh it), from the last two right-hand-side evaluations.
  std::string failureLocation(int flag) const override {
    const auto& a = bridge_.last_input;
    const auto& b = bridge_.previous_input;
    if (flag != ARK_CONV_FAILURE || a.size() != b.size() || a.empty()) return "";
    Vector w(y_.size(), ctx_);
    if (ARKStepGetErrWeights(mem_, w.get()) != ARK_SUCCESS) return "";
    const double* ww = w.data();
    std::size_t worst = 0;
    double largest = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double d = std::fabs(a[i] - b[i]) * ww[i];
      if (d > largest) {
        largest = d;
        worst = i;
      }
    }
    if (!(largest > 0.0)) return "";
    const std::string what = bridge_.system->describeUnknown(worst);
    return what.empty() ? "" : fmt::format("; the last Newton iteration's largest change: {}", what);
  }
  std::string failureHint(int flag) const override {
    // A fixed step cannot be cut, and the direct solver's Newton keeps the Jacobian of the step
    // start (modified Newton), which a fast transient such as an impulsive start can defeat.
    const bool hint = flag == ARK_CONV_FAILURE && opt_.fixed_step && ls_ && ls_->direct();
    return hint ? " (KLU direct reuses the Jacobian of the step start; try time.adaptive = true, a smaller step or "
                  "time.linear_solver = gmres)"
                : "";
  }
  std::string table_;
  StageExtrapolation extrapolation_{opt_.stage_extrapolation_order, opt_.stage_extrapolation_weight};
};

class CvodeIntegrator final : public SundialsIntegrator<CvodeApi> {
public:
  CvodeIntegrator(OdeSystem& system, double t0, const double* y0, const IntegratorOptions& o)
      : SundialsIntegrator(system, t0, y0, o) {
    mem_ = CVodeCreate(CV_BDF, ctx_.get());
    if (!mem_) throw SundialsError("CVodeCreate failed");
    check(CVodeInit(mem_, rhsFn, t0, y_.get()), "CVodeInit");
    setUserData();
    setTolerances();
    setAdaptiveSteps();  // CVODE is always adaptive
    attachLinearSolver(0.05);
    if (o.max_order > 0) check(CVodeSetMaxOrd(mem_, o.max_order), "CVodeSetMaxOrd");
  }

  void rightHandSideChanged(double t, const double*) override {
    if (t != t_)
      throw SundialsError(fmt::format("CVODE: right-hand side changed at t = {} but the solution is at {}", t, t_));
  }
  std::string description() const override {
    return fmt::format("CVODE BDF (adaptive, rtol = {}, max order {}{})", opt_.rtol,
                       opt_.max_order > 0 ? opt_.max_order : 5, directDescription());
  }

private:
  std::string evolveName() const override { return "CVode (BDF)"; }
};

}  // namespace

const char* toString(IntegratorKind k) { return integratorNames().name(k); }
const char* toString(LinearSolverKind k) { return linearSolverNames().name(k); }

std::unique_ptr<Integrator> makeIntegrator(OdeSystem& system, double t0, const double* y0,
                                           const IntegratorOptions& options) {
  if (options.kind == IntegratorKind::CvodeBdf) return std::make_unique<CvodeIntegrator>(system, t0, y0, options);
  return std::make_unique<ArkodeIntegrator>(system, t0, y0, options);
}

const std::vector<std::string>& arkodeDirkTableNames() {
  static const std::vector<std::string> names{
      "ARKODE_SDIRK_2_1_2",           "ARKODE_BILLINGTON_3_3_2",      "ARKODE_TRBDF2_3_3_2",
      "ARKODE_KVAERNO_4_2_3",         "ARKODE_ARK324L2SA_DIRK_4_2_3", "ARKODE_CASH_5_2_4",
      "ARKODE_CASH_5_3_4",            "ARKODE_SDIRK_5_3_4",           "ARKODE_KVAERNO_5_3_4",
      "ARKODE_ARK436L2SA_DIRK_6_3_4", "ARKODE_KVAERNO_7_4_5",         "ARKODE_ARK548L2SA_DIRK_8_4_5",
      "ARKODE_ARK437L2SA_DIRK_7_3_4", "ARKODE_ARK548L2SAb_DIRK_8_4_5", "ARKODE_ESDIRK324L2SA_4_2_3",
      "ARKODE_ESDIRK325L2SA_5_2_3",   "ARKODE_ESDIRK32I5L2SA_5_2_3",  "ARKODE_ESDIRK436L2SA_6_3_4",
      "ARKODE_ESDIRK43I6L2SA_6_3_4",  "ARKODE_QESDIRK436L2SA_6_3_4",  "ARKODE_ESDIRK437L2SA_7_3_4",
      "ARKODE_ESDIRK547L2SA_7_4_5",   "ARKODE_ESDIRK547L2SA2_7_4_5"};
  return names;
}

const std::vector<std::string>& arkodeErkTableNames() {
  static const std::vector<std::string> names{
      "ARKODE_HEUN_EULER_2_1_2",     "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3",
      "ARKODE_ZONNEVELD_5_3_4",      "ARKODE_ARK436L2SA_ERK_6_3_4",   "ARKODE_SAYFY_ABURUB_6_3_4",
      "ARKODE_CASH_KARP_6_4_5",      "ARKODE_FEHLBERG_6_4_5",         "ARKODE_DORMAND_PRINCE_7_4_5",
      "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_VERNER_8_5_6",           "ARKODE_FEHLBERG_13_7_8",
      "ARKODE_KNOTH_WOLKE_3_3",      "ARKODE_ARK437L2SA_ERK_7_3_4",   "ARKODE_ARK548L2SAb_ERK_8_4_5"};
  return names;
}

}  // namespace aeromol::time
