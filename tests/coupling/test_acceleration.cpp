// Interface accelerations of the subiterated coupling (coupling/InterfaceAcceleration) on small
// made-up fixed-point problems q = H(q): bit-for-bit equivalence with the former inline loop of
// AeroelasticMarch::step(), the methods' known convergence on linear maps, startStep() forgetting
// the previous step, and the name table.
#define BOOST_TEST_MODULE acceleration
#include <boost/test/unit_test.hpp>

#include "coupling/ConvergenceMeasure.hpp"
#include "coupling/InterfaceAcceleration.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

using namespace aeromol::coupling;

namespace {

using Map = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

struct Run {
  std::vector<Eigen::VectorXd> iterates;  // q_0, q_1, ...: one more than the subiterations accelerated
  bool converged = false;
  int accelerated() const { return static_cast<int>(iterates.size()) - 1; }
};

// Verbatim copy of the former inline loop (one time step), with x_np1.head(mi) -> H(q) and the
// throw -> return unconverged. m caps the IQN-ILS columns (the inline code: the interface size).
const auto referenceStep = [](InterfaceAccelerationKind acceleration, const Map& H, const Eigen::VectorXd& q0,
                              double coupling_tolerance, int max_subiterations, std::size_t m) {
  using Kind = InterfaceAccelerationKind;
  const auto mi = q0.size();
  Run run{{q0}, false};
  std::vector<Eigen::VectorXd> dr, dh;
  Eigen::VectorXd q = q0, r_prev, h_prev;
  double omega = 1.0;
  for (int k = 1;; ++k) {
    const Eigen::VectorXd h = H(q), r = h - q;
    if (r.norm() <= coupling_tolerance * h.norm()) {
      run.converged = true;
      return run;
    }
    if (k >= max_subiterations) return run;
    Eigen::VectorXd q_next;
    if (acceleration == Kind::IqnIls && k > 1) {
      dr.insert(dr.begin(), r - r_prev);
      dh.insert(dh.begin(), h - h_prev);
      const auto cols = static_cast<Eigen::Index>(std::min<std::size_t>(dr.size(), m));
      Eigen::MatrixXd V(mi, cols), W(mi, cols);
      for (Eigen::Index c = 0; c < cols; ++c) {
        V.col(c) = dr[static_cast<std::size_t>(c)];
        W.col(c) = dh[static_cast<std::size_t>(c)];
      }
      const Eigen::VectorXd alpha = V.colPivHouseholderQr().solve(-r);
      q_next = h + W * alpha;
    } else if (acceleration == Kind::Aitken && k > 1) {
      const Eigen::VectorXd d = r - r_prev;
      if (d.squaredNorm() > 0) omega = -omega * r_prev.dot(d) / d.squaredNorm();
      q_next = q + omega * r;
    } else {
      q_next = q + (acceleration == Kind::None ? 1.0 : omega) * r;
    }
    r_prev = r;
    h_prev = h;
    q = q_next;
    run.iterates.push_back(q);
  }
};

// The same time step driven through the strategy, the way AeroelasticMarch::step() would.
Run acceleratedStep(InterfaceAcceleration& acceleration, const Map& H, const Eigen::VectorXd& q0,
                    double coupling_tolerance, int max_subiterations) {
  const RelativeConvergence convergence{coupling_tolerance};
  acceleration.startStep();
  Run run{{q0}, false};
  Eigen::VectorXd q = q0;
  for (int k = 1;; ++k) {
    const Eigen::VectorXd h = H(q);
    if (convergence.converged(q, h)) {
      run.converged = true;
      return run;
    }
    if (k >= max_subiterations) return run;
    q = acceleration.next(q, h);
    run.iterates.push_back(q);
  }
}

void requireIdentical(const Run& a, const Run& b) {
  BOOST_TEST(a.converged == b.converged);
  BOOST_REQUIRE_EQUAL(a.iterates.size(), b.iterates.size());
  for (std::size_t i = 0; i < a.iterates.size(); ++i) {
    BOOST_REQUIRE_EQUAL(a.iterates[i].size(), b.iterates[i].size());
    BOOST_TEST((a.iterates[i] == b.iterates[i]),
               "iterate " << i << " differs: " << (a.iterates[i] - b.iterates[i]).norm());
  }
}

// H(q) = A q + b + eps sin(q): a contraction with a mild nonlinearity.
Map nonlinearMap(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double eps) {
  return
      [A, b, eps](const Eigen::VectorXd& q) -> Eigen::VectorXd { return A * q + b + eps * q.array().sin().matrix(); };
}

Map linearMap(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  return [A, b](const Eigen::VectorXd& q) -> Eigen::VectorXd { return A * q + b; };
}

// A = S diag(lambda) S^-1 (non-normal), b such that q_star is the fixed point.
Eigen::MatrixXd withEigenvalues(const Eigen::VectorXd& lambda) {
  const auto n = lambda.size();
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) S(i, j) = 0.3 * static_cast<double>(i + 2 * j) / static_cast<double>(n);
  return S * lambda.asDiagonal() * S.inverse();
}

