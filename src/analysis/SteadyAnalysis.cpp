#include "analysis/SteadyAnalysis.hpp"

#include "analysis/Discretization.hpp"
#include "analysis/SteadySolver.hpp"
#include "flow/Surface.hpp"
#include "io/Output.hpp"

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <fstream>

namespace aeromol::analysis {
void writeFlowState(const std::string& path, const std::vector<double>& U, std::size_t cells, int nv) {
  const std::uint64_t header[2] = {cells, static_cast<std::uint64_t>(nv)};
  std::string bytes(reinterpret_cast<const char*>(header), sizeof header);
  bytes.append(reinterpret_cast<const char*>(U.data()), U.size() * sizeof(double));
  io::writeFileAtomically(path, bytes);
}

template <int Dim>
std::vector<io::CellField> flowFields(const std::vector<double>& U, const flow::FreeStream& fs, std::size_t cells) {
  constexpr int Nv = Dim + 2;
  io::CellField rho{"density", 1, {}}, vel{"velocity", 3, {}}, p{"pressure", 1, {}}, mach{"mach", 1, {}},
      cp{"cp", 1, {}};
  for (std::size_t c = 0; c < cells; ++c) {
    double W[Nv];
    flow::consToPrim<Dim>(&U[c * Nv], fs.gamma, W);
    rho.values.push_back(W[0]);
    const double w = Dim == 3 ? W[3] : 0.0;
    vel.values.insert(vel.values.end(), {W[1], W[2], w});
    p.values.push_back(W[Nv - 1]);
    const double speed = Dim == 3 ? std::sqrt(W[1] * W[1] + W[2] * W[2] + w * w) : std::hypot(W[1], W[2]);
    mach.values.push_back(speed / std::sqrt(fs.gamma * W[Nv - 1] / W[0]));
    cp.values.push_back((W[Nv - 1] - fs.pressure()) / fs.dynamicPressure());
  }
  return {rho, vel, p, mach, cp};
}
template std::vector<io::CellField> flowFields<2>(const std::vector<double>&, const flow::FreeStream&, std::size_t);
template std::vector<io::CellField> flowFields<3>(const std::vector<double>&, const flow::FreeStream&, std::size_t);

template <int Dim>
RunOutcome runSteadyAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                             bool verbose, const RunControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  io::ensureDirectory(out_dir);
  const MeshSetup& m = disc.mesh;
  if (verbose) {
    fmt::print("mesh: {} ({} cells)\n{}", m.origin, m.metrics.cellCount(), m.layout.describe());
    fmt::print("{}\n", m.quality.toText());
  }
  const flow::FreeStream& fs = disc.free_stream;
  const auto& residual = disc.residual;

  const int every = static_cast<int>(c.integer("output.residual_every"));
  io::CsvWriter history(out_dir + "/residual.csv", {"iteration", "residual_l2", "drop_orders", "cfl",
                                                    "linear_iterations", "relaxation", "wall_seconds"});
  auto progress = [&](const SteadyIteration& r) {
    history.row({double(r.iteration), r.residual, r.drop_orders, r.cfl, double(r.linear_iterations), r.relaxation,
                 r.wall_seconds});
    if (verbose && r.iteration % every == 0)
      fmt::print("iter {:4d}  residual {:.4e}  drop {:6.2f}  cfl {:9.3e}  gmres {:3d}  t {:7.2f} s\n", r.iteration,
                 r.residual, r.drop_orders, r.cfl, r.linear_iterations, r.wall_seconds);
  };
  SteadyOptions options = steadyOptionsFromCase(c);
  options.stop = control.stop;
  const SteadyResult result =
      solveSteady<Dim>(residual, disc.first_order, m.metrics, residual.freeStreamState(), options, progress);
  history.close();
  for (const auto& r : result.restarts) fmt::print(stderr, "aeromol: {}\n", r);

  const auto surface = flow::surfacePressure<Dim>(residual, m.metrics, result.state.data());
  const auto forces = flow::integrateForces(surface, fs, 0.25, 0.0, forceReferenceArea(m));
  {
    io::CsvWriter csv(out_dir + "/surface.csv", {"x", "y", "cp", "cp_extrapolated"});
    for (const auto& sp : surface) csv.row({sp.x[0], sp.x[1], sp.cp, sp.cp_extrapolated});
    csv.close();
  }
  writeFlowState(out_dir + "/state.bin", result.state, residual.cellCount(), Dim + 2);
  if (c.flag("output.vtk"))
    io::writeVtkStructuredGrid(out_dir + "/flow.vts", m.block, flowFields<Dim>(result.state, fs, residual.cellCount()));

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json s;
  s["analysis"] = "steady";
  s["cl"] = forces.cl;
  s["cd"] = forces.cd;
  s["cm"] = forces.cm;
  s["iterations"] = result.history.empty() ? 0 : result.history.back().iteration;
  s["residual_drop_orders"] = result.drop_orders;
  s["converged"] = result.converged;
  s["failure"] = result.failure;
  s["restarts"] = result.restarts;
  s["wall_seconds"] = wall;
  s["solver_seconds"] = result.wall_seconds;
  const auto& st = result.stats;
  s["statistics"] = {{"residual_evaluations", st.residual_evaluations},
                     {"jacobian_vector_products", st.jacobian_vector_products},
                     {"jacobian_assemblies", st.jacobian_assemblies},
                     {"factorizations", st.factorizations},
                     {"linear_iterations", st.linear_iterations},
                     {"preconditioner_solves", st.preconditioner_solves},
                     {"lu_nonzeros", st.lu_nonzeros},
                     {"seconds_assembly", st.seconds_assembly},
                     {"seconds_factorization", st.seconds_factor},
                     {"seconds_linear_solves", st.seconds_linear},
                     {"seconds_jacobian_vector", st.seconds_jv},
                     {"seconds_preconditioner_solves", st.seconds_psolve}};
  s["mesh"] = m.toJson();
  s["case"] = c.toJson();
  io::writeJson(out_dir + "/summary.json", s);

  RunOutcome o;
  if (result.converged) {
    o.message =
        fmt::format("converged: {:.2f} orders in {} iterations, {:.2f} s; cl {:.6f} cd {:.6f} cm {:.6f}; results in {}",
                    result.drop_orders, s["iterations"].get<int>(), wall, forces.cl, forces.cd, forces.cm, out_dir);
  } else {
    o.exit_code = result.stopped ? 130 : 2;
    o.message = fmt::format("{}: {}; last good state written to {}/state.bin{}", c.source(), result.failure, out_dir,
                            c.flag("output.vtk") ? fmt::format(" and {}/flow.vts", out_dir) : std::string());
  }
  return o;
}

template RunOutcome runSteadyAnalysis<2>(const io::Case&, const FlowDiscretization<2>&, const std::string&, bool,
                                         const RunControl&);
template RunOutcome runSteadyAnalysis<3>(const io::Case&, const FlowDiscretization<3>&, const std::string&, bool,
                                         const RunControl&);

}  // namespace aeromol::analysis
