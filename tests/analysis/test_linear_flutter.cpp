// Linear flutter (analysis/LinearFlutter): the Schur complement onto the modal unknowns against
// dense eigenvalues of the whole Jacobian on a small synthetic system, the eigenvalue sensitivity
// against finite differences, the reduced model's moment matching, the crossing of the imaginary
// axis, and on the coarse flow case the Schur eigenvalue against shift-invert Arnoldi on the full
// coupled Jacobian.
#define BOOST_TEST_MODULE linear_flutter
#include <boost/test/unit_test.hpp>

#include "CoarseCase.hpp"
#include "SyntheticAeroelastic.hpp"
#include "analysis/FlutterAnalysis.hpp"
#include "analysis/LinearFlutter.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "coupling/MonolithicAeroelasticSystem.hpp"
#include "flow/Jacobian.hpp"

#include <iomanip>
#include <random>

using namespace aeromol;
using analysis::Complex;
using testing::Synthetic;

namespace {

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

BOOST_AUTO_TEST_CASE(low_rank_flow_term_is_exact_through_woodbury) {
  // The flow block given as a sparse part plus a rank-two term P Q^T (as the point-vortex far field
  // is): Gamma, Gamma', the products with J_ff and J_ff^T, the Arnoldi eigenvalues and a reduced
  // model are those of the whole J_ff; without the term they are not.
  const Synthetic s;
  const double qbar = 0.5;
  analysis::LowRankFlow lr;
  lr.P = 0.3 * Eigen::MatrixXd::Random(s.nf, 2);
  lr.Q = 0.3 * Eigen::MatrixXd::Random(s.nf, 2);
  Eigen::MatrixXd J = s.full(qbar);
  J.topLeftCorner(s.nf, s.nf) -= lr.P * lr.Q.transpose();
  const auto [p, v] = Synthetic::csr(J);
  analysis::LinearizedAeroelasticSystem lin(p, v, static_cast<std::size_t>(s.nf), s.rows(qbar), lr);
  analysis::LinearizedAeroelasticSystem sparse_only(p, v, static_cast<std::size_t>(s.nf), s.rows(qbar));
  const Complex lambda(0.05, 0.7);
  const auto t = lin.evaluate(lambda, true);
  BOOST_TEST((t.gamma - s.gamma(lambda)).norm() / s.gamma(lambda).norm() < 1e-12);
  const double h = 1e-5;
  const Eigen::MatrixXcd fd = (s.gamma(lambda + h) - s.gamma(lambda - h)) / (2 * h);
  BOOST_TEST((t.dgamma - fd).norm() / fd.norm() < 1e-8);
  BOOST_TEST((sparse_only.evaluate(lambda, false).gamma - s.gamma(lambda)).norm() / s.gamma(lambda).norm() > 1e-3);
  const Eigen::MatrixXcd x = Eigen::MatrixXcd::Random(s.nf, 3);
  BOOST_TEST((lin.multiplyFlow(x) - s.Jff.cast<Complex>() * x).norm() < 1e-13 * x.norm());
  BOOST_TEST((lin.multiplyFlowTransposed(x) - s.Jff.transpose().cast<Complex>() * x).norm() < 1e-13 * x.norm());
  const auto rows = s.rows(qbar);
  const auto e = analysis::solveAeroelasticEigenvalue(lin, rows, Complex(0.0, 0.7 * rows.omega_alpha_flow));
  BOOST_REQUIRE(e.converged);
  const Complex exact = nearestDense(s.full(qbar), e.lambda);
  BOOST_TEST(std::abs(e.lambda - exact) < 1e-11 * rows.omega_alpha_flow);
  const auto ritz = lin.nearestEigenvalues(rows, e.lambda + Complex(1e-3, 1e-3), 3, 10);
  BOOST_TEST(std::abs(ritz.front().lambda - exact) < 1e-10);
  analysis::ReducedAeroTransfer rom(lin, 2);
  rom.addShift(Complex(0.0, 0.4));
  const auto full = s.gamma(Complex(0.0, 0.4));
  BOOST_TEST((rom.evaluate(Complex(0.0, 0.4), false).gamma - full).norm() / full.norm() < 1e-10);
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

// A tangential shift (one solve) makes the reduced model exact along its direction at its shift,
// and only there: the greedy basis' premise.
BOOST_AUTO_TEST_CASE(tangential_shift_is_exact_along_its_direction) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  analysis::ReducedAeroTransfer rom(*lin, 4);
  const Complex l0(-0.02, 0.45);
  Eigen::VectorXcd d(2 * s.m);
  for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = Complex(1.0 + 0.3 * double(i), 0.2 - 0.1 * double(i));
  rom.addTangents({{l0, d}});
  BOOST_TEST(rom.basisSize() == 1u);
  BOOST_TEST(rom.solves() == 1);
  const Eigen::VectorXcd exact = lin->evaluate(l0, false).gamma * d;
  BOOST_TEST((rom.evaluate(l0, false).gamma * d - exact).norm() / exact.norm() < 1e-10);
  BOOST_TEST(rom.residual(l0, d) < 1e-10);
  // Another direction at the same shift, and the same direction elsewhere, are not exact.
  Eigen::VectorXcd other = Eigen::VectorXcd::Zero(2 * s.m);
  other(0) = 1.0;
  const Eigen::VectorXcd exact_other = lin->evaluate(l0, false).gamma * other;
  BOOST_TEST((rom.evaluate(l0, false).gamma * other - exact_other).norm() / exact_other.norm() > 1e-6);
  BOOST_TEST(rom.residual(l0, other) > 1e-6);
  BOOST_TEST(rom.residual(Complex(0.0, 1.2), d) > 1e-6);
}

BOOST_AUTO_TEST_CASE(crossing_is_where_the_whole_jacobian_has_an_imaginary_eigenvalue) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  analysis::LinearFlutterOptions o;
  for (int k = 1; k <= 30; ++k) o.qbar.push_back(0.1 * k);
  for (int variant : {0, 1, 2}) {
    const bool reduced = variant > 0;
    o.reduced_model = reduced;
    o.basis = variant == 2 ? analysis::LinearFlutterOptions::Basis::greedy : analysis::LinearFlutterOptions::Basis::moments;
    const auto r = analysis::linearFlutter(*lin, [&](double q) { return s.rows(q); }, o);
    if (variant == 2) BOOST_TEST(r.greedy_converged);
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

namespace {

// The linearized system of the coarse flow case at Qbar 0.5 for a section (the exact coupled
// Jacobian of the fully implicit monolithic system at the steady state).
std::unique_ptr<analysis::LinearizedAeroelasticSystem> coarseLinearized(const testing::CoarseCase& cc,
                                                                        const structure::TypicalSection& section,
                                                                        bool iterative = false, bool muscl = false,
                                                                        int restart = 0, int deflation = 0,
                                                                        double pseudo_cfl = 0.0, int fill = 0,
                                                                        bool single = false) {
  analysis::SectionAeroelasticOptions o;
  o.section = section;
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
  analysis::ShiftedSolveOptions so;
  if (iterative) {
    so = analysis::iterativeShiftedSolve<2>(*cc.r1_, *cc.r2_, cc.geom, cc.steady.state, muscl, pseudo_cfl);
    so.fill_level = fill;
    so.single_precision_preconditioner = single;
    so.gmres.tolerance = 1e-11;
    if (restart > 0) so.gmres.restart = restart;
    so.gmres.deflation = deflation;
  }
  return std::make_unique<analysis::LinearizedAeroelasticSystem>(
      pattern, values, system.structureOffset(),
      analysis::structuralRows(analysis::sectionStructure(section, o.damping_ratio, 0.5, cc.fs.mach)),
      analysis::LowRankFlow{}, std::move(so));
}

}  // namespace

// The coarse flow case (41 x 13, M 0.5): the Schur-complement eigenvalue of each branch is an
// eigenvalue of the full coupled Jacobian (shift-invert Arnoldi with KLU on every unknown), and the
// reduced model is exact at its shifts.
BOOST_AUTO_TEST_CASE(coarse_flow_case_schur_against_arnoldi) {
  testing::CoarseCase cc;
  analysis::SectionAeroelasticOptions o;
  auto lin_ptr = coarseLinearized(cc, o.section);
  auto& lin = *lin_ptr;
  auto rowsAt = [&](double q) {
    return analysis::structuralRows(analysis::sectionStructure(o.section, o.damping_ratio, q, cc.fs.mach));
  };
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

namespace {

// The coarse flow case linearized for the section, its structural rows over Qbar and root-locus
// options over Qbar 0.25 ... 3: what the greedy-basis tests share.
struct CoarseLocus {
  testing::CoarseCase cc;
  analysis::SectionAeroelasticOptions so;
  std::unique_ptr<analysis::LinearizedAeroelasticSystem> lin = coarseLinearized(cc, so.section);
  analysis::StructuralFamily family = [this](double q) {
    return analysis::structuralRows(analysis::sectionStructure(so.section, so.damping_ratio, q, cc.fs.mach));
  };
  analysis::LinearFlutterOptions options() const {
    analysis::LinearFlutterOptions o;
    for (int k = 1; k <= 12; ++k) o.qbar.push_back(0.25 * k);
    return o;
  }
  // The greedy basis with every point a target.
  analysis::LinearFlutterOptions greedyOptions() const {
    auto o = options();
    o.basis = analysis::LinearFlutterOptions::Basis::greedy;
    o.greedy_damping_ratio_limit = 1.0;
    return o;
  }
};

}  // namespace

// The greedy basis on the coarse flow case: the root locus of every branch within the greedy
// tolerance of the full model's (no reduced model) at every point, with fewer than half the solves
// of the moment-matching basis (measured 26 against 176).
BOOST_AUTO_TEST_CASE(greedy_basis_follows_the_full_root_locus) {
  CoarseLocus cl;
  auto& lin = cl.lin;
  const auto& family = cl.family;
  analysis::LinearFlutterOptions o = cl.options();
  o.reduced_model = false;
  const auto full = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(full.failure.empty(), full.failure);
  o.reduced_model = true;
  const auto moments = analysis::linearFlutter(*lin, family, o);
  o.basis = analysis::LinearFlutterOptions::Basis::greedy;
  o.greedy_damping_ratio_limit = 1.0;  // every point a target
  const auto greedy = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(greedy.failure.empty(), greedy.failure);
  BOOST_TEST(greedy.greedy_converged);
  BOOST_TEST_MESSAGE("greedy " << greedy.reduced_solves << " solves, moments " << moments.reduced_solves << "; "
                               << full.crossings.size() << " crossings");
  BOOST_TEST(greedy.reduced_solves < moments.reduced_solves / 2);
  // With a damping-ratio limit, only the points within it are held to the tolerance. This
  // section's branches stay below the default 0.2; at 0.05, branch 2 (sigma/omega_alpha down to
  // -0.36 at omega/omega_alpha 4.7) is beyond it at the larger Qbar, and fewer solves suffice.
  o.greedy_damping_ratio_limit = 0.05;
  const auto floored = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(floored.failure.empty(), floored.failure);
  BOOST_TEST(floored.greedy_converged);
  BOOST_TEST_MESSAGE("with the damping-ratio limit " << o.greedy_damping_ratio_limit << ": " << floored.reduced_solves
                                                      << " solves");
  BOOST_TEST(floored.reduced_solves < greedy.reduced_solves);
  int below = 0;
  for (std::size_t b = 0; b < full.branches.size(); ++b)
    for (std::size_t k = 0; k < full.branches[b].size(); ++k) {
      const auto &f = full.branches[b][k], &g = greedy.branches[b][k], &h = floored.branches[b][k];
      BOOST_TEST(std::abs(Complex(f.sigma - g.sigma, f.omega - g.omega)) < o.greedy_tolerance,
                 "branch " << b + 1 << " Qbar " << f.qbar << ": full " << f.sigma << " " << f.omega << ", greedy "
                           << g.sigma << " " << g.omega);
      // The limit applies to the model's own eigenvalue.
      if (-h.sigma > o.greedy_damping_ratio_limit * std::hypot(h.sigma, h.omega)) {
        ++below;
        continue;
      }
      BOOST_TEST(std::abs(Complex(f.sigma - h.sigma, f.omega - h.omega)) < o.greedy_tolerance,
                 "branch " << b + 1 << " Qbar " << f.qbar << ": full " << f.sigma << " " << f.omega
                           << ", greedy with the floor " << h.sigma << " " << h.omega);
    }
  BOOST_TEST(below > 0);  // the limit was exercised
  // (At M 0.5 the section does not flutter below Qbar 3; the synthetic test above checks the
  // greedy basis' crossings.)
  BOOST_TEST(greedy.crossings.size() == full.crossings.size());
  BOOST_TEST(floored.crossings.size() == full.crossings.size());
}

// The stall guard's rule on measured residual histories (per branch, one per enrichment; the
// greedy logs of docs/linear-flutter.md): the paper wing's mode 2 at M 0.678 converged although
// its eigenvalue change did not fall steadily; Isogai's mode 1 at 200 chords (Qbar 0.1-1.0) held a
// plateau near 1e-2 for 16 enrichments and then converged to the right crossing; at 400 chords it
// never left it (stopped after 30). With the default 20 the first two never stall and the third
// does at its 23rd enrichment; 16 would have stopped the 200-chord run.
BOOST_AUTO_TEST_CASE(the_stall_guard_stops_a_flat_residual_history_only) {
  const std::vector<double> wing_mode2{3.2e-4, 2.6e-4, 6.4e-5, 9.7e-5, 5.9e-5, 4.4e-5, 1.1e-5, 9.2e-6, 6.0e-6,
                                       3.0e-6, 2.1e-6, 1.1e-6, 3.3e-7, 1.1e-5, 1.6e-7, 8.3e-8, 1.3e-7, 5.5e-9};
  const std::vector<double> d200{0.062,  0.014,  0.0086, 0.0087, 0.0089, 0.009,   0.0092,  0.0097,
                                  0.01,   0.011,  0.014,  0.016,  0.017,  0.0095,  0.011,   0.017,
                                  0.015,  0.0081, 0.001,  2.4e-4, 2.0e-4, 8.5e-5,  9.2e-5,  3.8e-5,
                                  3.5e-5, 2.9e-5, 1.3e-5, 5.5e-6, 1e-5,   7.1e-6,  1.8e-6};
  const std::vector<double> d400{0.041,  0.017,  0.01,  0.0077, 0.0083, 0.0083, 0.0083, 0.0085, 0.0082, 0.0085,
                                  0.0084, 0.01,   0.011, 0.011,  0.011,  0.017,  0.02,   0.035,  0.044,  0.044,
                                  0.0087, 0.0068, 0.007, 0.006,  0.0062, 0.0062, 0.0048, 0.0069, 0.0031, 0.0058};
  auto firstStall = [](const std::vector<double>& h, int k) {
    for (std::size_t n = 0; n <= h.size(); ++n)
      if (!analysis::greedyStallWindow({h.begin(), h.begin() + n}, k).empty()) return n;
    return std::size_t{0};
  };
  BOOST_TEST(firstStall(wing_mode2, 20) == 0u);
  BOOST_TEST(firstStall(d200, 20) == 0u);
  BOOST_TEST(firstStall(d200, 16) == 18u);
  BOOST_TEST(firstStall(d400, 20) == 23u);
  const auto w = analysis::greedyStallWindow({d400.begin(), d400.begin() + 23}, 20);
  BOOST_TEST_REQUIRE(w.size() == 21u);
  BOOST_TEST(w.front() == 0.01);
  BOOST_TEST(w.back() == 0.007);
  // One halving in the window is progress; k = 0 switches the guard off; fewer than k + 1 values
  // cannot stall.
  BOOST_TEST(analysis::greedyStallWindow({1.0, 0.9, 0.9, 0.9, 0.9, 0.9, 0.49}, 6).empty());
  BOOST_TEST(analysis::greedyStallWindow({1.0, 0.9, 0.9, 0.9, 0.9, 0.9, 0.5}, 6).size() == 7u);
  BOOST_TEST(analysis::greedyStallWindow({1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0}, 0).empty());
  BOOST_TEST(analysis::greedyStallWindow({1.0, 1.0, 1.0, 1.0, 1.0, 1.0}, 6).empty());
}

// A tolerance below what the solves can deliver: the residual floors, and the guard ends the
// analysis long before the solve limit as a failure naming the mode, with the root locus as the
// model stood (here a converged one: it equals the normal run's).
BOOST_AUTO_TEST_CASE(greedy_basis_on_an_unreachable_tolerance_fails_on_its_stall_before_the_solve_limit) {
  CoarseLocus cl;
  analysis::LinearFlutterOptions o = cl.options();
  o.basis = analysis::LinearFlutterOptions::Basis::greedy;
  o.greedy_damping_ratio_limit = 1.0;
  const auto normal = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST_REQUIRE(normal.failure.empty(), normal.failure);
  BOOST_TEST(normal.greedy_converged);
  BOOST_TEST(normal.greedy_stalls.empty());
  o.greedy_tolerance = 1e-15;
  o.greedy_max_solves = 400;
  const auto tight = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST(!tight.greedy_converged);
  BOOST_TEST_MESSAGE("tolerance 1e-15: " << tight.reduced_solves << " solves (normal " << normal.reduced_solves
                                         << "): " << tight.failure);
  BOOST_TEST(tight.failure.find("stalls on mode") != std::string::npos, tight.failure);
  BOOST_TEST(tight.crossings.empty());
  BOOST_TEST_REQUIRE(tight.greedy_stalls.size() == 1u);
  BOOST_TEST(tight.reduced_solves < o.greedy_max_solves);
  for (const auto& st : tight.greedy_stalls) {
    BOOST_TEST(st.branch < normal.branches.size());
    BOOST_TEST(st.residuals.size() == static_cast<std::size_t>(o.greedy_stall_enrichments) + 1);
    BOOST_TEST(*std::min_element(st.residuals.begin() + 1, st.residuals.end()) >= 0.5 * st.residuals.front());
  }
  // The model it stopped on is as good as the converged one (both within 1e-4 of the full model's).
  BOOST_TEST_REQUIRE(tight.branches.size() == normal.branches.size());
  for (std::size_t b = 0; b < normal.branches.size(); ++b)
    for (std::size_t k = 0; k < normal.branches[b].size(); ++k) {
      const auto &n = normal.branches[b][k], &t = tight.branches[b][k];
      BOOST_TEST(std::abs(Complex(n.sigma - t.sigma, n.omega - t.omega)) < 2e-4);
    }
}

// The moments basis' refinement (LinearFlutterOptions::moments_residual_tolerance): covering
// shifts far too sparse for this case leave the reduced model's root locus away from the full
// model's; refined by shifts at the points of large model residual, every branch point within
// the greedy tolerance of the full model's, and every point's model residual reported.
BOOST_AUTO_TEST_CASE(sparse_covering_shifts_are_refined_to_the_full_root_locus) {
  CoarseLocus cl;
  auto& lin = cl.lin;
  const auto& family = cl.family;
  analysis::LinearFlutterOptions o = cl.options();
  o.greedy_damping_ratio_limit = 1.0;  // every point a target
  o.reduced_model = false;
  const auto full = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(full.failure.empty(), full.failure);
  for (const auto& br : full.branches)
    for (const auto& p : br) BOOST_TEST(std::isnan(p.model_residual));  // exact Gamma: no model
  o.reduced_model = true;
  o.shift_ratio = 50.0;
  o.moments = 1;
  auto worst = [&](const analysis::LinearFlutterResult& r) {
    double d = 0.0;
    for (std::size_t b = 0; b < full.branches.size(); ++b)
      for (std::size_t k = 0; k < full.branches[b].size(); ++k) {
        const auto &f = full.branches[b][k], &g = r.branches[b][k];
        d = std::max(d, std::abs(Complex(f.sigma - g.sigma, f.omega - g.omega)));
      }
    return d;
  };
  o.moments_residual_tolerance = INFINITY;
  const auto sparse = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(sparse.failure.empty(), sparse.failure);
  BOOST_TEST_REQUIRE(sparse.branches.size() == full.branches.size());
  const double sparse_error = worst(sparse);
  double sparse_residual = 0.0;
  for (const auto& br : sparse.branches)
    for (const auto& p : br) sparse_residual = std::max(sparse_residual, p.model_residual);
  BOOST_TEST_MESSAGE("covering shifts alone (" << sparse.shifts.size() << "): largest eigenvalue error "
                                               << sparse_error << ", largest model residual " << sparse_residual);
  BOOST_TEST(sparse_error > 10 * o.greedy_tolerance);  // the refinement has something to do
  BOOST_TEST(sparse_residual > 1e-6);
  o.moments_residual_tolerance = 1e-6;
  const auto refined = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(refined.failure.empty(), refined.failure);
  BOOST_TEST(refined.greedy_converged);
  BOOST_TEST(refined.shifts.size() > sparse.shifts.size());
  BOOST_TEST_MESSAGE("refined: " << refined.shifts.size() << " shifts, largest eigenvalue error " << worst(refined));
  BOOST_TEST(worst(refined) < o.greedy_tolerance);
  for (const auto& br : refined.branches)
    for (const auto& p : br) BOOST_TEST(std::isfinite(p.model_residual));
  BOOST_TEST(refined.crossings.size() == full.crossings.size());
}

// A greedy basis stopped after some rounds and continued from its checkpoint (the basis, the
// shifts, the solve count and the progress) ends where the uninterrupted basis ends: the same
// rounds, solves and root locus. A restored model equals the one it was saved from, and a basis
// that is not orthonormal or has the wrong size is refused.
BOOST_AUTO_TEST_CASE(greedy_basis_resumed_from_its_checkpoint_ends_as_the_uninterrupted_one) {
  CoarseLocus cl;
  auto& lin = cl.lin;
  const auto& family = cl.family;
  analysis::LinearFlutterOptions o = cl.options();
  o.basis = analysis::LinearFlutterOptions::Basis::greedy;
  o.greedy_damping_ratio_limit = 1.0;
  int calls = 0;
  o.greedy_checkpoint = [&](const analysis::ReducedAeroTransfer&, const analysis::GreedyProgress&, bool) { ++calls; };
  const auto whole = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(whole.failure.empty(), whole.failure);
  BOOST_TEST_REQUIRE(whole.greedy_converged);
  BOOST_TEST_MESSAGE("uninterrupted: " << whole.greedy_rounds.size() << " rounds, " << whole.reduced_solves
                                       << " solves, " << calls << " checkpoint calls");
  BOOST_TEST_REQUIRE(whole.greedy_rounds.size() >= 3u);
  // One call after the wind-off tangents, one per round, one at the end.
  BOOST_TEST(calls == static_cast<int>(whole.greedy_rounds.size()) + 2);

  // Stopped after the wind-off tangents and two rounds; the final call keeps that state.
  int rounds_seen = 0;
  bool stop = false;
  auto saved = std::make_shared<analysis::GreedyResume>();
  o.stop_requested = [&] { return stop; };
  o.greedy_checkpoint = [&](const analysis::ReducedAeroTransfer& rom, const analysis::GreedyProgress& p, bool final) {
    if (!final && ++rounds_seen == 3) stop = true;
    if (final) *saved = {rom.basis(), rom.shifts(), rom.solves(), p};
  };
  const auto first = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST(first.stopped);
  BOOST_TEST(saved->progress.rounds.size() == 2u);
  BOOST_TEST_REQUIRE(saved->basis.cols() > 0);

  // The restored model is the saved one.
  {
    analysis::ReducedAeroTransfer a(*lin, o.moments), b(*lin, o.moments);
    a.restore(saved->basis, saved->shifts, saved->solves);
    BOOST_TEST(a.basisSize() == static_cast<std::size_t>(saved->basis.cols()));
    BOOST_TEST(a.solves() == saved->solves);
    // A Galerkin model depends on the subspace only: another orthonormal basis of it (rotated by a
    // random unitary matrix) gives the same Gamma and Gamma'.
    const Eigen::Index r = saved->basis.cols();
    std::mt19937 gen(7);
    std::normal_distribution<double> nd;
    Eigen::MatrixXcd X(r, r);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < r; ++j) X(i, j) = Complex(nd(gen), nd(gen));
    const Eigen::MatrixXcd U = Eigen::HouseholderQR<Eigen::MatrixXcd>(X).householderQ();
    b.restore(saved->basis * U, saved->shifts, saved->solves);
    const Complex z(-0.01, 0.4);
    const auto t = a.evaluate(z, true), u = b.evaluate(z, true);
    BOOST_TEST((t.gamma - u.gamma).norm() <= 1e-9 * t.gamma.norm());
    BOOST_TEST((t.dgamma - u.dgamma).norm() <= 1e-9 * t.dgamma.norm());
    Eigen::MatrixXcd skewed = saved->basis;
    skewed.col(0) *= 1.001;
    BOOST_CHECK_THROW(a.restore(skewed, saved->shifts, saved->solves), std::invalid_argument);
    BOOST_CHECK_THROW(a.restore(saved->basis.topRows(saved->basis.rows() - 1), saved->shifts, saved->solves),
                      std::invalid_argument);
  }

  // Continued: the same rounds and solves as the uninterrupted basis, and its root locus. (The
  // analysis moves from the resume it is given: the copy for the last check is taken first.)
  auto wrong = std::make_shared<analysis::GreedyResume>(*saved);
  stop = false;
  o.greedy_checkpoint = {};
  o.greedy_resume = saved;
  const auto resumed = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(resumed.failure.empty(), resumed.failure);
  BOOST_TEST(resumed.greedy_converged);
  BOOST_TEST(resumed.resumed_rounds == 2u);
  BOOST_TEST(resumed.greedy_rounds.size() == whole.greedy_rounds.size());
  BOOST_TEST(resumed.reduced_solves == whole.reduced_solves);
  BOOST_TEST(resumed.reduced_basis == whole.reduced_basis);
  BOOST_TEST_REQUIRE(resumed.branches.size() == whole.branches.size());
  for (std::size_t b = 0; b < whole.branches.size(); ++b)
    for (std::size_t k = 0; k < whole.branches[b].size(); ++k) {
      const auto &w = whole.branches[b][k], &r = resumed.branches[b][k];
      BOOST_TEST(std::abs(w.lambda - r.lambda) <= 1e-9 * std::abs(w.lambda),
                 "branch " << b + 1 << " Qbar " << w.qbar << ": " << w.lambda << " vs " << r.lambda);
    }
  BOOST_TEST(resumed.crossings.size() == whole.crossings.size());
  // A progress of another number of branches is refused.
  BOOST_TEST_REQUIRE(wrong->progress.gain.size() == whole.branches.size());
  wrong->progress.gain.pop_back();
  o.greedy_resume = wrong;
  BOOST_CHECK_THROW(analysis::linearFlutter(*lin, family, o), std::invalid_argument);
}

namespace {

// The synthetic system with its modes replaced by combinations C of the assembled ones, assembled
// directly (J_fs (C ⊕ C), C^T G_f, C^T G_s (C ⊕ C)): the reference for CombinedModes.
std::unique_ptr<analysis::LinearizedAeroelasticSystem> combinedSynthetic(const Synthetic& s, const Eigen::MatrixXd& C,
                                                                         const analysis::StructuralRows& rows) {
  Synthetic t = s;
  Eigen::MatrixXd CC = Eigen::MatrixXd::Zero(2 * s.m, 2 * s.m);
  CC.topLeftCorner(s.m, s.m) = C;
  CC.bottomRightCorner(s.m, s.m) = C;
  t.Jfs = s.Jfs * CC;
  t.Gf = C.transpose() * s.Gf;
  t.Gs = C.transpose() * s.Gs * CC;
  Eigen::MatrixXd J(s.nf + 2 * s.m, s.nf + 2 * s.m);
  J << t.Jff, t.Jfs, rows.L * t.Gf, rows.A + rows.L * t.Gs;
  const auto [p, v] = Synthetic::csr(J);
  return std::make_unique<analysis::LinearizedAeroelasticSystem>(p, v, static_cast<std::size_t>(s.nf), rows);
}

}  // namespace

// Flutter sensitivities (item 8): a parameter that moves a structural frequency, the load rows and
// mixes the modes. The eigenvector derivative is checked against the built-in check and against
// central differences of the whole analysis on systems assembled with the perturbed structure.
BOOST_AUTO_TEST_CASE(flutter_sensitivity_matches_whole_analyses_of_the_perturbed_structure) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  const double p0 = 0.3;
  analysis::StructuralParameter par;
  par.name = "p";
  par.value = p0;
  par.step = 1e-3;
  par.rows = [&](double q, double p) {
    auto r = s.rows(q);
    r.A(3, 1) *= 1.0 + 0.5 * (p - p0);       // second mode's stiffness
    r.L *= 1.0 + 0.2 * (p - p0) * (p - p0) + 0.1 * (p - p0);
    return r;
  };
  par.modes = [&](double p) {
    Eigen::MatrixXd C(2, 2);
    C << 1.0, 0.4 * (p - p0), -0.3 * (p - p0), 1.0 + 0.2 * (p - p0);
    return C;
  };
  analysis::LinearFlutterOptions o;
  for (int k = 1; k <= 30; ++k) o.qbar.push_back(0.1 * k);
  o.parameters = {par};
  for (int variant : {0, 1, 2}) {
    const bool reduced = variant > 0;
    o.reduced_model = reduced;
    o.basis = variant == 2 ? analysis::LinearFlutterOptions::Basis::greedy : analysis::LinearFlutterOptions::Basis::moments;
    const auto r = analysis::linearFlutter(*lin, [&](double q) { return s.rows(q); }, o);
    if (variant == 2) BOOST_TEST(r.greedy_converged);
    BOOST_TEST_REQUIRE(r.failure.empty(), r.failure);
    BOOST_TEST_REQUIRE(r.flutter.has_value());
    BOOST_TEST_REQUIRE(r.sensitivities.size() == 1u);
    const auto& x = r.sensitivities[0];
    BOOST_TEST(std::abs(x.dqbar) > 1e-3, "the parameter must move the flutter point: " << x.dqbar);
    BOOST_TEST(std::abs(x.dqbar - x.dqbar_check) < 1e-6 * std::abs(x.dqbar),
               "variant " << variant << ": " << std::setprecision(10) << x.dqbar << " vs " << x.dqbar_check);
    BOOST_TEST(std::abs(x.domega - x.domega_check) < 1e-6 * std::max(1e-3, std::abs(x.domega)),
               x.domega << " vs " << x.domega_check);
    if (reduced) continue;
    // Independent: the whole analysis of the structure assembled at p0 ± h.
    const double h = 1e-4;
    double qf[2], wf[2];
    for (int sgn = 0; sgn < 2; ++sgn) {
      const double p = p0 + (sgn ? h : -h);
      auto other = combinedSynthetic(s, par.modes(p), par.rows(0.5, p));
      analysis::LinearFlutterOptions op = o;
      op.parameters.clear();
      op.crossing_tolerance = 1e-13;
      const auto rp = analysis::linearFlutter(*other, [&](double q) { return par.rows(q, p); }, op);
      BOOST_TEST_REQUIRE(rp.flutter.has_value());
      qf[sgn] = rp.flutter->qbar;
      wf[sgn] = rp.flutter->omega;
    }
    const double fd = (qf[1] - qf[0]) / (2 * h), fdw = (wf[1] - wf[0]) / (2 * h);
    BOOST_TEST(std::abs(x.dqbar - fd) < 1e-6 * std::abs(x.dqbar), x.dqbar << " vs whole analyses " << fd);
    BOOST_TEST(std::abs(x.domega - fdw) < 1e-5 * std::max(1e-3, std::abs(x.domega)),
               x.domega << " vs whole analyses " << fdw);
  }
}

// On the flow case: the section's modes at another x_alpha, r_alpha, a or omega_h, as combinations of
// the assembled modes (analysis::sectionParameters), give the same Gamma as the coupled Jacobian
// assembled with that section (the claim that makes the sensitivities free of flow solves).
BOOST_AUTO_TEST_CASE(combined_modes_equal_the_coupled_jacobian_of_the_changed_section) {
  testing::CoarseCase cc;
  auto linearized = [&](const structure::TypicalSection& section) { return coarseLinearized(cc, section); };
  const structure::TypicalSection nominal;
  auto lin0 = linearized(nominal);
  const auto parameters = analysis::sectionParameters(nominal, {0.0, 0.0}, cc.fs.mach);
  const Complex lambda(-0.02, 0.35);
  const auto g0 = lin0->evaluate(lambda, false).gamma;
  for (const auto& par : parameters) {
    if (par.name == "mu") continue;  // mu changes no mode
    const double v = par.value + (par.name == "r_alpha" ? 0.05 : -0.3);
    structure::TypicalSection changed = nominal;
    if (par.name == "x_alpha") changed.x_alpha = v;
    if (par.name == "r_alpha") changed.r_alpha = v;
    if (par.name == "a") changed.a = v;
    if (par.name == "omega_h_over_omega_alpha") changed.omega_h = v * nominal.omega_alpha;
    auto lin1 = linearized(changed);
    analysis::CombinedModes combined(*lin0, par.modes(v));
    const auto ga = lin1->evaluate(lambda, true), gb = combined.evaluate(lambda, true);
    // The assembled blocks, directly: J_fs (C ⊕ C), C^T G_f and C^T G_s (C ⊕ C).
    const Eigen::MatrixXd C = par.modes(v);
    Eigen::MatrixXd CC = Eigen::MatrixXd::Zero(4, 4);
    CC.topLeftCorner(2, 2) = C;
    CC.bottomRightCorner(2, 2) = C;
    const double dfs = (lin1->flowToStructure() - lin0->flowToStructure() * CC).norm() / lin1->flowToStructure().norm();
    const double dgf = (lin1->forceOfFlow() - C.transpose() * lin0->forceOfFlow()).norm() / lin1->forceOfFlow().norm();
    const double dgs = (lin1->forceOfStructure() - C.transpose() * lin0->forceOfStructure() * CC).norm() /
                       lin1->forceOfStructure().norm();
    // G_f (exact, complex step) to roundoff. The q columns of J_fs and G_s are central differences
    // along each mode (CoupledJacobian), whose truncation error is not linear in the shape: measured
    // 1.1e-8 (J_fs) and up to 2.8e-9 (G_s) for these changes, the same for a change ten times
    // smaller. A missing or wrongly transformed term would show at 1e-3 or more.
    BOOST_TEST(dfs < 3e-8, par.name << ": J_fs differs by " << dfs);
    BOOST_TEST(dgf < 1e-12, par.name << ": G_f differs by " << dgf);
    BOOST_TEST(dgs < 1e-8, par.name << ": G_s differs by " << dgs);
    // Gamma, Gamma' then agree to 2e-9 and 3e-8.
    const double dg = (ga.gamma - gb.gamma).norm() / ga.gamma.norm(), ddg = (ga.dgamma - gb.dgamma).norm() / ga.dgamma.norm();
    BOOST_TEST(dg < 1e-8, par.name << ": Gamma differs by " << dg);
    BOOST_TEST(ddg < 1e-7, par.name << ": Gamma' differs by " << ddg);
    BOOST_TEST((ga.gamma - g0).norm() > 1e-3 * ga.gamma.norm(), par.name << " must change Gamma");
    const auto rows = par.rows(0.7, v);
    const auto direct = analysis::structuralRows(analysis::sectionStructure(changed, {0.0, 0.0}, 0.7, cc.fs.mach));
    BOOST_TEST((rows.A - direct.A).norm() < 1e-14 * direct.A.norm());
    BOOST_TEST((rows.L - direct.L).norm() < 1e-14 * direct.L.norm());
  }
}

// The iterative shifted solves (elimination of the mesh and volume rows, GMRES with the fluid
// block's ILU(0), of the first-order Jacobian or of the exact one on the full stencil) give the
// direct LU's transfer matrix and derivative on the coarse flow case.
BOOST_AUTO_TEST_CASE(iterative_shifted_solves_match_the_direct_lu) {
  testing::CoarseCase cc;
  analysis::SectionAeroelasticOptions o;
  auto direct = coarseLinearized(cc, o.section);
  double per_solve[2] = {0.0, 0.0};
  for (const bool muscl : {false, true}) {
    auto iterative = coarseLinearized(cc, o.section, true, muscl);
    BOOST_TEST(iterative->iterative());
    for (const Complex lambda : {Complex(0.0, 0.3), Complex(-0.02, 0.05), Complex(0.01, 1.2)}) {
      const auto a = direct->evaluate(lambda, true), b = iterative->evaluate(lambda, true);
      BOOST_TEST_INFO("lambda " << lambda << (muscl ? ", ilu0-muscl" : ", ilu0"));
      BOOST_TEST((a.gamma - b.gamma).norm() / a.gamma.norm() < 1e-8);
      BOOST_TEST((a.dgamma - b.dgamma).norm() / a.dgamma.norm() < 1e-7);
    }
    BOOST_TEST(iterative->krylovSolves() == 3 * 2 * 2 * 2);  // 3 shifts, 2 moments, 2m = 4 columns
    BOOST_TEST(iterative->worstKrylovResidual() <= 1e-11);
    per_solve[muscl] = double(iterative->krylovIterations()) / double(iterative->krylovSolves());
    BOOST_TEST_MESSAGE((muscl ? "ilu0-muscl" : "ilu0") << ": GMRES iterations per solve " << per_solve[muscl]);
  }
  // Measured 102 and 62: the full stencil's ILU is the closer preconditioner.
  BOOST_TEST(per_solve[1] < 0.8 * per_solve[0]);
}

// GMRES-DR in the shifted solves (flutter.krylov_deflation): the same answers as the direct LU,
// and with a short restart fewer iterations than plain restarted GMRES.
BOOST_AUTO_TEST_CASE(deflated_gmres_shifted_solves_match_the_direct_lu) {
  testing::CoarseCase cc;
  analysis::SectionAeroelasticOptions o;
  auto direct = coarseLinearized(cc, o.section);
  double per_solve[2] = {0.0, 0.0};
  for (const int deflation : {0, 6}) {
    auto iterative = coarseLinearized(cc, o.section, true, false, 20, deflation);
    for (const Complex lambda : {Complex(0.0, 0.3), Complex(-0.02, 0.05)}) {
      const auto a = direct->evaluate(lambda, true), b = iterative->evaluate(lambda, true);
      BOOST_TEST_INFO("lambda " << lambda << ", deflation " << deflation);
      BOOST_TEST((a.gamma - b.gamma).norm() / a.gamma.norm() < 1e-8);
      BOOST_TEST((a.dgamma - b.dgamma).norm() / a.dgamma.norm() < 1e-7);
    }
    BOOST_TEST(iterative->worstKrylovResidual() <= 1e-11);
    per_solve[deflation > 0] = double(iterative->krylovIterations()) / double(iterative->krylovSolves());
    BOOST_TEST_MESSAGE("GMRES(20), deflation " << deflation << ": iterations per solve " << per_solve[deflation > 0]);
  }
  BOOST_TEST(per_solve[1] < per_solve[0]);
}

// The pseudo-time term, fill and single-precision factors in the preconditioner
// (flutter.krylov_pseudo_cfl, flutter.krylov_fill_level, flutter.krylov_preconditioner_precision)
// change only how fast GMRES gets there: the same answers as the direct LU, in fewer iterations
// than plain ILU(0) of the full stencil, and single-precision factors within an iteration or two of
// the double ones.
BOOST_AUTO_TEST_CASE(stabilized_fill_preconditioner_matches_the_direct_lu_in_fewer_iterations) {
  testing::CoarseCase cc;
  analysis::SectionAeroelasticOptions o;
  auto direct = coarseLinearized(cc, o.section);
  struct Variant {
    double cfl;
    int fill;
    bool single = false;
  };
  std::vector<double> per_solve;
  for (const Variant v : {Variant{0.0, 0}, Variant{100.0, 0}, Variant{100.0, 1}, Variant{100.0, 1, true}}) {
    auto iterative = coarseLinearized(cc, o.section, true, true, 0, 0, v.cfl, v.fill, v.single);
    for (const Complex lambda : {Complex(0.0, 0.3), Complex(-0.02, 0.05), Complex(0.01, 1.2)}) {
      const auto a = direct->evaluate(lambda, true), b = iterative->evaluate(lambda, true);
      BOOST_TEST_INFO("lambda " << lambda << ", pseudo-CFL " << v.cfl << ", fill " << v.fill << ", single " << v.single);
      BOOST_TEST((a.gamma - b.gamma).norm() / a.gamma.norm() < 1e-8);
      BOOST_TEST((a.dgamma - b.dgamma).norm() / a.dgamma.norm() < 1e-7);
    }
    BOOST_TEST(iterative->worstKrylovResidual() <= 1e-11);
    per_solve.push_back(double(iterative->krylovIterations()) / double(iterative->krylovSolves()));
    BOOST_TEST_MESSAGE("pseudo-CFL " << v.cfl << ", ILU(" << v.fill << (v.single ? "), single" : "), double")
                                     << ": GMRES iterations per solve " << per_solve.back());
  }
  BOOST_TEST(per_solve[1] < per_solve[0]);
  BOOST_TEST(per_solve[2] < per_solve[1]);
  BOOST_TEST(std::fabs(per_solve[3] - per_solve[2]) <= 2.0);
}

// Two branches that pass close to each other (frequencies veering apart 2 eps = 0.02 apart at
// Qbar 0.6): from the points at 0.35 and 0.6 the linear extrapolation puts branch 1's guess at 0.85
// into branch 2's basin, so both converged to branch 2's eigenvalue and the locus stopped. The
// step is now halved where that happens: each branch stays on its own eigenvalue at every point.
BOOST_AUTO_TEST_CASE(branches_are_followed_through_a_close_pass) {
  struct NoAerodynamics final : analysis::AeroTransfer {
    analysis::Transfer evaluate(Complex, bool derivative) override {
      return {Eigen::MatrixXcd::Zero(2, 4), derivative ? Eigen::MatrixXcd::Zero(2, 4) : Eigen::MatrixXcd()};
    }
  } model;
  const double eps = 0.01;
  const analysis::StructuralFamily family = [eps](double q) {
    Eigen::Matrix2d K;
    K << 0.9 + q, eps, eps, 2.1 - q;
    analysis::StructuralRows s;
    s.A = Eigen::MatrixXd::Zero(4, 4);
    s.A.topRightCorner(2, 2) = Eigen::Matrix2d::Identity();
    s.A.bottomLeftCorner(2, 2) = -K;
    s.A.bottomRightCorner(2, 2) = -0.02 * Eigen::Matrix2d::Identity();
    s.L = Eigen::MatrixXd::Zero(4, 2);
    return s;
  };
  analysis::LinearFlutterOptions o;
  o.qbar = {0.1, 0.35, 0.6, 0.85, 1.1};
  const auto r = analysis::linearFlutter(model, 2, family, o);
  BOOST_TEST_REQUIRE(r.failure.empty(), r.failure);
  BOOST_REQUIRE(r.branches.size() == 2u);
  for (std::size_t k = 0; k < o.qbar.size(); ++k) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(family(o.qbar[k]).A);
    std::vector<double> omega;
    for (Eigen::Index i = 0; i < 4; ++i)
      if (es.eigenvalues()(i).imag() > 0) omega.push_back(es.eigenvalues()(i).imag());
    std::sort(omega.begin(), omega.end());
    for (std::size_t b = 0; b < 2; ++b) {
      BOOST_TEST_INFO("Qbar " << o.qbar[k] << ", branch " << b + 1);
      BOOST_TEST(std::fabs(r.branches[b][k].omega - omega[b]) < 1e-8);
      BOOST_TEST(r.branches[b][k].qbar == o.qbar[k]);
    }
  }
}

