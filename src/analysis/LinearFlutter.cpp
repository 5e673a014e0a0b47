#include "analysis/LinearFlutter.hpp"

#include "time/BlockIlu.hpp"
#include "time/Threads.hpp"

#include <omp.h>

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <stdexcept>

namespace aeromol::analysis {

namespace {

// G = L_q'^-1 (J_q' - A_q'): the q' rows of L (m x m) must be invertible.
Eigen::MatrixXd loadRowsInverse(const StructuralRows& r, std::size_t m) {
  const Eigen::MatrixXd Lq = r.L.bottomRows(static_cast<Eigen::Index>(m));
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Lq);
  if (!lu.isInvertible()) throw std::invalid_argument("linear flutter: the load rows of the structure are singular");
  return lu.inverse();
}


std::vector<double> modalContent(const Eigen::VectorXcd& s, std::size_t m) {
  std::vector<double> c(m);
  double big = 0.0;
  for (std::size_t i = 0; i < m; ++i) big = std::max(big, c[i] = std::abs(s(static_cast<Eigen::Index>(i))));
  for (double& x : c) x = big > 0 ? x / big : 0.0;
  return c;
}

// Solves with A + s P Q^T given the sparse LU of A (Sherman-Morrison-Woodbury):
//   (A + s P Q^T)^-1 = A^-1 - s Z (I + s Q^T Z)^-1 Q^T A^-1,  Z = A^-1 P.
class WoodburySolver {
public:
  WoodburySolver(time::ComplexKluSolver& lu, const LowRankFlow& low_rank, double s) : lu_(lu), s_(s) {
    if (low_rank.rank() == 0) return;
    Z_ = low_rank.P.cast<Complex>();
    lu_.solve(Z_.data(), static_cast<std::size_t>(Z_.cols()));
    Qt_ = low_rank.Q.transpose().cast<Complex>();
    const auto r = low_rank.rank();
    capacitance_ = Eigen::PartialPivLU<Eigen::MatrixXcd>(Eigen::MatrixXcd::Identity(r, r) + s_ * Qt_ * Z_);
  }
  // X (nf x cols, column-major) is overwritten by the solution.
  void solve(Complex* X, std::size_t cols) const {
    lu_.solve(X, cols);
    if (Z_.cols() == 0) return;
    Eigen::Map<Eigen::MatrixXcd> x(X, Z_.rows(), static_cast<Eigen::Index>(cols));
    x -= s_ * Z_ * capacitance_.solve(Qt_ * x);
  }

private:
  time::ComplexKluSolver& lu_;
  double s_;
  Eigen::MatrixXcd Z_, Qt_;
  Eigen::PartialPivLU<Eigen::MatrixXcd> capacitance_;
};

}  // namespace

LinearizedAeroelasticSystem::LinearizedAeroelasticSystem(const time::CsrPattern& pattern,
                                                         const std::vector<double>& values,
                                                         std::size_t structure_offset,
                                                         const StructuralRows& assembled_with, LowRankFlow low_rank,
                                                         ShiftedSolveOptions shifted)
    : nf_(structure_offset), modes_(static_cast<std::size_t>(assembled_with.L.cols())),
      low_rank_(std::move(low_rank)), shifted_(std::move(shifted)) {
  if (low_rank_.rank() > 0 &&
      (low_rank_.P.rows() != static_cast<Eigen::Index>(nf_) || low_rank_.Q.rows() != static_cast<Eigen::Index>(nf_) ||
       low_rank_.Q.cols() != low_rank_.rank()))
    throw std::invalid_argument("linear flutter: the low-rank flow term does not fit the flow block");
  const std::size_t n = pattern.rows(), m = modes_;
  if (n != nf_ + 2 * m || values.size() != pattern.nonzeros() ||
      assembled_with.A.rows() != static_cast<Eigen::Index>(2 * m))
    throw std::invalid_argument("linear flutter: Jacobian and structural rows do not fit together");
  const auto M = static_cast<Eigen::Index>(m);
  // J_ff is copied straight into its own CSR arrays (two passes: count, then fill), with a zero
  // diagonal added where J has none: on the paper's wing J has 1.4e8 entries, and an intermediate
  // list of rows would double the peak memory of the analysis.
  jff_pattern_ = {};
  jff_pattern_.row_start.assign(nf_ + 1, 0);
  for (std::size_t i = 0; i < nf_; ++i) {
    std::int64_t count = 0;
    bool diagonal = false;
    for (auto k = pattern.row_start[i]; k < pattern.row_start[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(pattern.column[static_cast<std::size_t>(k)]);
      if (j < nf_) ++count;
      diagonal = diagonal || j == i;
    }
    jff_pattern_.row_start[i + 1] = jff_pattern_.row_start[i] + count + (diagonal ? 0 : 1);
  }
  jff_pattern_.column.resize(static_cast<std::size_t>(jff_pattern_.row_start[nf_]));
  jff_.assign(jff_pattern_.column.size(), 0.0);
  jff_diagonal_.assign(nf_, 0);
  jfs_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nf_), 2 * M);
  Eigen::MatrixXd js = Eigen::MatrixXd::Zero(2 * M, static_cast<Eigen::Index>(n));  // structural rows of J
  for (std::size_t i = 0; i < n; ++i) {
    auto e = i < nf_ ? static_cast<std::size_t>(jff_pattern_.row_start[i]) : 0;
    bool diagonal_done = false;
    auto placeDiagonal = [&] {  // a zero diagonal where J's sorted columns pass i without one
      jff_diagonal_[i] = e;
      jff_pattern_.column[e++] = static_cast<std::int64_t>(i);
      diagonal_done = true;
    };
    for (auto k = pattern.row_start[i]; k < pattern.row_start[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(pattern.column[static_cast<std::size_t>(k)]);
      const double v = values[static_cast<std::size_t>(k)];
      if (i < nf_ && j < nf_) {
        if (!diagonal_done && j > i) placeDiagonal();
        if (j == i) {
          jff_diagonal_[i] = e;
          diagonal_done = true;
        }
        jff_pattern_.column[e] = static_cast<std::int64_t>(j);
        jff_[e++] = v;
      } else if (i < nf_) {
        jfs_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j - nf_)) = v;
      } else {
        js(static_cast<Eigen::Index>(i - nf_), static_cast<Eigen::Index>(j)) = v;
      }
    }
    if (i < nf_ && !diagonal_done) placeDiagonal();
  }
  // The q rows are q' exactly (no load); the q' rows are A + L G.
  const Eigen::MatrixXd sub = js.rightCols(2 * M) - assembled_with.A;
  if (js.topRows(M).leftCols(static_cast<Eigen::Index>(nf_)).cwiseAbs().maxCoeff() != 0.0 ||
      sub.topRows(M).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + assembled_with.A.cwiseAbs().maxCoeff()))
    throw std::logic_error("linear flutter: the q rows of the Jacobian are not dq/dt = q'");
  const Eigen::MatrixXd Linv = loadRowsInverse(assembled_with, m);
  gf_ = Linv * js.bottomRows(M).leftCols(static_cast<Eigen::Index>(nf_));
  gs_ = Linv * sub.bottomRows(M);
  if (shifted_.iterative) prepareIterative();
}

LinearizedAeroelasticSystem::~LinearizedAeroelasticSystem() = default;

