#pragma once
// The semi-discrete Euler residual of the cell-centred finite-volume scheme in generalized
// coordinates (paper eq. (1)):
//     d(V U)/dt = -R(U, X, X_t),    R_c = Σ_faces F(U_L, U_R, S_f, g_f),
// with MUSCL face states, van Leer or Roe fluxes and ghost-cell boundary conditions. R is a pure
// function of the state and of the geometry (BlockMetrics carries the mesh coordinates' metrics and
// the grid fluxes from the mesh velocities); the object holds only the discretization's settings
// and the block's topology. Scalar type T is double or std::complex<double> (complex step).
#include "base/NameTable.hpp"
#include "flow/Boundary.hpp"
#include "flow/Flux.hpp"
#include "flow/Gas.hpp"
#include "flow/Reconstruction.hpp"
#include "mesh/Metrics.hpp"

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

namespace aeromol::flow {

// The exterior state of the characteristic far field: the uniform free stream, or the free stream
// plus the compressible point vortex of the airfoil's own lift (2-D only; docs/verification.md,
// "Point-vortex far field"). The lift decays as 1/r in 2-D, so without the vortex the outer
// boundary imposes zero circulation at a finite distance and the lift depends on it as 1/D.
enum class FarFieldState { FreeStream, PointVortex };
inline const NameTable<FarFieldState>& farFieldStateNames() {
  static const NameTable<FarFieldState> t{{FarFieldState::FreeStream, "free-stream"},
                                         {FarFieldState::PointVortex, "point-vortex"}};
  return t;
}

// Absorbing ("sponge") layer in front of the far field. The characteristic condition is exact
// only for waves that meet the boundary head-on; oblique acoustic waves and the wake's outflow are
// partly reflected, and a resolved outer field then has weakly damped acoustic modes that couple to
// the structure (docs/linear-flutter.md, "Session 28"). In the cells whose distance d from a
// far-field face, measured along the grid line that ends on it, is below `length`, the residual
// gains the relaxation towards the free stream
//     sigma(d) V0 (U - U_inf),   sigma(d) = strength ((length - d) / length)^exponent,
// with V0 the cell's volume on the mesh as built (the outer field does not move), so R stays a
// function of U and the geometry, the free stream stays an exact solution and the Jacobian picks the
// term up by the complex step. Lengths in the mesh's unit (chords), strength in a_inf / chord.
struct SpongeLayer {
  double length = 0.0;    // 0: no layer
  double strength = 0.0;  // sigma at the far-field face
  double exponent = 2.0;
  bool enabled() const { return length > 0.0 && strength > 0.0; }
};

// Ghost state of a slip wall. `Mirror` reflects the donor's relative normal velocity and copies its
// pressure and density: the wall pressure is then extrapolated with zero normal gradient, an O(h)
// error of size rho V^2 kappa h/2 that is largest where the wall's curvature kappa is (the leading
// edge: 0.13 rho V^2 at a first cell of 0.004 chord on the NACA 0012's radius 0.0158). It also makes
// the stagnation region produce entropy that does not vanish as the first cells shrink at a fixed
// cell shape (docs/linear-flutter.md, "Leading-edge resolution"). `CurvatureCorrected` is the
// curvature-corrected symmetry technique of Dadone & Grossman (AIAA J. 32(2), 1994): the ghost's
// pressure follows the wall's normal-momentum balance dp/dn = rho V_t . (grad_t n) V_t, and its
// density and tangential speed keep the donor's entropy and total enthalpy.
enum class WallCondition { Mirror, CurvatureCorrected };
inline const NameTable<WallCondition>& wallConditionNames() {
  static const NameTable<WallCondition> t{{WallCondition::Mirror, "mirror"},
                                         {WallCondition::CurvatureCorrected, "curvature-corrected"}};
  return t;
}

struct SpatialScheme {
  FluxScheme flux = FluxScheme::VanLeer;
  WallCondition wall = WallCondition::Mirror;
  Reconstruction reconstruction;
  double entropy_fix = 0.05;
  FarFieldState far_field = FarFieldState::FreeStream;
  // Width of the band of the far field's normal velocity, as a fraction of the boundary's sound
  // speed, over which its entropy and tangential velocity pass smoothly (C1) from the exterior's
  // (inflow) to the interior's (outflow). 0: the sharp switch at zero normal velocity, which is not
  // differentiable where the flow runs along the boundary (the C-mesh's upper and lower far field)
  // and stalls Newton once shocks carry entropy there (M 0.9, 0.95).
  double far_field_blend = 0.0;
  SpongeLayer sponge;
};

// Scratch space of one residual evaluation (padded primitive field). Not state: any content is
// overwritten by every call.
template <class T> struct ResidualWorkspace { std::vector<T> primitive; };

// One wall face, as needed for surface pressures and forces.
struct WallFace {
  int dir = 1, side = 0;
  std::size_t face = 0;  // index into metrics.face_area[dir]
  std::size_t cell = 0;  // adjacent interior cell
};

template <int Dim> class EulerResidual {
public:
  static constexpr int Nv = Dim + 2;

  EulerResidual(const mesh::BlockMetrics& metrics, BoundaryLayout layout, FreeStream free_stream, SpatialScheme scheme);

  std::size_t cellCount() const { return ncells_; }
  std::size_t size() const { return ncells_ * Nv; }
  const FreeStream& freeStream() const { return free_stream_; }
  const SpatialScheme& scheme() const { return scheme_; }
  const BoundaryLayout& layout() const { return layout_; }
  const std::vector<WallFace>& wallFaces() const { return wall_faces_; }

  // R(U) for conserved U (size() values, cell-major: U[c*Nv + v]). With the point-vortex far field
  // the circulation is computed from U (R stays a pure function of U); `frozen_circulation`, if
  // given, is used instead (the local part of the Jacobian, and dR/dGamma, are taken at fixed Gamma).
  template <class T>
  void evaluate(const mesh::BlockMetrics& geom, const T* U, T* R, ResidualWorkspace<T>& ws,
                const T* frozen_circulation = nullptr) const;
  void evaluate(const mesh::BlockMetrics& geom, const double* U, double* R) const;

  // Point-vortex far field: whether it is on, its circulation Gamma = L / (rho_inf U_inf) from the
  // wall fluxes at U, and the exact derivatives that make the Jacobian's non-local part:
  //   dR/dU = (dR/dU at fixed Gamma) + (dR/dGamma) (dGamma/dU)^T,
  // a rank-one term coupling every far-field cell to the cells next to the wall.
  bool pointVortex() const { return vortex_.enabled; }
  double circulation(const mesh::BlockMetrics& geom, const double* U) const;
  std::vector<double> circulationColumn(const mesh::BlockMetrics& geom, const double* U) const;  // dR/dGamma
  std::vector<std::pair<std::size_t, double>> circulationGradient(const mesh::BlockMetrics& geom,
                                                                  const double* U) const;  // (index c*Nv+v, dGamma/dU)

  // Net flux through each wall face (integrated, Nv values per wall face): the discrete surface force.
  // T = Complex gives the loads' exact derivatives by complex step (coupling::CoupledJacobian).
  template <class T> void wallFluxes(const mesh::BlockMetrics& geom, const T* U, std::vector<T>& flux) const;

  // Cells whose state the residual of each cell depends on (including itself), for a stencil of the
  // given radius (2: MUSCL, 1: first order); boundary ghosts are resolved to their donor cells.
  std::vector<std::vector<std::size_t>> dependencyStencil(int radius) const;

  // Sum over cells of |u·S| + a|S| per direction: the convective spectral radius (local time step).
  void spectralRadius(const mesh::BlockMetrics& geom, const double* U, std::vector<double>& lambda) const;

  // Uniform free-stream state.
  std::vector<double> freeStreamState() const;

  // The sponge layer's cells and their coefficients sigma(d) V0 (empty without a layer).
  const std::vector<std::pair<std::size_t, double>>& spongeCells() const { return sponge_cells_; }

  // Which boundary faces contribute to the total boundary flux (wall, far field, symmetry).
  std::vector<double> boundaryFluxSum(const mesh::BlockMetrics& geom, const double* U) const;

private:
  struct Ghost {
    std::size_t padded = 0;  // padded index of the ghost cell
    std::size_t donor = 0;   // interior cell whose state defines it
    BoundaryKind kind = BoundaryKind::FarField;
    int dir = 0;
    std::size_t face = 0;  // boundary face between the ghost layers and the interior
    double outward = 1.0;  // +1 if the face area vector points out of the domain
    // Wall ghosts: the neighbouring wall faces along each tangential index direction (the face
    // itself where the wall ends), from which the curvature-corrected condition takes the wall's
    // shape operator; `tangents` is how many directions have a neighbour at all.
    std::array<std::size_t, 2> tangent_lo{0, 0}, tangent_hi{0, 0};
    int tangents = 0;
    // Distance of the donor's centre from the wall face on the mesh as built: the ghost's centre is
    // as deep inside the wall. Taken as built (cells next to the wall move with it), so the ghost
    // depends only on its donor and on the wall's own nodes, and the Jacobian's pattern holds.
    double depth = 0.0;
  };

  std::size_t padded(int i, int j, int k) const {
    return static_cast<std::size_t>(i + 2) +
           pdims_[0] * (static_cast<std::size_t>(j + 2) + pdims_[1] * static_cast<std::size_t>(Dim == 3 ? k + 2 : 0));
  }
  // Fills the ghosts of either the far-field faces or all the others (which read only interior cells).
  template <class T> void fillGhosts(const mesh::BlockMetrics& geom, T* W, bool far_field, const T& circulation) const;
  // Wall ghost `Wg` (already mirrored from the donor `Wd`, un = donor normal velocity along the
  // out-of-domain normal n, urel relative to the wall) corrected for the wall's curvature.
  template <class T>
  void curvatureCorrectGhost(const mesh::BlockMetrics& geom, const Ghost& g, const double* n, const T* Wd, const T& un,
                             const T& urel, T* Wg) const;
  // Primitive variables of every cell and ghost, in the workspace's padded layout. `with_far_field`
  // false leaves the far-field ghosts unset (the wall fluxes do not read them).
  template <class T>
  const T* paddedPrimitive(const mesh::BlockMetrics& geom, const T* U, ResidualWorkspace<T>& ws,
                           bool with_far_field = true, const T* frozen_circulation = nullptr) const;
  // Lift per unit span of each wall face's flux (excluding the free-stream pressure), divided by
  // rho_inf U_inf: the face's share of the circulation. Reads only wall ghosts and interior cells.
  // Net flux out of the fluid through wall face w (Nv values), from the padded primitive field.
  template <class T> void wallFaceFlux(const mesh::BlockMetrics& geom, const T* W, std::size_t w, T* flux) const;
  template <class T> void circulationShares(const mesh::BlockMetrics& geom, const T* W, std::vector<T>& share) const;

  struct PointVortex {
    bool enabled = false;
    double x = 0.25, y = 0.0;  // quarter chord of the wall at construction
    double beta = 1.0;         // sqrt(1 - M^2)
  };
  template <class T>
  void faceFlux(const mesh::BlockMetrics& geom, const T* W, int d, std::size_t f, std::size_t pl, T* F) const;
  void buildSponge(const mesh::BlockMetrics& metrics);

  std::array<int, 3> cells_{1, 1, 1};
  std::size_t ncells_ = 0;
  std::array<std::size_t, 3> pdims_{1, 1, 1}, stride_{1, 1, 1};
  std::size_t npadded_ = 0;
  BoundaryLayout layout_;
  FreeStream free_stream_;
  SpatialScheme scheme_;
  std::vector<Ghost> ghosts_;
  std::vector<long> ghost_donor_;  // padded index -> donor cell, -1 for interior/unused
  std::vector<WallFace> wall_faces_;
  std::vector<std::size_t> interior_padded_;  // cell -> padded index
  PointVortex vortex_;
  std::vector<std::pair<std::size_t, double>> sponge_cells_;  // (cell, sigma V0), ascending cells
  std::array<double, Nv> free_stream_conserved_{};
};

}  // namespace aeromol::flow
