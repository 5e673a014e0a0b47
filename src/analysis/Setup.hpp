#pragma once
// Translation of a case (io::Case) into the solver's objects: the mesh (built-in C-mesh
// generator or a Plot3D file), its boundary layout, the free stream and the spatial scheme.
#include "analysis/SteadySolver.hpp"
#include "coupling/AleFlowSystem.hpp"
#include "flow/EulerResidual.hpp"
#include "io/Case.hpp"
#include "time/Integrator.hpp"
#include "mesh/MeshQuality.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace aeromol::analysis {

struct MeshSetup {
  mesh::StructuredBlock block;
  mesh::BlockMetrics metrics;
  flow::BoundaryLayout layout;
  mesh::MeshQualityReport quality;
  std::string origin;  // "generated naca0012 159x49" or the Plot3D path
  nlohmann::json toJson() const;
};

// Directory of the airfoil ordinate tables: $AEROMOL_DATA_DIR, else the source tree's models/airfoils.
std::string airfoilDataDirectory();

// Every n-th node in each direction (throws naming `what` unless (points-1) is divisible by n).
mesh::StructuredBlock coarsen(const mesh::StructuredBlock& b, int n, const std::string& what);

// Builds and checks the mesh (non-positive volumes are refused naming the cell).
MeshSetup buildMesh(const io::Case& c);

flow::FreeStream freeStreamFromCase(const io::Case& c);
flow::SpatialScheme schemeFromCase(const io::Case& c);
SteadyOptions steadyOptionsFromCase(const io::Case& c);
// [time]: the SUNDIALS integrator, the stage solves' preconditioner and Jacobian products.
time::IntegratorOptions integratorOptionsFromCase(const io::Case& c);
coupling::PreconditionerKind preconditionerFromCase(const io::Case& c);
bool exactJacobianProductsFromCase(const io::Case& c);

}  // namespace aeromol::analysis