struct Problem {
  const char* label;
  Map step1, step2;
  Eigen::VectorXd q0;
};

std::vector<Problem> nonlinearProblems() {
  Eigen::MatrixXd A2(2, 2), A3(3, 3);
  A2 << 0.55, 0.30, -0.25, 0.45;
  A3 << 0.5, 0.2, -0.1, -0.3, 0.6, 0.2, 0.1, -0.2, 0.7;
  Eigen::VectorXd b2(2), c2(2), b3(3), c3(3), q2(2), q3(3);
  b2 << 1.0, -0.5;
  c2 << 1.1, -0.4;  // the next time step: loads changed a little
  b3 << 0.3, -1.2, 0.8;
  c3 << 0.35, -1.1, 0.9;
  q2 << 0.2, 0.1;
  q3 << -0.1, 0.4, 0.2;
  return {{"2-D", nonlinearMap(A2, b2, 0.1), nonlinearMap(A2, c2, 0.1), q2},
          {"3-D", nonlinearMap(A3, b3, 0.1), nonlinearMap(A3, c3, 0.1), q3},
          {"3-D, stronger nonlinearity", nonlinearMap(A3, b3, 0.3), nonlinearMap(A3, c3, 0.3), q3}};
}

constexpr double kTolerance = 1e-10;
constexpr int kMaxSubiterations = 500;

