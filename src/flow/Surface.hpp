#pragma once
// Surface pressure and integrated force coefficients on the wall faces.
// The wall pressure is the scheme's own: the normal momentum flux through each wall face (the
// Riemann solution between the wall cell and its mirror ghost), so the forces are exactly those of
// the discrete momentum balance. (A cell-centre pressure extrapolated to the wall, also reported,
// made CD converge non-monotonically on nested meshes; see docs/verification.md.)
// Forces integrate (p - p_inf) over the wall faces, so a closed body in uniform flow feels none.
#include "flow/EulerResidual.hpp"

#include <vector>

namespace aeromol::flow {

struct SurfacePoint {
  mesh::Vec3 x{0, 0, 0};       // face centre
  mesh::Vec3 normal{0, 0, 0};  // unit normal out of the body (into the fluid)
  double area = 0.0;
  double pressure = 0.0;  // from the wall-face momentum flux (used for forces)
  double cp = 0.0;
  double pressure_extrapolated = 0.0;  // cell-centre pressure extrapolated from two cells
  double cp_extrapolated = 0.0;
  std::size_t cell = 0;
};

struct ForceCoefficients {
  double cl = 0.0, cd = 0.0, cm = 0.0;  // cm about the reference point, positive nose up
  mesh::Vec3 force{0, 0, 0};            // nondimensional force on the body (CFL3D units)
};

template <int Dim>
std::vector<SurfacePoint> surfacePressure(const EulerResidual<Dim>& residual, const mesh::BlockMetrics& geom,
                                          const double* U);

// Reference length = chord 1, moment reference point (x_ref, y_ref) (default the quarter chord of
// the airfoil at rest; a plunging airfoil carries its reference point along); coefficients per
// unit dynamic pressure and reference_area (1 in 2-D: unit span; the wall's planform in 3-D).
ForceCoefficients integrateForces(const std::vector<SurfacePoint>& surface, const FreeStream& fs, double x_ref = 0.25,
                                  double y_ref = 0.0, double reference_area = 1.0);

// Generalized force coefficients of structural modes, C_Qi = -Σ_faces Cp (n . d_i) area / reference_area,
// with d_i the displacement of mode i per unit q_i at each wall face (surfacePressure's face order).
std::vector<double> modalForceCoefficients(const std::vector<SurfacePoint>& surface,
                                           const std::vector<std::vector<mesh::Vec3>>& face_shapes,
                                           double reference_area = 1.0);

// dC_Qi / dp_k, the weight of wall-face k's pressure in mode i's generalized force (C_Q is linear
// in the face pressures): -(n_k . d_ik) area_k / q_inf / reference_area. Indexed [i][k].
std::vector<std::vector<double>> modalForcePressureWeights(const std::vector<SurfacePoint>& surface,
                                                           const std::vector<std::vector<mesh::Vec3>>& face_shapes,
                                                           const FreeStream& fs, double reference_area = 1.0);

}  // namespace aeromol::flow
