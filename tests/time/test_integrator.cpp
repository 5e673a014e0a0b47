// time::KluSolver on a small made-up sparse system (solve, refactor, errors), and the SUNDIALS
// integrators on a made-up oscillator: accuracy with GMRES and KLU stage solves, and error
// messages that keep the text of an exception thrown in a callback (and no stale one).
#define BOOST_TEST_MODULE integrator
#include <boost/test/unit_test.hpp>

#include "time/Integrator.hpp"
#include "time/KluSolver.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

using namespace aeromol;

namespace {

// 1-D Laplacian tridiag(-1, diagonal, -1) of size n.
std::unique_ptr<time::SparseMatrix> laplacian(std::size_t n, double diagonal, const time::Context& ctx) {
  time::CsrPattern p;
  p.row_start.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) p.column.push_back(static_cast<std::int64_t>(i - 1));
    p.column.push_back(static_cast<std::int64_t>(i));
    if (i + 1 < n) p.column.push_back(static_cast<std::int64_t>(i + 1));
    p.row_start.push_back(static_cast<std::int64_t>(p.column.size()));
  }
  auto A = std::make_unique<time::SparseMatrix>(p, ctx);
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = p.row_start[i]; k < p.row_start[i + 1]; ++k)
      A->values()[k] = p.column[static_cast<std::size_t>(k)] == static_cast<std::int64_t>(i) ? diagonal : -1.0;
  return A;
}

// Largest |x - x_exact| after solving A x = A x_exact.
double solveError(time::KluSolver& klu, const time::SparseMatrix& A, const std::vector<double>& exact,
                  const time::Context& ctx) {
  const auto n = static_cast<sunindextype>(exact.size());
  time::Vector x(n, ctx), b(n, ctx);
  A.multiply(exact.data(), b.data());
  BOOST_TEST(klu.solve(A, x, b) == 0);
  double e = 0.0;
  for (sunindextype i = 0; i < n; ++i) e = std::max(e, std::abs(x.data()[i] - exact[static_cast<std::size_t>(i)]));
  return e;
}

std::string failureOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const time::SundialsError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

struct NotAStdException {};

// y1' = y2, y2' = -y1: y = (sin t, cos t) from (0, 1). Every part of the OdeSystem contract, with
// made-up failures on request.
struct Oscillator final : time::OdeSystem {
  double fail_after = std::numeric_limits<double>::infinity();  // rhs throws for t > fail_after
  bool fail_unknown = false;                                    // ... something that is not a std::exception
  int psetup_failures = 0;                                      // the first preconditioner setups throw
  int psetup_calls = 0;
  bool jacobian_fails = false;
  bool jtimes_fails = false, psolve_fails = false;  // the Jacobian-vector product / preconditioner solve throw
  double gamma = 0.0;
  time::CsrPattern pattern{{0, 2, 4}, {0, 1, 0, 1}};

  std::size_t size() const override { return 2; }
  void rhs(double t, const double* y, double* ydot) override {
    if (t > fail_after) {
      if (fail_unknown) throw NotAStdException{};
      throw std::runtime_error("made-up failure");
    }
    ydot[0] = y[1];
    ydot[1] = -y[0];
  }
  void jacobianTimes(double, const double*, const double*, const double* v, double* Jv) override {
    if (jtimes_fails) throw std::runtime_error("made-up Jv failure");
    Jv[0] = v[1];
    Jv[1] = -v[0];
  }
  bool preconditionerSetup(double, const double*, double g, bool) override {
    if (psetup_calls++ < psetup_failures) throw std::runtime_error("made-up preconditioner failure");
    gamma = g;
    return true;
  }
  // Exact: (I - gamma J)^{-1} r.
  void preconditionerSolve(const double* r, double* z) override {
    if (psolve_fails) throw std::runtime_error("made-up psolve failure");
    const double det = 1.0 + gamma * gamma;
    z[0] = (r[0] + gamma * r[1]) / det;
    z[1] = (r[1] - gamma * r[0]) / det;
  }
  const time::CsrPattern* jacobianPattern() override { return &pattern; }
  void jacobianMatrix(double, const double*, double* v) override {
    if (jacobian_fails) throw std::runtime_error("made-up Jacobian failure");
    v[0] = 0.0, v[1] = 1.0, v[2] = -1.0, v[3] = 0.0;
  }
};

