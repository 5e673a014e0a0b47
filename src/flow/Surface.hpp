#pragma once
// Surface pressure and integrated force coefficients on the wall faces.
// The wall pressure is the cell-centre pressure linearly extrapolated from the first two cells off
// the wall to the face (as CFL3D reports surface pressures); forces integrate (p - p_inf) over the
// wall faces, so a closed body in uniform flow feels exactly zero force.
#include "flow/EulerResidual.hpp"

#include <vector>

namespace aeromol::flow {

struct SurfacePoint {
  mesh::Vec3 x{0, 0, 0};       // face centre
  mesh::Vec3 normal{0, 0, 0};  // unit normal out of the body (into the fluid)
  double area = 0.0;
  double pressure = 0.0;
  double cp = 0.0;
  std::size_t cell = 0;
};

struct ForceCoefficients {
  double cl = 0.0, cd = 0.0, cm = 0.0;  // cm about the reference point, positive nose up
  mesh::Vec3 force{0, 0, 0};            // nondimensional force on the body (CFL3D units)
};

template <int Dim>
std::vector<SurfacePoint> surfacePressure(const EulerResidual<Dim>& residual, const mesh::BlockMetrics& geom,
                                          const double* U);

// Reference length = chord 1, reference point (x_ref, 0, 0) (default quarter chord).
ForceCoefficients integrateForces(const std::vector<SurfacePoint>& surface, const FreeStream& fs,
                                  double x_ref = 0.25);

}  // namespace aeromol::flow
