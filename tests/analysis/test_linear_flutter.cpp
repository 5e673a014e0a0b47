// Linear flutter (analysis/LinearFlutter): the Schur complement onto the modal unknowns against
// dense eigenvalues of the whole Jacobian on a small synthetic system, the eigenvalue sensitivity
// against finite differences, the reduced model's moment matching, the crossing of the imaginary
// axis, and on the coarse flow case the Schur eigenvalue against shift-invert Arnoldi on the full
// coupled Jacobian.
#define BOOST_TEST_MODULE linear_flutter
#include <boost/test/unit_test.hpp>

#include "CoarseCase.hpp"
#include "analysis/FlutterAnalysis.hpp"
#include "analysis/LinearFlutter.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "coupling/MonolithicAeroelasticSystem.hpp"

#include <random>

using namespace aeromol;
using analysis::Complex;

namespace {

// A synthetic aeroelastic system: a stable "fluid" of nf unknowns driven by the modes, whose
// response feeds back as generalized forces; the structure x' = A x + L u of two modes whose
// frequencies scale as 1/sqrt(Qbar) (as the section's in flow units) with load rows L = B.
struct Synthetic {
  int nf = 8, m = 2;
  Eigen::MatrixXd Jff, Jfs, Gf, Gs;
  Synthetic() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Jff = Eigen::MatrixXd::Zero(nf, nf);
    for (int i = 0; i < nf; ++i) {
      Jff(i, i) = -0.3 - 0.2 * i;
      for (int j = 0; j < nf; ++j)
        if (j != i) Jff(i, j) = 0.15 * u(rng);
    }
    Jfs = Eigen::MatrixXd::Zero(nf, 2 * m);
    Gf = Eigen::MatrixXd::Zero(m, nf);
    for (int i = 0; i < nf; ++i)
      for (int j = 0; j < 2 * m; ++j) Jfs(i, j) = u(rng);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < nf; ++j) Gf(i, j) = 0.2 * u(rng);
    Gs = 0.05 * Eigen::MatrixXd::Random(m, 2 * m);
  }
  analysis::StructuralRows rows(double qbar) const {
    analysis::StructuralRows r;
    const double w0 = 0.8 / std::sqrt(qbar);
    r.omega_alpha_flow = w0;
    const double w[2] = {0.7 * w0, 1.6 * w0};
    r.A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
    r.L = Eigen::MatrixXd::Zero(2 * m, m);
    for (int i = 0; i < m; ++i) {
      r.A(i, m + i) = 1.0;
      r.A(m + i, i) = -w[i] * w[i];
      r.A(m + i, m + i) = -0.01 * w[i];
      r.L(m + i, i) = 0.6;
    }
    return r;
  }
  Eigen::MatrixXd full(double qbar) const {
    const auto r = rows(qbar);
    Eigen::MatrixXd J(nf + 2 * m, nf + 2 * m);
    J << Jff, Jfs, r.L * Gf, r.A + r.L * Gs;
    return J;
  }
  static std::pair<time::CsrPattern, std::vector<double>> csr(const Eigen::MatrixXd& J) {
    time::CsrPattern p;
    std::vector<double> v;
    p.row_start.push_back(0);
    for (Eigen::Index i = 0; i < J.rows(); ++i) {
      for (Eigen::Index j = 0; j < J.cols(); ++j)
        if (J(i, j) != 0.0) {
          p.column.push_back(j);
          v.push_back(J(i, j));
        }
      p.row_start.push_back(static_cast<std::int64_t>(p.column.size()));
    }
    return {p, v};
  }
  std::unique_ptr<analysis::LinearizedAeroelasticSystem> linearized(double qbar) const {
    const auto [p, v] = csr(full(qbar));
    return std::make_unique<analysis::LinearizedAeroelasticSystem>(p, v, static_cast<std::size_t>(nf), rows(qbar));
  }
  Eigen::MatrixXcd gamma(Complex lambda) const {
    const Eigen::MatrixXcd M = lambda * Eigen::MatrixXcd::Identity(nf, nf) - Jff.cast<Complex>();
    return Gs.cast<Complex>() + Gf.cast<Complex>() * M.partialPivLu().solve(Jfs.cast<Complex>());
  }
};

Complex nearestDense(const Eigen::MatrixXd& J, Complex z) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(J);
  Complex best = es.eigenvalues()(0);
  for (Eigen::Index i = 1; i < es.eigenvalues().size(); ++i)
    if (std::abs(es.eigenvalues()(i) - z) < std::abs(best - z)) best = es.eigenvalues()(i);
  return best;
}

}  // namespace

