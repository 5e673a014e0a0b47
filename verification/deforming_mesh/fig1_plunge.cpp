// Verification (paper Fig. 1): the coarse 43 x 11 C-mesh about the NACA 0012 plunged +/-1 chord
// sinusoidally for one cycle with the spring-analogy deforming mesh (predictor eqs. 3 + Jacobi
// sweeps eqs. 4). Writes the meshes at rest, at maximum and at minimum plunge, the history of the
// smallest cell area relative to its initial value, and the difference from the exact spring
// equilibrium (what the Jacobi shortcut costs).
// usage: aeromol_fig1_plunge OUT_DIR [steps_per_cycle=100] [p=2] [sweeps=4]
#include "mesh/CMeshGenerator.hpp"
#include "mesh/Metrics.hpp"
#include "motion/SpringMesh.hpp"

#include <fmt/format.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#ifndef AEROMOL_DEFAULT_DATA_DIR
#define AEROMOL_DEFAULT_DATA_DIR "models/airfoils"
#endif

using namespace aeromol;

static void writeMesh(const std::string& path, const mesh::StructuredBlock& b) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  fmt::print(f, "i,j,x,y\n");
  for (int j = 0; j < b.nj(); ++j)
    for (int i = 0; i < b.ni(); ++i) fmt::print(f, "{},{},{:.10g},{:.10g}\n", i, j, b.at(i, j)[0], b.at(i, j)[1]);
  std::fclose(f);
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [steps_per_cycle] [p] [sweeps]\n", argv[0]);
    return 1;
  }
  const std::string out = argv[1];
  const int steps = argc > 2 ? std::atoi(argv[2]) : 100;
  motion::SpringOptions opt;
  opt.stiffness_power = argc > 3 ? std::atof(argv[3]) : 2.0;
  opt.jacobi_sweeps = argc > 4 ? std::atoi(argv[4]) : 4;
  std::filesystem::create_directories(out);
  const char* env = std::getenv("AEROMOL_DATA_DIR");
  mesh::CMeshSpec spec;
  spec.ni = 43;
  spec.nj = 11;
  spec.airfoil_points = 31;
  const auto ref = mesh::generateCMesh(mesh::Airfoil::byName("naca0012", env ? env : AEROMOL_DEFAULT_DATA_DIR), spec);
  const int te = mesh::trailingEdgeIndex(spec);
  const auto sm = motion::SpringMesh::forCMesh(ref, te, opt);
  const auto v0 = mesh::computeMetrics(ref).volume;

  const double amplitude = 1.0;  // chords
  motion::Displacements d_nm1(ref.nodeCount(), {0, 0, 0}), d_n = d_nm1, wall = d_nm1;
  writeMesh(out + "/mesh_rest.csv", ref);
  std::FILE* h = std::fopen((out + "/history.csv").c_str(), "w");
  fmt::print(h, "step,t_over_T,plunge,min_area_ratio,max_jacobi_minus_exact\n");
  double worst_ratio = 1.0, worst_exact = 0.0;
  for (int n = 1; n <= steps; ++n) {
    const double t = double(n) / steps;
    const double y = amplitude * std::sin(2.0 * M_PI * t);
    for (std::size_t c = 0; c < wall.size(); ++c)
      wall[c] = sm.roles()[c] == motion::NodeRole::Prescribed ? mesh::Vec3{0.0, y, 0.0} : mesh::Vec3{0, 0, 0};
    const auto d = sm.advance(d_n, d_nm1, wall);
    const auto block = sm.displaced(d);
    const auto m = mesh::computeMetrics(block);
    try {
      mesh::requirePositiveVolumes(m, fmt::format("plunge amplitude {} c, t/T = {:.3f}", amplitude, t));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      writeMesh(out + "/mesh_last_good.csv", sm.displaced(d_n));
      return 2;
    }
    double ratio = 1e300;
    for (std::size_t c = 0; c < v0.size(); ++c) ratio = std::min(ratio, m.volume[c] / v0[c]);
    // Exact equilibrium for the same wall position, stiffness from the previous level (as advance).
    const auto exact = sm.solveEquilibrium(d, d_n);
    double diff = 0.0;
    for (std::size_t c = 0; c < d.size(); ++c)
      diff = std::max(diff, std::hypot(d[c][0] - exact[c][0], d[c][1] - exact[c][1]));
    fmt::print(h, "{},{:.6f},{:.6f},{:.6f},{:.6e}\n", n, t, y, ratio, diff);
    worst_ratio = std::min(worst_ratio, ratio);
    worst_exact = std::max(worst_exact, diff);
    if (4 * n == steps) writeMesh(out + "/mesh_up.csv", block);
    if (4 * n == 3 * steps) writeMesh(out + "/mesh_down.csv", block);
    d_nm1 = d_n;
    d_n = d;
  }
  std::fclose(h);
  fmt::print(
      "43x11 C-mesh plunged +/-{} chord, {} steps per cycle, p = {}, {} Jacobi sweeps: smallest cell area "
      "{:.3f} of its initial value; largest node distance from the exact spring equilibrium {:.3e} chords\n",
      amplitude, steps, opt.stiffness_power, opt.jacobi_sweeps, worst_ratio, worst_exact);
  return worst_ratio > 0.0 ? 0 : 1;
}