void LinearizedAeroelasticSystem::prepareIterative() {
  const std::size_t B = static_cast<std::size_t>(shifted_.block), nc = shifted_.cells, nw = nc * B, nv = nw + nc;
  if ((B != 4 && B != 5) || nv > nf_ || shifted_.preconditioner_blocks.size() != nc)
    throw std::invalid_argument("linear flutter: the iterative solve's layout does not fit the flow block");
  // The elimination needs J_ff block lower triangular in the order d -> V -> W (see the header).
  for (std::size_t i = nw; i < nf_; ++i)
    for (auto k = jff_pattern_.row_start[i]; k < jff_pattern_.row_start[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(jff_pattern_.column[static_cast<std::size_t>(k)]);
      const bool allowed = j == i || (i < nv && j >= nv);
      if (!allowed && jff_[static_cast<std::size_t>(k)] != 0.0)
        throw std::logic_error(fmt::format("linear flutter: the {} row {} depends on unknown {}: the iterative solve "
                                           "needs mesh rows that read only the mesh node itself and volume rows "
                                           "that read only the mesh", i < nv ? "volume" : "mesh", i, j));
    }
  for (Eigen::Index r = 0; r < low_rank_.rank(); ++r)
    for (std::size_t i = nw; i < nf_; ++i)
      if (low_rank_.P(static_cast<Eigen::Index>(i), r) != 0.0 || low_rank_.Q(static_cast<Eigen::Index>(i), r) != 0.0)
        throw std::logic_error("linear flutter: a low-rank flow term outside the fluid block");
  // The kept blocks of each cell, sorted, with the diagonal block; `first` counts the entries of
  // the preconditioner's own CSR order (cell by cell, row by row, the blocks sorted), the order of
  // preconditioner_values.
  auto& kept = shifted_.preconditioner_blocks;
  std::vector<std::size_t> first(nc + 1, 0);
  for (std::size_t c = 0; c < nc; ++c) {
    auto& blocks = kept[c];
    std::sort(blocks.begin(), blocks.end());
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
    if (!std::binary_search(blocks.begin(), blocks.end(), c)) blocks.insert(std::lower_bound(blocks.begin(), blocks.end(), c), c);
    if (blocks.back() >= nc) throw std::invalid_argument("linear flutter: a preconditioner block outside the fluid block");
    first[c + 1] = first[c] + blocks.size() * B * B;
  }
  if (!shifted_.preconditioner_shift.empty() && shifted_.preconditioner_shift.size() != nc)
    throw std::invalid_argument("linear flutter: the preconditioner's diagonal shift does not fit the cells");
  if (!shifted_.preconditioner_values.empty() && shifted_.preconditioner_values.size() != first[nc])
    throw std::invalid_argument(fmt::format("linear flutter: {} preconditioner values for {} entries of its blocks",
                                            shifted_.preconditioner_values.size(), first[nc]));
  // The ILU's pattern: the same blocks with the cells renumbered in the elimination order, and
  // where each entry's value comes from (J_ff or preconditioner_values).
  auto& order = shifted_.cell_order;
  if (order.empty())
    for (std::size_t c = 0; c < nc; ++c) order.push_back(c);
  std::vector<std::size_t> position(nc, nc);
  if (order.size() != nc) throw std::invalid_argument("linear flutter: the cell order is not a permutation");
  for (std::size_t r = 0; r < nc; ++r) {
    if (order[r] >= nc || position[order[r]] != nc)
      throw std::invalid_argument("linear flutter: the cell order is not a permutation");
    position[order[r]] = r;
  }
  const bool own_values = shifted_.preconditioner_values.empty();
  ilu_pattern_ = {};
  ilu_pattern_.row_start.reserve(nw + 1);
  ilu_pattern_.row_start.push_back(0);
  ilu_pattern_.column.reserve(first[nc]);
  ilu_source_.clear();
  ilu_source_.reserve(first[nc]);
  std::vector<std::pair<std::size_t, std::size_t>> row;  // (new block column, index among the sorted blocks)
  for (std::size_t r = 0; r < nc; ++r) {
    const std::size_t c = order[r];
    const auto& blocks = kept[c];
    row.clear();
    for (std::size_t q = 0; q < blocks.size(); ++q) row.emplace_back(position[blocks[q]], q);
    std::sort(row.begin(), row.end());
    for (std::size_t a = 0; a < B; ++a) {
      const std::size_t i = c * B + a;
      const auto jb = jff_pattern_.column.begin() + jff_pattern_.row_start[i];
      const auto je = jff_pattern_.column.begin() + jff_pattern_.row_start[i + 1];
      for (const auto& [pb, q] : row)
        for (std::size_t e = 0; e < B; ++e) {
          ilu_pattern_.column.push_back(static_cast<std::int64_t>(pb * B + e));
          if (own_values) {
            const auto j = static_cast<std::int64_t>(blocks[q] * B + e);
            const auto it = std::lower_bound(jb, je, j);
            ilu_source_.push_back(it != je && *it == j ? it - jff_pattern_.column.begin() : -1);
          } else {
            ilu_source_.push_back(static_cast<std::int64_t>(first[c] + (a * blocks.size() + q) * B + e));
          }
        }
      ilu_pattern_.row_start.push_back(static_cast<std::int64_t>(ilu_pattern_.column.size()));
    }
  }
}

double LinearizedAeroelasticSystem::worstKrylovResidual() const {
  const long long bits = worst_residual_bits_.load();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// lambda I - J_ff by its sparse LU (with the low-rank part by Sherman-Morrison-Woodbury).
class LinearizedAeroelasticSystem::DirectSolver final : public LinearizedAeroelasticSystem::ShiftedSolver {
public:
  DirectSolver(const LinearizedAeroelasticSystem& s, Complex lambda)
      : lu_(s.jff_pattern_, fmt::format("linear flutter: lambda I - J_ff at lambda = {:.6g}{:+.6g}i", lambda.real(),
                                        lambda.imag())) {
    std::vector<Complex> a(s.jff_.size());
    for (std::size_t k = 0; k < a.size(); ++k) a[k] = -s.jff_[k];
    for (std::size_t i = 0; i < s.nf_; ++i) a[s.jff_diagonal_[i]] += lambda;
    lu_.factor(a);
    ++s.factorizations_;
    s.lu_nonzeros_ = lu_.luNonzeros();
    woodbury_ = std::make_unique<WoodburySolver>(lu_, s.low_rank_, -1.0);  // (lambda I - J_sparse) - P Q^T
  }
  void solve(Complex* X, std::size_t cols, const Complex* = nullptr) const override { woodbury_->solve(X, cols); }

private:
  time::ComplexKluSolver lu_;
  std::unique_ptr<WoodburySolver> woodbury_;
};

// The block ILU of the iterative solves, for either block size and storage precision.
struct detail::ComplexIlu {
  virtual ~ComplexIlu() = default;
  virtual void factorize(const std::function<Complex(std::size_t)>& entry) = 0;
  virtual void solve(const Complex* r, Complex* z) const = 0;
  virtual std::size_t blockNonzeros() const = 0;
};

namespace {

using detail::ComplexIlu;

template <int B, class Storage> struct ComplexIluOf final : ComplexIlu {
  time::BlockIlu<B, Complex, Storage> ilu;
  ComplexIluOf(const time::CsrPattern& P, std::size_t cells, int fill)
      : ilu(P.row_start.data(), P.column.data(), P.rows(), cells, fill) {}
  void factorize(const std::function<Complex(std::size_t)>& entry) override { ilu.factorize(entry); }
  void solve(const Complex* r, Complex* z) const override { ilu.solve(r, z); }
  std::size_t blockNonzeros() const override { return ilu.blockNonzeros(); }
};

std::unique_ptr<ComplexIlu> makeIlu(int block, bool single, const time::CsrPattern& P, std::size_t cells, int fill) {
  using Single = std::complex<float>;
  if (block == 5) {
    if (single) return std::make_unique<ComplexIluOf<5, Single>>(P, cells, fill);
    return std::make_unique<ComplexIluOf<5, Complex>>(P, cells, fill);
  }
  if (single) return std::make_unique<ComplexIluOf<4, Single>>(P, cells, fill);
  return std::make_unique<ComplexIluOf<4, Complex>>(P, cells, fill);
}

}  // namespace

// lambda I - J_ff by elimination of the mesh and volume rows and GMRES on the fluid block.
class LinearizedAeroelasticSystem::IterativeSolver final : public LinearizedAeroelasticSystem::ShiftedSolver {
public:
  IterativeSolver(const LinearizedAeroelasticSystem& s, Complex lambda) : s_(s), lambda_(lambda) {
    const auto& o = s.shifted_;
    const auto& P = s.ilu_pattern_;
    // Each entry of lambda I + diag(1/dtau) - J_WW on the kept blocks, read by the factorization
    // as it goes (row e's diagonal: the CSR row of entry e, found by its column).
    const auto entry = [&](std::size_t e) {
      const std::int64_t k = s.ilu_source_[e];
      Complex v = !o.preconditioner_values.empty() ? Complex(-o.preconditioner_values[static_cast<std::size_t>(k)])
                  : k >= 0                         ? Complex(-s.jff_[static_cast<std::size_t>(k)])
                                                   : Complex(0.0);
      const std::size_t i = static_cast<std::size_t>(std::upper_bound(P.row_start.begin(), P.row_start.end(),
                                                                      static_cast<std::int64_t>(e)) -
                                                     P.row_start.begin()) - 1;
      if (P.column[e] == static_cast<std::int64_t>(i))
        v += lambda + (o.preconditioner_shift.empty() ? 0.0 : o.preconditioner_shift[o.cell_order[i / o.block]]);
      return v;
    };
    ilu_ = s.takeIlu();
    ilu_->factorize(entry);
    s.lu_nonzeros_ = static_cast<long>(ilu_->blockNonzeros()) * o.block * o.block;
    ++s.factorizations_;
  }

  ~IterativeSolver() override { s_.returnIlu(std::move(ilu_)); }

  void solve(Complex* X, std::size_t cols, const Complex* guess = nullptr) const override {
    const int n = static_cast<int>(cols);
    std::vector<std::string> error(cols);
#pragma omp parallel for schedule(dynamic, 1) if (!omp_in_parallel()) \
    num_threads(std::max(1, std::min(n, time::threadCount())))
    for (int c = 0; c < n; ++c) {
      try {
        solveOne(X + static_cast<std::size_t>(c) * s_.nf_, guess ? guess + static_cast<std::size_t>(c) * s_.nf_ : nullptr);
      } catch (const std::exception& e) {
        error[static_cast<std::size_t>(c)] = e.what();
      }
    }
    for (const auto& e : error)
      if (!e.empty()) throw std::runtime_error(e);
  }

private:
  void solveOne(Complex* x, const Complex* guess) const {
    const auto& o = s_.shifted_;
    const auto& p = s_.jff_pattern_;
    const std::size_t nw = o.cells * static_cast<std::size_t>(o.block), nv = nw + o.cells;
    auto diagonal = [&](std::size_t i) { return s_.jff_[s_.jff_diagonal_[i]]; };
    for (std::size_t i = nv; i < s_.nf_; ++i) x[i] /= lambda_ - diagonal(i);  // mesh
    if (o.flow_product) {
      solveMatrixFree(x, guess);
      return;
    }
    for (std::size_t i = nw; i < nv; ++i) {                                   // cell volumes
      Complex sum = x[i];
      for (auto k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(p.column[static_cast<std::size_t>(k)]);
        if (j >= nv) sum += s_.jff_[static_cast<std::size_t>(k)] * x[j];
      }
      x[i] = sum / (lambda_ - diagonal(i));
    }
    std::vector<Complex> b(nw), w(nw, Complex(0.0));
    if (guess) std::copy(guess, guess + nw, w.begin());
    for (std::size_t i = 0; i < nw; ++i) {  // the fluid's right-hand side
      Complex sum = x[i];
      for (auto k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(p.column[static_cast<std::size_t>(k)]);
        if (j >= nw) sum += s_.jff_[static_cast<std::size_t>(k)] * x[j];
      }
      b[i] = sum;
    }
    const auto& lr = s_.low_rank_;
    const auto NW = static_cast<Eigen::Index>(nw);
    const time::ComplexOperator A = [&](const Complex* in, Complex* out) {
      for (std::size_t i = 0; i < nw; ++i) {
        Complex sum = lambda_ * in[i];
        for (auto k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
          const auto j = static_cast<std::size_t>(p.column[static_cast<std::size_t>(k)]);
          if (j >= nw) break;  // columns are sorted: the fluid's come first
          sum -= s_.jff_[static_cast<std::size_t>(k)] * in[j];
        }
        out[i] = sum;
      }
      if (lr.rank() > 0) {
        Eigen::Map<const Eigen::VectorXcd> v(in, NW);
        Eigen::Map<Eigen::VectorXcd> y(out, NW);
        y -= lr.P.topRows(NW) * (lr.Q.topRows(NW).transpose() * v);
      }
    };
    finish(A, b, w, x);
  }

  // GMRES on the fluid block A w = b with the ILU preconditioner; w copied into x's fluid part.
  void finish(const time::ComplexOperator& A, const std::vector<Complex>& b, std::vector<Complex>& w,
              Complex* x) const {
    const auto& o = s_.shifted_;
    const std::size_t nw = b.size();
    std::vector<Complex> permuted(nw);
    const std::size_t B = static_cast<std::size_t>(o.block);
    const time::ComplexOperator M = [&](const Complex* in, Complex* out) {
      for (std::size_t r = 0; r < o.cells; ++r)
        for (std::size_t a = 0; a < B; ++a) permuted[r * B + a] = in[o.cell_order[r] * B + a];
      ilu_->solve(permuted.data(), permuted.data());
      for (std::size_t r = 0; r < o.cells; ++r)
        for (std::size_t a = 0; a < B; ++a) out[o.cell_order[r] * B + a] = permuted[r * B + a];
    };
    const auto r = time::complexGmres(nw, A, M, b.data(), w.data(), o.gmres);
    if (r.interrupted)
      throw std::runtime_error(fmt::format("linear flutter: lambda I - J_ff at lambda = {:.6g}{:+.6g}i: stopped",
                                           lambda_.real(), lambda_.imag()));
    s_.krylov_solves_ += 1;
    s_.krylov_iterations_ += r.iterations;
    long long bits;
    std::memcpy(&bits, &r.relative_residual, sizeof bits);
    long long old = s_.worst_residual_bits_.load();
    while (bits > old && !s_.worst_residual_bits_.compare_exchange_weak(old, bits)) {
    }
    if (!r.converged)
      throw std::runtime_error(fmt::format("linear flutter: lambda I - J_ff at lambda = {:.6g}{:+.6g}i: GMRES reached "
                                           "a relative residual of {:.2e} in {} iterations (flutter.linear_tolerance "
                                           "= {:.1e})", lambda_.real(), lambda_.imag(), r.relative_residual,
                                           r.iterations, o.gmres.tolerance));
    std::copy(w.begin(), w.end(), x);
  }

  // J_ff v for complex v: the real and imaginary parts by two products.
  void product(const std::vector<Complex>& v, std::vector<Complex>& y) const {
    const std::size_t n = s_.nf_;
    std::vector<double> re(n), im(n), a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) {
      re[i] = v[i].real();
      im[i] = v[i].imag();
    }
    // A zero part has a zero product (and no difference increment).
    auto apply = [&](const std::vector<double>& u, std::vector<double>& r) {
      if (std::all_of(u.begin(), u.end(), [](double z) { return z == 0.0; }))
        std::fill(r.begin(), r.end(), 0.0);
      else
        s_.shifted_.flow_product(u.data(), r.data());
    };
    apply(re, a);
    apply(im, b);
    y.resize(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = Complex(a[i], b[i]);
  }

  // The elimination and the fluid solve with matrix-free products (x_d already solved in x).
  void solveMatrixFree(Complex* x, const Complex* guess) const {
    const auto& o = s_.shifted_;
    const std::size_t n = s_.nf_, nw = o.cells * static_cast<std::size_t>(o.block), nv = nw + o.cells;
    std::vector<Complex> v(n, Complex(0.0)), y;
    for (std::size_t i = nv; i < n; ++i) v[i] = x[i];
    product(v, y);
    for (std::size_t i = nw; i < nv; ++i) v[i] = x[i] = (x[i] + y[i]) / lambda_;  // J_VV = 0 (checked)
    product(v, y);
    std::vector<Complex> b(nw), w(nw, Complex(0.0));
    if (guess) std::copy(guess, guess + nw, w.begin());
    for (std::size_t i = 0; i < nw; ++i) b[i] = x[i] + y[i];
    std::vector<Complex> full(n, Complex(0.0)), out;
    const time::ComplexOperator A = [&](const Complex* in, Complex* res) {
      std::copy(in, in + nw, full.begin());
      product(full, out);
      for (std::size_t i = 0; i < nw; ++i) res[i] = lambda_ * in[i] - out[i];
    };
    finish(A, b, w, x);
  }

  const LinearizedAeroelasticSystem& s_;
  Complex lambda_;
  std::unique_ptr<ComplexIlu> ilu_;
};

std::unique_ptr<detail::ComplexIlu> LinearizedAeroelasticSystem::takeIlu() const {
  {
    const std::lock_guard<std::mutex> lock(ilu_pool_mutex_);
    if (!ilu_pool_.empty()) {
      auto ilu = std::move(ilu_pool_.back());
      ilu_pool_.pop_back();
      return ilu;
    }
  }
  const auto& o = shifted_;
  return makeIlu(o.block, o.single_precision_preconditioner, ilu_pattern_, o.cells, o.fill_level);
}

void LinearizedAeroelasticSystem::releasePreconditioners() {
  const std::lock_guard<std::mutex> lock(ilu_pool_mutex_);
  ilu_pool_.clear();
}

void LinearizedAeroelasticSystem::returnIlu(std::unique_ptr<detail::ComplexIlu> ilu) const {
  if (!ilu) return;
  const std::lock_guard<std::mutex> lock(ilu_pool_mutex_);
  ilu_pool_.push_back(std::move(ilu));
}

std::unique_ptr<LinearizedAeroelasticSystem::ShiftedSolver> LinearizedAeroelasticSystem::shiftedSolver(
    Complex lambda) const {
  if (shifted_.iterative) return std::make_unique<IterativeSolver>(*this, lambda);
  return std::make_unique<DirectSolver>(*this, lambda);
}

std::vector<Eigen::MatrixXcd> LinearizedAeroelasticSystem::responses(Complex lambda, int moments) const {
  const auto solver = shiftedSolver(lambda);
  std::vector<Eigen::MatrixXcd> out;
  Eigen::MatrixXcd X = jfs_.cast<Complex>();  // column-major: the 2m right-hand sides one after the other
  for (int k = 0; k < moments; ++k) {
    solver->solve(X.data(), static_cast<std::size_t>(X.cols()));
    out.push_back(X);
  }
  return out;
}

Transfer LinearizedAeroelasticSystem::evaluate(Complex lambda, bool derivative) {
  const auto X = responses(lambda, derivative ? 2 : 1);
  const Eigen::MatrixXcd gf = gf_.cast<Complex>();
  Transfer t;
  t.gamma = gs_.cast<Complex>() + gf * X[0];
  if (derivative) t.dgamma = -gf * X[1];
  return t;
}

Eigen::MatrixXcd LinearizedAeroelasticSystem::multiplyFlow(const Eigen::MatrixXcd& x) const {
  Eigen::MatrixXcd y = Eigen::MatrixXcd::Zero(x.rows(), x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    for (std::size_t i = 0; i < nf_; ++i) {
      Complex sum = 0.0;
      for (auto k = jff_pattern_.row_start[i]; k < jff_pattern_.row_start[i + 1]; ++k)
        sum += jff_[static_cast<std::size_t>(k)] * x(jff_pattern_.column[static_cast<std::size_t>(k)], c);
      y(static_cast<Eigen::Index>(i), c) = sum;
    }
  if (low_rank_.rank() > 0) y += low_rank_.P * (low_rank_.Q.transpose() * x);
  return y;
}

Eigen::MatrixXcd LinearizedAeroelasticSystem::multiplyFlowTransposed(const Eigen::MatrixXcd& x) const {
  Eigen::MatrixXcd y = Eigen::MatrixXcd::Zero(x.rows(), x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    for (std::size_t i = 0; i < nf_; ++i) {
      const Complex xi = x(static_cast<Eigen::Index>(i), c);
      for (auto k = jff_pattern_.row_start[i]; k < jff_pattern_.row_start[i + 1]; ++k)
        y(jff_pattern_.column[static_cast<std::size_t>(k)], c) += jff_[static_cast<std::size_t>(k)] * xi;
    }
  if (low_rank_.rank() > 0) y += low_rank_.Q * (low_rank_.P.transpose() * x);
  return y;
}

Eigen::MatrixXcd LinearizedAeroelasticSystem::forceTransfer(Complex lambda) {
  const auto M = static_cast<Eigen::Index>(modes_);
  const Eigen::MatrixXcd g = evaluate(lambda, false).gamma;
  return g.leftCols(M) + lambda * g.rightCols(M);
}

Transfer CombinedModes::evaluate(Complex lambda, bool derivative) {
  const auto m = C_.rows();
  const Eigen::MatrixXcd C = C_.cast<Complex>();
  Eigen::MatrixXcd CC = Eigen::MatrixXcd::Zero(2 * m, 2 * m);
  CC.topLeftCorner(m, m) = C;      // displacements q
  CC.bottomRightCorner(m, m) = C;  // velocities q'
  Transfer t = assembled_.evaluate(lambda, derivative);
  t.gamma = C.transpose() * t.gamma * CC;
  if (derivative) t.dgamma = C.transpose() * t.dgamma * CC;
  return t;
}

void ReducedAeroTransfer::addShifts(const std::vector<Complex>& shifts, int moments) {
  const int n = static_cast<int>(shifts.size());
  std::vector<std::vector<Eigen::MatrixXcd>> X(shifts.size());
  std::vector<std::string> error(shifts.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(n, time::threadCount())))
  for (int k = 0; k < n; ++k) {
    try {
      X[static_cast<std::size_t>(k)] = full_.responses(shifts[static_cast<std::size_t>(k)], moments);
    } catch (const std::exception& e) {
      error[static_cast<std::size_t>(k)] = e.what();
    }
  }
  for (const auto& e : error)
    if (!e.empty()) throw std::runtime_error(e);
  shifts_.insert(shifts_.end(), shifts.begin(), shifts.end());
  solves_ += static_cast<long>(shifts.size()) * moments * full_.flowToStructure().cols();
  extend(X);
}

void ReducedAeroTransfer::addTangents(const std::vector<Tangent>& tangents) {
  const int n = static_cast<int>(tangents.size());
  std::vector<std::vector<Eigen::MatrixXcd>> X(tangents.size());
  std::vector<std::string> error(tangents.size());
  std::vector<Complex> used(tangents.size());
  const Eigen::MatrixXcd jfs = full_.flowToStructure().cast<Complex>();
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(n, time::threadCount())))
  for (int k = 0; k < n; ++k) {
    const auto& t = tangents[static_cast<std::size_t>(k)];
    auto solveAt = [&](Complex lambda) {
      Eigen::MatrixXcd x = jfs * t.direction;
      // The model's own solution as the iterative solve's start: it already has a small residual
      // there (ReducedAeroTransfer::residual), so GMRES has less to reduce.
      Eigen::VectorXcd guess;
      if (V_.cols() > 0) guess = reducedSolution(lambda, t.direction);
      full_.shiftedSolver(lambda)->solve(x.data(), 1, guess.size() ? guess.data() : nullptr);
      X[static_cast<std::size_t>(k)] = {std::move(x)};
      used[static_cast<std::size_t>(k)] = lambda;
    };
    try {
      try {
        solveAt(t.lambda);
      } catch (const std::runtime_error&) {
        if (!t.axis_fallback || t.lambda.real() == 0.0) throw;
        solveAt(Complex(0.0, t.lambda.imag()));  // on the axis, where the flow block is best conditioned
      }
    } catch (const std::exception& e) {
      error[static_cast<std::size_t>(k)] = e.what();
    }
  }
  for (const auto& e : error)
    if (!e.empty()) throw std::runtime_error(e);
  for (const auto& l : used) shifts_.push_back(l);
  solves_ += n;
  extend(X);
}

void ReducedAeroTransfer::extend(const std::vector<std::vector<Eigen::MatrixXcd>>& X) {
  for (const auto& responses : X) {
    // Orthonormal extension of the basis (Gram-Schmidt twice per column; dependent columns dropped).
    std::vector<Eigen::VectorXcd> kept;
    for (const auto& Xk : responses)
      for (Eigen::Index c = 0; c < Xk.cols(); ++c) {
        Eigen::VectorXcd w = Xk.col(c);
        const double norm0 = w.norm();
        for (int pass = 0; pass < 2; ++pass) {
          if (V_.cols() > 0) w -= V_ * (V_.adjoint() * w);
          for (const auto& q : kept) w -= q * q.dot(w);
        }
        const double nw = w.norm();
        if (nw > 1e-10 * norm0) kept.push_back(w / nw);
      }
    const Eigen::Index r0 = V_.cols(), r1 = r0 + static_cast<Eigen::Index>(kept.size());
    Eigen::MatrixXcd Vn(full_.flowSize(), r1 - r0);
    for (std::size_t c = 0; c < kept.size(); ++c) Vn.col(static_cast<Eigen::Index>(c)) = kept[c];
    // J_r = V^H J V grown by the new columns only: [[J_r, V^H J Vn], [(J^T Vn)^H V, Vn^H J Vn]].
    const Eigen::MatrixXcd JVn = full_.multiplyFlow(Vn);
    Eigen::MatrixXcd Jr(r1, r1);
    if (r0 > 0) {
      Jr.topLeftCorner(r0, r0) = Jr_;
      Jr.topRightCorner(r0, r1 - r0) = V_.adjoint() * JVn;
      Jr.bottomLeftCorner(r1 - r0, r0) = full_.multiplyFlowTransposed(Vn).adjoint() * V_;
    }
    Jr.bottomRightCorner(r1 - r0, r1 - r0) = Vn.adjoint() * JVn;
    Jr_ = std::move(Jr);
    Eigen::MatrixXcd V(full_.flowSize(), r1);
    V << V_, Vn;
    V_ = std::move(V);
  }
  br_ = V_.adjoint() * full_.flowToStructure().cast<Complex>();
  cr_ = full_.forceOfFlow().cast<Complex>() * V_;
}

void ReducedAeroTransfer::restore(Eigen::MatrixXcd basis, std::vector<Complex> shifts, long solves) {
  if (basis.rows() != static_cast<Eigen::Index>(full_.flowSize()))
    throw std::invalid_argument(fmt::format("reduced model: a basis of {} rows for {} flow unknowns", basis.rows(),
                                            full_.flowSize()));
  const Eigen::Index r = basis.cols();
  const double departure = r == 0 ? 0.0 : (basis.adjoint() * basis - Eigen::MatrixXcd::Identity(r, r)).norm();
  if (!(departure <= 1e-8))
    throw std::invalid_argument(fmt::format("reduced model: the basis' columns are not orthonormal (|V^H V - I| = {:.1e})",
                                            departure));
  V_ = std::move(basis);
  shifts_ = std::move(shifts);
  solves_ = solves;
  Jr_ = V_.adjoint() * full_.multiplyFlow(V_);
  br_ = V_.adjoint() * full_.flowToStructure().cast<Complex>();
  cr_ = full_.forceOfFlow().cast<Complex>() * V_;
}

Eigen::VectorXcd ReducedAeroTransfer::reducedSolution(Complex lambda, const Eigen::VectorXcd& direction) const {
  const Eigen::Index r = V_.cols();
  return V_ * (lambda * Eigen::MatrixXcd::Identity(r, r) - Jr_).partialPivLu().solve(br_ * direction);
}

double ReducedAeroTransfer::residual(Complex lambda, const Eigen::VectorXcd& direction) const {
  if (V_.cols() == 0) throw std::logic_error("reduced aerodynamic model without shifts");
  const Eigen::VectorXcd b = full_.flowToStructure().cast<Complex>() * direction;
  const Eigen::VectorXcd x = reducedSolution(lambda, direction);
  const Eigen::VectorXcd res = b - lambda * x + full_.multiplyFlow(x);
  return res.norm() / std::max(b.norm(), 1e-300);
}

Eigen::VectorXd ReducedAeroTransfer::residuals(Complex lambda, const Eigen::MatrixXcd& directions) const {
  if (V_.cols() == 0) throw std::logic_error("reduced aerodynamic model without shifts");
  const Eigen::Index r = V_.cols();
  const Eigen::MatrixXcd B = full_.flowToStructure().cast<Complex>() * directions;
  const Eigen::MatrixXcd X =
      V_ * (lambda * Eigen::MatrixXcd::Identity(r, r) - Jr_).partialPivLu().solve(br_ * directions);
  const Eigen::MatrixXcd R = B - lambda * X + full_.multiplyFlow(X);
  Eigen::VectorXd out(directions.cols());
  for (Eigen::Index j = 0; j < directions.cols(); ++j) out(j) = R.col(j).norm() / std::max(B.col(j).norm(), 1e-300);
  return out;
}

Transfer ReducedAeroTransfer::evaluate(Complex lambda, bool derivative) {
  if (V_.cols() == 0) throw std::logic_error("reduced aerodynamic model without shifts");
  const auto r = V_.cols();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(lambda * Eigen::MatrixXcd::Identity(r, r) - Jr_);
  const Eigen::MatrixXcd X = lu.solve(br_);
  Transfer t;
  t.gamma = full_.forceOfStructure().cast<Complex>() + cr_ * X;
  if (derivative) t.dgamma = -cr_ * lu.solve(X);
  return t;
}

Eigen::VectorXcd ReducedAeroTransfer::coupledEigenvalues(const StructuralRows& rows) {
  if (V_.cols() == 0) return {};
  const Eigen::Index n = rows.A.rows(), r = V_.cols();
  const Eigen::MatrixXcd L = rows.L.cast<Complex>();
  Eigen::MatrixXcd M(n + r, n + r);
  M << rows.A.cast<Complex>() + L * full_.forceOfStructure().cast<Complex>(), L * cr_, br_, Jr_;
  return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(M, false).eigenvalues();
}

std::vector<LinearizedAeroelasticSystem::RitzValue> LinearizedAeroelasticSystem::nearestEigenvalues(
    const StructuralRows& rows, Complex shift, int count, int krylov) {
  const std::size_t n = nf_ + 2 * modes_;
  const auto M2 = static_cast<Eigen::Index>(2 * modes_);
  const auto NF = static_cast<Eigen::Index>(nf_);
  // The full J = [[J_ff, J_fs], [L G_f, A + L G_s]] with these structural rows.
  const Eigen::MatrixXcd jsf = (rows.L * gf_).cast<Complex>();
  const Eigen::MatrixXcd jss = (rows.A + rows.L * gs_).cast<Complex>();
  const Eigen::MatrixXcd jfs = jfs_.cast<Complex>();
  auto multiply = [&](const Eigen::VectorXcd& x) {
    Eigen::VectorXcd y(static_cast<Eigen::Index>(n));
    y.head(NF) = multiplyFlow(x.head(NF)) + jfs * x.tail(M2);
    y.tail(M2) = jsf * x.head(NF) + jss * x.tail(M2);
    return y;
  };
  // (J - shift I)^-1 by block elimination on the flow block's LU (the dense modal columns would
  // fill an LU of the whole matrix): with F = J_ff - shift I, Y = F^-1 J_fs and the modal Schur
  // complement S = J_ss - shift I - J_sf Y,
  //   x_s = S^-1 (r_s - J_sf F^-1 r_f),  x_f = F^-1 r_f - Y x_s.
  // F^-1 = -(shift I - J_ff)^-1.
  const auto shifted = shiftedSolver(shift);
  auto solveF = [&](Complex* X, std::size_t cols) {
    shifted->solve(X, cols);
    Eigen::Map<Eigen::MatrixXcd>(X, NF, static_cast<Eigen::Index>(cols)) *= -1.0;
  };
  Eigen::MatrixXcd Y = jfs;
  solveF(Y.data(), static_cast<std::size_t>(Y.cols()));
  const Eigen::PartialPivLU<Eigen::MatrixXcd> S(jss - shift * Eigen::MatrixXcd::Identity(M2, M2) - jsf * Y);
  auto shiftInvert = [&](const Eigen::VectorXcd& r) {
    Eigen::VectorXcd z = r.head(NF);
    solveF(z.data(), 1);
    Eigen::VectorXcd x(static_cast<Eigen::Index>(n));
    x.tail(M2) = S.solve(r.tail(M2) - jsf * z);
    x.head(NF) = z - Y * x.tail(M2);
    return x;
  };
  // Arnoldi on (J - shift I)^-1 with full reorthogonalization (classical Gram-Schmidt, twice).
  const int k = std::min<int>(krylov, static_cast<int>(n) - 1);
  Eigen::MatrixXcd V(static_cast<Eigen::Index>(n), k + 1);
  Eigen::MatrixXcd H = Eigen::MatrixXcd::Zero(k + 1, k);
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> gauss;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(n); ++i) V(i, 0) = Complex(gauss(rng), gauss(rng));
  V.col(0).normalize();
  int used = k;
  for (int j = 0; j < k; ++j) {
    Eigen::VectorXcd w = shiftInvert(V.col(j));
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::VectorXcd h = V.leftCols(j + 1).adjoint() * w;
      w -= V.leftCols(j + 1) * h;
      H.col(j).head(j + 1) += h;
    }
    H(j + 1, j) = w.norm();
    if (std::abs(H(j + 1, j)) < 1e-14 * H.col(j).norm()) {
      used = j + 1;
      break;
    }
    V.col(j + 1) = w / H(j + 1, j);
  }
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(H.topLeftCorner(used, used));
  std::vector<std::pair<double, Eigen::Index>> order;
  for (Eigen::Index i = 0; i < used; ++i) order.emplace_back(-std::abs(es.eigenvalues()(i)), i);
  std::sort(order.begin(), order.end());
  std::vector<RitzValue> out;
  for (int r = 0; r < std::min(count, used); ++r) {
    const Eigen::Index i = order[static_cast<std::size_t>(r)].second;
    RitzValue rv;
    rv.lambda = shift + 1.0 / es.eigenvalues()(i);
    const Eigen::VectorXcd x = V.leftCols(used) * es.eigenvectors().col(i);
    rv.residual = (multiply(x) - rv.lambda * x).norm() / x.norm() / std::max(std::abs(rv.lambda), 1e-300);
    // Scale of the structural unknowns against the flow's: mean magnitude per unknown.
    const double xs = x.tail(M2).norm() / std::sqrt(static_cast<double>(M2));
    const double xf = x.head(NF).norm() / std::sqrt(static_cast<double>(nf_));
    rv.modal_fraction = xs / (xs + xf);
    out.push_back(rv);
  }
  return out;
}

