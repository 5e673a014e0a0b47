#pragma once
// Translation of a case (io::Case) into the solver's objects: the mesh (built-in C-mesh
// generator or a Plot3D file), its boundary layout, the free stream and the spatial scheme.
#include "analysis/SteadySolver.hpp"
#include "base/NameTable.hpp"
#include "coupling/AleFlowSystem.hpp"
#include "flow/EulerResidual.hpp"
#include "io/Case.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "mesh/MeshQuality.hpp"
#include "mesh/WingMeshGenerator.hpp"
#include "time/Integrator.hpp"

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

// The 2-D block b extruded along z to `planes` planes over `span` (a 3-D block).
mesh::StructuredBlock extrude(const mesh::StructuredBlock& b, int planes, double span);

// The C-mesh generator's parameters ([mesh]; also each section of the C-H wing mesh) and the
// wing planform ([wing]).
mesh::CMeshSpec sectionSpecFromCase(const io::Case& c);
mesh::WingPlanform planformFromCase(const io::Case& c);

// Builds and checks the mesh (non-positive volumes are refused naming the cell); mesh.span_planes > 1
// extrudes it to 3-D.
MeshSetup buildMesh(const io::Case& c);

// The area that force coefficients are per: 1 in 2-D (unit span), the spanwise extent of a 3-D block.
double forceReferenceArea(const mesh::StructuredBlock& b);
// True for a wing: a 3-D layout whose wall ends inside the block (far field at the k-max face).
bool isWingLayout(const flow::BoundaryLayout& layout);
// As above, and for a wing its planform area: half the wall's area projected on the x-z plane,
// root to tip plane (the layer that closes the tip left out).
double forceReferenceArea(const MeshSetup& m);

enum class AnalysisType { Steady, Forced, Pulse, Aeroelastic };
inline const NameTable<AnalysisType>& analysisTypeNames() {
  static const NameTable<AnalysisType> t{{AnalysisType::Steady, "steady"},
                                         {AnalysisType::Forced, "forced"},
                                         {AnalysisType::Pulse, "pulse"},
                                         {AnalysisType::Aeroelastic, "aeroelastic"}};
  return t;
}
AnalysisType analysisTypeFromCase(const io::Case& c);

// time.preconditioner: the flow block's (ILU(0), KLU) or, for the monolithic schemes, KLU of the
// whole coupled Jacobian.
enum class StagePreconditioner { Ilu0, Klu, CoupledKlu };
inline const NameTable<StagePreconditioner>& stagePreconditionerNames() {
  static const NameTable<StagePreconditioner> t{{StagePreconditioner::Ilu0, "ilu0"},
                                                {StagePreconditioner::Klu, "klu"},
                                                {StagePreconditioner::CoupledKlu, "coupled-klu"}};
  return t;
}
bool coupledPreconditionerFromCase(const io::Case& c);

flow::FreeStream freeStreamFromCase(const io::Case& c);
flow::SpatialScheme schemeFromCase(const io::Case& c);
SteadyOptions steadyOptionsFromCase(const io::Case& c);
// [time]: the SUNDIALS integrator, the stage solves' preconditioner and Jacobian products.
time::IntegratorOptions integratorOptionsFromCase(const io::Case& c);
coupling::FlowPreconditionerOptions preconditionerFromCase(const io::Case& c);
bool exactJacobianProductsFromCase(const io::Case& c);

}  // namespace aeromol::analysis