namespace {

// The synthetic system with one weakly damped oscillatory fluid mode (sigma_f +- i omega_f, a
// resolved outer field's acoustic mode) coupled to the modes with strength `c`.
struct SyntheticWithFluidMode : testing::Synthetic {
  SyntheticWithFluidMode(double sigma_f, double omega_f, double c) {
    const int n = nf + 2;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n), Js = Eigen::MatrixXd::Zero(n, 2 * m), G = Eigen::MatrixXd::Zero(m, n);
    J.topLeftCorner(nf, nf) = Jff;
    J(nf, nf) = J(nf + 1, nf + 1) = sigma_f;
    J(nf, nf + 1) = omega_f;
    J(nf + 1, nf) = -omega_f;
    Js.topRows(nf) = Jfs;
    G.leftCols(nf) = Gf;
    for (int j = 0; j < 2 * m; ++j) Js(nf, j) = c * (j % 2 == 0 ? 1.0 : 0.5);
    for (int i = 0; i < m; ++i) G(i, nf) = c * (i == 0 ? 1.0 : 0.3);
    Jff = J;
    Jfs = Js;
    Gf = G;
    nf = n;
  }
  // Mode b's eigenvalue at qbar followed densely from the wind-off one as the coupling rows L are
  // scaled from 0 to 1 (nearest eigenvalue of the whole matrix at each of `steps` steps).
  Complex followed(double qbar, int b, int steps = 4000) const {
    const auto r = rows(qbar);
    Eigen::EigenSolver<Eigen::MatrixXd> es0(r.A);
    std::vector<Complex> w;
    for (Eigen::Index i = 0; i < es0.eigenvalues().size(); ++i)
      if (es0.eigenvalues()(i).imag() > 0) w.push_back(es0.eigenvalues()(i));
    std::sort(w.begin(), w.end(), [](Complex a, Complex c) { return a.imag() < c.imag(); });
    Complex z = w[static_cast<std::size_t>(b)];
    for (int k = 1; k <= steps; ++k) {
      const double eps = double(k) / steps;
      Eigen::MatrixXd J(nf + 2 * m, nf + 2 * m);
      J << Jff, Jfs, eps * r.L * Gf, r.A + eps * r.L * Gs;
      z = nearestDense(J, z);
    }
    return z;
  }
};

}  // namespace

