#include "analysis/SteadySolver.hpp"

#include "coupling/FlowPreconditioner.hpp"
#include "flow/Jacobian.hpp"
#include "time/BlockIlu.hpp"
#include "time/FiniteDifference.hpp"
#include "time/KluSolver.hpp"
#include "time/Sundials.hpp"

#include <sunlinsol/sunlinsol_spgmr.h>

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace aeromol::analysis {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <int Dim> struct NewtonSystem {
  static constexpr int Nv = Dim + 2;
  const flow::EulerResidual<Dim>& residual;
  const flow::JacobianAssembler<Dim>& exact;
  const mesh::BlockMetrics& geom;
  const std::vector<double>& U;
  const std::vector<double>& diag;  // V/dt per cell
  const std::vector<double>& R;     // R(U), for finite-difference products
  bool exact_products = true;
  time::KluSolver* klu = nullptr;
  time::BlockIlu<Nv>* ilu = nullptr;
  time::BlockMultigrid<Nv>* multigrid = nullptr;
  time::SparseMatrix* precond = nullptr;
  time::Vector* scratch = nullptr;
  SteadyStatistics* stats = nullptr;
  std::vector<double> work_state, work_residual;

  static int atimes(void* data, N_Vector v, N_Vector z) {
    auto* s = static_cast<NewtonSystem*>(data);
    const double* vv = N_VGetArrayPointer(v);
    double* zz = N_VGetArrayPointer(z);
    const auto t0 = Clock::now();
    const std::size_t n = s->residual.cellCount();
    if (s->exact_products) {
      s->exact.multiply(s->geom, s->U.data(), vv, zz);
    } else {
      time::finiteDifferenceProduct(
          n * Nv, s->U.data(), s->R.data(), vv, zz,
          [s](const double* y, double* f) { s->residual.evaluate(s->geom, y, f); }, s->work_state, s->work_residual);
      s->stats->residual_evaluations++;
    }
    for (std::size_t c = 0; c < n; ++c)
      for (int a = 0; a < Nv; ++a) zz[c * Nv + a] += s->diag[c] * vv[c * Nv + a];
    s->stats->jacobian_vector_products++;
    s->stats->seconds_jv += since(t0);
    return 0;
  }
  static int psolve(void* data, N_Vector r, N_Vector z, double, int) {
    auto* s = static_cast<NewtonSystem*>(data);
    const auto t0 = Clock::now();
    // A failed solve is recoverable for GMRES, so no exception may cross its C frames.
    int flag = -1;
    try {
      if (s->multigrid) {
        s->multigrid->solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
        flag = SUNLS_SUCCESS;
      } else if (s->ilu) {
        s->ilu->solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
        flag = SUNLS_SUCCESS;
      } else {
        flag = s->klu->solve(*s->precond, z, r);
      }
    } catch (const std::exception&) {
    }
    s->stats->preconditioner_solves++;
    s->stats->seconds_psolve += since(t0);
    return flag == SUNLS_SUCCESS ? 0 : 1;
  }
};

bool physical(const double* u, int nv, double gamma) {
  if (!(u[0] > 0.0) || !std::isfinite(u[0])) return false;
  double ke = 0.0;
  for (int d = 1; d < nv - 1; ++d) {
    if (!std::isfinite(u[d])) return false;
    ke += u[d] * u[d];
  }
  const double p = (gamma - 1.0) * (u[nv - 1] - 0.5 * ke / u[0]);
  return p > 0.0 && std::isfinite(p);
}

std::string cellName(const mesh::BlockMetrics& geom, std::size_t c) {
  const auto ijk = geom.cellIjk(c);
  return geom.dim == 2 ? fmt::format("cell (i={}, j={})", ijk.i, ijk.j)
                       : fmt::format("cell (i={}, j={}, k={})", ijk.i, ijk.j, ijk.k);
}

// Index of the first cell with a non-finite entry among its nv values, or npos.
std::size_t firstNonFinite(const std::vector<double>& v, int nv) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return i / static_cast<std::size_t>(nv);
  return std::string::npos;
}


