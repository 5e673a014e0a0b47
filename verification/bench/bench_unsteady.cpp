// Benchmark (not a test) of the unsteady building blocks on the 159 x 49 NACA 0012 C-mesh:
//  - one spring-mesh update (predictor + 4 Jacobi sweeps, eqs. 3-4) against one residual evaluation;
//  - cost per time step of each integrator for a rigid plunge h = 0.01 sin(omega t), k = 0.5,
//    64 steps per cycle, started from the converged steady solution at M 0.8.
// usage: aeromol_bench_unsteady [steps=8] [rtol=1e-6]  (atol = 1e-3 rtol)
#include "analysis/SteadySolver.hpp"
#include "coupling/AleFlowSystem.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "motion/SpringMesh.hpp"
#include "time/Integrator.hpp"

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <cstdlib>

#include "BenchCase.hpp"

using namespace aeromol;
using Clock = std::chrono::steady_clock;
static double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 8;
  const double rtol = argc > 2 ? std::atof(argv[2]) : 1e-6;
  const bench::BenchCase bc;
  const auto& block = bc.block;
  const auto& geom = bc.geom;
  const auto& spec = bc.spec;
  const auto& r2 = *bc.r2;
  const auto& r1 = *bc.r1;
  const auto& fs = bc.fs;

  // Mesh update vs residual.
  motion::SpringOptions so;
  const auto springs = motion::SpringMesh::forCMesh(block, mesh::trailingEdgeIndex(spec), so);
  motion::Displacements d0(block.nodeCount(), {0, 0, 0}), d1 = d0, wall = d0;
  for (std::size_t c = 0; c < wall.size(); ++c)
    if (springs.roles()[c] == motion::NodeRole::Prescribed) wall[c] = {0.0, 0.01, 0.0};
  auto t0 = Clock::now();
  const int reps = 20;
  for (int r = 0; r < reps; ++r) d1 = springs.advance(d0, d0, wall);
  const double t_mesh = since(t0) / reps;
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) (void)mesh::computeMetrics(springs.displaced(d1));
  const double t_metrics = since(t0) / reps;
  auto U = r2.freeStreamState();
  std::vector<double> R(U.size());
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) r2.evaluate(geom, U.data(), R.data());
  const double t_res = since(t0) / reps;
  fmt::print(
      "spring mesh update (predictor + {} Jacobi sweeps): {:.3f} ms = {:.2f} residual evaluations "
      "({:.3f} ms); metrics of the new mesh {:.3f} ms\n",
      so.jacobi_sweeps, t_mesh * 1e3, t_mesh / t_res, t_res * 1e3, t_metrics * 1e3);

  // Steady start.
  const auto steady = analysis::solveSteady<2>(r2, r1, geom, r2.freeStreamState(), analysis::SteadyOptions{});
  fmt::print("steady start: {:.2f} orders in {:.2f} s\n", steady.drop_orders, steady.wall_seconds);
  const double k = 0.5, omega = 2.0 * k * fs.mach, period = 2.0 * M_PI / omega, dt = period / 64.0;
  std::vector<mesh::Vec3> shape(block.nodeCount(), {0.0, 1.0, 0.0});  // rigid plunge
  motion::ShapeMotion plunge(block, shape, [omega](double t) {
    return std::pair{0.01 * std::sin(omega * t), 0.01 * omega * std::cos(omega * t)};
  });
  struct Run {
    const char* name;
    time::IntegratorOptions opt;
  };
  std::vector<Run> runs;
  {
    time::IntegratorOptions o;
    o.kind = time::IntegratorKind::ArkodeDirk;
    o.dt = dt;
    o.rtol = rtol;
    o.atol = 1e-3 * rtol;
    runs.push_back({"ESDIRK3 (ARKODE_ESDIRK324L2SA_4_2_3)", o});
    o.table = "ARKODE_SDIRK_2_1_2";
    runs.push_back({"SDIRK2 (ARKODE_SDIRK_2_1_2)", o});
    time::IntegratorOptions b;
    b.kind = time::IntegratorKind::CvodeBdf;
    b.rtol = rtol;
    b.atol = 1e-3 * rtol;
    b.dt = dt;
    b.max_step = dt;
    runs.push_back({"CVODE BDF (max step dt)", b});
  }
  for (auto& run : runs)
    for (auto pk : {coupling::PreconditionerKind::BlockIlu0Muscl, coupling::PreconditionerKind::BlockIlu0,
                    coupling::PreconditionerKind::Klu}) {
      coupling::AleFlowSystem<2> sys(r2, r1, plunge, pk);
      auto y = sys.initialState(0.0, steady.state);
      auto integ = time::makeIntegrator(sys, 0.0, y.data(), run.opt);
      t0 = Clock::now();
      try {
        integ->advance(steps * dt, y.data());
      } catch (const std::exception& e) {
        fmt::print("{:<38} {:<10} failed: {}\n", run.name, coupling::toString(pk), e.what());
        continue;
      }
      const double wall_time = since(t0);
      const auto st = integ->statistics();
      fmt::print(
          "{:<38} {:<10} dt = T/64 = {:.4f}: {:.2f} s per step ({} steps: {} Newton, {} GMRES, {} preconditioner "
          "setups, "
          "{} Jv) -> {:.0f} s per cycle\n",
          run.name, coupling::toString(pk), dt, wall_time / std::max<long>(st.steps, 1), st.steps,
          st.nonlinear_iterations, st.linear_iterations, st.preconditioner_setups, st.jacobian_times,
          wall_time / (steps * dt) * period);
    }
  return 0;
}