// The oscillator at amplitude 1e-8, which says so through unknownScales: a scalar atol of 1e-10
// is then a loose 1 % of the state, a per-unknown one is not.
struct TinyOscillator final : time::OdeSystem {
  static constexpr double amplitude = 1e-8;
  Oscillator unit;
  std::size_t size() const override { return 2; }
  void rhs(double t, const double* y, double* ydot) override { unit.rhs(t, y, ydot); }
  void jacobianTimes(double t, const double* y, const double* fy, const double* v, double* Jv) override {
    unit.jacobianTimes(t, y, fy, v, Jv);
  }
  bool preconditionerSetup(double t, const double* y, double g, bool ok) override {
    return unit.preconditionerSetup(t, y, g, ok);
  }
  void preconditionerSolve(const double* r, double* z) override { unit.preconditionerSolve(r, z); }
  const time::CsrPattern* jacobianPattern() override { return unit.jacobianPattern(); }
  void jacobianMatrix(double t, const double* y, double* v) override { unit.jacobianMatrix(t, y, v); }
  bool unknownScales(double* scale) const override {
    scale[0] = scale[1] = amplitude;
    return true;
  }
};

// A pendulum y1' = y2, y2' = -sin y1: nonlinear, so that the stage Newton iteration's count depends
// on its first iterate. The preconditioner is the exact inverse of I - gamma J at its setup state.
struct Pendulum final : time::OdeSystem {
  double gamma = 0.0, cos_setup = 1.0;
  std::size_t size() const override { return 2; }
  void rhs(double, const double* y, double* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -std::sin(y[0]);
  }
  void jacobianTimes(double, const double* y, const double*, const double* v, double* Jv) override {
    Jv[0] = v[1];
    Jv[1] = -std::cos(y[0]) * v[0];
  }
  bool preconditionerSetup(double, const double* y, double g, bool) override {
    gamma = g;
    cos_setup = std::cos(y[0]);
    return true;
  }
  void preconditionerSolve(const double* r, double* z) override {
    const double det = 1.0 + gamma * gamma * cos_setup;
    z[0] = (r[0] + gamma * r[1]) / det;
    z[1] = (r[1] - gamma * cos_setup * r[0]) / det;
  }
};

time::IntegratorOptions options(time::IntegratorKind kind, time::LinearSolverKind ls = time::LinearSolverKind::Gmres) {
  time::IntegratorOptions o;
  o.kind = kind;
  o.linear_solver = ls;
  o.dt = 0.01;
  return o;
}

