#pragma once
// Flutter from the aeroelastic system linearized at its steady state, without time marching
// (docs/linear-flutter.md).
//
// The monolithic system y' = f(y) (coupling/MonolithicAeroelasticSystem, fully implicit) has the
// exact sparse Jacobian J = df/dy (coupling/CoupledJacobian, every block checked against finite
// differences). At the steady state y0 (q = q' = 0, mesh at rest) partition y = [f | s], f = the
// fluid W, the cell volumes V and the mesh d, s = [q; q'] (2m unknowns):
//   J = [ J_ff    J_fs      ]     J_ff, J_fs: the flow, volume and mesh rows,
//       [ L G_f   A + L G_s ]     A, L = B load_scale: the modal equations (eqs. 6-7), G = dC_Q/dy.
// In the section's nondimensionalization at a fixed Mach number only A depends on Qbar (the
// wind-off frequencies in flow units, w_i = omega_i c/a_inf ∝ 1/sqrt(Qbar)); load_scale =
// w_alpha^2 2 Qbar/pi = 8 M^2/(pi mu) does not. J_ff, J_fs and G are therefore computed once per
// Mach number and every Qbar costs only small dense algebra plus the shifted solves below.
//
// Small motions y = y0 + v e^{lambda t} exist where (Schur complement onto the modal unknowns)
//   D(lambda) s = 0,   D(lambda) = lambda I - A - L Gamma(lambda),
//   Gamma(lambda) = G_s + G_f (lambda I - J_ff)^{-1} J_fs        (m x 2m, independent of Qbar):
// Gamma is the linear frequency-domain generalized-force matrix, C_Q per unit (q, q') of the
// motion e^{lambda t}. One evaluation = one complex sparse LU (KLU) of lambda I - J_ff and 2m solves
// (4m with the derivative Gamma').
#include "structure/ModalModel.hpp"
#include "time/ComplexGmres.hpp"
#include "time/ComplexKluSolver.hpp"
#include "time/CsrPattern.hpp"

#include <Eigen/Dense>

#include <atomic>
#include <cmath>
#include <complex>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace aeromol::analysis {

namespace detail {
struct ComplexIlu;  // the block ILU of the iterative shifted solves (LinearFlutter.cpp)
}

using Complex = std::complex<double>;

// The structural rows at one Qbar: x' = A x + L u with u = C_Q (L = B load_scale), and the time
// scale that makes eigenvalues per omega_alpha.
struct StructuralRows {
  Eigen::MatrixXd A;  // 2m x 2m
  Eigen::MatrixXd L;  // 2m x m
  double omega_alpha_flow = 1.0;  // omega_alpha in flow units (c/a_inf)^-1
};
using StructuralFamily = std::function<StructuralRows(double qbar)>;

// Gamma(lambda) and Gamma'(lambda), exact or from a reduced model.
struct Transfer {
  Eigen::MatrixXcd gamma;   // m x 2m
  Eigen::MatrixXcd dgamma;  // d gamma / d lambda (empty unless asked for)
};
class AeroTransfer {
public:
  virtual ~AeroTransfer() = default;
  virtual Transfer evaluate(Complex lambda, bool derivative) = 0;
  // Every eigenvalue of the coupled system with these structural rows, where the forces have a
  // small state-space form Gamma(lambda) = G_s + C (lambda I - J_r)^-1 B (a reduced model): those of
  // [[A + L G_s, L C], [B, J_r]]. Empty where there is none (the full flow block is too large for a
  // dense eigensolver). The root locus' step test uses them: a weakly damped fluid eigenvalue beside
  // a branch is another curve a step can jump onto.
  virtual Eigen::VectorXcd coupledEigenvalues(const StructuralRows&) { return {}; }
};

// A low-rank part of the flow block outside its sparse pattern, J_ff = J_sparse + P Q^T (nf x r
// each): the point-vortex far field's coupling of every far-field cell to the wall
// (coupling::CoupledJacobian::lowRankTerms). Every solve with lambda I - J_ff then goes through the
// Sherman-Morrison-Woodbury identity on the sparse LU (r more solves per factorization), since the
// dense block would fill the LU.
struct LowRankFlow {
  Eigen::MatrixXd P, Q;
  Eigen::Index rank() const { return P.cols(); }
};