AeroelasticEigenvalue solveAeroelasticEigenvalue(AeroTransfer& system, const StructuralRows& rows,
                                                 Complex guess, const EigenOptions& options) {
  // Newton on mu(lambda) = lambda, mu the eigenvalue of T(lambda) = A + L Gamma(lambda) that follows
  // the branch (nearest the guess, then the iterate): at the root T r = lambda r, i.e. D(lambda) r = 0.
  // Choosing the eigenvalue by nearness keeps the iteration on its branch, where Newton on det D
  // can be drawn to another branch or towards a pole of det D at a fluid eigenvalue.
  AeroelasticEigenvalue e;
  e.lambda = guess;
  const auto n = rows.A.rows();
  const Eigen::MatrixXcd L = rows.L.cast<Complex>();
  for (int it = 1; it <= options.max_iterations; ++it) {
    const auto t = system.evaluate(e.lambda, true);
    const Eigen::MatrixXcd T = rows.A.cast<Complex>() + L * t.gamma;
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> right(T), left(T.adjoint());
    Eigen::Index j = 0, k = 0;
    for (Eigen::Index i = 1; i < n; ++i)
      if (std::abs(right.eigenvalues()(i) - e.lambda) < std::abs(right.eigenvalues()(j) - e.lambda)) j = i;
    const Complex mu = right.eigenvalues()(j);
    for (Eigen::Index i = 1; i < n; ++i)
      if (std::abs(left.eigenvalues()(i) - std::conj(mu)) < std::abs(left.eigenvalues()(k) - std::conj(mu))) k = i;
    e.right = right.eigenvectors().col(j).normalized();
    e.left = left.eigenvectors().col(k).normalized();
    e.gamma = t.gamma;
    e.dD = Eigen::MatrixXcd::Identity(n, n) - L * t.dgamma;
    e.iterations = it;
    const Complex lr = (e.left.adjoint() * e.right)(0, 0);
    const Complex dmu = (e.left.adjoint() * L * t.dgamma * e.right)(0, 0) / lr;
    const Complex step = (mu - e.lambda) / (1.0 - dmu);
    if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) break;
    e.lambda += step;
    if (std::abs(step) <= options.tolerance * rows.omega_alpha_flow) {
      e.converged = true;
      break;
    }
  }
  return e;
}