// Two consecutive time steps: the second starts from a predictor off the first one's solution.
void checkTwoStepsAgainstReference(InterfaceAcceleration& acceleration, InterfaceAccelerationKind kind,
                                   std::size_t m_override = 0) {
  for (const auto& p : nonlinearProblems()) {
    BOOST_TEST_CONTEXT(p.label << ", " << toString(kind)) {
      const std::size_t m = m_override == 0 ? static_cast<std::size_t>(p.q0.size()) : m_override;
      const Run ref1 = referenceStep(kind, p.step1, p.q0, kTolerance, kMaxSubiterations, m);
      const Run got1 = acceleratedStep(acceleration, p.step1, p.q0, kTolerance, kMaxSubiterations);
      BOOST_TEST(ref1.converged);
      BOOST_TEST(ref1.accelerated() >= 3);
      requireIdentical(got1, ref1);
      const Eigen::VectorXd predictor = 1.5 * ref1.iterates.back() - 0.5 * p.q0;
      const Run ref2 = referenceStep(kind, p.step2, predictor, kTolerance, kMaxSubiterations, m);
      const Run got2 = acceleratedStep(acceleration, p.step2, predictor, kTolerance, kMaxSubiterations);
      BOOST_TEST(ref2.converged);
      requireIdentical(got2, ref2);
      BOOST_TEST_MESSAGE(p.label << ", " << toString(kind) << (m_override ? " (1 column)" : "") << ": subiterations "
                                 << ref1.accelerated() << ", " << ref2.accelerated());
    }
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(plain_iteration_matches_inline_code_bitwise) {
  const auto acceleration = makeInterfaceAcceleration(InterfaceAccelerationKind::None);
  checkTwoStepsAgainstReference(*acceleration, InterfaceAccelerationKind::None);
}

BOOST_AUTO_TEST_CASE(aitken_matches_inline_code_bitwise) {
  const auto acceleration = makeInterfaceAcceleration(InterfaceAccelerationKind::Aitken);
  checkTwoStepsAgainstReference(*acceleration, InterfaceAccelerationKind::Aitken);
}

BOOST_AUTO_TEST_CASE(iqn_ils_matches_inline_code_bitwise) {
  const auto acceleration = makeInterfaceAcceleration(InterfaceAccelerationKind::IqnIls);
  checkTwoStepsAgainstReference(*acceleration, InterfaceAccelerationKind::IqnIls);
  // The history outgrew the interface dimension, so the column cap was exercised.
  const auto p = nonlinearProblems()[2];
  const Run run = acceleratedStep(*acceleration, p.step1, p.q0, kTolerance, kMaxSubiterations);
  BOOST_TEST(run.accelerated() > static_cast<int>(p.q0.size()) + 1);
}

BOOST_AUTO_TEST_CASE(iqn_ils_with_one_column_matches_inline_code_with_m_1) {
  IqnIls acceleration(1);
  checkTwoStepsAgainstReference(acceleration, InterfaceAccelerationKind::IqnIls, 1);
  BOOST_TEST(acceleration.columns() <= 1u);
}

BOOST_AUTO_TEST_CASE(iqn_ils_solves_linear_maps_in_n_plus_1_subiterations) {
  struct Case {
    Eigen::VectorXd lambda, q_star;
  };
  std::vector<Case> cases;
  for (int n = 1; n <= 4; ++n) {
    Eigen::VectorXd contracting(n), expanding(n), q_star(n);
    for (int i = 0; i < n; ++i) {
      contracting(i) = 0.8 - 0.35 * i;              // 0.8, 0.45, 0.1, -0.25
      expanding(i) = i == 0 ? 1.5 : 0.9 - 0.6 * i;  // 1.5, 0.3, -0.3, -0.9: plain iteration diverges
      q_star(i) = 1.0 + 0.5 * i - 0.2 * i * i;
    }
    cases.push_back({contracting, q_star});
    cases.push_back({expanding, q_star});
  }
  for (const auto& c : cases) {
    const auto n = c.lambda.size();
    const Eigen::MatrixXd A = withEigenvalues(c.lambda);
    const Eigen::VectorXd b = c.q_star - A * c.q_star;
    const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n);
    BOOST_TEST_CONTEXT("n = " << n << ", largest eigenvalue " << c.lambda(0)) {
      IqnIls iqn;
      const Run run = acceleratedStep(iqn, linearMap(A, b), q0, 1e-12, 50);
      BOOST_TEST(run.converged);
      BOOST_TEST(run.accelerated() <= n + 1);
      BOOST_TEST((run.iterates.back() - c.q_star).norm() <= 1e-12 * c.q_star.norm());
    }
  }
}

BOOST_AUTO_TEST_CASE(aitken_solves_scalar_linear_maps_in_2_subiterations) {
  for (const double a : {0.6, -0.8, 1.5, 3.0}) {
    BOOST_TEST_CONTEXT("H(q) = " << a << " q + b") {
      const double q_star = 2.0, b = q_star - a * q_star;
      AitkenRelaxation aitken;
      const Run run =
          acceleratedStep(aitken, linearMap(Eigen::MatrixXd::Constant(1, 1, a), Eigen::VectorXd::Constant(1, b)),
                          Eigen::VectorXd::Zero(1), 1e-13, 50);
      BOOST_TEST(run.converged);
      BOOST_TEST(run.accelerated() == 2);
      BOOST_TEST(std::fabs(run.iterates.back()(0) - q_star) <= 1e-14 * q_star);
      BOOST_TEST(aitken.omega() == 1.0 / (1.0 - a), boost::test_tools::tolerance(1e-13));  // the exact relaxation
    }
  }
}

BOOST_AUTO_TEST_CASE(plain_iteration_diverges_where_aitken_and_iqn_ils_converge) {
  // Spectral radius 1.5: scalar a = 1.5 for all three; a 3-D map with eigenvalues 1.5, 0.3, -0.3
  // for plain iteration and IQN-ILS (one Aitken factor cannot damp eigenvalues on both sides of 1).
  const Map scalar = linearMap(Eigen::MatrixXd::Constant(1, 1, 1.5), Eigen::VectorXd::Constant(1, -1.0));  // q* = 2
  Eigen::VectorXd lambda(3), q_star(3);
  lambda << 1.5, 0.3, -0.3;
  q_star << 1.0, -2.0, 0.5;
  const Eigen::MatrixXd A = withEigenvalues(lambda);
  const Map vector3 = linearMap(A, q_star - A * q_star);
  const auto residual = [](const Map& H, const Eigen::VectorXd& q) {
    return RelativeConvergence{0.0}.residual(q, H(q));
  };

  for (const auto& [label, H, q0] : {std::tuple{"scalar", scalar, Eigen::VectorXd::Constant(1, 0.0).eval()},
                                     std::tuple{"3-D", vector3, Eigen::VectorXd::Zero(3).eval()}}) {
    BOOST_TEST_CONTEXT(label) {
      ConstantRelaxation plain(1.0);
      const Run run = acceleratedStep(plain, H, q0, 1e-10, 40);
      BOOST_TEST(!run.converged);
      BOOST_TEST(residual(H, run.iterates.back()) > 1e5 * residual(H, q0));  // 1.5^39 ~ 7e6
      IqnIls iqn;
      const Run accelerated = acceleratedStep(iqn, H, q0, 1e-12, 40);
      BOOST_TEST(accelerated.converged);
      BOOST_TEST(accelerated.accelerated() <= static_cast<int>(q0.size()) + 1);
    }
  }
  AitkenRelaxation aitken;
  const Run run = acceleratedStep(aitken, scalar, Eigen::VectorXd::Zero(1), 1e-12, 40);
  BOOST_TEST(run.converged);
  BOOST_TEST(run.iterates.back()(0) == 2.0, boost::test_tools::tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(start_step_forgets_the_previous_step) {
  const auto p = nonlinearProblems()[1];
  // Aitken: omega moved away from its initial value, and the next step starts with it again.
  AitkenRelaxation aitken(0.5);
  const Run first = acceleratedStep(aitken, p.step1, p.q0, kTolerance, kMaxSubiterations);
  BOOST_TEST(first.accelerated() >= 3);
  BOOST_TEST(aitken.omega() != 0.5);
  aitken.startStep();
  const Eigen::VectorXd q = first.iterates.back() + Eigen::VectorXd::Constant(3, 0.05), h = p.step2(q);
  const Eigen::VectorXd r = h - q;
  const Eigen::VectorXd expected = q + 0.5 * r;
  BOOST_TEST((aitken.next(q, h) == expected));
  BOOST_TEST(aitken.omega() == 0.5);

  // Every method: a step after another behaves exactly as a fresh object's first step.
  for (const auto kind :
       {InterfaceAccelerationKind::None, InterfaceAccelerationKind::Aitken, InterfaceAccelerationKind::IqnIls}) {
    BOOST_TEST_CONTEXT(toString(kind)) {
      const auto used = makeInterfaceAcceleration(kind), fresh = makeInterfaceAcceleration(kind);
      const Run step1 = acceleratedStep(*used, p.step1, p.q0, kTolerance, kMaxSubiterations);
      BOOST_TEST(step1.converged);
      const Eigen::VectorXd predictor = step1.iterates.back() + Eigen::VectorXd::Constant(3, 0.05);
      requireIdentical(acceleratedStep(*used, p.step2, predictor, kTolerance, kMaxSubiterations),
                       acceleratedStep(*fresh, p.step2, predictor, kTolerance, kMaxSubiterations));
    }
  }
  IqnIls iqn;
  acceleratedStep(iqn, p.step1, p.q0, kTolerance, kMaxSubiterations);
  BOOST_TEST(iqn.columns() > 0u);
  iqn.startStep();
  BOOST_TEST(iqn.columns() == 0u);
}

BOOST_AUTO_TEST_CASE(first_subiteration_is_plain_relaxation) {
  Eigen::VectorXd q(3), h(3);
  q << 3.0, 0.7, -0.3;
  h << 0.1, 1.0 / 3.0, -0.29;
  const Eigen::VectorXd r = h - q;
  const Eigen::VectorXd unit = q + 1.0 * r, relaxed = q + 0.7 * r;
  BOOST_TEST_REQUIRE(!(unit == h));  // 3 + (0.1 - 3) != 0.1 in floating point: the step is not h
  BOOST_TEST((IqnIls().next(q, h) == unit));
  BOOST_TEST((AitkenRelaxation().next(q, h) == unit));
  BOOST_TEST((AitkenRelaxation(0.7).next(q, h) == relaxed));
  BOOST_TEST((ConstantRelaxation(0.7).next(q, h) == relaxed));
  BOOST_TEST((makeInterfaceAcceleration(InterfaceAccelerationKind::None)->next(q, h) == unit));
}

BOOST_AUTO_TEST_CASE(mismatched_sizes_are_rejected) {
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(2), h = Eigen::VectorXd::Ones(3);
  BOOST_CHECK_THROW(ConstantRelaxation(1.0).next(q, h), std::invalid_argument);
  BOOST_CHECK_THROW(AitkenRelaxation().next(q, h), std::invalid_argument);
  BOOST_CHECK_THROW(IqnIls().next(q, h), std::invalid_argument);
  IqnIls iqn;
  iqn.next(q, q + Eigen::VectorXd::Ones(2));
  BOOST_CHECK_THROW(iqn.next(h, 2.0 * h), std::invalid_argument);  // the interface changed within a step
}

BOOST_AUTO_TEST_CASE(relative_convergence) {
  Eigen::VectorXd q(2), h(2);
  q << 1.0, 2.0;
  h << 1.0, 2.5;  // |r| = 0.5, |h| = sqrt(7.25)
  const double ratio = 0.5 / std::sqrt(7.25);
  BOOST_TEST(RelativeConvergence{1e-6}.residual(q, h) == 0.5);
  BOOST_TEST(RelativeConvergence{ratio * 1.01}.converged(q, h));
  BOOST_TEST(!RelativeConvergence{ratio * 0.99}.converged(q, h));
  BOOST_TEST(RelativeConvergence{0.0}.converged(h, h));  // r = 0 exactly
}

BOOST_AUTO_TEST_CASE(names_round_trip) {
  const auto& names = interfaceAccelerationNames();
  BOOST_REQUIRE_EQUAL(names.size(), 3u);
  BOOST_TEST(std::string(names[0].second) == "none");
  BOOST_TEST(std::string(names[1].second) == "aitken");
  BOOST_TEST(std::string(names[2].second) == "iqn-ils");
  for (const auto& [kind, name] : names) {
    BOOST_TEST(std::string(toString(kind)) == name);
    BOOST_TEST((interfaceAccelerationFromString(name) == kind));
  }
  BOOST_TEST(std::string(makeInterfaceAcceleration(InterfaceAccelerationKind::None)->name()) == "constant-relaxation");
  BOOST_TEST(std::string(makeInterfaceAcceleration(InterfaceAccelerationKind::Aitken)->name()) == "aitken");
  BOOST_TEST(std::string(makeInterfaceAcceleration(InterfaceAccelerationKind::IqnIls)->name()) == "iqn-ils");
  for (const std::string bad : {"IQN-ILS", "iqn", "", "none "}) {
    BOOST_CHECK_EXCEPTION(interfaceAccelerationFromString(bad), std::invalid_argument,
                          [&](const std::invalid_argument& e) {
                            return std::string(e.what()) ==
                                   "unknown interface acceleration '" + bad + "' (expected none, aitken or iqn-ils)";
                          });
  }
}