// How the shifted flow systems (lambda I - J_ff) X = B are solved. Direct: one complex sparse LU
// (KLU) per lambda, exact, for 2-D meshes. Iterative: for meshes whose LU does not fit (3-D). J_ff
// is block lower triangular in the order mesh d -> cell volumes V -> fluid W (the mesh rows are
// d' = S_F q' - lambda_m (d - S_F q), the volume rows the GCL fluxes of the mesh motion, and neither
// reads W), so
//   x_d = b_d / (lambda - J_dd),  x_V = (b_V + J_Vd x_d) / lambda,
//   (lambda I - J_WW) x_W = b_W + J_WV x_V + J_Wd x_d,
// and only the fluid block is solved by GMRES, right-preconditioned by a block ILU(k) of
// lambda I - J_WW + diag(1/dtau) on the kept blocks (the full stencil or the first-order one): a
// pseudo-time term and level-k fill, cost and memory linear in the cells. Without the pseudo-time
// term lambda I - J_WW is far from diagonally dominant at small |lambda| and its incomplete factors
// are unstable: fill alone then makes GMRES worse, not better (docs/performance.md).
struct ShiftedSolveOptions {
  bool iterative = false;
  std::size_t cells = 0;  // J_ff = [W: cells x block | V: cells | d]
  int block = 0;          // fluid unknowns per cell (Dim + 2)
  std::vector<std::vector<std::size_t>> preconditioner_blocks;  // per cell: sorted block columns kept
  // The values that approximate J_WW on those blocks (CSR order of the blocks' entries, row by
  // row, the blocks sorted): e.g. the first-order Jacobian -J1 diag(1/V). Empty: J_ff's own
  // entries there (the exact Jacobian's near-neighbour blocks).
  std::vector<double> preconditioner_values;
  // The order in which the ILU(0) eliminates the cells (position -> cell; empty: the cells' own
  // order). ILU(0) is exact along the direction that varies fastest, so putting the stiff
  // wall-normal direction first makes it a near line solve there.
  std::vector<std::size_t> cell_order;
  // Level of fill of the block ILU (0: ILU(0), the kept blocks' own pattern). Fill captures the
  // coupling that ILU(0) drops across the slower directions; each level costs memory and time
  // per iteration (docs/performance.md).
  int fill_level = 0;
  // Keep the ILU factors in single precision (computed in double): half the memory and bandwidth.
  bool single_precision_preconditioner = false;
  // Added to the diagonal of the preconditioner's cells (per cell, all its unknowns; empty: none):
  // a pseudo-time term 1/dtau that makes the factored matrix more diagonally dominant, so that its
  // incomplete factors stay stable where lambda I - J alone is far from dominant.
  std::vector<double> preconditioner_shift;
  // Matrix-free products y = J_ff v (v and y over the nf flow unknowns, real) used in place of the
  // assembled flow block for everything but the preconditioner and the mesh rows' diagonal, e.g.
  // differences of the right-hand side as the time-marching Newton iterations use them. Empty:
  // the assembled values.
  std::function<void(const double* v, double* y)> flow_product;
  time::ComplexGmresOptions gmres;
};

class LinearizedAeroelasticSystem final : public AeroTransfer {
public:
  // J in CSR (pattern, values) at the steady state, the offset of the structural unknowns and the
  // structural rows that J was assembled with (to separate A from L G); `low_rank`: the flow
  // block's part outside the pattern (may be empty).
  LinearizedAeroelasticSystem(const time::CsrPattern& pattern, const std::vector<double>& values,
                              std::size_t structure_offset, const StructuralRows& assembled_with,
                              LowRankFlow low_rank = {}, ShiftedSolveOptions shifted = {});
  ~LinearizedAeroelasticSystem();

  std::size_t modeCount() const { return modes_; }
  std::size_t flowSize() const { return nf_; }  // fluid + volume + mesh unknowns

  // Gamma(lambda) (and Gamma'(lambda)): one complex LU of lambda I - J_ff.
  Transfer evaluate(Complex lambda, bool derivative) override;
  // (lambda I - J_ff)^-k J_fs for k = 1..moments (nf x 2m each): the moments a reduced model
  // matches at lambda. One complex LU (its own, so that several shifts can be factored at once on
  // several threads).
  std::vector<Eigen::MatrixXcd> responses(Complex lambda, int moments) const;
  // J_ff x and J_ff^T x (real sparse times complex dense).
  Eigen::MatrixXcd multiplyFlow(const Eigen::MatrixXcd& x) const;
  Eigen::MatrixXcd multiplyFlowTransposed(const Eigen::MatrixXcd& x) const;
  const Eigen::MatrixXd& flowToStructure() const { return jfs_; }  // J_fs
  const Eigen::MatrixXd& forceOfFlow() const { return gf_; }        // G_f
  const Eigen::MatrixXd& forceOfStructure() const { return gs_; }   // G_s
  // The generalized-force matrix per unit q of the harmonic motion q e^{lambda t}, q' = lambda q:
  // C_Q = H(lambda) q, H = Gamma_q + lambda Gamma_q' (m x m).
  Eigen::MatrixXcd forceTransfer(Complex lambda);