BOOST_AUTO_TEST_CASE(the_first_point_is_the_eigenvalue_continuous_from_the_wind_off_mode) {
  // A weakly damped fluid mode (sigma -0.02, omega 1.8) beside mode 1 (omega 1.77 at Qbar 0.1).
  // Reference: mode 1 followed densely (4000 steps of the whole matrix's eigenvalues) while the
  // coupling is switched on. Measured with the exact Gamma: Newton from the wind-off eigenvalue
  // lands on the fluid mode's eigenvalue at coupling 0.6 and 1.0 (sigma -0.26 and -0.43 against
  // the mode's +0.22 and +0.38); the coupling homotopy of 4 steps lands on the mode's. At weak
  // coupling (0.1) both are the same eigenvalue.
  for (double c : {0.1, 0.6, 1.0}) {
    const SyntheticWithFluidMode s(-0.02, 1.8, c);
    auto lin = s.linearized(0.1);
    analysis::LinearFlutterOptions o;
    o.qbar = {0.1, 0.15};
    o.reduced_model = false;
    Complex got[2];
    for (int n : {0, 4}) {
      o.start_steps = n;
      const auto r = analysis::linearFlutter(*lin, [&](double q) { return s.rows(q); }, o);
      BOOST_TEST_REQUIRE(!r.branches[0].empty());
      got[n / 4] = r.branches[0][0].lambda;
    }
    const Complex ref = s.followed(0.1, 0);
    BOOST_TEST_CONTEXT("coupling " << c << ": wind-off Newton " << got[0] << ", homotopy " << got[1] << ", followed "
                                   << ref) {
      BOOST_TEST(std::abs(got[1] - ref) < 1e-8);
      if (c < 0.5)
        BOOST_TEST(std::abs(got[0] - ref) < 1e-8);
      else
        BOOST_TEST(std::abs(got[0] - ref) > 0.1);  // the defect the homotopy removes
    }
  }
}

