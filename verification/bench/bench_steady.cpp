// Benchmark of the steady NACA 0012 building blocks (not a test): residual evaluation per cell,
// Jacobian assembly, KLU factorization and solve, and the whole steady solve.
// usage: aeromol_bench [ni nj] [--skip-full-klu]   (default 159 49; prints a table and JSON)
#include "analysis/SteadySolver.hpp"
#include "flow/Jacobian.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "time/Sundials.hpp"

#include <sunlinsol/sunlinsol_klu.h>

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>

#ifndef AEROMOL_DEFAULT_DATA_DIR
#define AEROMOL_DEFAULT_DATA_DIR "models/airfoils"
#endif

using namespace aeromol;
using Clock = std::chrono::steady_clock;

// Best wall time of `repeat` calls of f (seconds).
static double best(int repeat, const std::function<void()>& f) {
  double b = 1e300;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    f();
    b = std::min(b, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return b;
}

int main(int argc, char** argv) {
  int ni = 159, nj = 49;
  bool full_klu = true;
  int pos = 0;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--skip-full-klu"))
      full_klu = false;
    else if (pos == 0) {
      ni = std::atoi(argv[a]);
      ++pos;
    } else
      nj = std::atoi(argv[a]);
  }
  const char* env = std::getenv("AEROMOL_DATA_DIR");
  const auto airfoil = mesh::Airfoil::byName("naca0012", env ? env : AEROMOL_DEFAULT_DATA_DIR);
  mesh::CMeshSpec spec;
  spec.ni = ni;
  spec.nj = nj;
  spec.airfoil_points = 2 * static_cast<int>(0.35 * ni) + 1;
  const auto block = mesh::generateCMesh(airfoil, spec);
  const auto geom = mesh::computeMetrics(block);
  const auto layout = flow::detectCMesh(block, "bench");
  flow::FreeStream fs;
  fs.mach = 0.8;
  flow::SpatialScheme vl, roe, first;
  roe.flux = flow::FluxScheme::Roe;
  first.reconstruction.order = 1;
  flow::EulerResidual<2> r_vl(geom, layout, fs, vl), r_roe(geom, layout, fs, roe), r_1(geom, layout, fs, first);
  const std::size_t cells = r_vl.cellCount(), N = r_vl.size();

  // A non-trivial state: free stream with smooth random perturbations.
  std::vector<double> U = r_vl.freeStreamState(), R(N);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-0.01, 0.01);
  for (double& u : U) u *= 1.0 + d(rng);

  nlohmann::json j;
  j["mesh"] = {{"ni", ni}, {"nj", nj}, {"cells", cells}};
  const int rep = 50;
  const double t_vl = best(rep, [&] { r_vl.evaluate(geom, U.data(), R.data()); });
  const double t_roe = best(rep, [&] { r_roe.evaluate(geom, U.data(), R.data()); });
  const double t_1 = best(rep, [&] { r_1.evaluate(geom, U.data(), R.data()); });
  std::vector<flow::Complex> Uc(U.begin(), U.end()), Rc(N);
  flow::ResidualWorkspace<flow::Complex> wsc;
  const double t_c = best(10, [&] { r_vl.evaluate(geom, Uc.data(), Rc.data(), wsc); });
  fmt::print("mesh {}x{} ({} cells)\n", ni, nj, cells);
  fmt::print("residual, MUSCL k=1/3 van Albada + van Leer : {:8.3f} ms  {:.3f} us/cell\n", t_vl * 1e3,
             t_vl * 1e6 / cells);
  fmt::print("residual, MUSCL k=1/3 van Albada + Roe      : {:8.3f} ms  {:.3f} us/cell\n", t_roe * 1e3,
             t_roe * 1e6 / cells);
  fmt::print("residual, first order van Leer              : {:8.3f} ms  {:.3f} us/cell\n", t_1 * 1e3,
             t_1 * 1e6 / cells);
  fmt::print("residual, complex (Jacobian-vector product) : {:8.3f} ms  {:.3f} us/cell\n", t_c * 1e3,
             t_c * 1e6 / cells);
  j["residual_us_per_cell"] = {{"muscl_van_leer", t_vl * 1e6 / cells},
                               {"muscl_roe", t_roe * 1e6 / cells},
                               {"first_order_van_leer", t_1 * 1e6 / cells},
                               {"complex_muscl_van_leer", t_c * 1e6 / cells}};

  time::Context ctx;
  std::vector<double> diag(cells, 0.0);
  std::vector<double> lambda;
  r_vl.spectralRadius(geom, U.data(), lambda);
  for (std::size_t c = 0; c < cells; ++c) diag[c] = lambda[c] / 1e3;  // CFL 1000
  auto klu_bench = [&](const flow::EulerResidual<2>& res, const char* name) {
    flow::JacobianAssembler<2> J(res);
    auto A = J.createMatrix(ctx);
    const double t_asm = best(3, [&] { J.assemble(geom, U.data(), diag.data(), *A); });
    time::Vector x(static_cast<sunindextype>(N), ctx), b(static_cast<sunindextype>(N), ctx);
    N_VConst(1.0, b.get());
    time::LinearSolver ls(SUNLinSol_KLU(x.get(), A->get(), ctx.get()));
    time::checkLinearSolver(SUNLinSol_KLUSetOrdering(ls.get(), 0), "SUNLinSol_KLUSetOrdering");
    time::checkLinearSolver(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
    auto t0 = Clock::now();
    time::checkLinearSolver(SUNLinSolSetup(ls.get(), A->get()), "SUNLinSolSetup");
    const double t_first = std::chrono::duration<double>(Clock::now() - t0).count();
    const double t_refac =
        best(3, [&] { time::checkLinearSolver(SUNLinSolSetup(ls.get(), A->get()), "SUNLinSolSetup"); });
    const double t_solve = best(10, [&] { SUNLinSolSolve(ls.get(), A->get(), x.get(), b.get(), 0.0); });
    const auto* num = SUNLinSol_KLUGetNumeric(ls.get());
    const long lu = num ? num->lnz + num->unz : 0;
    fmt::print(
        "{:<12} colours {:3d}  nnz {:9d}  assembly {:7.3f} s  KLU analyse+factor {:7.3f} s  refactor {:7.3f} s  "
        "solve {:7.4f} s  nnz(L+U) {}\n",
        name, J.colorCount(), J.nonzeros(), t_asm, t_first, t_refac, t_solve, lu);
    j["jacobian"][name] = {
        {"colours", J.colorCount()}, {"nonzeros", J.nonzeros()}, {"assembly_s", t_asm}, {"klu_first_factor_s", t_first},
        {"klu_refactor_s", t_refac}, {"klu_solve_s", t_solve},   {"lu_nonzeros", lu}};
  };
  klu_bench(r_1, "first-order");
  if (full_klu) klu_bench(r_vl, "MUSCL");

  analysis::SteadyOptions opt;
  const auto res = analysis::solveSteady<2>(r_vl, r_1, geom, r_vl.freeStreamState(), opt);
  const auto& st = res.stats;
  fmt::print(
      "steady NACA 0012 M 0.8 (newton-krylov): {} iterations, {:.2f} orders, {:.2f} s "
      "(assembly {:.2f}, factor {:.2f} x{}, GMRES {} its: Jv {:.2f}, preconditioner {:.2f})\n",
      res.history.back().iteration, res.drop_orders, res.wall_seconds, st.seconds_assembly, st.seconds_factor,
      st.factorizations, st.linear_iterations, st.seconds_jv, st.seconds_psolve);
  j["steady"] = {{"iterations", res.history.back().iteration},
                 {"drop_orders", res.drop_orders},
                 {"wall_seconds", res.wall_seconds},
                 {"factorizations", st.factorizations},
                 {"linear_iterations", st.linear_iterations},
                 {"seconds_factor", st.seconds_factor},
                 {"seconds_preconditioner", st.seconds_psolve},
                 {"seconds_jv", st.seconds_jv}};
  fmt::print("{}\n", j.dump());
  return res.converged ? 0 : 2;
}
