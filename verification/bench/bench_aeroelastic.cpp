// Benchmark (not a test): cost per time step of every aeroelastic coupling scheme on the 159 x 49
// NACA 0012 C-mesh, Isogai Case A at Qbar 0.5 (M 0.8), from the converged steady solution, the
// paper's initial velocities. Prints wall seconds per step and Newton and GMRES iterations per step.
// usage: aeromol_bench_aeroelastic [steps=20] [dt=0.1] [linear_tolerance_factor=0 (per integrator)]
#include "analysis/SectionAeroelastic.hpp"
#include "analysis/SteadySolver.hpp"
#include "mesh/CMeshGenerator.hpp"

#include <fmt/format.h>
#include <chrono>
#include <cstdlib>

#include "BenchCase.hpp"

using namespace aeromol;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 20;
  const double dt = argc > 2 ? std::atof(argv[2]) : 0.1;
  const double eplifac = argc > 3 ? std::atof(argv[3]) : 0.0;
  const bench::BenchCase bc;
  const auto& block = bc.block;
  const auto& geom = bc.geom;
  const auto& layout = bc.layout;
  const auto& r2 = *bc.r2;
  const auto& r1 = *bc.r1;
  const auto steady = analysis::solveSteady<2>(r2, r1, geom, r2.freeStreamState(), analysis::SteadyOptions{});
  if (!steady.converged) {
    fmt::print(stderr, "steady start did not converge\n");
    return 2;
  }
  struct Variant {
    const char* name;
    coupling::CouplingSchemeKind scheme;
    time::IntegratorKind kind;
    bool hermite;
  };
  const Variant variants[] = {
      {"staggered", coupling::CouplingSchemeKind::Staggered, time::IntegratorKind::ArkodeDirk, false},
      {"stm", coupling::CouplingSchemeKind::Stm, time::IntegratorKind::ArkodeDirk, false},
      {"stm-hermite", coupling::CouplingSchemeKind::Stm, time::IntegratorKind::ArkodeDirk, true},
      {"subiterated-iqn-ils", coupling::CouplingSchemeKind::Subiterated, time::IntegratorKind::ArkodeDirk, false},
      {"monolithic-imex", coupling::CouplingSchemeKind::MonolithicImex, time::IntegratorKind::ArkodeImex, false},
      {"monolithic-implicit", coupling::CouplingSchemeKind::MonolithicImplicit, time::IntegratorKind::ArkodeDirk,
       false},
      {"monolithic-bdf", coupling::CouplingSchemeKind::MonolithicImplicit, time::IntegratorKind::CvodeBdf, false},
  };
  fmt::print(
      "159x49, Isogai A, Qbar 0.5, dt {} c/a_inf, {} steps per scheme (ESDIRK3 / ARK3 / BDF rtol 1e-6), "
      "linear tolerance factor {}\n",
      dt, steps, eplifac);
  fmt::print("{:<22} {:>10} {:>10} {:>10} {:>11}\n", "scheme", "s/step", "Newton/st", "GMRES/st", "flow steps");
  for (const auto& v : variants) {
    analysis::SectionAeroelasticOptions o;
    o.qbar = 0.5;
    o.march.dt = dt;
    o.scheme = v.scheme;
    o.march.integrator.kind = v.kind;
    o.march.integrator.fixed_step = v.kind != time::IntegratorKind::CvodeBdf;
    o.march.integrator.max_order = 2;
    o.march.integrator.linear_tolerance_factor = eplifac;
    o.partitioned.hermite_mesh_motion = v.hermite;
    const auto march = analysis::makeSectionScheme<2>(r2, r1, block, layout, steady.state, o);
    const auto t0 = Clock::now();
    for (int n = 0; n < steps; ++n) march->step();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto st = march->statistics();
    fmt::print("{:<22} {:>10.3f} {:>10.2f} {:>10.1f} {:>11}\n", v.name, wall / steps,
               double(st.nonlinear_iterations) / steps, double(st.linear_iterations) / steps, march->flowSteps());
  }
  return 0;
}