  // Eigenvalues of the full Jacobian J(rows) (all n unknowns, the structural rows replaced by
  // `rows`) nearest `shift`, by shift-invert Arnoldi (`krylov` vectors; (J - shift I)^-1 by block
  // elimination on the LU of J_ff - shift I): an independent check of the Schur-complement eigenvalues that also shows fluid
  // eigenvalues near the axis. Sorted by distance to the shift.
  struct RitzValue {
    Complex lambda;
    double residual = 0.0;       // |J x - lambda x| / |x| / |lambda| (x the Ritz vector)
    double modal_fraction = 0.0;  // |x_s| / |x| over the structural unknowns (scaled to the flow's size)
  };
  std::vector<RitzValue> nearestEigenvalues(const StructuralRows& rows, Complex shift, int count, int krylov = 40);

  long factorizations() const { return factorizations_; }
  long luNonzeros() const { return lu_nonzeros_; }  // of the last LU of lambda I - J_ff (iterative: ILU factors)
  bool iterative() const { return shifted_.iterative; }
  // Iterative solves: how many, their GMRES iterations, the worst final relative residual.
  long krylovSolves() const { return krylov_solves_; }
  long krylovIterations() const { return krylov_iterations_; }
  double worstKrylovResidual() const;
  // Frees the block ILUs kept from finished iterative solves (later solves build new ones).
  void releasePreconditioners();

  // Solves (lambda I - J_ff) X = B in place (nf x cols, column-major) by the configured method.
  // `guess` (nf x cols, or null): an approximate solution the iterative method starts from (the
  // direct one ignores it).
  class ShiftedSolver {
  public:
    virtual ~ShiftedSolver() = default;
    virtual void solve(Complex* X, std::size_t cols, const Complex* guess = nullptr) const = 0;
  };
  std::unique_ptr<ShiftedSolver> shiftedSolver(Complex lambda) const;

private:
  class DirectSolver;
  class IterativeSolver;
  void prepareIterative();
  std::size_t nf_ = 0, modes_ = 0;
  time::CsrPattern jff_pattern_;
  std::vector<double> jff_;                // J_ff values in jff_pattern_ (diagonal always present)
  std::vector<std::size_t> jff_diagonal_;  // position of each row's diagonal
  Eigen::MatrixXd jfs_;                    // nf x 2m
  Eigen::MatrixXd gf_;                     // m x nf
  Eigen::MatrixXd gs_;                     // m x 2m
  LowRankFlow low_rank_;                   // J_ff = (sparse) + P Q^T
  ShiftedSolveOptions shifted_;
  // Iterative: the preconditioner's pattern (the kept blocks of the fluid rows) in the elimination
  // order (cell_order), and each entry's position in jff_ (-1: not in J_ff) or, with
  // preconditioner_values, in those.
  time::CsrPattern ilu_pattern_;
  std::vector<std::int64_t> ilu_source_;
  // ILU objects of finished solves, kept for the next ones: the symbolic ILU(k) and the factors'
  // storage are the same at every shift, only the values change (one object per concurrent solve;
  // building them anew cost 16 % of the 2-D root locus, mostly the allocation's page faults).
  std::unique_ptr<detail::ComplexIlu> takeIlu() const;
  void returnIlu(std::unique_ptr<detail::ComplexIlu> ilu) const;
  mutable std::mutex ilu_pool_mutex_;
  mutable std::vector<std::unique_ptr<detail::ComplexIlu>> ilu_pool_;
  mutable std::atomic<long> factorizations_{0}, lu_nonzeros_{0};
  mutable std::atomic<long> krylov_solves_{0}, krylov_iterations_{0};
  mutable std::atomic<long long> worst_residual_bits_{0};  // the worst residual's double bits (>= 0)
};