BOOST_AUTO_TEST_CASE(the_greedy_model_starts_on_the_eigenvalue_continuous_from_the_wind_off_mode) {
  // The same system through the greedy reduced model: its first point is the mode's eigenvalue
  // followed densely. Measured: with flutter.start_steps = 0 the greedy model, too, lands on the
  // fluid mode's (sigma -0.26 and -0.43, 7 solves).
  for (double c : {0.6, 1.0}) {
    const SyntheticWithFluidMode s(-0.02, 1.8, c);
    auto lin = s.linearized(0.1);
    analysis::LinearFlutterOptions o;
    o.qbar = {0.1, 0.15};
    o.basis = analysis::LinearFlutterOptions::Basis::greedy;
    o.greedy_damping_ratio_limit = 1.0;
    const auto r = analysis::linearFlutter(
        *lin, [&](double q) { return s.rows(q); }, o);
    BOOST_TEST_REQUIRE(r.failure.empty(), r.failure);
    BOOST_TEST_REQUIRE(!r.branches[0].empty());
    const Complex got = r.branches[0][0].lambda, ref = s.followed(0.1, 0);
    BOOST_TEST(
        std::abs(got - ref) < 1e-4 * s.rows(0.1).omega_alpha_flow,
        "coupling " << c << ": greedy " << got << ", followed " << ref << " (" << r.reduced_solves << " solves)");
  }
}

