#pragma once
// The semidiscretization of a case in one value, as Trixi.jl's SemidiscretizationHyperbolic: the
// mesh (block, metrics, boundary layout, quality), the free stream, the spatial scheme and the
// residual pair R (the scheme's) and R1 (its first-order copy, which preconditions the implicit
// solves). Built once from the case by Setup at the dimension of its mesh; every analysis takes
// it, so none rebuilds the discretization on its own.
#include "analysis/Setup.hpp"
#include "flow/EulerResidual.hpp"

#include <fmt/format.h>

#include <limits>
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

// Explicit Runge-Kutta steps are stable only up to a CFL number of order one on the local time
// step V / sum_d(|u.S_d| + a|S_d|) of the smallest cell (the MUSCL operator's spectrum reaches
// about that radius; ARKODE's explicit tables were measured stable up to CFL 2-4, docs/reliability.md). On
// the clustered C-mesh that step is ~1e-4 c/a_inf, so a fixed-step arkode-erk run at an implicit
// scheme's step blows up within its first steps. Refused before the steady start, from the
// free-stream state: beyond kMaxExplicitCfl no explicit table is stable.
inline constexpr double kMaxExplicitCfl = 4.0;

struct ExplicitStepLimit {
  double dt = 0.0;  // the local time step at CFL 1 of the most restrictive cell
  mesh::CellIndex cell;
};

template <int Dim> ExplicitStepLimit explicitStepLimit(const FlowDiscretization<Dim>& disc) {
  std::vector<double> lambda;
  disc.residual.spectralRadius(disc.mesh.metrics, disc.residual.freeStreamState().data(), lambda);
  ExplicitStepLimit lim{std::numeric_limits<double>::infinity(), {}};
  for (std::size_t c = 0; c < lambda.size(); ++c) {
    const double dt = disc.mesh.metrics.volume[c] / lambda[c];
    if (dt < lim.dt) lim = {dt, disc.mesh.metrics.cellIjk(c)};
  }
  return lim;
}

// Throws io::CaseError if the case marches a fixed-step explicit integrator with step dt (case key
// dt_key) beyond kMaxExplicitCfl times the explicit limit.
template <int Dim>
void requireStableExplicitStep(const io::Case& c, const FlowDiscretization<Dim>& disc, double dt,
                               const std::string& dt_key) {
  const time::IntegratorOptions o = integratorOptionsFromCase(c);
  if (o.kind != time::IntegratorKind::ArkodeErk || !o.fixed_step) return;
  const ExplicitStepLimit lim = explicitStepLimit(disc);
  const double cfl = dt / lim.dt;
  if (cfl <= kMaxExplicitCfl) return;
  throw io::CaseError(fmt::format(
      "{}: time.integrator = \"arkode-erk\" with fixed steps: {} = {:.6g} is CFL {:.3g} in cell (i={}, j={}{}), "
      "where explicit Runge-Kutta steps are stable up to CFL 2-4 (by time.table); use a step of at most "
      "{:.3g} (CFL 1), time.adaptive = true, or an implicit time.integrator",
      c.source(), dt_key, dt, cfl, lim.cell.i, lim.cell.j, Dim == 3 ? fmt::format(", k={}", lim.cell.k) : "",
      lim.dt));
}

// Builds the case's mesh and calls f(const FlowDiscretization<Dim>&) at the mesh's dimension (the
// one place where the dimension is chosen); returns what f returns.
template <class F> auto withDiscretization(const io::Case& c, F&& f) {
  MeshSetup mesh = buildMesh(c);
  if (mesh.block.dimension() == 3) return f(*makeDiscretization<3>(c, std::move(mesh)));
  return f(*makeDiscretization<2>(c, std::move(mesh)));
}

}  // namespace aeromol::analysis