// Galerkin projection of the flow block onto a rational Krylov basis: V spans
// (s_j I - J_ff)^-1 J_fs and (s_j I - J_ff)^-2 J_fs at the shifts s_j, and
//   Gamma_r(lambda) = G_s + (G_f V) (lambda I - V^H J_ff V)^-1 V^H J_fs
// matches Gamma and Gamma' at every shift (two moments each). One complex LU per shift; every
// evaluation after that is dense algebra of the basis size (4m per shift).
//
// Tangential shifts (addTangents): the response to one motion direction s only,
// x = (lambda I - J_ff)^-1 J_fs s, one solve instead of 2m per moment. If x lies in the basis, the
// reduced Gamma_r(lambda) s equals Gamma(lambda) s (Galerkin: (lambda - V^H J V) y = V^H b has the
// exact solution's coordinates), so an eigenpair (lambda, s) of the full model at which the model
// was enriched is one of the reduced model too. That is what the greedy basis of the root locus
// builds on (LinearFlutterOptions::basis).
class ReducedAeroTransfer final : public AeroTransfer {
public:
  ReducedAeroTransfer(LinearizedAeroelasticSystem& full, int moments) : full_(full), moments_(moments) {}
  void addShift(Complex s) { addShifts({s}); }
  // The shifts' LUs run concurrently on the run's threads (time::threadCount()); the basis is
  // extended in the order given, so the model does not depend on the thread count.
  void addShifts(const std::vector<Complex>& s) { addShifts(s, moments_); }
  void addShifts(const std::vector<Complex>& s, int moments);
  struct Tangent {
    Complex lambda;
    Eigen::VectorXcd direction;  // 2m: (q, q')
    // If the solve at lambda fails (GMRES does not reach its tolerance), solve at i Im lambda.
    bool axis_fallback = false;
  };
  // One solve per tangent, concurrently as addShifts.
  void addTangents(const std::vector<Tangent>& t);
  // The reduced solution's relative residual in the full flow system at (lambda, s):
  // |J_fs s - (lambda I - J_ff) V y| / |J_fs s|, y the reduced solution. One product with J_ff, no
  // solve: the greedy basis' error indicator.
  double residual(Complex lambda, const Eigen::VectorXcd& direction) const;
  // The same for several directions at once (2m x d; one pass over the flow block): per column.
  Eigen::VectorXd residuals(Complex lambda, const Eigen::MatrixXcd& directions) const;
  const std::vector<Complex>& shifts() const { return shifts_; }
  std::size_t basisSize() const { return static_cast<std::size_t>(V_.cols()); }
  long solves() const { return solves_; }  // right-hand sides solved with the full flow block
  const Eigen::MatrixXcd& basis() const { return V_; }  // V (nf x basisSize), orthonormal columns
  // Continues from a basis an earlier run built on the same system (a checkpoint): V is taken as
  // it is (nf rows, orthonormal columns, else std::invalid_argument) and its projections
  // V^H J_ff V, V^H J_fs, G_f V are computed anew from this system, so that the reduced model is
  // exactly the Galerkin projection of this run's Jacobian onto that subspace.
  void restore(Eigen::MatrixXcd basis, std::vector<Complex> shifts, long solves);
  Transfer evaluate(Complex lambda, bool derivative) override;
  Eigen::VectorXcd coupledEigenvalues(const StructuralRows& rows) override;

private:
  void extend(const std::vector<std::vector<Eigen::MatrixXcd>>& responses);
  // The reduced model's flow response V (lambda I - J_r)^-1 V^H J_fs s (nf), for the basis so far.
  Eigen::VectorXcd reducedSolution(Complex lambda, const Eigen::VectorXcd& direction) const;
  LinearizedAeroelasticSystem& full_;
  int moments_;
  long solves_ = 0;
  std::vector<Complex> shifts_;
  Eigen::MatrixXcd V_, Jr_, br_, cr_;
};

// Modes that are fixed combinations of the assembled ones: new mode j = sum_i C(i, j) assembled
// mode i. The wall and mesh motion, the wall velocity and the generalized forces C_Qi = -∮Cp n.d_i
// are linear in the shapes at the linearization point (G_s bilinear), so
//   Gamma_new(lambda) = C^T Gamma(lambda) (C ⊕ C)
// with no new flow solve. This is how another structure (other coupled modes, another elastic
// axis: every rigid motion of a section is a combination of two of them) reuses the flow block's
// factorizations (flutter sensitivities, docs/linear-flutter.md).
class CombinedModes final : public AeroTransfer {
public:
  CombinedModes(AeroTransfer& assembled, Eigen::MatrixXd combination)
      : assembled_(assembled), C_(std::move(combination)) {}
  Transfer evaluate(Complex lambda, bool derivative) override;

private:
  AeroTransfer& assembled_;
  Eigen::MatrixXd C_;  // m x m
};

