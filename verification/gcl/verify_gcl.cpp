// Discrete geometric conservation law on the real 159 x 49 NACA 0012 C-mesh, for every time
// integrator offered: the wall is turned into far field (a uniform stream is then an exact
// solution), every interior node moves on its own sinusoid (amplitude 15 % of its shortest edge,
// random phase, period 1), and max |U - U_inf| is recorded after each of 100 steps to t = 1.
// usage: aeromol_verify_gcl OUT.csv [ni nj [jv]]   (prints one summary line per integrator)
//   jv: "finite-difference" (default, as the case files) or "complex-step" Jacobian-vector products
#include "analysis/Setup.hpp"
#include "coupling/AleFlowSystem.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "time/Integrator.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>

using namespace aeromol;

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: aeromol_verify_gcl OUT.csv [ni nj]\n");
    return 1;
  }
  mesh::CMeshSpec spec;
  spec.ni = argc > 3 ? std::atoi(argv[2]) : 159;
  spec.nj = argc > 3 ? std::atoi(argv[3]) : 49;
  if (const char* ap = std::getenv("AEROMOL_GCL_AIRFOIL_POINTS")) spec.airfoil_points = std::atoi(ap);
  if (const char* ws = std::getenv("AEROMOL_GCL_WALL_SPACING")) spec.wall_spacing = std::atof(ws);
  const auto block = mesh::generateCMesh(mesh::Airfoil::byName("naca0012", analysis::airfoilDataDirectory()), spec);
  const auto metrics = mesh::computeMetrics(block);
  auto layout = flow::detectCMesh(block, "gcl verification");
  for (auto& seg : layout.segments)
    if (seg.kind == flow::BoundaryKind::Wall) seg.kind = flow::BoundaryKind::FarField;
  const auto motion = motion::randomInteriorMotion(block, 0.15, 11, 2.0 * M_PI);
  flow::FreeStream fs;
  fs.mach = 0.8;
  fs.alpha_deg = 3.0;
  flow::SpatialScheme scheme, first;
  first.reconstruction.order = 1;
  const flow::EulerResidual<2> r2(metrics, layout, fs, scheme), r1(metrics, layout, fs, first);

  struct Run {
    std::string name;
    time::IntegratorOptions o;
    coupling::PreconditionerKind pk = coupling::PreconditionerKind::BlockIlu0;
  };
  const bool exact_jv = argc > 4 && std::string(argv[4]) == "complex-step";
  // Nonlinear tolerance of the implicit methods (default 1e-6 as the case files).
  const double rtol = std::getenv("AEROMOL_GCL_RTOL") ? std::atof(std::getenv("AEROMOL_GCL_RTOL")) : 1e-6;
  std::vector<Run> runs;
  auto dirk = [](const char* table, double rtol) {
    time::IntegratorOptions o;
    o.kind = time::IntegratorKind::ArkodeDirk;
    o.table = table;
    o.dt = 0.01;
    o.rtol = rtol;
    o.atol = 1e-3 * rtol;
    // Tight stage solves must include the GMRES solves: with aeromol's ARKODE default (GMRES to
    // 0.5 of the Newton tolerance) ESDIRK3 at rtol 1e-12 ends at 1.35e-12, with SUNDIALS' 0.05 at
    // 2.5e-13 (docs/unsteady.md). The default-tolerance runs keep the default, as real runs do.
    if (rtol < 1e-9) o.linear_tolerance_factor = 0.05;
    return o;
  };
  runs.push_back({"ESDIRK3 fixed, ILU(0)", dirk("", rtol)});
  runs.push_back({"ESDIRK3 fixed, KLU", dirk("", rtol), coupling::PreconditionerKind::Klu});
  runs.push_back({"SDIRK2 fixed", dirk("ARKODE_SDIRK_2_1_2", rtol)});
  runs.push_back({"TRBDF2 fixed (partitioned default)", dirk("ARKODE_TRBDF2_3_3_2", rtol)});
  {
    auto o = dirk("", rtol);
    o.fixed_step = false;
    o.dt = 0.001;
    o.max_step = 0.01;
    runs.push_back({"ESDIRK3 adaptive", o});
  }
  {
    time::IntegratorOptions o;
    o.kind = time::IntegratorKind::ArkodeErk;
    o.dt = 0.01 / 128.0;
    runs.push_back({"ERK (Bogacki-Shampine) fixed", o});
  }
  for (int order : {2, 5}) {
    time::IntegratorOptions o;
    o.kind = time::IntegratorKind::CvodeBdf;
    o.rtol = rtol;
    o.atol = 1e-3 * rtol;
    o.dt = 0.001;
    o.max_step = 0.01;
    o.max_order = order;
    runs.push_back({fmt::format("CVODE BDF order <= {}", order), o});
  }
  std::ofstream csv(argv[1]);
  csv << "integrator,step,t,max_deviation\n";
  const char* only = std::getenv("AEROMOL_GCL_ONLY");  // run only integrators whose name contains this
  for (const auto& run : runs) {
    if (only && run.name.find(only) == std::string::npos) continue;
    coupling::AleFlowSystem<2> sys(r2, r1, motion, run.pk);
    sys.setExactJacobianProducts(exact_jv);
    const auto Uinf = r2.freeStreamState();
    auto y = sys.initialState(0.0, Uinf);
    auto integ = time::makeIntegrator(sys, 0.0, y.data(), run.o);
    const auto t0 = std::chrono::steady_clock::now();
    double worst = 0.0;
    for (int n = 1; n <= 100; ++n) {
      const double t = 0.01 * n;
      integ->advance(t, y.data());
      const auto U = sys.conserved(y.data());
      double e = 0.0;
      for (std::size_t i = 0; i < U.size(); ++i) e = std::max(e, std::fabs(U[i] - Uinf[i]));
      worst = std::max(worst, e);
      csv << '"' << run.name << "\"," << n << ',' << t << ',' << fmt::format("{:.6e}", e) << '\n';
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("{:<32} max |U - U_inf| over 100 steps = {:.2e} ({}; {} steps, {:.1f} s)\n", run.name, worst,
               worst <= 1e-12 ? "GCL holds to round-off" : "ABOVE 1e-12", integ->statistics().steps, wall);
    std::fflush(stdout);
  }
  return 0;
}
