// Benchmark (not a test): the assembled Jacobian of the monolithic aeroelastic system and the
// three ways of solving its stage equations, on a NACA 0012 C-mesh, Isogai Case A at Qbar 0.5
// (M 0.8) from the converged steady solution with the paper's initial velocities:
//   1. size, assembly time and KLU factorization time of the exact Jacobian (MUSCL flow block)
//      and of the approximate one (first-order flow block);
//   2. wall seconds, Newton and GMRES iterations per step of ESDIRK3 and ARK3-IMEX with
//      block Gauss-Seidel GMRES (default), coupled-KLU-preconditioned GMRES and KLU direct.
// usage: aeromol_bench_coupled_jacobian [ni=81] [nj=25] [steps=10] [dt=0.1] [direct=1]
#include "analysis/SectionAeroelastic.hpp"
#include "analysis/SteadySolver.hpp"
#include "coupling/CoupledJacobian.hpp"
#include "coupling/MonolithicScheme.hpp"

#include <sunlinsol/sunlinsol_klu.h>

#include <fmt/format.h>
#include <chrono>
#include <cstdlib>

#include "BenchCase.hpp"

using namespace aeromol;
using Clock = std::chrono::steady_clock;

namespace {
double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct KluCost {
  double first = 0, refactor = 0, solve = 0;
  long factor_nonzeros = 0;
};
// Factors I - gamma J with KLU twice (analysis + factorization, then refactorization), solves once.
KluCost kluTimes(const time::CsrPattern& p, const std::vector<double>& J, double gamma) {
  time::Context ctx;
  const auto n = static_cast<sunindextype>(p.rows());
  time::SparseMatrix A(p, ctx);
  for (std::size_t k = 0; k < J.size(); ++k) A.values()[k] = -gamma * J[k];
  for (std::size_t d : p.diagonalPositions()) A.values()[d] += 1.0;
  time::Vector b(n, ctx);
  time::LinearSolver ls(SUNLinSol_KLU(b.get(), A.get(), ctx.get()));
  time::checkLinearSolver(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
  KluCost c;
  auto t0 = Clock::now();
  time::checkLinearSolver(SUNLinSolSetup(ls.get(), A.get()), "SUNLinSolSetup");
  c.first = seconds(t0);
  t0 = Clock::now();
  time::checkLinearSolver(SUNLinSolSetup(ls.get(), A.get()), "SUNLinSolSetup");
  c.refactor = seconds(t0);
  time::Vector x(n, ctx);
  std::fill(b.data(), b.data() + n, 1.0);
  t0 = Clock::now();
  time::checkLinearSolver(SUNLinSolSolve(ls.get(), A.get(), x.get(), b.get(), 0.0), "SUNLinSolSolve");
  c.solve = seconds(t0);
  const auto* numeric = SUNLinSol_KLUGetNumeric(ls.get());
  c.factor_nonzeros = static_cast<long>(numeric->lnz + numeric->unz);
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  const int ni = argc > 1 ? std::atoi(argv[1]) : 81;
  const int nj = argc > 2 ? std::atoi(argv[2]) : 25;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 10;
  const double dt = argc > 4 ? std::atof(argv[4]) : 0.1;
  const bool direct = argc > 5 ? std::atoi(argv[5]) != 0 : true;
  const bench::BenchCase bc(ni, nj);
  const auto& r2 = *bc.r2;
  const auto& r1 = *bc.r1;
  const auto steady = analysis::solveSteady<2>(r2, r1, bc.geom, r2.freeStreamState(), analysis::SteadyOptions{});
  if (!steady.converged) {
    fmt::print(stderr, "steady start did not converge\n");
    return 2;
  }
  fmt::print("steady start: {:.2f} orders\n", steady.drop_orders);
  analysis::SectionAeroelasticOptions base;
  base.qbar = 0.5;
  base.march.dt = dt;
  base.scheme = coupling::CouplingSchemeKind::MonolithicImplicit;

  // 1. The matrices.
  {
    auto march = analysis::makeSectionScheme<2>(r2, r1, bc.block, bc.layout, steady.state, base);
    for (int n = 0; n < 3; ++n) march->step();
    auto& sys = (*coupling::monolithicSystemOf(*march));
    const std::vector<double> y = march->state();
    const double gamma = dt * 0.4358665215;  // ESDIRK3's diagonal coefficient
    fmt::print("{}x{} mesh, N = {} unknowns; gamma = {:.4f}\n", ni, nj, sys.size(), gamma);
    fmt::print("{:<32} {:>9} {:>10} {:>7} {:>7} {:>10} {:>10} {:>9} {:>10}\n", "Jacobian", "nonzeros", "assembly s",
               "real f", "cmplx R", "KLU first", "KLU refact", "solve s", "L+U nnz");
    for (int exact = 1; exact >= 0; --exact) {
      const coupling::CoupledJacobian<2> jac(sys, exact ? r2 : r1);
      std::vector<double> J(jac.pattern().nonzeros());
      const auto t0 = Clock::now();
      jac.assemble(0.0, y.data(), J.data());
      const double assembly = seconds(t0);
      const KluCost k = kluTimes(jac.pattern(), J, gamma);
      fmt::print("{:<32} {:>9} {:>10.3f} {:>7} {:>7} {:>10.3f} {:>10.3f} {:>9.4f} {:>10}\n",
                 exact ? "exact (MUSCL flow block)" : "approximate (first-order flow)", jac.pattern().nonzeros(),
                 assembly, jac.realEvaluations(), jac.complexEvaluations(), k.first, k.refactor, k.solve,
                 k.factor_nonzeros);
    }
  }

  // 2. Per-step cost of the stage solvers.
  struct Variant {
    const char* name;
    coupling::CouplingSchemeKind scheme;
    bool coupled;
    bool direct;
    bool flow_klu;
  };
  const Variant variants[] = {
      {"ESDIRK3, block-GS(ILU0) GMRES", coupling::CouplingSchemeKind::MonolithicImplicit, false, false, false},
      {"ESDIRK3, block-GS(KLU) GMRES", coupling::CouplingSchemeKind::MonolithicImplicit, false, false, true},
      {"ESDIRK3, coupled-KLU GMRES", coupling::CouplingSchemeKind::MonolithicImplicit, true, false, false},
      {"ESDIRK3, KLU direct", coupling::CouplingSchemeKind::MonolithicImplicit, false, true, false},
      {"ARK3 IMEX, block-GS(ILU0) GMRES", coupling::CouplingSchemeKind::MonolithicImex, false, false, false},
      {"ARK3 IMEX, coupled-KLU GMRES", coupling::CouplingSchemeKind::MonolithicImex, true, false, false},
      {"ARK3 IMEX, KLU direct", coupling::CouplingSchemeKind::MonolithicImex, false, true, false},
  };
  fmt::print("\ndt {} c/a_inf, {} steps per variant (fixed steps, Newton tolerance from rtol 1e-6)\n", dt, steps);
  fmt::print("{:<32} {:>9} {:>10} {:>9} {:>10}\n", "stage solver", "s/step", "Newton/st", "GMRES/st", "Jacobians");
  for (const auto& v : variants) {
    if (v.direct && !direct) continue;
    auto o = base;
    o.scheme = v.scheme;
    o.monolithic.coupled_preconditioner = v.coupled;
    if (v.flow_klu) o.partitioned.preconditioner = o.monolithic.preconditioner = coupling::PreconditionerKind::Klu;
    if (v.direct) o.march.integrator.linear_solver = time::LinearSolverKind::KluDirect;
    auto march = analysis::makeSectionScheme<2>(r2, r1, bc.block, bc.layout, steady.state, o);
    const auto t0 = Clock::now();
    try {
      for (int n = 0; n < steps; ++n) march->step();
    } catch (const std::exception& e) {
      fmt::print("{:<32} failed: {}\n", v.name, e.what());
      continue;
    }
    const double wall = seconds(t0);
    const auto st = march->statistics();
    fmt::print("{:<32} {:>9.3f} {:>10.2f} {:>9.1f} {:>10}\n", v.name, wall / steps,
               double(st.nonlinear_iterations) / steps, double(st.linear_iterations) / steps,
               march->jacobianEvaluations());
  }
  return 0;
}