struct EigenOptions {
  double tolerance = 1e-11;  // |Newton step| <= tolerance * omega_alpha_flow
  int max_iterations = 30;
};

struct AeroelasticEigenvalue {
  Complex lambda;           // flow units
  Eigen::VectorXcd right;   // D(lambda) right = 0, |right| = 1
  Eigen::VectorXcd left;    // left^H D(lambda) = 0
  Eigen::MatrixXcd gamma;   // Gamma at the last evaluation
  Eigen::MatrixXcd dD;      // D'(lambda)
  int iterations = 0;
  bool converged = false;
};

// Newton's method on mu(lambda) = lambda from `guess`, mu the eigenvalue of A + L Gamma(lambda)
// nearest the iterate (then D(lambda) right = 0).
AeroelasticEigenvalue solveAeroelasticEigenvalue(AeroTransfer& system, const StructuralRows& rows,
                                                 Complex guess, const EigenOptions& options = {});

// d lambda / d p of a converged eigenvalue, given dA/dp and dL/dp (left and right eigenvectors),
// and d Gamma / d p if the aerodynamic forces change with p too.
Complex eigenvalueSensitivity(const AeroelasticEigenvalue& e, const Eigen::MatrixXd& dA, const Eigen::MatrixXd& dL,
                              const Eigen::MatrixXcd& dgamma = {}, const Eigen::MatrixXd& L = {});

struct RootLocusPoint {
  double qbar = 0.0;
  Complex lambda;                    // flow units
  double sigma = 0.0, omega = 0.0;   // per omega_alpha
  std::vector<double> modal_content;  // |q_i| / max_j |q_j| of the eigenvector
  int iterations = 0;
  Eigen::VectorXcd right;  // the eigenvector (q, q')
  // Reduced model: the full flow system's relative residual of its flow response at this
  // eigenpair (ReducedAeroTransfer::residual); NaN with the exact Gamma.
  double model_residual = NAN;
  // The scale of the aerodynamic load rows L: 1 on the root locus, below 1 on the coupling
  // homotopy's path to its first point (flutter.start_steps).
  double coupling = 1.0;
};

struct FlutterCrossing {
  std::size_t branch = 0;
  double qbar = 0.0;
  double omega = 0.0;  // per omega_alpha
  Complex lambda;
  bool onset = true;  // true: stable -> unstable with increasing Qbar
  int iterations = 0;
  std::vector<double> modal_content;
  // Reduced model: how far the last enrichment moved the crossing (Qbar; omega per omega_alpha).
  double refinement_qbar_change = 0.0, refinement_omega_change = 0.0;
  Eigen::VectorXcd right;  // the eigenvector (q, q')
  // False: the crossing of an eigenvalue other than the followed branches, found by the spectrum
  // watch (LinearFlutterOptions::watch_spectrum); `branch` is then its mode of largest content.
  bool followed = true;
};

// A structural parameter p whose effect on the flutter point is wanted: the structural rows at
// (Qbar, p) and the modes at p as combinations of the assembled ones (CombinedModes; the identity
// at p = value). Derivatives of both are taken by fourth-order central differences with `step`
// (they are small closed-form matrices); everything aerodynamic comes from the eigenvectors.
struct StructuralParameter {
  std::string name;
  double value = 0.0;
  double step = 1e-3;
  std::function<StructuralRows(double qbar, double p)> rows;
  std::function<Eigen::MatrixXd(double p)> modes;
};

// d(flutter point)/dp at a crossing: Re lambda(Qbar_f(p), p) = 0, so
//   dQbar_f/dp = -Re(dlambda/dp) / Re(dlambda/dQbar),
// dlambda/dp = w^H (dA + dL Gamma + L dGamma) v / w^H D' v, dGamma = dC^T Gamma + Gamma (dC ⊕ dC).
struct FlutterSensitivity {
  std::string name;
  double value = 0.0;
  double dqbar = 0.0;        // dQbar_f / dp
  double dspeed_index = 0.0;  // dV_f / dp, V_f = sqrt(Qbar_f)
  double domega = 0.0;       // d(omega_f / omega_alpha) / dp
  // The check: central differences (p ± step) of the crossing located again (Newton on
  // Re lambda(Qbar) = 0 with the perturbed rows and CombinedModes). NaN if not asked for.
  double dqbar_check = NAN, domega_check = NAN;
};