const std::vector<time::IntegratorOptions>& everyIntegrator() {
  static const std::vector<time::IntegratorOptions> all = {
      options(time::IntegratorKind::ArkodeErk),
      options(time::IntegratorKind::ArkodeDirk),
      options(time::IntegratorKind::ArkodeDirk, time::LinearSolverKind::KluDirect),
      options(time::IntegratorKind::ArkodeImex),
      options(time::IntegratorKind::CvodeBdf),
      options(time::IntegratorKind::CvodeBdf, time::LinearSolverKind::KluDirect)};
  return all;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(klu_solver)

BOOST_AUTO_TEST_CASE(laplacian_solve_and_refactor) {
  for (auto ordering : {time::KluOrdering::Colamd, time::KluOrdering::Amd, time::KluOrdering::Natural}) {
    BOOST_TEST_CONTEXT("ordering " << static_cast<int>(ordering)) {
      time::Context ctx;
      const std::size_t n = 12;
      auto A = laplacian(n, 2.0, ctx);
      time::Vector tmpl(static_cast<sunindextype>(n), ctx);
      time::KluSolver klu(*A, tmpl, "test KLU", ordering);
      BOOST_TEST(klu.luNonzeros() == 0);
      std::vector<double> exact(n);
      for (std::size_t i = 0; i < n; ++i) exact[i] = std::sin(1.0 + static_cast<double>(i)) + 0.5;
      BOOST_TEST(klu.factor(*A) == 0);
      BOOST_TEST(klu.luNonzeros() >= A->nnz());
      BOOST_TEST(solveError(klu, *A, exact, ctx) < 1e-12);
      // New values on the same pattern (numeric refactorization), made unsymmetric.
      for (sunindextype k = 0; k < A->nnz(); ++k) A->values()[k] *= 1.0 + 0.1 * static_cast<double>(k % 3);
      A->values()[0] += 1.0;
      BOOST_TEST(klu.factor(*A) == 0);
      BOOST_TEST(solveError(klu, *A, exact, ctx) < 1e-12);
    }
  }
}

BOOST_AUTO_TEST_CASE(errors_name_the_call_and_the_site) {
  time::Context ctx;
  auto A = laplacian(4, 0.0, ctx);
  std::fill(A->values(), A->values() + A->nnz(), 0.0);  // singular
  time::Vector tmpl(4, ctx);
  time::KluSolver klu(*A, tmpl, "test KLU");
  const std::string msg = failureOf([&] { klu.factor(*A); });
  BOOST_TEST(contains(msg, "SUNLinSolSetup(test KLU) failed"), msg);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(integrator)

BOOST_AUTO_TEST_CASE(oscillator_accuracy) {
  for (auto o : everyIntegrator()) {
    BOOST_TEST_CONTEXT(time::toString(o.kind) << " " << time::toString(o.linear_solver)) {
      o.fixed_step = false;
      o.rtol = 1e-8;
      o.atol = 1e-10;
      Oscillator sys;
      const double y0[2] = {0.0, 1.0};
      auto integ = time::makeIntegrator(sys, 0.0, y0, o);
      double y[2];
      integ->advance(1.0, y);
      BOOST_TEST(integ->time() == 1.0);
      BOOST_TEST(std::abs(y[0] - std::sin(1.0)) < 1e-5);
      BOOST_TEST(std::abs(y[1] - std::cos(1.0)) < 1e-5);
    }
  }
}

// time.atol_scaling = per-unknown: atol_i = atol s_i from the system's unknownScales (SVtolerances).
BOOST_AUTO_TEST_CASE(per_unknown_absolute_tolerance_follows_the_unknowns_size) {
  for (auto o : everyIntegrator()) {
    BOOST_TEST_CONTEXT(time::toString(o.kind) << " " << time::toString(o.linear_solver)) {
      o.fixed_step = false;
      o.rtol = 1e-8;
      o.atol = 1e-10;
      double error[2];
      for (int scaled = 0; scaled < 2; ++scaled) {
        o.atol_per_unknown = scaled == 1;
        TinyOscillator sys;
        const double y0[2] = {0.0, TinyOscillator::amplitude};
        auto integ = time::makeIntegrator(sys, 0.0, y0, o);
        double y[2];
        integ->advance(3.0, y);
        error[scaled] = std::hypot(y[0] - TinyOscillator::amplitude * std::sin(3.0),
                                   y[1] - TinyOscillator::amplitude * std::cos(3.0)) /
                        TinyOscillator::amplitude;
      }
      BOOST_TEST_MESSAGE("relative error, scalar atol " << error[0] << ", per-unknown " << error[1]);
      BOOST_TEST(error[0] > 1e-5);  // the scalar atol is 1 % of the state: loose
      BOOST_TEST(error[1] < 1e-5);  // with atol 1e-18 the rtol of 1e-8 rules
      BOOST_TEST(error[1] < error[0] / 10);
    }
  }
}

BOOST_AUTO_TEST_CASE(rhs_exception_text_reaches_the_message) {
  for (const auto& o : everyIntegrator()) {
    BOOST_TEST_CONTEXT(time::toString(o.kind) << " " << time::toString(o.linear_solver)) {
      Oscillator sys;
      sys.fail_after = 0.5;
      const double y0[2] = {0.0, 1.0};
      auto integ = time::makeIntegrator(sys, 0.0, y0, o);
      double y[2];
      const std::string msg = failureOf([&] { integ->advance(1.0, y); });
      // RHSFUNC_FAIL, or CONV_FAILURE where ARKODE's fixed step cannot be cut.
      BOOST_TEST(contains(msg, "failed: "), msg);
      BOOST_TEST(contains(msg, "threw: made-up failure"), msg);
      // SUNDIALS' own text is in the one line (its error handler keeps it instead of printing it).
      BOOST_TEST((contains(msg, " (ARKODE: ") || contains(msg, " (CVODE: ")), msg);
      BOOST_TEST(!contains(msg, "\n"), msg);
    }
  }
}

BOOST_AUTO_TEST_CASE(unknown_exception_and_jacobian_failure) {
  const double y0[2] = {0.0, 1.0};
  double y[2];
  {
    Oscillator sys;
    sys.fail_after = 0.5;
    sys.fail_unknown = true;
    auto integ = time::makeIntegrator(sys, 0.0, y0, options(time::IntegratorKind::ArkodeErk));
    const std::string msg = failureOf([&] { integ->advance(1.0, y); });
    BOOST_TEST(contains(msg, "the right-hand side threw: unknown exception"), msg);
  }
  {
    Oscillator sys;
    sys.jacobian_fails = true;
    auto integ =
        time::makeIntegrator(sys, 0.0, y0, options(time::IntegratorKind::CvodeBdf, time::LinearSolverKind::KluDirect));
    const std::string msg = failureOf([&] { integ->advance(1.0, y); });
    BOOST_TEST(contains(msg, "the Jacobian threw: made-up Jacobian failure"), msg);
  }
}

BOOST_AUTO_TEST_CASE(krylov_callbacks_keep_their_reason) {
  // An exception in J v or in the preconditioner solve must not cross SUNDIALS' C code: it ends
  // the integration with its text in the message (before, it was undefined behaviour).
  const double y0[2] = {0.0, 1.0};
  double y[2];
  for (int which = 0; which < 2; ++which)
    for (auto kind : {time::IntegratorKind::ArkodeDirk, time::IntegratorKind::CvodeBdf}) {
      Oscillator sys;
      (which == 0 ? sys.jtimes_fails : sys.psolve_fails) = true;
      auto integ = time::makeIntegrator(sys, 0.0, y0, options(kind));
      const std::string msg = failureOf([&] { integ->advance(1.0, y); });
      BOOST_TEST(contains(msg, which == 0 ? "the Jacobian-vector product threw: made-up Jv failure"
                                          : "the preconditioner solve threw: made-up psolve failure"),
                 msg);
    }
}

BOOST_AUTO_TEST_CASE(preconditioner_failure_reason) {
  const double y0[2] = {0.0, 1.0};
  double y[2];
  for (auto kind : {time::IntegratorKind::ArkodeDirk, time::IntegratorKind::CvodeBdf}) {
    BOOST_TEST_CONTEXT(time::toString(kind)) {
      auto o = options(kind);
      o.fixed_step = false;
      {
        // Every setup fails: the reason of the last one is in the message.
        Oscillator sys;
        sys.psetup_failures = 1000000;
        auto integ = time::makeIntegrator(sys, 0.0, y0, o);
        const std::string msg = failureOf([&] { integ->advance(1.0, y); });
        BOOST_TEST(contains(msg, "the preconditioner setup threw: made-up preconditioner failure"), msg);
      }
      {
        // The first setup fails, SUNDIALS recovers, and a later failure of another kind (too
        // many steps) must not carry the recovered one's reason.
        Oscillator sys;
        sys.psetup_failures = 1;
        o.max_steps = 20;
        auto integ = time::makeIntegrator(sys, 0.0, y0, o);
        const std::string msg = failureOf([&] { integ->advance(1e6, y); });
        BOOST_TEST(sys.psetup_calls > 1);
        BOOST_TEST(contains(msg, "TOO_MUCH_WORK"), msg);
        BOOST_TEST(!contains(msg, "threw"), msg);
      }
    }
  }
}

// time.stage_extrapolation: the coupling schemes' protocol (a reset at every step boundary, one
// fixed step per advance). The extrapolated first iterates need fewer Newton iterations, give the
// same solution within the stage tolerance, and a new integrator handed the history continues
// bit for bit as the first one does (a restart), which it does not without the history.
BOOST_AUTO_TEST_CASE(stage_extrapolation_starts_newton_nearer_and_restarts_bitwise) {
  const double y0[2] = {2.5, 0.0};  // a large swing: the pendulum is far from linear
  const int steps = 40, restart_at = 20;
  auto march = [&](time::Integrator& integ, double* y, int from, int to) {
    for (int n = from; n < to; ++n) {
      integ.rightHandSideChanged(n * 0.1, y);
      integ.advance((n + 1) * 0.1, y);
    }
  };
  auto optionsOf = [](int order, double weight) {
    auto o = options(time::IntegratorKind::ArkodeDirk);
    o.dt = 0.1;
    o.rtol = 1e-8;
    o.atol = 1e-10;
    o.stage_extrapolation_order = order;
    o.stage_extrapolation_weight = weight;
    return o;
  };
  Pendulum sys;
  double trivial[2] = {y0[0], y0[1]};
  auto a = time::makeIntegrator(sys, 0.0, y0, optionsOf(0, 1.0));
  march(*a, trivial, 0, steps);
  BOOST_TEST(a->extrapolationHistory().times.empty());
  const long trivial_newton = a->statistics().nonlinear_iterations;
  for (const auto& [order, weight] : std::vector<std::pair<int, double>>{{1, 1.0}, {2, 1.0}, {1, 0.7}, {2, 0.7}}) {
    BOOST_TEST_CONTEXT("order " << order << ", weight " << weight) {
      double y[2] = {y0[0], y0[1]};
      auto b = time::makeIntegrator(sys, 0.0, y0, optionsOf(order, weight));
      march(*b, y, 0, restart_at);
      const auto history = b->extrapolationHistory();
      BOOST_TEST(history.times.size() == static_cast<std::size_t>(order + 1));
      BOOST_TEST(history.times.back() == (restart_at - 1) * 0.1);
      const double y_restart[2] = {y[0], y[1]};
      march(*b, y, restart_at, steps);
      const long newton = b->statistics().nonlinear_iterations;
      BOOST_TEST(newton < trivial_newton, newton << " Newton iterations against " << trivial_newton);
      // Within a tenth of the stage tolerance of the trivial predictor's answer (measured: 1e-11).
      BOOST_TEST(std::abs(y[0] - trivial[0]) < 0.1 * optionsOf(order, weight).rtol);
      BOOST_TEST(std::abs(y[1] - trivial[1]) < 0.1 * optionsOf(order, weight).rtol);

      double resumed[2] = {y_restart[0], y_restart[1]};
      auto c = time::makeIntegrator(sys, restart_at * 0.1, y_restart, optionsOf(order, weight));
      c->setExtrapolationHistory(history);
      march(*c, resumed, restart_at, steps);
      BOOST_TEST(resumed[0] == y[0]);
      BOOST_TEST(resumed[1] == y[1]);
      double fresh[2] = {y_restart[0], y_restart[1]};
      auto d = time::makeIntegrator(sys, restart_at * 0.1, y_restart, optionsOf(order, weight));
      march(*d, fresh, restart_at, steps);
      BOOST_TEST((fresh[0] != y[0] || fresh[1] != y[1]));
    }
  }
}

BOOST_AUTO_TEST_CASE(reason_is_cleared_at_each_advance) {
  Oscillator sys;
  sys.fail_after = 0.5;
  auto o = options(time::IntegratorKind::ArkodeErk);
  o.max_steps = 1000;
  const double y0[2] = {0.0, 1.0};
  double y[2];
  auto integ = time::makeIntegrator(sys, 0.0, y0, o);
  std::string msg = failureOf([&] { integ->advance(1.0, y); });
  BOOST_TEST(contains(msg, "made-up failure"), msg);
  sys.fail_after = std::numeric_limits<double>::infinity();
  msg = failureOf([&] { integ->advance(100.0, y); });  // 1000 steps of 0.01 do not get there
  BOOST_TEST(contains(msg, "TOO_MUCH_WORK"), msg);
  BOOST_TEST(!contains(msg, "made-up"), msg);
}

BOOST_AUTO_TEST_SUITE_END()