Complex eigenvalueSensitivity(const AeroelasticEigenvalue& e, const Eigen::MatrixXd& dA, const Eigen::MatrixXd& dL,
                              const Eigen::MatrixXcd& dgamma, const Eigen::MatrixXd& L) {
  Eigen::MatrixXcd dP = dA.cast<Complex>() + dL.cast<Complex>() * e.gamma;
  if (dgamma.size() > 0) dP += L.cast<Complex>() * dgamma;
  return (e.left.adjoint() * dP * e.right)(0, 0) / (e.left.adjoint() * e.dD * e.right)(0, 0);
}

namespace {

// dA/dQbar, dL/dQbar by central differences of the (cheap, analytic) structural family.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> structuralDerivative(const StructuralFamily& family, double qbar) {
  const double h = 1e-6 * qbar;
  const auto p = family(qbar + h), m = family(qbar - h);
  return {(p.A - m.A) / (2 * h), (p.L - m.L) / (2 * h)};
}

RootLocusPoint locusPoint(double qbar, const AeroelasticEigenvalue& e, double w_alpha, std::size_t m) {
  RootLocusPoint p;
  p.qbar = qbar;
  p.lambda = e.lambda;
  p.sigma = e.lambda.real() / w_alpha;
  p.omega = e.lambda.imag() / w_alpha;
  p.modal_content = modalContent(e.right, m);
  p.iterations = e.iterations;
  p.right = e.right;
  return p;
}

}  // namespace

namespace {

struct Stopped {};  // thrown when LinearFlutterOptions::stop_requested says so

// The model with a stop check before each evaluation.
class StoppableTransfer final : public AeroTransfer {
public:
  StoppableTransfer(AeroTransfer& inner, const std::function<bool()>& stop) : inner_(inner), stop_(stop) {}
  Transfer evaluate(Complex lambda, bool derivative) override {
    if (stop_ && stop_()) throw Stopped{};
    return inner_.evaluate(lambda, derivative);
  }
  Eigen::VectorXcd coupledEigenvalues(const StructuralRows& rows) override { return inner_.coupledEigenvalues(rows); }

private:
  AeroTransfer& inner_;
  const std::function<bool()>& stop_;
};

// Newton on Re lambda(Qbar) = 0 in [lo, hi] (sigma changes sign there), from Qbar q and the
// normalized eigenvalue z; d lambda/d Qbar from the eigenvectors. Keeps inside the bracket.
FlutterCrossing locateCrossing(AeroTransfer& model, const StructuralFamily& family, std::size_t branch, double lo,
                               double hi, bool onset, double q, Complex z, const LinearFlutterOptions& o,
                               std::size_t m) {
  FlutterCrossing c;
  c.branch = branch;
  c.onset = onset;
  for (int it = 1; it <= 40; ++it) {
    const StructuralRows s = family(q);
    const auto e = solveAeroelasticEigenvalue(model, s, z * s.omega_alpha_flow, o.eigen);
    if (!e.converged)
      throw std::runtime_error(fmt::format("linear flutter: Qbar {}: branch {} did not converge while locating its "
                                           "crossing", q, branch + 1));
    const double sigma = e.lambda.real() / s.omega_alpha_flow;
    c.iterations = it;
    c.qbar = q;
    c.lambda = e.lambda;
    c.omega = e.lambda.imag() / s.omega_alpha_flow;
    c.modal_content = modalContent(e.right, m);
    c.right = e.right;
    if (std::abs(sigma) <= o.crossing_tolerance) return c;
    if ((sigma > 0) == onset) hi = q; else lo = q;
    const auto [dA, dL] = structuralDerivative(family, q);
    const Complex dl = eigenvalueSensitivity(e, dA, dL);
    // d/dQbar of the normalized eigenvalue lambda / w_alpha, w_alpha ∝ Qbar^-1/2.
    const double dsigma = dl.real() / s.omega_alpha_flow + sigma / (2.0 * q);
    const double domega = dl.imag() / s.omega_alpha_flow + c.omega / (2.0 * q);
    double next = q - sigma / dsigma;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    z = Complex(sigma + (next - q) * dsigma, c.omega + (next - q) * domega);
    q = next;
  }
  throw std::runtime_error(fmt::format("linear flutter: branch {}: the crossing between Qbar {} and {} did not converge",
                                       branch + 1, lo, hi));
}

// Shifts on the imaginary axis covering each branch's frequency (flow units) between the first and
// the last Qbar, with margins for the aerodynamic frequency shift, at most `ratio` apart.
std::vector<Complex> coveringShifts(const std::vector<Complex>& first, const std::vector<Complex>& last,
                                    double ratio) {
  std::vector<double> w;
  for (std::size_t b = 0; b < first.size(); ++b) {
    const double lo = 0.7 * std::min(first[b].imag(), last[b].imag());
    const double hi = 1.3 * std::max(first[b].imag(), last[b].imag());
    const int n = std::max(1, static_cast<int>(std::ceil(std::log(hi / lo) / std::log(ratio) - 1e-9)));
    for (int k = 0; k <= n; ++k) w.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / n));
  }
  std::sort(w.begin(), w.end());
  // Shifts of neighbouring branches closer than sqrt(ratio) are merged.
  std::vector<Complex> out;
  for (double x : w)
    if (out.empty() || x > std::sqrt(ratio) * out.back().imag()) out.emplace_back(0.0, x);
  return out;
}

// Fourth-order central difference of a small matrix-valued function.
template <class F>
Eigen::MatrixXd derivative4(const F& f, double p, double h) {
  return (f(p - 2 * h) - 8.0 * f(p - h) + 8.0 * f(p + h) - f(p + 2 * h)) / (12.0 * h);
}

FlutterSensitivity flutterSensitivity(AeroTransfer& model, const StructuralFamily& family, const FlutterCrossing& c,
                                      const StructuralParameter& par, const LinearFlutterOptions& o, std::size_t m) {
  const double q = c.qbar;
  const StructuralRows s = family(q);
  const auto e = solveAeroelasticEigenvalue(model, s, c.lambda, o.eigen);
  if (!e.converged)
    throw std::runtime_error(fmt::format("linear flutter: sensitivity to {}: the flutter eigenvalue at Qbar {} did "
                                         "not converge again", par.name, q));
  const auto [dAq, dLq] = structuralDerivative(family, q);
  const Complex dlq = eigenvalueSensitivity(e, dAq, dLq);
  const double p0 = par.value, h = par.step;
  const Eigen::MatrixXd dA = derivative4([&](double p) { return par.rows(q, p).A; }, p0, h);
  const Eigen::MatrixXd dL = derivative4([&](double p) { return par.rows(q, p).L; }, p0, h);
  const Eigen::MatrixXd dC = derivative4([&](double p) { return par.modes(p); }, p0, h);
  const double dwa_dp = derivative4([&](double p) {
    return Eigen::MatrixXd::Constant(1, 1, par.rows(q, p).omega_alpha_flow);
  }, p0, h)(0, 0);
  const double dwa_dq = (family(q * (1 + 1e-6)).omega_alpha_flow - family(q * (1 - 1e-6)).omega_alpha_flow) /
                        (2e-6 * q);
  const auto M = static_cast<Eigen::Index>(m);
  Eigen::MatrixXcd dCC = Eigen::MatrixXcd::Zero(2 * M, 2 * M);
  dCC.topLeftCorner(M, M) = dC.cast<Complex>();
  dCC.bottomRightCorner(M, M) = dC.cast<Complex>();
  const Eigen::MatrixXcd dgamma = dC.transpose().cast<Complex>() * e.gamma + e.gamma * dCC;
  const Complex dlp = eigenvalueSensitivity(e, dA, dL, dgamma, s.L);
  FlutterSensitivity r;
  r.name = par.name;
  r.value = p0;
  r.dqbar = -dlp.real() / dlq.real();
  r.dspeed_index = r.dqbar / (2.0 * std::sqrt(q));
  // omega_f / omega_alpha = Im lambda / w_alpha(Qbar, p), along the flutter point's path.
  const double wa = s.omega_alpha_flow, dim = dlp.imag() + dlq.imag() * r.dqbar;
  r.domega = dim / wa - e.lambda.imag() / (wa * wa) * (dwa_dp + dwa_dq * r.dqbar);
  if (!o.sensitivity_check) return r;
  // Check: the crossing of the perturbed structure located again on the same aerodynamic model.
  LinearFlutterOptions tight = o;
  tight.crossing_tolerance = 1e-12;
  auto relocate = [&](double p) {
    CombinedModes combined(model, par.modes(p));
    const StructuralFamily perturbed = [&](double qb) { return par.rows(qb, p); };
    return locateCrossing(combined, perturbed, c.branch, 0.5 * q, 2.0 * q, c.onset, q, Complex(0.0, c.omega), tight,
                          m);
  };
  try {
    const FlutterCrossing plus = relocate(p0 + h), minus = relocate(p0 - h);
    r.dqbar_check = (plus.qbar - minus.qbar) / (2 * h);
    r.domega_check = (plus.omega - minus.omega) / (2 * h);
  } catch (const std::runtime_error&) {
    // left NaN: reported as not checked
  }
  return r;
}