template <int Dim>
SteadyResult solveSteadyOnce(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                             const mesh::BlockMetrics& geom, std::vector<double> U, const SteadyOptions& opt,
                             const SteadyProgress& progress, int iteration_offset, Clock::time_point t_start) {
  constexpr int Nv = Dim + 2;
  const std::size_t ncell = residual.cellCount();
  const std::size_t N = residual.size();
  const double gamma = residual.freeStream().gamma;

  SteadyResult out;
  time::Context ctx;
  flow::JacobianAssembler<Dim> exact(residual);
  flow::JacobianAssembler<Dim> approx(first_order);
  const bool direct = opt.linear_solver == SteadyLinearSolver::KluDirect;
  const flow::JacobianAssembler<Dim>& factored = direct ? exact : approx;
  auto M = factored.createMatrix(ctx);
  time::Vector x(static_cast<sunindextype>(N), ctx), b(static_cast<sunindextype>(N), ctx);
  // AMD instead of SUNDIALS' default COLAMD: the Jacobian is structurally symmetric, and AMD
  // gives far less fill on it.
  // KLU only where it factors: every solver but Newton-Krylov with ILU(0) (no super-linear fill).
  const bool use_ilu = opt.linear_solver == SteadyLinearSolver::NewtonKrylov &&
                       opt.preconditioner == SteadyPreconditioner::BlockIlu0;
  std::unique_ptr<time::KluSolver> klu;
  std::unique_ptr<time::BlockIlu<Nv>> ilu;
  std::unique_ptr<time::BlockMultigrid<Nv>> multigrid;
  if (use_ilu && opt.multigrid_levels > 1 && opt.ilu_fill_level > 0)
    throw std::invalid_argument("steady solver: the multigrid smooths with block ILU(0), without fill");
  if (use_ilu && opt.multigrid_levels > 1)
    multigrid = std::make_unique<time::BlockMultigrid<Nv>>(
        *M, coupling::structuredAggregates(geom.cells, opt.multigrid_levels), opt.multigrid_cycle);
  else if (use_ilu)
    ilu = std::make_unique<time::BlockIlu<Nv>>(*M, ncell, opt.ilu_fill_level);
  else
    klu = std::make_unique<time::KluSolver>(*M, x, "steady KLU", time::KluOrdering::Amd);

  std::vector<double> diag(ncell), lambda, R(N), Unew(N);
  NewtonSystem<Dim> sys{residual, exact, geom, U, diag, R, opt.exact_jacobian_products, klu.get(), ilu.get(),
                        multigrid.get(), M.get(), &x, &out.stats, {}, {}};
  time::LinearSolver gmres;
  if (opt.linear_solver == SteadyLinearSolver::NewtonKrylov) {
    gmres = time::LinearSolver(SUNLinSol_SPGMR(x.get(), SUN_PREC_RIGHT, opt.krylov_max_iterations, ctx.get()));
    if (!gmres.get()) throw time::SundialsError("SUNLinSol_SPGMR failed to create the solver");
    time::checkLinearSolver(SUNLinSolSetATimes(gmres.get(), &sys, &NewtonSystem<Dim>::atimes), "SUNLinSolSetATimes");
    time::checkLinearSolver(SUNLinSolSetPreconditioner(gmres.get(), &sys, nullptr, &NewtonSystem<Dim>::psolve),
                            "SUNLinSolSetPreconditioner");
    time::checkLinearSolver(SUNLinSol_SPGMRSetMaxRestarts(gmres.get(), 2), "SUNLinSol_SPGMRSetMaxRestarts");
    time::checkLinearSolver(SUNLinSolInitialize(gmres.get()), "SUNLinSolInitialize(SPGMR)");
  }

  auto evalResidual = [&](const std::vector<double>& state) {
    const auto t0 = Clock::now();
    residual.evaluate(geom, state.data(), R.data());
    out.stats.residual_evaluations++;
    out.stats.seconds_residual += since(t0);
    double s = 0.0;
    for (std::size_t c = 0; c < ncell; ++c)
      for (int a = 0; a < Nv; ++a) {
        const double r = R[c * Nv + a] / geom.volume[c];
        s += r * r;
      }
    return std::sqrt(s / static_cast<double>(N));
  };

  double res = evalResidual(U);
  const double res0 = opt.reference_residual > 0.0 ? opt.reference_residual : res;
  double cfl_scale = 1.0;  // reduced after a relaxed (positivity-limited) update
  int since_factor = opt.preconditioner_lag;
  double cfl_at_factor = 0.0;
  double eta_prev = opt.krylov_tolerance;
  out.state = U;
  for (int it = 0;; ++it) {
    SteadyIteration rec;
    rec.iteration = iteration_offset + it;
    rec.residual = res;
    rec.drop_orders = res > 0.0 ? std::log10(res0 / res) : 16.0;
    if (!std::isfinite(res)) {
      const std::size_t bad = firstNonFinite(R, Nv);
      out.non_physical = it > 0;  // at iteration 0 the start itself is bad: no CFL number helps
      out.failure = fmt::format("non-finite residual at iteration {} in {}", rec.iteration,
                                bad == std::string::npos ? std::string("?") : cellName(geom, bad));
      break;
    }
    const double cfl = std::min(opt.cfl_max, cfl_scale * opt.cfl_initial * std::pow(res0 / res, opt.ser_exponent));
    rec.cfl = cfl;
    if (rec.drop_orders >= opt.residual_drop || res == 0.0) {
      out.converged = true;
      rec.wall_seconds = since(t_start);
      out.history.push_back(rec);
      if (progress) progress(rec);
      break;
    }
    if (it >= opt.max_iterations) {
      rec.wall_seconds = since(t_start);
      out.history.push_back(rec);
      if (progress) progress(rec);
      // Where the residual is largest: a shock, a sonic point or a boundary that keeps it up.
      std::size_t worst = 0;
      double worst_norm = -1.0;
      for (std::size_t c = 0; c < ncell; ++c) {
        double r2 = 0.0;
        for (int a = 0; a < Nv; ++a) r2 += R[c * Nv + a] * R[c * Nv + a];
        const double r = std::sqrt(r2) / geom.volume[c];
        if (r > worst_norm) {
          worst_norm = r;
          worst = c;
        }
      }
      // The sharp inflow-outflow switch of the far field stalls Newton once shocks carry entropy to
      // where the flow runs along the boundary (docs/performance.md): say so while it is in use.
      const bool sharp_far_field = residual.scheme().far_field_blend == 0.0;
      out.failure = fmt::format(
          "not converged: residual dropped {:.2f} of {:.1f} orders in {} iterations (largest residual in {}){}",
          rec.drop_orders, opt.residual_drop, it, cellName(geom, worst),
          sharp_far_field ? "; if shocks reach the far field, scheme.far_field_blend = 0.05 smooths its inflow-outflow "
                            "switch"
                          : "");
      break;
    }
    if (opt.stop && opt.stop->load() != 0) {
      rec.wall_seconds = since(t_start);
      out.history.push_back(rec);
      if (progress) progress(rec);
      out.stopped = true;
      out.failure = fmt::format("stopped by a signal at iteration {} ({:.2f} orders)", it, rec.drop_orders);
      break;
    }
    residual.spectralRadius(geom, U.data(), lambda);
    for (std::size_t c = 0; c < ncell; ++c) diag[c] = lambda[c] / cfl;

    // (Re)factorize the matrix: always for direct solves; for the others when lagged out or when
    // the CFL number has changed by more than a factor 10 since the last factorization.
    // Beyond CFL ~1e5 the pseudo-time term no longer changes the matrix appreciably, so CFL growth
    // there is no reason to refactorize.
    const double cfl_eff = std::min(cfl, 1e5);
    const bool refactor = direct || since_factor >= opt.preconditioner_lag || cfl_eff > 10.0 * cfl_at_factor ||
                          cfl_eff < 0.1 * cfl_at_factor;
    if (refactor) {
      auto t0 = Clock::now();
      factored.assemble(geom, U.data(), diag.data(), *M);
      out.stats.jacobian_assemblies++;
      out.stats.seconds_assembly += since(t0);
      t0 = Clock::now();
      if (multigrid) {
        multigrid->factorize(*M);
        out.stats.lu_nonzeros = static_cast<long>(multigrid->blockNonzeros()) * Nv * Nv;
      } else if (ilu) {
        ilu->factorize(*M);
        out.stats.lu_nonzeros = static_cast<long>(ilu->blockNonzeros()) * Nv * Nv;
      } else {
        klu->factor(*M);
        out.stats.lu_nonzeros = klu->luNonzeros();
      }
      out.stats.factorizations++;
      out.stats.seconds_factor += since(t0);
      since_factor = 0;
      cfl_at_factor = cfl_eff;
    }
    ++since_factor;

    double* bb = b.data();
    for (std::size_t i = 0; i < N; ++i) bb[i] = -R[i];
    N_VConst(0.0, x.get());
    const auto t_lin = Clock::now();
    if (opt.linear_solver == SteadyLinearSolver::NewtonKrylov) {
      double bnorm = 0.0;
      for (std::size_t i = 0; i < N; ++i) bnorm += bb[i] * bb[i];
      bnorm = std::sqrt(bnorm);
      // Linear tolerance: constant, or Eisenstat & Walker's choice 2 (eta = 0.9 (R_k/R_{k-1})^2,
      // safeguarded), which spends few Krylov iterations while the nonlinear residual falls slowly.
      double eta = opt.krylov_tolerance;
      if (opt.eisenstat_walker && it > 0) {
        const double prev = out.history.back().residual;
        double e = 0.9 * (res / prev) * (res / prev);
        if (0.9 * eta_prev * eta_prev > 0.1) e = std::max(e, 0.9 * eta_prev * eta_prev);
        eta = std::clamp(e, opt.krylov_tolerance * 0.1, 0.5);
      }
      eta_prev = eta;
      const int flag = SUNLinSolSolve(gmres.get(), nullptr, x.get(), b.get(), eta * bnorm);
      time::checkLinearSolver(flag, "SUNLinSolSolve(SPGMR)");
      rec.linear_iterations = SUNLinSolNumIters(gmres.get());
    } else {
      klu->solve(*M, x, b);
      rec.linear_iterations = 1;
    }
    out.stats.linear_iterations += rec.linear_iterations;
    out.stats.seconds_linear += since(t_lin);

    // Positivity safeguard: halve the update until every cell keeps rho > 0 and p > 0.
    const double* dx = x.data();
    double omega = 1.0;
    for (int halving = 0;; ++halving) {
      bool ok = true;
      std::size_t bad = 0;
      for (std::size_t c = 0; c < ncell && ok; ++c) {
        for (int a = 0; a < Nv; ++a) Unew[c * Nv + a] = U[c * Nv + a] + omega * dx[c * Nv + a];
        ok = physical(&Unew[c * Nv], Nv, gamma);
        bad = c;
      }
      if (ok) break;
      if (halving == 12) {
        out.non_physical = true;
        out.failure = fmt::format(
            "update at iteration {} gives negative density or pressure (or NaN) in {} even "
            "when relaxed by 1/4096",
            rec.iteration, cellName(geom, bad));
        break;
      }
      omega *= 0.5;
    }
    if (!out.failure.empty()) break;
    rec.relaxation = omega;
    cfl_scale = omega < 1.0 ? std::max(1e-3, cfl_scale * 0.5) : std::min(1.0, cfl_scale * 2.0);
    U.swap(Unew);
    const double res_new = evalResidual(U);
    if (!std::isfinite(res_new)) {
      const std::size_t bad = firstNonFinite(R, Nv);
      out.non_physical = true;
      out.failure = fmt::format("non-finite residual after iteration {} in {}", rec.iteration,
                                bad == std::string::npos ? std::string("?") : cellName(geom, bad));
      rec.wall_seconds = since(t_start);
      out.history.push_back(rec);
      break;
    }
    out.state = U;  // last good state
    res = res_new;
    rec.wall_seconds = since(t_start);
    out.history.push_back(rec);
    if (progress) progress(rec);
  }
  out.drop_orders = out.history.empty() ? 0.0 : out.history.back().drop_orders;
  out.wall_seconds = since(t_start);
  return out;
}

}  // namespace