BOOST_AUTO_TEST_CASE(the_greedy_model_holds_the_coupling_homotopy_to_its_tolerance) {
  // The coarse flow case from Qbar 1 (strong coupling at the first point). The homotopy's points
  // are greedy targets like the root locus': at each, Newton on the full model from the greedy
  // model's eigenvalue (the load rows scaled by the point's coupling) moves it by less than
  // flutter.greedy_tolerance.
  CoarseLocus cl;
  analysis::LinearFlutterOptions o = cl.options();
  o.qbar.erase(o.qbar.begin(), o.qbar.begin() + 3);  // 1.0 ... 3.0
  o.basis = analysis::LinearFlutterOptions::Basis::greedy;
  o.greedy_damping_ratio_limit = 1.0;
  // Tighter than the default 1e-4, which this case meets without the path's points as targets
  // (the homotopy's eigenvalues then off by up to 1.9e-5; at 1e-6 by up to 3.5e-6: measured).
  o.greedy_tolerance = 1e-6;
  const auto r = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST_REQUIRE(r.failure.empty(), r.failure);
  BOOST_TEST(r.greedy_converged);
  BOOST_TEST_REQUIRE(r.start_path.size() == 2u);
  for (std::size_t b = 0; b < 2; ++b) {
    BOOST_TEST_REQUIRE(r.start_path[b].size() == std::size_t(o.start_steps - 1));
    for (const auto& p : r.start_path[b]) {
      BOOST_TEST(p.coupling > 0.0);
      BOOST_TEST(p.coupling < 1.0);
      BOOST_TEST(p.model_residual >= 0.0);
      auto rows = cl.family(p.qbar);
      rows.L *= p.coupling;
      const auto e = analysis::solveAeroelasticEigenvalue(*cl.lin, rows, p.lambda);
      BOOST_TEST_REQUIRE(e.converged);
      const double moved = std::abs(e.lambda - p.lambda) / rows.omega_alpha_flow;
      BOOST_TEST_MESSAGE("branch " << b + 1 << " coupling " << p.coupling << ": moved " << moved << ", residual "
                                   << p.model_residual);
      BOOST_TEST(moved < o.greedy_tolerance, "branch " << b + 1 << " coupling " << p.coupling << ": moved " << moved);
    }
  }
}