// One round of the greedy basis: the basis size after it, the largest residual found and the
// largest eigenvalue change its enrichment caused (per omega_alpha).
struct GreedyRound {
  std::size_t basis = 0;
  double worst_residual = 0.0, worst_change = 0.0;
};

// Where the greedy basis stands besides the basis itself: per branch the eigenvalue change per
// unit residual its last enrichment showed (NaN: none yet) and that change (infinite: none yet),
// and the rounds so far. With the model's basis, shifts and solve count, that is all a later run
// needs to continue the greedy rounds where this one stopped (aeromol flutter --restart).
struct GreedyProgress {
  bool started = false;  // the wind-off tangents are in the basis
  std::vector<double> gain, last_change;
  std::vector<GreedyRound> rounds;
  // Per branch, its largest full-system residual at each round that enriched it (the stall guard:
  // LinearFlutterOptions::greedy_stall_enrichments). Empty lists for a basis resumed from a
  // checkpoint that predates them: the guard then starts with the resumed run.
  std::vector<std::vector<double>> enrichment_residuals;
};

// The branch the greedy rounds stalled on: its last `residuals` (one per enrichment) never fell
// below half the residual before them (LinearFlutterOptions::greedy_stall_enrichments).
struct GreedyStall {
  std::size_t branch = 0;
  double qbar = 0.0;  // its worst point in the last round that enriched it
  std::vector<double> residuals;
};
struct GreedyResume {
  Eigen::MatrixXcd basis;  // nf x r, orthonormal
  std::vector<Complex> shifts;
  long solves = 0;
  GreedyProgress progress;
};

// The stall guard (LinearFlutterOptions::greedy_stall_enrichments = k): with the residuals
// r_1..r_n of one branch's enrichments, the branch stalls when none of the last k fell below
// r_(n-k) / 2. Returns r_(n-k)..r_n then, else nothing (also for k <= 0 or n <= k).
std::vector<double> greedyStallWindow(const std::vector<double>& residuals, int k);

