#pragma once
// The benchmarks' case: NACA 0012 on a C-mesh (default 159 x 49) at M 0.8, alpha 0, with the
// default (MUSCL) scheme and its first-order counterpart (preconditioners).
#include "flow/EulerResidual.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/CMeshGenerator.hpp"

#include <cstdlib>
#include <memory>

#ifndef AEROMOL_DEFAULT_DATA_DIR
#define AEROMOL_DEFAULT_DATA_DIR "models/airfoils"
#endif

namespace aeromol::bench {

struct BenchCase {
  mesh::CMeshSpec spec;
  mesh::StructuredBlock block;
  mesh::BlockMetrics geom;
  flow::BoundaryLayout layout;
  flow::FreeStream fs;
  std::unique_ptr<flow::EulerResidual<2>> r2, r1;

  explicit BenchCase(int ni = 159, int nj = 49) {
    spec.ni = ni;
    spec.nj = nj;
    spec.airfoil_points = 2 * static_cast<int>(0.35 * ni) + 1;  // as the case files' default
    const char* env = std::getenv("AEROMOL_DATA_DIR");
    block = mesh::generateCMesh(mesh::Airfoil::byName("naca0012", env ? env : AEROMOL_DEFAULT_DATA_DIR), spec);
    geom = mesh::computeMetrics(block);
    layout = flow::detectCMesh(block, "bench");
    fs.mach = 0.8;
    flow::SpatialScheme scheme, first;
    first.reconstruction.order = 1;
    r2 = std::make_unique<flow::EulerResidual<2>>(geom, layout, fs, scheme);
    r1 = std::make_unique<flow::EulerResidual<2>>(geom, layout, fs, first);
  }
};

}  // namespace aeromol::bench