std::vector<Complex> windOff(const Eigen::MatrixXd& A) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<Complex> w;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    if (es.eigenvalues()(i).imag() > 0) w.push_back(es.eigenvalues()(i));
  std::sort(w.begin(), w.end(), [](Complex a, Complex b) { return a.imag() < b.imag(); });
  return w;
}

}  // namespace

std::vector<double> greedyStallWindow(const std::vector<double>& residuals, int k) {
  if (k <= 0 || residuals.size() <= static_cast<std::size_t>(k)) return {};
  const auto first = residuals.end() - k - 1;
  if (*std::min_element(first + 1, residuals.end()) < 0.5 * *first) return {};
  return {first, residuals.end()};
}

namespace {

// The iterative solves so far, for progress lines (empty for direct solves).
std::string krylovNote(const LinearizedAeroelasticSystem& system) {
  if (!system.iterative() || system.krylovSolves() == 0) return {};
  return fmt::format(" ({} GMRES solves so far, {:.0f} iterations each, worst residual {:.1e})", system.krylovSolves(),
                     double(system.krylovIterations()) / double(system.krylovSolves()), system.worstKrylovResidual());
}

// A branch whose eigenvalue did not converge at a Qbar point: where and from what guess (the
// greedy basis enriches the model there and tries again).
struct BranchNotConverged : std::runtime_error {
  BranchNotConverged(const std::string& what, Complex g, Eigen::VectorXcd d)
      : std::runtime_error(what), guess(g), direction(std::move(d)) {}
  Complex guess;
  Eigen::VectorXcd direction;
};

// Every branch over o.qbar on `model`, continued in Qbar from the wind-off eigenpairs `start`
// (appended to `branches`, so what was done is kept if a point fails). Where two branches pass
// close to each other (bending and torsion nearing coalescence) a full step's guess can fall into
// the other's basin: the step to that point is then halved, up to kMaxHalvings times, through
// intermediate points that serve only as the guesses' history (and lengthened again after each
// intermediate point reached).
// Each branch's distance at `at` to the nearest other branch, and to the nearest eigenvalue of the
// coupled system's `spectrum` there other than its own (the one nearest it; infinite without a
// spectrum, AeroTransfer::coupledEigenvalues).
struct Gaps {
  std::vector<double> branch, spectrum;
};
Gaps gapsAt(const std::vector<Complex>& at, const Eigen::VectorXcd& spectrum) {
  const std::size_t m = at.size();
  Gaps g{std::vector<double>(m, std::numeric_limits<double>::infinity()),
         std::vector<double>(m, std::numeric_limits<double>::infinity())};
  for (std::size_t b = 0; b < m; ++b) {
    for (std::size_t c = 0; c < m; ++c)
      if (c != b) g.branch[b] = std::min(g.branch[b], std::abs(at[b] - at[c]));
    Eigen::Index own = -1;
    for (Eigen::Index i = 0; i < spectrum.size(); ++i)
      if (own < 0 || std::abs(spectrum(i) - at[b]) < std::abs(spectrum(own) - at[b])) own = i;
    for (Eigen::Index i = 0; i < spectrum.size(); ++i)
      if (i != own) g.spectrum[b] = std::min(g.spectrum[b], std::abs(spectrum(i) - at[b]));
  }
  return g;
}

// Whether branch b's step from `from` to `to` is longer than half its gap at `from`: such a step may
// have jumped onto another eigenvalue's curve.
bool jumped(const std::vector<Complex>& from, const std::vector<Complex>& to, std::size_t b,
            const std::vector<double>& gap) {
  return std::abs(to[b] - from[b]) > 0.5 * gap[b];
}

// With `start_path`, also each branch's points on the coupling homotopy to the first Qbar (below
// full coupling; RootLocusPoint::coupling).
void followBranches(AeroTransfer& model, const StructuralFamily& family, const LinearFlutterOptions& o,
                    const std::vector<Complex>& start, const std::vector<Eigen::VectorXcd>& start_vectors,
                    std::size_t m, std::vector<std::vector<RootLocusPoint>>& branches,
                    const std::function<void(const std::string&)>& progress,
                    std::vector<std::vector<RootLocusPoint>>* start_path = nullptr,
                    const std::vector<Complex>& first_point = {}) {
  constexpr int kMaxHalvings = 6;
  branches.assign(m, {});
  if (start_path) start_path->assign(m, {});
  std::vector<std::vector<RootLocusPoint>> track(m);  // every point reached, intermediate ones included
  std::vector<Complex> first_guesses;  // the first point's, from the coupling homotopy (empty: wind-off)
  // All branches at qbar from their tracks' history; throws without changing anything if one fails.
  // With `separated`, also if a branch moved by more than half its distance to the nearest other
  // branch at the point it came from: a step that long may have jumped onto another branch's curve
  // (where two curves veer apart, extrapolation can carry both across the gap, and they swap).
  struct StepTooLong {};
  Gaps gaps;  // at the track's last point, Qbar gaps_qbar
  double gaps_qbar = NAN;
  auto stepTo = [&](double qbar, bool separated) {
    const StructuralRows s = family(qbar);
    std::vector<RootLocusPoint> next;
    for (std::size_t b = 0; b < m; ++b) {
      const auto& br = track[b];
      // Guess: the previous points' normalized eigenvalue, extrapolated linearly in Qbar.
      Complex guess;
      if (br.empty())
        guess = first_guesses.empty() ? start[b] : first_guesses[b];
      else if (br.size() == 1)
        guess = Complex(br.back().sigma, br.back().omega) * s.omega_alpha_flow;
      else {
        const auto& p1 = br[br.size() - 1];
        const auto& p0 = br[br.size() - 2];
        const Complex z1(p1.sigma, p1.omega), z0(p0.sigma, p0.omega);
        guess = (z1 + (z1 - z0) * (qbar - p1.qbar) / (p1.qbar - p0.qbar)) * s.omega_alpha_flow;
      }
      const auto e = solveAeroelasticEigenvalue(model, s, guess, o.eigen);
      if (!e.converged)
        throw BranchNotConverged(fmt::format("linear flutter: Qbar {}: branch {} did not converge in {} Newton "
                                             "iterations (last lambda/omega_alpha = {:.6g}{:+.6g}i)",
                                             qbar, b + 1, e.iterations, e.lambda.real() / s.omega_alpha_flow,
                                             e.lambda.imag() / s.omega_alpha_flow),
                                 guess, br.empty() ? start_vectors[b] : br.back().right);
      next.push_back(locusPoint(qbar, e, s.omega_alpha_flow, m));
    }
    for (std::size_t b = 1; b < m; ++b)
      for (std::size_t c = 0; c < b; ++c)
        if (std::abs(next[b].lambda - next[c].lambda) < 1e-6 * s.omega_alpha_flow)
          throw BranchNotConverged(fmt::format("linear flutter: Qbar {}: branches {} and {} converged to the same "
                                               "eigenvalue (also with the step to it halved {} times: refine the "
                                               "Qbar points)", qbar, c + 1, b + 1, kMaxHalvings),
                                   next[b].lambda, next[b].right);
    if (separated && !track[0].empty()) {
      std::vector<Complex> from(m), to(m);
      for (std::size_t b = 0; b < m; ++b) {
        from[b] = track[b].back().lambda;
        to[b] = next[b].lambda;
      }
      const double at = track[0].back().qbar;
      if (gaps_qbar != at) {
        gaps = gapsAt(from, model.coupledEigenvalues(family(at)));
        gaps_qbar = at;
      }
      for (std::size_t b = 0; b < m; ++b)
        if (jumped(from, to, b, gaps.branch) || jumped(from, to, b, gaps.spectrum)) throw StepTooLong{};
    }
    for (std::size_t b = 0; b < m; ++b) track[b].push_back(next[b]);
  };
  // The first point's guesses: the branches followed in the coupling strength eps at the first
  // Qbar, from the wind-off eigenvalues (eps 0, exact) to eps 1, extrapolated linearly in eps.
  // A step is halved (up to kMaxHalvings times) where Newton fails or a branch moves more than half
  // its distance to the nearest other branch; also, except at the shortest step, more than half its
  // distance to the nearest other eigenvalue of the coupled system where the model gives them all.
  // (A tangent predictor with a bound on the corrector's
  // move was tried: next to a fluid mode 0.03 omega_alpha away the path bends within 1/256 of the
  // coupling, and it failed where these steps land on the densely followed eigenvalue.)
  auto couplingHomotopy = [&](double qbar) {
    const StructuralRows full = family(qbar);
    std::vector<Complex> last(start.begin(), start.begin() + static_cast<std::ptrdiff_t>(m)), previous;
    std::vector<Eigen::VectorXcd> last_vectors(start_vectors.begin(),
                                               start_vectors.begin() + static_cast<std::ptrdiff_t>(m));
    double at = 0.0, at_previous = 0.0, step = 1.0 / o.start_steps;
    Gaps from_gaps;
    double gaps_at = NAN;
    for (int halvings = 0; at < 1.0;) {
      if (gaps_at != at) {
        StructuralRows here = full;
        here.L *= at;
        from_gaps = gapsAt(last, model.coupledEigenvalues(here));
        gaps_at = at;
      }
      const double eps = std::min(1.0, at + step);
      StructuralRows s = full;
      s.L *= eps;
      std::vector<Complex> next(m);
      std::vector<Eigen::VectorXcd> next_vectors(m);
      std::vector<RootLocusPoint> points;
      std::size_t failed = m;
      for (std::size_t b = 0; b < m && failed == m; ++b) {
        const Complex guess =
            previous.empty() ? last[b] : last[b] + (last[b] - previous[b]) * (eps - at) / (at - at_previous);
        const auto e = solveAeroelasticEigenvalue(model, s, guess, o.eigen);
        next[b] = e.lambda;
        next_vectors[b] = e.right;
        if (!e.converged || jumped(last, next, b, from_gaps.branch) ||
            (halvings < kMaxHalvings && jumped(last, next, b, from_gaps.spectrum))) {
          failed = b;
        } else if (start_path && eps < 1.0) {
          points.push_back(locusPoint(qbar, e, s.omega_alpha_flow, m));
          points.back().coupling = eps;
        }
      }
      if (failed < m) {
        // (The greedy basis enriches the model at the failed branch's last point and tries again.)
        if (halvings == kMaxHalvings)
          throw BranchNotConverged(fmt::format("linear flutter: Qbar {}: branch {} could not be followed from its "
                                               "wind-off mode to the full aerodynamic coupling (stuck at {:.4g} of "
                                               "it with its step halved {} times; flutter.start_steps)",
                                               qbar, failed + 1, at, kMaxHalvings),
                                   last[failed], last_vectors[failed]);
        ++halvings;
        step /= 2;
        continue;
      }
      for (std::size_t b = 0; b < points.size(); ++b) (*start_path)[b].push_back(std::move(points[b]));
      previous = last;
      last = next;
      last_vectors = next_vectors;
      at_previous = at;
      at = eps;
    }
    return last;
  };
  for (std::size_t k = 0; k < o.qbar.size(); ++k) {
    const double target = o.qbar[k];
    if (k == 0) {
      // (first_point: the full system's eigenvalues there, from the greedy basis' start check.)
      if (!first_point.empty())
        first_guesses = first_point;
      else if (o.start_steps > 0)
        first_guesses = couplingHomotopy(target);
      stepTo(target, false);
      first_guesses.clear();
    } else {
      double reached = o.qbar[k - 1], step = target - reached;
      for (int halvings = 0; reached != target;) {
        const double q = std::abs(target - reached) <= std::abs(step) * (1.0 + 1e-12) ? target : reached + step;
        bool halve = false;
        try {
          // At the shortest step a branch may move farther than the gap (a fast, strongly damped
          // branch): accepted then, as before the halving existed.
          stepTo(q, halvings < kMaxHalvings);
          reached = q;
          if (halvings > 0) {  // past the close pass: lengthen the steps again
            --halvings;
            step *= 2;
          }
        } catch (const BranchNotConverged&) {
          if (halvings == kMaxHalvings) throw;
          halve = true;
        } catch (const StepTooLong&) {
          halve = true;
        }
        if (halve) {
          ++halvings;
          step /= 2;
        }
      }
    }
    std::string line = fmt::format("Qbar {:.5g}:", target);
    for (std::size_t b = 0; b < m; ++b) {
      branches[b].push_back(track[b].back());
      line += fmt::format(" mode {} sigma/w_a {:+.5f} w/w_a {:.5f};", b + 1, track[b].back().sigma,
                          track[b].back().omega);
    }
    if (progress) progress(line);
  }
}

// One eigenvalue of `model` continued in Qbar from (q0, lambda0) to q1 (either direction): steps
// halved where Newton fails or a step moves it more than half its distance to the model's nearest
// other eigenvalue (accepted at the shortest step), the guesses extrapolated linearly. Every point
// reached, from q0's on.
struct TrackPoint {
  double qbar;
  AeroelasticEigenvalue e;
};
std::vector<TrackPoint> followOne(AeroTransfer& model, const StructuralFamily& family, const LinearFlutterOptions& o,
                                  double q0, Complex lambda0, double q1) {
  constexpr int kMaxHalvings = 8;
  double q = q0, q_previous = NAN, step = 0.5 * (q1 - q0);
  std::vector<TrackPoint> track{{q0, solveAeroelasticEigenvalue(model, family(q0), lambda0, o.eigen)}};
  if (!track[0].e.converged)
    throw std::runtime_error(fmt::format("linear flutter: an eigenvalue at Qbar {} did not converge", q0));
  Complex z = track[0].e.lambda / family(q0).omega_alpha_flow, z_previous;
  double gap = NAN, gap_at = NAN;  // the gap at q, computed once per point reached
  for (int halvings = 0; q != q1;) {
    const double next = std::abs(q1 - q) <= std::abs(step) * (1.0 + 1e-12) ? q1 : q + step;
    const StructuralRows s = family(next);
    const Complex guess = std::isfinite(q_previous) ? z + (z - z_previous) * (next - q) / (q - q_previous) : z;
    const auto e = solveAeroelasticEigenvalue(model, s, guess * s.omega_alpha_flow, o.eigen);
    bool accept = e.converged;
    if (accept && halvings < kMaxHalvings) {
      const StructuralRows here = family(q);
      if (gap_at != q) {
        gap = gapsAt({z * here.omega_alpha_flow}, model.coupledEigenvalues(here)).spectrum[0];
        gap_at = q;
      }
      accept = std::abs(e.lambda - z * here.omega_alpha_flow) <= 0.5 * gap;
    }
    if (!accept) {
      if (halvings == kMaxHalvings)
        throw std::runtime_error(
            fmt::format("linear flutter: an eigenvalue could not be followed from Qbar {} to {} "
                        "(stuck at {})",
                        q0, q1, q));
      ++halvings;
      step /= 2;
      continue;
    }
    q_previous = q;
    z_previous = z;
    q = next;
    z = e.lambda / s.omega_alpha_flow;
    track.push_back({q, e});
  }
  return track;
}

// The unstable eigenvalues in the model's `spectrum` at `rows` other than the followed branches'
// (`followed`), with frequencies between half the lowest branch's and twice the highest's.
std::vector<Complex> otherUnstable(const Eigen::VectorXcd& spectrum, const StructuralRows& rows,
                                   const std::vector<Complex>& followed, const LinearFlutterOptions& o) {
  std::vector<Complex> out;
  if (spectrum.size() == 0 || followed.empty()) return out;
  double lowest = INFINITY, highest = 0.0;
  for (const Complex& l : followed) {
    lowest = std::min(lowest, l.imag());
    highest = std::max(highest, l.imag());
  }
  const double w = rows.omega_alpha_flow;
  for (Eigen::Index i = 0; i < spectrum.size(); ++i) {
    const Complex mu = spectrum(i);
    if (!(mu.real() > o.crossing_tolerance * w) || mu.imag() < 0.5 * lowest || mu.imag() > 2.0 * highest) continue;
    const bool own =
        std::any_of(followed.begin(), followed.end(), [&](const Complex& l) { return std::abs(mu - l) <= 1e-6 * w; });
    if (!own) out.push_back(mu);
  }
  std::sort(out.begin(), out.end(), [](const Complex& a, const Complex& b) { return a.real() < b.real(); });
  return out;
}

// The oscillatory eigenpairs of A (Im lambda > 0), by frequency.
std::vector<std::pair<Complex, Eigen::VectorXcd>> windOffPairs(const Eigen::MatrixXd& A) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<std::pair<Complex, Eigen::VectorXcd>> w;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    if (es.eigenvalues()(i).imag() > 0) w.emplace_back(es.eigenvalues()(i), es.eigenvectors().col(i).normalized());
  std::sort(w.begin(), w.end(), [](const auto& a, const auto& b) { return a.first.imag() < b.first.imag(); });
  return w;
}