template <int Dim>
SteadyResult solveSteady(const flow::EulerResidual<Dim>& residual, const flow::EulerResidual<Dim>& first_order,
                         const mesh::BlockMetrics& geom, std::vector<double> U, const SteadyOptions& opt,
                         const SteadyProgress& progress) {
  const auto t_start = Clock::now();
  SteadyOptions attempt = opt;
  std::vector<std::string> restarts;
  int offset = 0;
  for (int k = 0;; ++k) {
    SteadyResult out = solveSteadyOnce<Dim>(residual, first_order, geom, U, attempt, progress, offset, t_start);
    if (out.converged || out.stopped || !out.non_physical || k >= opt.positivity_restarts) {
      out.restarts = std::move(restarts);
      out.wall_seconds = since(t_start);
      return out;
    }
    // The iterations so far are in the progress log; the restart's continue their numbering.
    offset = out.history.empty() ? offset + 1 : out.history.back().iteration + 1;
    attempt.cfl_initial /= 5.0;
    restarts.push_back(fmt::format("{}; restarted from the initial state at steady.cfl_initial = {:g}", out.failure,
                                   attempt.cfl_initial));
  }
}

template SteadyResult solveSteady<2>(const flow::EulerResidual<2>&, const flow::EulerResidual<2>&,
                                     const mesh::BlockMetrics&, std::vector<double>, const SteadyOptions&,
                                     const SteadyProgress&);
template SteadyResult solveSteady<3>(const flow::EulerResidual<3>&, const flow::EulerResidual<3>&,
                                     const mesh::BlockMetrics&, std::vector<double>, const SteadyOptions&,
                                     const SteadyProgress&);

}  // namespace aeromol::analysis
