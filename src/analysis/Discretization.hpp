#pragma once
// The semidiscretization of a case in one value, as Trixi.jl's SemidiscretizationHyperbolic: the
// mesh (block, metrics, boundary layout, quality), the free stream, the spatial scheme and the
// residual pair R (the scheme's) and R1 (its first-order copy, which preconditions the implicit
// solves). Built once from the case by Setup at the dimension of its mesh; every analysis takes
// it, so none rebuilds the discretization on its own.
#include "analysis/Setup.hpp"
#include "flow/EulerResidual.hpp"

#include <memory>
#include <stdexcept>
#include <utility>

namespace aeromol::analysis {

template <int Dim> struct FlowDiscretization {
  MeshSetup mesh;
  flow::FreeStream free_stream;
  flow::SpatialScheme scheme;
  flow::EulerResidual<Dim> residual, first_order;

  FlowDiscretization(MeshSetup m, const flow::FreeStream& fs, const flow::SpatialScheme& s)
      : mesh(std::move(m)),
        free_stream(fs),
        scheme(s),
        residual(mesh.metrics, mesh.layout, fs, s),
        first_order(mesh.metrics, mesh.layout, fs, firstOrder(s)) {}
  FlowDiscretization(const FlowDiscretization&) = delete;
  FlowDiscretization& operator=(const FlowDiscretization&) = delete;

  std::size_t cellCount() const { return mesh.metrics.cellCount(); }
  static flow::SpatialScheme firstOrder(flow::SpatialScheme s) {
    s.reconstruction.order = 1;
    return s;
  }
};

template <int Dim> std::unique_ptr<FlowDiscretization<Dim>> makeDiscretization(const io::Case& c, MeshSetup mesh) {
  const flow::SpatialScheme scheme = schemeFromCase(c);
  if (Dim == 3 && scheme.far_field == flow::FarFieldState::PointVortex)
    throw std::invalid_argument(c.source() + ": scheme.far_field = point-vortex is a 2-D far field, but the mesh is 3-D");
  return std::make_unique<FlowDiscretization<Dim>>(std::move(mesh), freeStreamFromCase(c), scheme);
}

// Builds the case's mesh and calls f(const FlowDiscretization<Dim>&) at the mesh's dimension (the
// one place where the dimension is chosen); returns what f returns.
template <class F> auto withDiscretization(const io::Case& c, F&& f) {
  MeshSetup mesh = buildMesh(c);
  if (mesh.block.dimension() == 3) return f(*makeDiscretization<3>(c, std::move(mesh)));
  return f(*makeDiscretization<2>(c, std::move(mesh)));
}

}  // namespace aeromol::analysis