// Largest -Re/Im lambda at which the greedy basis enriches (strongly damped points are enriched
// at this ratio instead).
constexpr double kGreedyDampingRatio = 0.3;

// The stall guard: a branch whose enrichments stopped reducing its residual (greedyStallWindow)
// ends the analysis. Its root locus there is not the full system's; merely no longer enriching it
// is worse: Isogai at 300 chords over Qbar 0.1-1.0 (guard at 6 enrichments) then converged the
// model on a weakly damped fluid eigenvalue instead of mode 1 and showed no onset where the full
// system has one at Qbar 0.43, a silent wrong answer. The checkpoint is written before, so the
// run can be continued with the guard off.
void stallGuard(const GreedyProgress& state, const LinearFlutterOptions& o, const char* name,
                const std::vector<double>& last_qbar, LinearFlutterResult& r) {
  for (std::size_t b = 0; b < state.enrichment_residuals.size(); ++b) {
    const auto w = greedyStallWindow(state.enrichment_residuals[b], o.greedy_stall_enrichments);
    if (w.empty()) continue;
    r.greedy_stalls.push_back({b, last_qbar[b], w});
    throw std::runtime_error(fmt::format(
        "linear flutter: the {} stalls on mode {} (last enriched at Qbar {:.4g}): {} enrichments left its largest "
        "residual at {:.1e} to {:.1e}, above half the {:.1e} before them, so its root locus is not the full "
        "system's; narrow flutter.qbar_first/last around the crossing, use flutter.linear_solver = direct, or "
        "continue with --restart and flutter.greedy_stall_enrichments = 0",
        name, b + 1, last_qbar[b], w.size() - 1, *std::min_element(w.begin() + 1, w.end()),
        *std::max_element(w.begin() + 1, w.end()), w.front()));
  }
}

// The scale that turns a point's flow residual into its eigenvalue error per omega_alpha, up to a
// factor the greedy rounds measure per branch (the gain): the error in lambda is the load rows'
// first-order effect of the flow response's error, so it grows with |L| (the coupling's scale on
// the homotopy's path) and is measured per omega_alpha. At fixed Mach number the section's L is
// the same at every Qbar in flow units and omega_alpha ~ 1/sqrt(Qbar); the wing's L grows with Q/Q_ref
// at a fixed omega_alpha. A gain per plain residual, measured at one Qbar, was 3.5x too small
// for another 12x larger on the coarse flow case (measured 3.2 at Qbar 0.25, 9-11 at 3).
double loadScale(const StructuralFamily& family, const RootLocusPoint& p) {
  const StructuralRows s = family(p.qbar);
  return p.coupling * s.L.norm() / s.omega_alpha_flow;
}

// How the greedy rounds enrich the model at a point: the tangent (one solve along the point's
// eigenvector: the greedy basis), or a shift there (one LU, every direction and its first moment:
// the moments basis' refinement, where the LU is the cost and the solves are nearly free).
enum class Enrichment { tangents, shifts };

// The greedy basis (LinearFlutterOptions::Basis::greedy), or the moments basis' refinement
// (LinearFlutterOptions::moments_residual_tolerance; the model then holds the covering shifts and
// `state` is started): see there.
void buildGreedyBasis(ReducedAeroTransfer& rom, const LinearizedAeroelasticSystem& system, AeroTransfer& model,
                      const StructuralFamily& family, const LinearFlutterOptions& o, const std::vector<Complex>& start,
                      const std::vector<Eigen::VectorXcd>& start_vectors, std::size_t m, LinearFlutterResult& r,
                      GreedyProgress& state, const std::function<void()>& checkStop,
                      const std::function<void(const std::string&)>& progress, Enrichment how = Enrichment::tangents,
                      double residual_floor = 0.0, const std::vector<Complex>& first_point = {}, bool widened = false) {
  const char* name = how == Enrichment::tangents ? "greedy reduced model" : "reduced model refined";
  auto checkpoint = [&] {
    state.rounds = r.greedy_rounds;
    if (o.greedy_checkpoint && how == Enrichment::tangents) o.greedy_checkpoint(rom, state, false);
  };
  // The enrichment budget (greedy_max_solves): right-hand sides for tangents (a resumed basis'
  // included), shifts added by this refinement for shifts.
  long shifts_added = 0;
  auto used = [&] { return how == Enrichment::tangents ? rom.solves() : shifts_added; };
  auto enrich = [&](const std::vector<ReducedAeroTransfer::Tangent>& t) {
    shifts_added += static_cast<long>(t.size());
    if (how == Enrichment::tangents) {
      rom.addTangents(t);
      return;
    }
    std::vector<Complex> at;
    for (const auto& x : t) at.push_back(x.lambda);
    rom.addShifts(at, 2);
  };
  if (state.started) {
    if (progress && how == Enrichment::tangents && first_point.empty() && !widened)
      progress(fmt::format("greedy reduced model: resumed with basis {} after {} rounds and {} solves", rom.basisSize(),
                           state.rounds.size(), rom.solves()));
  } else {
    std::vector<ReducedAeroTransfer::Tangent> initial;
    for (double q : {o.qbar.front(), o.qbar.back()})
      for (const auto& [lambda, v] : windOffPairs(family(q).A)) {
        // (A wing's A does not change with Q/Q_ref: its wind-off pairs are the same at both ends.)
        const bool known = std::any_of(initial.begin(), initial.end(), [&](const auto& t) {
          return std::abs(t.lambda - lambda) <= 1e-12 * std::abs(lambda);
        });
        if (!known) initial.push_back({lambda, v});
      }
    checkStop();
    rom.addTangents(initial);
    state.started = true;
    state.gain.assign(m, NAN);
    state.last_change.assign(m, INFINITY);
    if (progress)
      progress(fmt::format("greedy reduced model: {} wind-off tangents, basis {}{}", initial.size(), rom.basisSize(),
                           krylovNote(system)));
    checkpoint();
  }
  const auto group = static_cast<std::size_t>(std::max(1, time::threadCount()));
  std::vector<bool> done(m, false);
  std::vector<double>& gain = state.gain;
  std::vector<double>& last_change = state.last_change;
  if (state.enrichment_residuals.size() != m) state.enrichment_residuals.assign(m, {});
  std::vector<double> last_qbar(m, NAN);  // each branch's point in the last round that enriched it
  r.greedy_converged = false;
  stallGuard(state, o, name, last_qbar, r);  // a resumed history may already stall
  while (true) {
    checkStop();
    std::vector<std::vector<RootLocusPoint>> branches, start_path;
    try {
      followBranches(model, family, o, start, start_vectors, m, branches, {}, &start_path, first_point);
    } catch (const BranchNotConverged& f) {
      // The model is too poor there to follow the branch (or two branches fell onto one eigenvalue
      // of it): enrich it there, unless that adds nothing new.
      if (used() + 1 > o.greedy_max_solves) throw;
      const std::size_t before = rom.basisSize();
      enrich({{f.guess, f.direction}});
      if (rom.basisSize() == before) throw;
      r.greedy_rounds.push_back({rom.basisSize(), NAN, NAN});
      if (progress) progress(fmt::format("{}: {} (enriched there), basis {}", name, f.what(), rom.basisSize()));
      checkpoint();
      continue;
    }
    // Each branch's worst point by its predicted eigenvalue error: the full-system residual of the
    // reduced solution, times the point's load scale, times the branch's gain (what its last
    // enrichment showed; unknown before its first one: see loadScale).
    struct Candidate {
      double residual, predicted;
      std::size_t branch, point;
      double weighted;  // residual times load scale
    };
    std::vector<Candidate> candidates, seconds;
    for (std::size_t b = 0; b < m; ++b) {
      const auto& br = branches[b];
      // Residuals of the points within the damping-ratio limit only (-1: not a target).
      std::vector<double> res(br.size(), -1.0), weighted(br.size(), -1.0);
      std::vector<char> target(br.size());
      for (std::size_t k = 0; k < br.size(); ++k)
        target[k] = -br[k].lambda.real() <= o.greedy_damping_ratio_limit * std::abs(br[k].lambda);
      const int n = static_cast<int>(br.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(n, time::threadCount())))
      for (int k = 0; k < n; ++k) {
        const auto& p = br[static_cast<std::size_t>(k)];
        if (target[static_cast<std::size_t>(k)]) res[static_cast<std::size_t>(k)] = rom.residual(p.lambda, p.right);
      }
      for (std::size_t k = 0; k < br.size(); ++k)
        if (res[k] >= 0.0) weighted[k] = res[k] * loadScale(family, br[k]);
      const auto worst =
          static_cast<std::size_t>(std::max_element(weighted.begin(), weighted.end()) - weighted.begin());
      if (br.empty() || weighted[worst] < 0.0) {  // the whole branch is damped beyond the limit
        done[b] = true;
        continue;
      }
      const double predicted = std::isfinite(gain[b]) ? gain[b] * weighted[worst] : INFINITY;
      // Below the residual floor (the moments basis' refinement) a branch needs no refinement,
      // unless one already showed it gains more than the tolerance from a residual that small.
      const bool below_floor = residual_floor > 0.0 && *std::max_element(res.begin(), res.end()) <= residual_floor &&
                               !(predicted > o.greedy_tolerance && std::isfinite(predicted));
      done[b] = below_floor || (last_change[b] <= o.greedy_tolerance && predicted <= o.greedy_tolerance);
      if (done[b]) continue;
      candidates.push_back({res[worst], predicted, b, worst, weighted[worst]});
      // Its worst point at least two points away from the first: to keep every thread busy when
      // fewer branches than threads are left.
      std::size_t second = br.size();
      for (std::size_t k = 0; k < br.size(); ++k)
        if ((k + 2 <= worst || k >= worst + 2) && (second == br.size() || weighted[k] > weighted[second])) second = k;
      if (second < br.size() && weighted[second] >= 0.0)
        seconds.push_back(
            {res[second], std::isfinite(gain[b]) ? gain[b] * weighted[second] : INFINITY, b, second, weighted[second]});
    }
    if (candidates.empty()) {
      // Every branch is done. The coupling homotopy's path to the first Qbar is held to the same
      // tolerance (its points enriched where the residual times the branch's gain, 1 if unknown,
      // exceeds it): a model poor there can carry the first point onto another eigenvalue, which
      // enriching the root locus alone would then make exact.
      std::vector<ReducedAeroTransfer::Tangent> path_targets;
      std::string line;
      for (std::size_t b = 0; b < m && path_targets.size() < group; ++b) {
        const auto& path = start_path[b];
        double worst = -1.0;
        std::size_t at = path.size();
        for (std::size_t k = 0; k < path.size(); ++k) {
          if (-path[k].lambda.real() > o.greedy_damping_ratio_limit * std::abs(path[k].lambda)) continue;
          const double res = rom.residual(path[k].lambda, path[k].right) * loadScale(family, path[k]);
          if (res > worst) {
            worst = res;
            at = k;
          }
        }
        // (Below the moments refinement's residual floor a path point needs nothing, as a locus point.)
        const double residual = at == path.size() ? 0.0 : worst / loadScale(family, path[at]);
        if (at == path.size() || (residual_floor > 0.0 && residual <= residual_floor) ||
            (std::isfinite(gain[b]) ? gain[b] : 1.0 / loadScale(family, path[at])) * worst <= o.greedy_tolerance)
          continue;
        path_targets.push_back({path[at].lambda, path[at].right, true});
        line += fmt::format(" mode {} at coupling {:.3g} of Qbar {:.5g} (residual {:.1e});", b + 1, path[at].coupling,
                            path[at].qbar, residual);
      }
      const std::size_t before = rom.basisSize();
      if (!path_targets.empty() && used() + static_cast<long>(path_targets.size()) <= o.greedy_max_solves) {
        enrich(path_targets);
        if (rom.basisSize() > before) {
          r.greedy_rounds.push_back({rom.basisSize(), NAN, NAN});
          if (progress)
            progress(
                fmt::format("{}: basis {}: the start's path:{}{}", name, rom.basisSize(), line, krylovNote(system)));
          checkpoint();
          continue;
        }
      }
      r.greedy_converged = path_targets.empty();
      break;
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
      return a.predicted != b.predicted ? a.predicted > b.predicted : a.residual > b.residual;
    });
    auto byPriority = [](const Candidate& a, const Candidate& b) {
      return a.predicted != b.predicted ? a.predicted > b.predicted : a.residual > b.residual;
    };
    std::sort(seconds.begin(), seconds.end(), byPriority);
    for (const auto& c : seconds)
      if (candidates.size() < group) candidates.push_back(c);
    if (candidates.size() > group) candidates.resize(group);
    if (used() + static_cast<long>(candidates.size()) > o.greedy_max_solves) break;
    std::vector<ReducedAeroTransfer::Tangent> t;
    for (const auto& c : candidates) {
      const auto& p = branches[c.branch][c.point];
      // Strongly damped points are enriched nearer the imaginary axis: deep in the left half-plane
      // lambda I - J_ff approaches the fluid's own spectrum, and GMRES stalls there (measured: at
      // M 0.499 on the coarse wing a first-round point at Re/Im lambda = -0.79 stopped at 2e-2).
      t.push_back({Complex(std::max(p.lambda.real(), -kGreedyDampingRatio * std::abs(p.lambda.imag())),
                           p.lambda.imag()),
                   p.right, true});
    }
    // A branch picked twice in a round keeps the larger change. Reset before the solves: a run
    // stopped after them and resumed does not take the old change for the new basis'. The gain is
    // the largest any enrichment of the branch showed: it varies along the branch (on the coarse
    // flow case mode 2's, per load-scaled residual, 4x between Qbar 1.75 and 3), and the last
    // one's alone let a point end 1.04x the tolerance off.
    for (const auto& c : candidates) last_change[c.branch] = 0.0;
    enrich(t);
    // The stall guard's history: each enriched branch's largest residual this round.
    std::vector<double> round_residual(m, -1.0);
    for (const auto& c : candidates)
      if (c.residual > round_residual[c.branch]) {
        round_residual[c.branch] = c.residual;
        last_qbar[c.branch] = branches[c.branch][c.point].qbar;
      }
    for (std::size_t b = 0; b < m; ++b)
      if (round_residual[b] >= 0.0) state.enrichment_residuals[b].push_back(round_residual[b]);
    GreedyRound gr;
    gr.basis = rom.basisSize();
    std::string line;
    for (const auto& c : candidates) {
      const auto& p = branches[c.branch][c.point];
      const StructuralRows s = family(p.qbar);
      const auto e = solveAeroelasticEigenvalue(model, s, p.lambda, o.eigen);
      const double change = e.converged ? std::abs(e.lambda - p.lambda) / s.omega_alpha_flow : INFINITY;
      last_change[c.branch] = std::max(last_change[c.branch], change);
      if (c.weighted > 0 && std::isfinite(change))
        gain[c.branch] =
            std::isfinite(gain[c.branch]) ? std::max(gain[c.branch], change / c.weighted) : change / c.weighted;
      gr.worst_residual = std::max(gr.worst_residual, c.residual);
      gr.worst_change = std::max(gr.worst_change, change);
      line += fmt::format(" mode {} at Qbar {:.5g} (residual {:.1e}) moved {:.1e};", c.branch + 1, p.qbar, c.residual,
                          change);
    }
    r.greedy_rounds.push_back(gr);
    if (progress)
      progress(fmt::format("{}: basis {}:{}{}", name, rom.basisSize(), line, krylovNote(system)));
    checkpoint();
    r.branches = std::move(branches);  // the locus as the model stood, should the guard end it here
    stallGuard(state, o, name, last_qbar, r);
    r.branches.clear();
  }
}

