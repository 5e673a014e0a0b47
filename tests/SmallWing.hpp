#pragma once
// A small C-H wing mesh for unit tests (the AGARD 445.6 planform and section): `section` points
// around each section with `airfoil` on it, `nj` outward, `nk` spanwise planes with the tip at
// plane `tip`, the far field `far_field` root chords away.
#include "analysis/Setup.hpp"
#include "flow/EulerResidual.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/Metrics.hpp"
#include "mesh/WingMeshGenerator.hpp"
#include "motion/MeshMotion.hpp"

#include <random>
#include <vector>

namespace aeromol::testing {

inline mesh::CHMeshSpec smallWingSpec(int section, int airfoil, int nj, int nk, int tip, double far_field,
                                      double root_spacing, double tip_spacing) {
  mesh::CHMeshSpec s;
  s.section.ni = section;
  s.section.nj = nj;
  s.section.airfoil_points = airfoil;
  s.section.smoothing_iterations = 50;
  s.section.far_field = far_field;
  s.nk = nk;
  s.tip_plane = tip;
  s.root_spacing = root_spacing;
  s.tip_spacing = tip_spacing;
  return s;
}

inline const mesh::Airfoil& agardSection() {
  static const mesh::Airfoil a = mesh::Airfoil::byName("naca65a004-agard765", analysis::airfoilDataDirectory());
  return a;
}

inline mesh::StructuredBlock smallWing(const mesh::CHMeshSpec& spec) {
  return mesh::generateCHMesh(agardSection(), mesh::WingPlanform{}, spec);
}

// The small wing at rest at M 0.9 with its second- and first-order residuals (the pair every
// stage preconditioner is built from) and a state near the free stream: each conserved value
// scaled by 1 + u, u uniform in [-0.02, 0.02] from `seed`.
struct StillSmallWing {
  explicit StillSmallWing(const mesh::CHMeshSpec& spec, unsigned seed)
      : block(smallWing(spec)),
        geometry(mesh::computeMetrics(block)),
        layout(flow::detectCMesh(block, "small wing")),
        second_order(geometry, layout, freeStream(), flow::SpatialScheme{}),
        first_order(geometry, layout, freeStream(), firstOrder()),
        still(block, std::vector<mesh::Vec3>(block.nodeCount(), {0.0, 0.0, 0.0}),
              [](double) { return std::make_pair(0.0, 0.0); }),
        state(second_order.freeStreamState()) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.02, 0.02);
    for (double& x : state) x *= 1.0 + u(rng);
  }
  static flow::FreeStream freeStream() {
    flow::FreeStream fs;
    fs.mach = 0.9;
    return fs;
  }
  static flow::SpatialScheme firstOrder() {
    flow::SpatialScheme s;
    s.reconstruction.order = 1;
    return s;
  }
  mesh::StructuredBlock block;
  mesh::BlockMetrics geometry;
  flow::BoundaryLayout layout;
  flow::EulerResidual<3> second_order, first_order;
  motion::ShapeMotion still;
  std::vector<double> state;
};

}  // namespace aeromol::testing
