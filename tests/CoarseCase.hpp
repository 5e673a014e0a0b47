#pragma once
// Shared test fixture: NACA 0012 on a coarse 41 x 13 C-mesh at M 0.5 with its converged steady
// solution (fast enough for unsteady tests).
#include "analysis/Setup.hpp"
#include "analysis/SteadySolver.hpp"
#include "mesh/CMeshGenerator.hpp"

#include <boost/test/unit_test.hpp>

#include <memory>

namespace aeromol::testing {

// NACA 0012 on a coarse 41 x 13 C-mesh at M 0.5, with its converged steady solution.
struct CoarseCase {
  mesh::StructuredBlock block;
  mesh::BlockMetrics geom;
  flow::BoundaryLayout layout;
  flow::FreeStream fs;
  std::unique_ptr<flow::EulerResidual<2>> r2_, r1_;
  analysis::SteadyResult steady;

  CoarseCase() {
    mesh::CMeshSpec s;
    s.ni = 41;
    s.nj = 13;
    s.airfoil_points = 27;
    s.wall_spacing = 0.01;
    block = mesh::generateCMesh(mesh::Airfoil::byName("naca0012", analysis::airfoilDataDirectory()), s);
    geom = mesh::computeMetrics(block);
    layout = flow::detectCMesh(block, "coarse case");
    fs.mach = 0.5;
    flow::SpatialScheme scheme, first;
    first.reconstruction.order = 1;
    r2_ = std::make_unique<flow::EulerResidual<2>>(geom, layout, fs, scheme);
    r1_ = std::make_unique<flow::EulerResidual<2>>(geom, layout, fs, first);
    steady = analysis::solveSteady<2>(*r2_, *r1_, geom, r2_->freeStreamState(), analysis::SteadyOptions{});
    BOOST_REQUIRE(steady.converged);
  }
};

}  // namespace aeromol::testing