BOOST_AUTO_TEST_CASE(the_start_check_puts_a_poor_model_on_the_full_systems_first_point) {
  // The coarse flow case from Qbar 1 with the greedy basis held to its wind-off tangents
  // (greedy_max_solves 4): the model's first point is then off the full system's. With the start
  // check it is found again on the full system, the model is enriched there and the branches start
  // from it: the first point is the full system's within the tolerance. Without the check (and on
  // a converged basis) it is not corrected.
  CoarseLocus cl;
  analysis::LinearFlutterOptions o = cl.options();
  o.qbar.erase(o.qbar.begin(), o.qbar.begin() + 3);  // 1.0 ... 3.0
  o.reduced_model = false;
  const auto full = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST_REQUIRE(full.failure.empty(), full.failure);
  o.reduced_model = true;
  o.basis = analysis::LinearFlutterOptions::Basis::greedy;
  o.greedy_damping_ratio_limit = 1.0;
  o.greedy_max_solves = 4;
  const double w = cl.family(o.qbar.front()).omega_alpha_flow;
  auto firstError = [&](const analysis::LinearFlutterResult& r) {
    double e = 0.0;
    for (std::size_t b = 0; b < 2; ++b)
      e = std::max(e, std::abs(r.branches[b][0].lambda - full.branches[b][0].lambda) / w);
    return e;
  };
  o.check_start = false;
  const auto unchecked = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST_REQUIRE(unchecked.failure.empty(), unchecked.failure);
  BOOST_TEST(unchecked.start_check_full.empty());
  BOOST_TEST(firstError(unchecked) > 10 * o.greedy_tolerance, "unchecked: " << firstError(unchecked));
  o.check_start = true;
  const auto checked = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST_REQUIRE(checked.failure.empty(), checked.failure);
  BOOST_TEST(checked.start_corrected);
  BOOST_TEST_REQUIRE(checked.start_check_full.size() == 2u);
  for (std::size_t b = 0; b < 2; ++b)
    BOOST_TEST(std::abs(checked.start_check_full[b] - full.branches[b][0].lambda) / w < 1e-10);
  BOOST_TEST(firstError(checked) < o.greedy_tolerance, "checked: " << firstError(checked));
  BOOST_TEST_MESSAGE("first point off by " << firstError(unchecked) << " unchecked, " << firstError(checked)
                                           << " checked");
  o.greedy_max_solves = 120;
  const auto converged = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST(!converged.start_corrected);
  BOOST_TEST(firstError(converged) < o.greedy_tolerance);
}