struct LinearFlutterOptions {
  std::vector<double> qbar;  // root-locus points, ascending
  EigenOptions eigen;
  double crossing_tolerance = 1e-9;  // |sigma| / omega_alpha at the crossing
  // The root locus on a reduced model (ReducedAeroTransfer) with shifts on the imaginary axis
  // covering every branch's frequency range at most this ratio apart; each crossing then refined by
  // adding its own frequency as a shift until it moves less than the tolerances (so that the
  // crossing is that of the exact Gamma). false: the exact Gamma at every Newton iteration.
  bool reduced_model = true;
  // How the reduced model's basis is built:
  // - moments: shifts on the imaginary axis covering every branch (shift_ratio apart), the 2m
  //   responses and their moments at each (2m * moments solves per shift);
  // - greedy: tangential shifts (ReducedAeroTransfer::addTangents, one solve each, started from
  //   the model's own solution) at the wind-off eigenpairs of the first and the last Qbar; then,
  //   round after round, at the root-locus points of largest predicted error: each branch's point
  //   of largest full-system residual (ReducedAeroTransfer::residual) times the branch's gain, the
  //   eigenvalue change per unit residual its last enrichment caused. A branch is done when its
  //   last enrichment moved the eigenvalue, and its predicted error, by at most greedy_tolerance
  //   (|d lambda| / omega_alpha). Each round enriches one point per thread. Far fewer solves than
  //   the moments when each is expensive (3-D); the crossings are then refined by tangents too.
  enum class Basis { moments, greedy };
  Basis basis = Basis::moments;
  double shift_ratio = 1.5;
  int moments = 4;  // per shift: Gamma and its first moments-1 derivatives are matched there
  double greedy_tolerance = 1e-4;
  int greedy_max_solves = 120;  // the greedy rounds stop there (reported as not converged)
  // Branch points with a damping ratio -Re(lambda)/|lambda| above this are neither enrichment
  // targets nor held to greedy_tolerance: so damped a branch is not near a crossing, and a strongly
  // damped structural branch that has merged with the fluid's own modes has no single eigenvalue
  // to converge to (at M 0.678 on the wing such points took 90 of 120 solves). >= 1: every point.
  double greedy_damping_ratio_limit = 0.2;
  // The stall guard: a branch whose last this many enrichments all left its largest full-system
  // residual above half the residual before them ends the analysis as a failure (GreedyStall, the
  // locus as the model stood kept; 0: never). A converging basis can sit on a plateau first:
  // Isogai at 200 chords over Qbar 0.1-1.0 held mode 1 near 1e-2 for 16 enrichments and then
  // converged to the right crossing; at 400 chords it stayed there for 30 (run stopped after
  // 1152 s). 20 lets the first through and stops the second at its 23rd (docs/linear-flutter.md).
  int greedy_stall_enrichments = 20;
  // The first root-locus point is reached from the wind-off eigenvalues by switching the
  // aerodynamic coupling on in this many steps (the load rows L scaled by 1/n, 2/n, ..., 1, each
  // step halved where Newton fails or a branch jumps), so that each branch is the eigenvalue
  // continuous from its structural mode. 0: Newton from the wind-off eigenvalue at once, which on
  // a resolved outer field can converge to a weakly damped fluid eigenvalue next to the mode
  // (Isogai at 200 and 300 chords with outward steps of 0.5 chord; docs/linear-flutter.md).
  int start_steps = 4;
  // Greedy basis: > 0 builds it on a growing window of the root locus: the first greedy_window Qbar
  // points until the rounds converge there, then twice as many, and so on up to all points, each
  // wider window starting from the narrower one's basis (the stall guard's history restarts with
  // each window). Over the whole range at once, a model whose basis comes from far-off points can
  // carry the first point onto another eigenvalue (Isogai at 200 chords over Qbar 0.1-1.0), where
  // the basis of a narrow range gives the full system's. Where a wider window stalls or exhausts
  // greedy_max_solves after a narrower one has shown an onset, the locus ends at the narrower one
  // (LinearFlutterResult::window_truncated). 0: all points at once.
  int greedy_window = 0;
  // Greedy basis: once it has converged, the first Qbar point is found again on the full system
  // (the same homotopy, full solves); where a branch's eigenvalue there differs from the model's by
  // more than greedy_tolerance, the model is enriched at the full system's eigenpair, the branch
  // starts from it, and the rounds continue. Near a weakly damped fluid mode the model's Newton can
  // converge to the other eigenvalue and the rounds then make the model exact there (Isogai at
  // 200 chords with outward steps of 0.5 chord: mode 1 at Qbar 0.1 at sigma -0.041 and no onset,
  // against -0.0127 on the full system). Costs the homotopy's Newton iterations in full solves;
  // there it corrected the first point, and the next Qbar step fell back onto the other eigenvalue.
  bool check_start = false;
  // Where the model gives its whole coupled spectrum (the reduced model), look at every root-locus
  // point for an unstable eigenvalue other than the followed branches, near their frequencies
  // (between half the lowest and twice the highest). The lowest Qbar point with one is followed
  // back in Qbar to where it is stable, and its crossing located and refined like a branch's
  // (FlutterCrossing::followed false). A branch follows the eigenvalue continuous in Qbar; where
  // it passes a weakly damped fluid eigenvalue closely, the two exchange character, and the one
  // that then goes unstable may be the other (docs/linear-flutter.md, "The spectrum watch").
  bool watch_spectrum = true;
  // Moments basis: after the covering shifts, every root-locus point's model residual is checked;
  // where a branch has points within greedy_damping_ratio_limit above this, the model is refined
  // there by a shift at the point itself (Gamma and Gamma' exact there, one LU each), round after
  // round as the greedy basis (the same greedy_tolerance and greedy_max_solves), until every such
  // branch's last refinement moved it by at most greedy_tolerance. The covering shifts miss the
  // weakly damped fluid eigenvalues of a large, resolved domain, and the model then has eigenvalues
  // the full Jacobian has not (docs/linear-flutter.md, far field). 0: every branch is refined at
  // least once; infinite: never (the covering shifts alone).
  double moments_residual_tolerance = 1e-6;
  // Sensitivities of the first onset (LinearFlutterResult::sensitivities), checked by finite
  // differences of the re-located crossing if `sensitivity_check`.
  std::vector<StructuralParameter> parameters;
  bool sensitivity_check = true;
  // Polled before every sparse LU and every Qbar point: true ends the analysis (`stopped`).
  std::function<bool()> stop_requested;
  // Greedy basis: called with the model and its progress after the wind-off tangents, after every
  // round (`final` false: the caller may skip it), and once when the analysis ends, however it ends
  // (`final` true; the basis then includes the crossings' refinement). A stop or failure in the
  // middle of a round leaves the model and the progress as the last whole round left them.
  std::function<void(const ReducedAeroTransfer&, const GreedyProgress&, bool final)> greedy_checkpoint;
  // Greedy basis: start from this instead of the wind-off tangents (moved from). Its progress must
  // have one entry per branch.
  std::shared_ptr<GreedyResume> greedy_resume;
};