// The spectrum watch (LinearFlutterOptions::watch_spectrum) over the root locus r.branches: the lowest
// point with an unstable eigenvalue other than the branches'; that eigenvalue followed back in Qbar
// point by point to where it is stable, and its crossing located there and refined (`refine`).
// With a reduced model (`rom`), a candidate counts only if the full system confirms it: its model
// residual at most kWatchResidual, and Newton on `exact` from it converging to an unstable
// eigenvalue. The model is then enriched there (a tangent), so that it has the full system's
// eigenvalue before it is followed. A reduced model's spectrum has spurious eigenvalues, unstable
// ones too: the 81x25 moments model has 2-3 at every point from Qbar 0.1 (+0.066+0.905i there),
// with residuals 8e-3 to 0.4 against 1e-13 at the branches; confirming all 55 of them took 202
// more LUs (187 s against 24 s). So an eigenvalue the model represents worse than kWatchResidual
// is not seen.
constexpr double kWatchResidual = 1e-3;
template <class Refine>
void watchSpectrum(AeroTransfer& model, AeroTransfer& exact, ReducedAeroTransfer* rom, const StructuralFamily& family,
                   const LinearFlutterOptions& o, std::size_t m, LinearFlutterResult& r, const Refine& refine,
                   const std::function<void(const std::string&)>& progress) {
  if (m == 0 || r.branches[0].empty()) return;
  auto say = [&](const std::string& line) {
    r.spectrum_watch = line;
    if (progress) progress("spectrum watch: " + line);
  };
  const std::size_t n = r.branches[0].size();
  for (std::size_t k = 0; k < n; ++k) {
    const double q = r.branches[0][k].qbar;
    const StructuralRows rows = family(q);
    const Eigen::VectorXcd spectrum = model.coupledEigenvalues(rows);
    if (spectrum.size() == 0) return;  // no spectrum to watch
    std::vector<Complex> followed;
    for (const auto& br : r.branches) followed.push_back(br[k].lambda);
    auto other = otherUnstable(spectrum, rows, followed, o);
    const double w = rows.omega_alpha_flow;
    int spurious = 0;
    if (rom) {
      std::vector<Complex> confirmed;
      for (const Complex& mu : other) {
        const auto e = solveAeroelasticEigenvalue(model, rows, mu, o.eigen);
        if (!e.converged || !(rom->residual(e.lambda, e.right) <= kWatchResidual)) {
          ++spurious;
          continue;
        }
        const auto f = solveAeroelasticEigenvalue(exact, rows, e.lambda, o.eigen);
        if (!f.converged || !(f.lambda.real() > o.crossing_tolerance * w) ||
            std::any_of(followed.begin(), followed.end(),
                        [&](const Complex& l) { return std::abs(f.lambda - l) <= 1e-6 * w; })) {
          ++spurious;
          continue;
        }
        rom->addTangents({{f.lambda, f.right}});
        const auto g = solveAeroelasticEigenvalue(model, rows, f.lambda, o.eigen);
        if (g.converged) confirmed.push_back(g.lambda);
      }
      r.watch_spurious += spurious;
      other = confirmed;
    }
    if (other.empty()) continue;
    const std::string found = fmt::format(
        "at Qbar {:.5g}, {} unstable eigenvalue(s) of the model besides the "
        "branches' (least unstable {:+.5f}{:+.5f}i per omega_alpha)",
        q, other.size(), other[0].real() / w, other[0].imag() / w);
    if (k == 0) {
      r.unstable_at_start = other[0] / w;
      say(found + ": unstable from the first point on, no crossing in range");
      return;
    }
    try {
      // Back in Qbar, point by point, to where it is stable: the crossing lies in the last step of
      // that track (short where another eigenvalue is near).
      std::vector<TrackPoint> back;
      for (std::size_t j = k; j > 0 && (back.empty() || back.back().e.lambda.real() >= 0.0); --j) {
        auto part = followOne(model, family, o, r.branches[0][j].qbar, back.empty() ? other[0] : back.back().e.lambda,
                              r.branches[0][j - 1].qbar);
        back.insert(back.end(), part.begin() + (back.empty() ? 0 : 1), part.end());
      }
      std::size_t i = 1;
      while (i < back.size() && back[i].e.lambda.real() >= 0.0) ++i;
      if (i == back.size()) {
        r.unstable_at_start = back.back().e.lambda / family(back.back().qbar).omega_alpha_flow;
        say(found + "; followed back, it is unstable at the first point too: no crossing in range");
        return;
      }
      const TrackPoint &stable = back[i], &unstable = back[i - 1];
      const double lo = stable.qbar, hi = unstable.qbar;
      const double w_lo = family(lo).omega_alpha_flow, w_hi = family(hi).omega_alpha_flow;
      const double s_lo = stable.e.lambda.real() / w_lo, s_hi = unstable.e.lambda.real() / w_hi;
      const double f_lo = stable.e.lambda.imag() / w_lo, f_hi = unstable.e.lambda.imag() / w_hi;
      const double q0 = lo - s_lo * (hi - lo) / (s_hi - s_lo);
      const Complex z0(0.0, f_lo + (f_hi - f_lo) * (q0 - lo) / (hi - lo));
      // Labelled by its mode of largest modal content.
      const auto content = modalContent(stable.e.right, m);
      const auto b = static_cast<std::size_t>(std::max_element(content.begin(), content.end()) - content.begin());
      FlutterCrossing c = locateCrossing(model, family, b, lo, hi, true, q0, z0, o, m);
      c.followed = false;
      c = refine(c, lo, hi, true);
      r.crossings.push_back(c);
      say(found +
          fmt::format("; it crosses at Qbar {:.6f}, w/w_a {:.5f} (mode {} content largest)", c.qbar, c.omega, b + 1));
    } catch (const std::runtime_error& e) {
      // The branches' result stands; the watch's failure is said, not fatal (a stop is a stop).
      if (o.stop_requested && o.stop_requested()) throw;
      say(found + "; following or locating it failed: " + e.what());
    }
    return;
  }
  say(r.watch_spurious > 0
          ? fmt::format("no unstable eigenvalue besides the branches' at the root-locus points ({} of the model's "
                        "set aside: model residual above {:g}, or not confirmed by the full system)",
                        r.watch_spurious, kWatchResidual)
          : std::string("no unstable eigenvalue of the model besides the branches' at the root-locus points"));
}