BOOST_AUTO_TEST_CASE(transfer_matrix_is_the_schur_complement) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  const Complex lambda(0.05, 0.7);
  const auto t = lin->evaluate(lambda, true);
  BOOST_TEST((t.gamma - s.gamma(lambda)).norm() / s.gamma(lambda).norm() < 1e-12);
  const double h = 1e-5;
  const Eigen::MatrixXcd fd = (s.gamma(lambda + h) - s.gamma(lambda - h)) / (2 * h);
  BOOST_TEST((t.dgamma - fd).norm() / fd.norm() < 1e-8);
  // The structural rows the Jacobian was assembled with are separated exactly: a family member at
  // another Qbar gives the same Gamma (it does not depend on Qbar).
  auto other = s.linearized(0.9);
  BOOST_TEST((other->evaluate(lambda, false).gamma - t.gamma).norm() / t.gamma.norm() < 1e-12);
}

BOOST_AUTO_TEST_CASE(schur_eigenvalues_are_eigenvalues_of_the_whole_jacobian) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  for (double qbar : {0.3, 0.5, 0.8}) {
    const auto rows = s.rows(qbar);
    for (double w : {0.7, 1.6}) {
      const Complex guess(0.0, w * rows.omega_alpha_flow);
      const auto e = analysis::solveAeroelasticEigenvalue(*lin, rows, guess);
      BOOST_REQUIRE(e.converged);
      const Complex exact = nearestDense(s.full(qbar), e.lambda);
      BOOST_TEST(std::abs(e.lambda - exact) < 1e-11 * rows.omega_alpha_flow, "Qbar " << qbar << ": " << e.lambda
                                                                                     << " vs " << exact);
      // The same branch (not a fluid eigenvalue): near its wind-off frequency.
      BOOST_TEST(std::abs(e.lambda.imag() / rows.omega_alpha_flow - w) < 0.3);
      // Independent check: Arnoldi on the full matrix with the eigenvalue as shift.
      const auto ritz = lin->nearestEigenvalues(rows, e.lambda + Complex(1e-3, 1e-3), 3, 10);
      BOOST_TEST(std::abs(ritz.front().lambda - exact) < 1e-10);
      BOOST_TEST(ritz.front().residual < 1e-9);
    }
  }
}

BOOST_AUTO_TEST_CASE(eigenvalue_sensitivity_matches_finite_differences) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  const double q = 0.6, h = 1e-5;
  auto at = [&](double qb) {
    return analysis::solveAeroelasticEigenvalue(*lin, s.rows(qb), Complex(0.0, 0.7 * s.rows(qb).omega_alpha_flow));
  };
  const auto e = at(q);
  const Eigen::MatrixXd dA = (s.rows(q + h).A - s.rows(q - h).A) / (2 * h);
  const Eigen::MatrixXd dL = (s.rows(q + h).L - s.rows(q - h).L) / (2 * h);
  const Complex d = analysis::eigenvalueSensitivity(e, dA, dL);
  const Complex fd = (at(q + h).lambda - at(q - h).lambda) / (2 * h);
  BOOST_TEST(std::abs(d - fd) / std::abs(fd) < 1e-6, d << " vs " << fd);
}

BOOST_AUTO_TEST_CASE(reduced_model_matches_the_moments_at_its_shifts) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  // One moment at one shift: 4 basis columns for 8 flow unknowns, so the model is a true reduction.
  analysis::ReducedAeroTransfer rom(*lin, 1);
  const Complex s0(0.0, 0.4);
  rom.addShift(s0);
  BOOST_TEST(rom.basisSize() == 4u);
  const auto exact = lin->evaluate(s0, false), red = rom.evaluate(s0, false);
  BOOST_TEST((red.gamma - exact.gamma).norm() / exact.gamma.norm() < 1e-10);
  // Away from the shift it is an approximation, not the full model (the check above can fail).
  const Complex s1(0.0, 1.5);
  const auto e1 = lin->evaluate(s1, false), r1 = rom.evaluate(s1, false);
  BOOST_TEST((r1.gamma - e1.gamma).norm() / e1.gamma.norm() > 1e-6);
  // Two moments match the derivative too.
  analysis::ReducedAeroTransfer rom2(*lin, 2);
  rom2.addShift(Complex(0.0, 0.4));
  const auto exact2 = lin->evaluate(s0, true), red2 = rom2.evaluate(s0, true);
  BOOST_TEST((red2.dgamma - exact2.dgamma).norm() / exact2.dgamma.norm() < 1e-9);
}