struct LinearFlutterResult {
  std::vector<std::vector<RootLocusPoint>> branches;  // per structural branch, along opts.qbar
  // Per branch, its points on the coupling homotopy to the first Qbar (flutter.start_steps), at
  // RootLocusPoint::coupling below 1; empty without the homotopy.
  std::vector<std::vector<RootLocusPoint>> start_path;
  std::vector<FlutterCrossing> crossings;             // every sign change of sigma, by Qbar
  std::optional<FlutterCrossing> flutter;             // the first onset
  long factorizations = 0;
  std::size_t reduced_basis = 0;             // 0: exact Gamma throughout
  std::vector<Complex> shifts;               // of the reduced model, in the order added
  // The reduced model as refined at the crossings (null: exact Gamma); it refers to the system.
  std::shared_ptr<ReducedAeroTransfer> reduced;
  std::vector<FlutterSensitivity> sensitivities;  // of `flutter`, per options.parameters
  // Greedy basis: per round (those of the run resumed from first), GreedyRound; converged: every
  // branch within the tolerance before the solve limit.
  std::vector<GreedyRound> greedy_rounds;
  std::size_t resumed_rounds = 0;  // of greedy_rounds, done by the run resumed from (options.greedy_resume)
  long resumed_solves = 0;         // of reduced_solves, done by that run
  bool greedy_converged = false;
  // LinearFlutterOptions::greedy_window: why the root locus ends before the last Qbar (empty: it
  // does not), the window sizes the rounds converged on and the solves spent by then.
  std::string window_truncated;
  std::vector<std::size_t> windows;
  std::vector<long> window_solves;
  // check_start: per branch, the full system's eigenvalue at the first Qbar and the model's before
  // the check (flow units; empty without the check), and whether the model was corrected there.
  std::vector<Complex> start_check_full, start_check_model;
  bool start_corrected = false;
  std::vector<GreedyStall> greedy_stalls;  // the branch the stall guard ended the analysis on
  long reduced_solves = 0;  // right-hand sides solved with the full flow block for the reduced model
  std::string failure;  // non-empty: why the locus stopped (a point or crossing that did not converge)
  bool stopped = false;  // by stop_requested
  // The spectrum watch (LinearFlutterOptions::watch_spectrum): an eigenvalue other than the
  // branches', per omega_alpha, unstable already at the first Qbar point (NaN: none).
  Complex unstable_at_start{NAN, NAN};
  // What the watch found, in one line (empty: it did not run, the model having no spectrum).
  std::string spectrum_watch;
  int watch_spurious = 0;  // unstable eigenvalues of the reduced model the full system did not confirm
};

// Root locus of every structural branch (started from the wind-off eigenvalues of A at the first
// Qbar, continued in Qbar) and each crossing of the imaginary axis by Newton on Re lambda(Qbar) = 0
// with d lambda/d Qbar from the eigenvectors. `progress` gets one line per Qbar point. A point that
// does not converge ends the locus: `failure` names its Qbar and branch, what was done is kept.
LinearFlutterResult linearFlutter(LinearizedAeroelasticSystem& system, const StructuralFamily& family,
                                  const LinearFlutterOptions& options,
                                  const std::function<void(const std::string&)>& progress = {});
// The same on any aerodynamic model of `modes` modes (e.g. tabulated forces, analysis/ClassicalFlutter):
// the forces as given throughout (options.reduced_model is ignored).
LinearFlutterResult linearFlutter(AeroTransfer& model, std::size_t modes, const StructuralFamily& family,
                                  const LinearFlutterOptions& options,
                                  const std::function<void(const std::string&)>& progress = {});

}  // namespace aeromol::analysis