// The root locus on `exact` (system: the linearized system it is, for the reduced model and the
// factorization count; null for any other model, e.g. tabulated forces: no reduced model then).
LinearFlutterResult rootLocus(AeroTransfer& exact, LinearizedAeroelasticSystem* system, std::size_t m,
                              const StructuralFamily& family, LinearFlutterOptions o,
                              const std::function<void(const std::string&)>& progress) {
  if (!system) o.reduced_model = false;
  if (o.qbar.empty()) throw std::invalid_argument("linear flutter: no Qbar points");
  if (!std::is_sorted(o.qbar.begin(), o.qbar.end()) || !(o.qbar.front() > 0))
    throw std::invalid_argument("linear flutter: the Qbar points must be positive and ascending");
  const long f0 = system ? system->factorizations() : 0;
  LinearFlutterResult r;
  const std::vector<Complex> start = windOff(family(o.qbar.front()).A);
  if (start.size() != m)
    throw std::invalid_argument(fmt::format("linear flutter: {} oscillatory wind-off modes for {} modes "
                                            "(overdamped modes are not followed)", start.size(), m));
  std::shared_ptr<ReducedAeroTransfer> rom;
  if (o.reduced_model) rom = std::make_shared<ReducedAeroTransfer>(*system, o.moments);
  const bool greedy = o.reduced_model && o.basis == LinearFlutterOptions::Basis::greedy;
  GreedyProgress greedy_state;
  if (greedy && o.greedy_resume) {
    GreedyResume& g = *o.greedy_resume;
    if (g.progress.gain.size() != m || g.progress.last_change.size() != m)
      throw std::invalid_argument(fmt::format("linear flutter: the greedy basis to resume has {} branches, the case {}",
                                              g.progress.gain.size(), m));
    rom->restore(std::move(g.basis), std::move(g.shifts), g.solves);
    greedy_state = std::move(g.progress);
    r.greedy_rounds = greedy_state.rounds;
    r.resumed_rounds = greedy_state.rounds.size();
    r.resumed_solves = rom->solves();
  }
  StoppableTransfer model(o.reduced_model ? static_cast<AeroTransfer&>(*rom) : exact, o.stop_requested);
  auto checkStop = [&] {
    if (o.stop_requested && o.stop_requested()) throw Stopped{};
  };
  r.branches.assign(m, {});
  std::vector<Eigen::VectorXcd> start_vectors;
  for (const auto& w : windOffPairs(family(o.qbar.front()).A)) start_vectors.push_back(w.second);
  std::vector<Complex> first_point;  // the full system's first point, where the start check corrected the model
  try {
    if (greedy && o.greedy_window > 0 && o.qbar.size() > static_cast<std::size_t>(o.greedy_window)) {
      // The growing window (LinearFlutterOptions::greedy_window).
      auto onsetIn = [&](const LinearFlutterOptions& w) {
        std::vector<std::vector<RootLocusPoint>> br;
        followBranches(model, family, w, start, start_vectors, m, br, {});
        for (const auto& b : br)
          for (std::size_t k = 1; k < b.size(); ++k)
            if (b[k - 1].sigma < 0 && b[k].sigma > 0) return true;
        return false;
      };
      bool widened = false;  // a window after the first (or a resumed basis) continues the same basis
      auto build = [&](const LinearFlutterOptions& w) {
        greedy_state.enrichment_residuals.assign(m, {});
        buildGreedyBasis(*rom, *system, model, family, w, start, start_vectors, m, r, greedy_state, checkStop, progress,
                         Enrichment::tangents, 0.0, {}, widened);
        widened = true;
      };
      std::size_t n = static_cast<std::size_t>(o.greedy_window), good = 0;
      bool onset = false;
      while (true) {
        LinearFlutterOptions w = o;
        w.qbar.assign(o.qbar.begin(), o.qbar.begin() + static_cast<std::ptrdiff_t>(n));
        std::string why;
        try {
          build(w);
          if (!r.greedy_converged) why = fmt::format("reached flutter.greedy_max_solves = {}", o.greedy_max_solves);
        } catch (const std::runtime_error& e) {
          if (!onset) throw;
          why = e.what();
        }
        if (!why.empty()) {
          if (!onset) break;  // not converged without an onset: reported as the plain rounds are
          r.window_truncated = fmt::format(
              "the greedy rounds over Qbar {:.5g}-{:.5g} did not converge ({}); the "
              "root locus ends at Qbar {:.5g}, the end of the last window over which they converged and "
              "showed an onset",
              w.qbar.front(), w.qbar.back(), why, o.qbar[good - 1]);
          if (progress) progress(r.window_truncated);
          r.greedy_stalls.clear();
          o.qbar.resize(good);
          build(o);  // the narrower window again, with the basis the wider one left
          break;
        }
        good = n;
        r.windows.push_back(n);
        r.window_solves.push_back(rom->solves());
        if (progress)
          progress(fmt::format("greedy reduced model: converged over Qbar {:.5g}-{:.5g} ({} points), basis {}",
                               w.qbar.front(), w.qbar.back(), n, rom->basisSize()));
        if (n == o.qbar.size()) break;
        onset = onset || onsetIn(w);
        n = std::min(o.qbar.size(), 2 * n);
      }
    } else if (greedy) {
      buildGreedyBasis(*rom, *system, model, family, o, start, start_vectors, m, r, greedy_state, checkStop, progress);
    }
    if (greedy) {
      if (o.check_start) {
        // The first point on the full system (LinearFlutterOptions::check_start).
        LinearFlutterOptions first = o;
        first.qbar = {o.qbar.front()};
        std::vector<std::vector<RootLocusPoint>> full_first, model_first;
        StoppableTransfer exact_model(exact, o.stop_requested);
        try {
          followBranches(exact_model, family, first, start, start_vectors, m, full_first, {});
        } catch (const BranchNotConverged& f) {
          full_first.clear();  // the model's start stands; said below
          if (progress)
            progress(fmt::format("start check on the full system failed ({}); the model's start is kept", f.what()));
        }
        if (!full_first.empty()) followBranches(model, family, first, start, start_vectors, m, model_first, {});
        const double w = family(o.qbar.front()).omega_alpha_flow;
        std::vector<ReducedAeroTransfer::Tangent> at;
        std::string line;
        for (std::size_t b = 0; b < m && !full_first.empty(); ++b) {
          const auto &f = full_first[b].front(), &g = model_first[b].front();
          r.start_check_full.push_back(f.lambda);
          r.start_check_model.push_back(g.lambda);
          line += fmt::format(" mode {} {:+.5f}{:+.5f}i (model {:+.5f}{:+.5f}i);", b + 1, f.sigma, f.omega, g.sigma,
                              g.omega);
          if (std::abs(f.lambda - g.lambda) > o.greedy_tolerance * w) at.push_back({f.lambda, f.right, true});
        }
        if (progress && !full_first.empty())
          progress(fmt::format("start check on the full system at Qbar {:.5g}:{}", o.qbar.front(), line));
        if (!at.empty()) {
          r.start_corrected = true;
          first_point.clear();
          for (const auto& br : full_first) first_point.push_back(br.front().lambda);
          rom->addTangents(at);
          if (progress)
            progress(
                fmt::format("greedy reduced model: enriched at the full system's first point (basis {}); the "
                            "branches start there",
                            rom->basisSize()));
          buildGreedyBasis(*rom, *system, model, family, o, start, start_vectors, m, r, greedy_state, checkStop,
                           progress, Enrichment::tangents, 0.0, first_point);
        }
      }
    } else if (o.reduced_model) {
      const auto shifts = coveringShifts(start, windOff(family(o.qbar.back()).A), o.shift_ratio);
      // In groups of the thread count, so that a stop request is seen between groups.
      const std::size_t group = static_cast<std::size_t>(std::max(1, time::threadCount()));
      for (std::size_t k = 0; k < shifts.size(); k += group) {
        checkStop();
        const std::vector<Complex> g(shifts.begin() + static_cast<std::ptrdiff_t>(k),
                                     shifts.begin() + static_cast<std::ptrdiff_t>(std::min(shifts.size(), k + group)));
        rom->addShifts(g);
        std::string w;
        for (const auto& z : g) w += fmt::format(" {:.5f}i", z.imag());
        if (progress) progress(fmt::format("reduced model: shifts{}, basis {}{}", w, rom->basisSize(), krylovNote(*system)));
      }
      if (std::isfinite(o.moments_residual_tolerance)) {
        GreedyProgress refinement;
        refinement.started = true;
        refinement.gain.assign(m, NAN);
        refinement.last_change.assign(m, INFINITY);
        buildGreedyBasis(*rom, *system, model, family, o, start, start_vectors, m, r, refinement, checkStop, progress,
                         Enrichment::shifts, o.moments_residual_tolerance);
      }
    }
    followBranches(model, family, o, start, start_vectors, m, r.branches, progress, &r.start_path, first_point);
    // Each point's model residual: how far the reduced flow response is from the full system's.
    auto modelResiduals = [&](std::vector<RootLocusPoint>& br) {
      const int n = static_cast<int>(br.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(n, time::threadCount())))
      for (int k = 0; k < n; ++k) {
        auto& p = br[static_cast<std::size_t>(k)];
        p.model_residual = rom->residual(p.lambda, p.right);
      }
    };
    if (o.reduced_model) {
      for (auto& br : r.branches) modelResiduals(br);
      for (auto& br : r.start_path) modelResiduals(br);
    }
    // Crossings: located on the model; with the reduced model, refined by adding the crossing's own
    // frequency as a shift (Gamma and Gamma' then exact there) until it no longer moves.
    auto refine = [&](FlutterCrossing c, double lo, double hi, bool onset) {
      if (!o.reduced_model) return c;
      const std::size_t b = c.branch;
      for (int pass = 0; pass < 6; ++pass) {
        checkStop();
        if (greedy)
          rom->addTangents({{c.lambda, c.right}});
        else
          rom->addShift(Complex(0.0, c.lambda.imag()));
        FlutterCrossing next = locateCrossing(model, family, b, lo, hi, onset, c.qbar, Complex(0.0, c.omega), o, m);
        const std::pair<double, double> change{std::abs(next.qbar - c.qbar), std::abs(next.omega - c.omega)};
        next.followed = c.followed;
        c = next;
        c.refinement_qbar_change = change.first;
        c.refinement_omega_change = change.second;
        if (progress)
          progress(fmt::format("{} {} crossing with shift {:.6f}i: Qbar {:.7f}, w/w_a {:.7f} (moved {:.1e}, {:.1e})",
                               c.followed ? "mode" : "other eigenvalue, mode", b + 1, rom->shifts().back().imag(),
                               c.qbar, c.omega, change.first, change.second));
        if (change.first <= 1e-7 * c.qbar && change.second <= 1e-7) break;
      }
      return c;
    };
    for (std::size_t b = 0; b < m; ++b) {
      const auto& br = r.branches[b];
      for (std::size_t k = 1; k < br.size(); ++k) {
        if ((br[k - 1].sigma < 0) == (br[k].sigma < 0)) continue;
        const double lo = br[k - 1].qbar, hi = br[k].qbar;
        const bool onset = br[k].sigma > 0;
        const double q0 = lo - br[k - 1].sigma * (hi - lo) / (br[k].sigma - br[k - 1].sigma);
        const Complex z0(0.0, br[k - 1].omega + (br[k].omega - br[k - 1].omega) * (q0 - lo) / (hi - lo));
        r.crossings.push_back(refine(locateCrossing(model, family, b, lo, hi, onset, q0, z0, o, m), lo, hi, onset));
      }
    }
    if (o.watch_spectrum) {
      StoppableTransfer exact_model(exact, o.stop_requested);
      watchSpectrum(model, exact_model, o.reduced_model ? rom.get() : nullptr, family, o, m, r, refine, progress);
    }
  } catch (const std::runtime_error& e) {
    // A solve interrupted by a stop request ends as the stop it is, not as a failure.
    if (o.stop_requested && o.stop_requested())
      r.stopped = true;
    else
      r.failure = e.what();  // everything computed so far is kept
  } catch (const Stopped&) {
    r.stopped = true;
  }
  std::sort(r.crossings.begin(), r.crossings.end(),
            [](const FlutterCrossing& a, const FlutterCrossing& b) { return a.qbar < b.qbar; });
  for (const auto& c : r.crossings)
    if (c.onset) {
      r.flutter = c;
      break;
    }
  if (r.flutter && r.failure.empty() && !r.stopped) {
    try {
      // The sensitivities need Gamma at the flutter point in every direction (the modes change with
      // the parameter) and Gamma' along the eigenvector: a tangential basis has neither, so the
      // flutter point's full responses and first moments are added (4m solves).
      if (greedy && !o.parameters.empty()) {
        checkStop();
        rom->addShifts({r.flutter->lambda}, 2);
      }
      for (const auto& par : o.parameters) {
        r.sensitivities.push_back(flutterSensitivity(model, family, *r.flutter, par, o, m));
        const auto& x = r.sensitivities.back();
        if (progress)
          progress(fmt::format("dQbar_f/d{} = {:+.6g} ({}), d(w_f/w_a)/d{} = {:+.6g}", x.name, x.dqbar,
                               std::isfinite(x.dqbar_check) ? fmt::format("re-located crossings: {:+.6g}", x.dqbar_check)
                                                            : std::string("not checked"),
                               x.name, x.domega));
      }
    } catch (const std::runtime_error& e) {
      r.failure = e.what();
    } catch (const Stopped&) {
      r.stopped = true;
    }
  }
  if (greedy && greedy_state.started && o.greedy_checkpoint) {
    greedy_state.rounds = r.greedy_rounds;
    o.greedy_checkpoint(*rom, greedy_state, true);
  }
  r.factorizations = system ? system->factorizations() - f0 : 0;
  r.reduced_basis = rom ? rom->basisSize() : 0;
  r.reduced_solves = rom ? rom->solves() : 0;
  if (rom) r.shifts = rom->shifts();
  r.reduced = rom;
  return r;
}

}  // namespace

LinearFlutterResult linearFlutter(LinearizedAeroelasticSystem& system, const StructuralFamily& family,
                                  const LinearFlutterOptions& options,
                                  const std::function<void(const std::string&)>& progress) {
  return rootLocus(system, &system, system.modeCount(), family, options, progress);
}

LinearFlutterResult linearFlutter(AeroTransfer& model, std::size_t modes, const StructuralFamily& family,
                                  const LinearFlutterOptions& options,
                                  const std::function<void(const std::string&)>& progress) {
  return rootLocus(model, nullptr, modes, family, options, progress);
}

}  // namespace aeromol::analysis