namespace {

// The synthetic system's forces in their state-space form, exact (the whole flow block is the
// model's state), with or without its coupled spectrum (AeroTransfer::coupledEigenvalues).
struct StateSpaceForces final : analysis::AeroTransfer {
  const Synthetic& s;
  bool spectrum;
  StateSpaceForces(const Synthetic& sys, bool with_spectrum) : s(sys), spectrum(with_spectrum) {}
  analysis::Transfer evaluate(Complex lambda, bool derivative) override {
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(lambda * Eigen::MatrixXcd::Identity(s.nf, s.nf) -
                                                   s.Jff.cast<Complex>());
    const Eigen::MatrixXcd X = lu.solve(s.Jfs.cast<Complex>());
    analysis::Transfer t;
    t.gamma = s.Gs.cast<Complex>() + s.Gf.cast<Complex>() * X;
    if (derivative) t.dgamma = -s.Gf.cast<Complex>() * lu.solve(X);
    return t;
  }
  Eigen::VectorXcd coupledEigenvalues(const analysis::StructuralRows& rows) override {
    if (!spectrum) return {};
    Eigen::MatrixXd J(s.nf + 2 * s.m, s.nf + 2 * s.m);
    J << s.Jff, s.Jfs, rows.L * s.Gf, rows.A + rows.L * s.Gs;
    return Eigen::EigenSolver<Eigen::MatrixXd>(J).eigenvalues();
  }
};

bool hasUnstableEigenvalue(const Eigen::MatrixXd& J) {
  const Eigen::VectorXcd l = Eigen::EigenSolver<Eigen::MatrixXd>(J).eigenvalues();
  for (Eigen::Index i = 0; i < l.size(); ++i)
    if (l(i).real() > 0.0) return true;
  return false;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_qbar_step_is_halved_where_another_eigenvalue_of_the_model_is_near) {
  // Mode 1's frequency (flow units) falls from 1.75 to 1.0 over Qbar 0.1-0.3 and passes a weakly
  // damped fluid mode (sigma -0.02). Reference: mode 1 followed densely in Qbar (4000 steps of the
  // whole matrix's eigenvalues) from the first point. Measured without the model's spectrum (the
  // step test sees the other branch only): the full steps land on the other eigenvalue's curve,
  // 0.25-0.62 away at Qbar 0.3, and at coupling 0.3 on a curve whose sign change then fails to
  // converge as a crossing. With it, every point is the followed eigenvalue.
  for (const auto& [omega_f, c] : {std::pair{1.3, 0.3}, std::pair{1.5, 0.3}, std::pair{1.6, 0.1}}) {
    const SyntheticWithFluidMode s(-0.02, omega_f, c);
    analysis::LinearFlutterOptions o;
    o.qbar = {0.1, 0.2, 0.3};
    std::vector<Complex> dense{s.followed(0.1, 0)};
    Complex z = dense.front();
    for (int k = 1; k <= 4000; ++k) {
      z = nearestDense(s.full(0.1 + 0.2 * k / 4000.0), z);
      if (k % 2000 == 0) dense.push_back(z);
    }
    for (bool spectrum : {false, true}) {
      StateSpaceForces f(s, spectrum);
      const auto r = analysis::linearFlutter(
          f, 2, [&](double q) { return s.rows(q); }, o);
      BOOST_TEST_CONTEXT("omega_f " << omega_f << ", coupling " << c << (spectrum ? ", with" : ", without")
                                    << " the spectrum (" << r.failure << ")") {
        BOOST_TEST_REQUIRE(r.branches[0].size() == 3u);
        const double off = std::abs(r.branches[0][2].lambda - dense[2]);
        if (!spectrum) {
          BOOST_TEST(off > 0.1);  // the defect the test removes
          continue;
        }
        BOOST_TEST(r.failure.empty());
        for (std::size_t k = 0; k < 3; ++k) BOOST_TEST(std::abs(r.branches[0][k].lambda - dense[k]) < 1e-8);
        // With coupling 0.3 the fluid mode's eigenvalue is unstable from Qbar 0.1 on (sigma +0.004
        // and +0.037 in flow units): the spectrum watch says so; at 0.1 nothing is unstable.
        BOOST_TEST(std::isfinite(r.unstable_at_start.real()) == (c > 0.2));
        BOOST_TEST(hasUnstableEigenvalue(s.full(0.1)) == (c > 0.2));
        BOOST_TEST(r.crossings.empty());
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(the_spectrum_watch_finds_the_onset_of_an_eigenvalue_no_branch_follows) {
  // Mode 1 passes the weakly damped fluid mode closely between Qbar 0.1 and 0.2: the two exchange
  // character, and the eigenvalue that goes unstable there is not the one continuous from mode 1
  // (the branch), which stays stable. Reference: the lowest Qbar on a grid of 10^-4 at which the
  // whole matrix has an eigenvalue with sigma > 0. Without the watch the root locus shows no onset
  // (measured); with it the crossing of that eigenvalue is reported, at the reference's Qbar, and
  // the whole matrix has the crossing's eigenvalue on the imaginary axis there.
  for (const auto& [omega_f, c] : {std::pair{1.2, 0.1}, std::pair{1.3, 0.15}, std::pair{1.1, 0.2}}) {
    const SyntheticWithFluidMode s(-0.02, omega_f, c);
    double onset = NAN;
    for (int k = 0; k <= 1000 && !std::isfinite(onset); ++k)
      if (hasUnstableEigenvalue(s.full(0.1 + 1e-4 * k))) onset = 0.1 + 1e-4 * k;
    BOOST_TEST_REQUIRE(std::isfinite(onset));
    analysis::LinearFlutterOptions o;
    o.qbar = {0.1, 0.2, 0.3, 0.4};
    StateSpaceForces f(s, true);
    for (bool watch : {false, true}) {
      o.watch_spectrum = watch;
      const auto r = analysis::linearFlutter(
          f, 2, [&](double q) { return s.rows(q); }, o);
      BOOST_TEST_CONTEXT("omega_f " << omega_f << ", coupling " << c << (watch ? ", with" : ", without")
                                    << " the watch (" << r.failure << "); onset at " << onset) {
        BOOST_TEST_REQUIRE(r.failure.empty());
        if (!watch) {
          BOOST_TEST(r.crossings.empty());  // the defect the watch removes
          continue;
        }
        BOOST_TEST_REQUIRE(r.crossings.size() == 1u);
        const auto& x = r.crossings[0];
        BOOST_TEST(!x.followed);
        BOOST_TEST(x.onset);
        BOOST_TEST_REQUIRE(r.flutter.has_value());
        BOOST_TEST(r.flutter->qbar == x.qbar);
        BOOST_TEST(x.qbar > onset - 1e-4);
        BOOST_TEST(x.qbar <= onset);
        const Complex d = nearestDense(s.full(x.qbar), x.lambda);
        BOOST_TEST(std::abs(d - x.lambda) < 1e-8 * s.rows(x.qbar).omega_alpha_flow);
        BOOST_TEST(std::abs(d.real()) < 1e-8 * s.rows(x.qbar).omega_alpha_flow);
        BOOST_TEST(!std::isfinite(r.unstable_at_start.real()));
      }
    }
  }
}

// The growing window (LinearFlutterOptions::greedy_window) on the coarse flow case: the same root
// locus as all points at once, within the greedy tolerance of the full model's. With negative
// structural damping in mode 1 (the same aerodynamics), the branch goes unstable near Qbar 3;
// where the widest window then runs out of solves, the locus ends at the narrower window that
// converged and showed the onset, with the same crossing.
BOOST_AUTO_TEST_CASE(the_growing_window_converges_to_the_same_locus_and_keeps_a_converged_onset) {
  CoarseLocus cl;
  analysis::LinearFlutterOptions o = cl.greedyOptions();
  o.reduced_model = false;
  const auto full = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST_REQUIRE(full.failure.empty(), full.failure);
  o.reduced_model = true;
  o.greedy_window = 2;
  const auto windowed = analysis::linearFlutter(*cl.lin, cl.family, o);
  BOOST_TEST_REQUIRE(windowed.failure.empty(), windowed.failure);
  BOOST_TEST(windowed.greedy_converged);
  BOOST_TEST(windowed.window_truncated.empty());
  BOOST_TEST(windowed.windows == (std::vector<std::size_t>{2, 4, 8, 12}), "windows");
  BOOST_TEST_MESSAGE("window 2: " << windowed.reduced_solves << " solves");
  for (std::size_t b = 0; b < full.branches.size(); ++b) {
    BOOST_TEST_REQUIRE(windowed.branches[b].size() == full.branches[b].size());
    for (std::size_t k = 0; k < full.branches[b].size(); ++k) {
      const auto &f = full.branches[b][k], &g = windowed.branches[b][k];
      BOOST_TEST(std::abs(Complex(f.sigma - g.sigma, f.omega - g.omega)) < o.greedy_tolerance,
                 "branch " << b + 1 << " Qbar " << f.qbar << ": full " << f.sigma << " " << f.omega << ", window "
                           << g.sigma << " " << g.omega);
    }
  }

  // Mode 1 with a damping ratio of -0.12 over Qbar 1.5 ... 4.5.
  analysis::StructuralFamily unstable = [&cl](double q) {
    return analysis::structuralRows(analysis::sectionStructure(cl.so.section, {-0.12, 0.0}, q, cl.cc.fs.mach));
  };
  o.qbar.clear();
  for (int k = 0; k <= 12; ++k) o.qbar.push_back(1.5 + 0.25 * k);
  const auto plenty = analysis::linearFlutter(*cl.lin, unstable, o);
  BOOST_TEST_REQUIRE(plenty.failure.empty(), plenty.failure);
  BOOST_TEST_REQUIRE(plenty.flutter.has_value());
  BOOST_TEST_MESSAGE("onset at Qbar " << plenty.flutter->qbar << "; windows " << plenty.windows.size() << ", solves "
                                      << plenty.reduced_solves);
  BOOST_TEST_REQUIRE(plenty.windows.size() == 4u);                           // 2, 4, 8, 13 points
  BOOST_TEST_REQUIRE(plenty.flutter->qbar < o.qbar[plenty.windows[2] - 1]);  // inside the 8-point window
  // Just enough solves for the 8-point window: the 13-point one cannot converge.
  BOOST_TEST_REQUIRE(plenty.window_solves[3] > plenty.window_solves[2] + 1);
  o.greedy_max_solves = static_cast<int>(plenty.window_solves[2] + 1);
  const auto cut = analysis::linearFlutter(*cl.lin, unstable, o);
  BOOST_TEST_REQUIRE(cut.failure.empty(), cut.failure);
  BOOST_TEST(!cut.window_truncated.empty());
  BOOST_TEST_MESSAGE(cut.window_truncated);
  BOOST_TEST(cut.branches[0].size() == plenty.windows[2]);
  BOOST_TEST(cut.branches[0].back().qbar == o.qbar[plenty.windows[2] - 1]);
  BOOST_TEST_REQUIRE(cut.flutter.has_value());
  BOOST_TEST(std::abs(cut.flutter->qbar - plenty.flutter->qbar) < 1e-6);
  // Without an onset in a converged window the plain outcome stands: not converged, not truncated.
  o.greedy_max_solves = static_cast<int>(plenty.window_solves[0] + 1);
  const auto early = analysis::linearFlutter(*cl.lin, unstable, o);
  BOOST_TEST(early.window_truncated.empty());
  BOOST_TEST(!early.greedy_converged);
}