BOOST_AUTO_TEST_CASE(crossing_is_where_the_whole_jacobian_has_an_imaginary_eigenvalue) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  analysis::LinearFlutterOptions o;
  for (int k = 1; k <= 30; ++k) o.qbar.push_back(0.1 * k);
  for (bool reduced : {false, true}) {
    o.reduced_model = reduced;
    const auto r = analysis::linearFlutter(*lin, [&](double q) { return s.rows(q); }, o);
    BOOST_TEST_REQUIRE(r.failure.empty(), r.failure);
    BOOST_TEST_REQUIRE(!r.crossings.empty(), "the synthetic system has no crossing in Qbar 0.1 ... 3");
    for (const auto& c : r.crossings) {
      const Complex exact = nearestDense(s.full(c.qbar), c.lambda);
      BOOST_TEST(std::abs(exact.real()) < 1e-8 * s.rows(c.qbar).omega_alpha_flow,
                 "reduced " << reduced << ": Re lambda = " << exact.real() << " at Qbar " << c.qbar);
      BOOST_TEST(std::abs(exact - c.lambda) < 1e-8);
    }
  }
}

// The coarse flow case (41 x 13, M 0.5): the Schur-complement eigenvalue of each branch is an
// eigenvalue of the full coupled Jacobian (shift-invert Arnoldi with KLU on every unknown), and the
// reduced model is exact at its shifts.
BOOST_AUTO_TEST_CASE(coarse_flow_case_schur_against_arnoldi) {
  testing::CoarseCase cc;
  analysis::SectionAeroelasticOptions o;
  o.qbar = 0.5;
  auto problem = analysis::sectionProblem<2>(*cc.r2_, *cc.r1_, cc.block, cc.layout, cc.steady.state, o);
  coupling::MonolithicOptions mo;
  mo.split = coupling::MonolithicSplit::FullyImplicit;
  mo.force_reference_area = problem.force_reference_area;
  coupling::MonolithicAeroelasticSystem<2> system(*problem.residual, *problem.first_order, problem.springs,
                                                  problem.node_shapes, problem.face_shapes, problem.structure,
                                                  problem.load_scale, mo);
  const std::vector<double> y0 = system.initialState(cc.steady.state, Eigen::VectorXd::Zero(4));
  const auto pattern = *system.jacobianPattern();
  std::vector<double> values(pattern.nonzeros());
  system.jacobianMatrix(0.0, y0.data(), values.data());
  auto rowsAt = [&](double q) {
    return analysis::structuralRows(analysis::sectionStructure(o.section, o.damping_ratio, q, cc.fs.mach));
  };
  analysis::LinearizedAeroelasticSystem lin(pattern, values, system.structureOffset(), rowsAt(0.5));
  const auto rows = rowsAt(0.5);
  const auto modes = structure::freeVibration(o.section);
  for (const auto& md : modes) {
    const Complex guess(0.0, md.omega / o.section.omega_alpha * rows.omega_alpha_flow);
    const auto e = analysis::solveAeroelasticEigenvalue(lin, rows, guess);
    BOOST_REQUIRE(e.converged);
    BOOST_TEST(e.lambda.real() < 0.0);  // M 0.5, Qbar 0.5: stable
    const auto ritz = lin.nearestEigenvalues(rows, e.lambda * Complex(1.0, 1e-3), 4, 30);
    BOOST_TEST(std::abs(ritz.front().lambda - e.lambda) < 1e-8 * std::abs(e.lambda),
               "Arnoldi " << ritz.front().lambda << " vs Schur " << e.lambda);
    BOOST_TEST(ritz.front().residual < 1e-7);
  }
  analysis::ReducedAeroTransfer rom(lin, 2);
  const Complex sh(0.0, 0.3);
  rom.addShift(sh);
  rom.addShift(Complex(0.0, 0.6));
  const auto exact = lin.evaluate(sh, true), red = rom.evaluate(sh, true);
  BOOST_TEST((red.gamma - exact.gamma).norm() / exact.gamma.norm() < 1e-9);
  BOOST_TEST((red.dgamma - exact.dgamma).norm() / exact.dgamma.norm() < 1e-7);
}
