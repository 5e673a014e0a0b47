#pragma once
// The semi-discrete Euler residual of the cell-centred finite-volume scheme in generalized
// coordinates (paper eq. (1)):
//     d(V U)/dt = -R(U, X, X_t),    R_c = Σ_faces F(U_L, U_R, S_f, g_f),
// with MUSCL face states, van Leer or Roe fluxes and ghost-cell boundary conditions. R is a pure
// function of the state and of the geometry (BlockMetrics carries the mesh coordinates' metrics and
// the grid fluxes from the mesh velocities); the object holds only the discretization's settings
// and the block's topology. Scalar type T is double or std::complex<double> (complex step).
#include "flow/Boundary.hpp"
#include "flow/Flux.hpp"
#include "flow/Gas.hpp"
#include "flow/Reconstruction.hpp"
#include "mesh/Metrics.hpp"

#include <cstddef>
#include <vector>

namespace aeromol::flow {

struct SpatialScheme {
  FluxScheme flux = FluxScheme::VanLeer;
  Reconstruction reconstruction;
  double entropy_fix = 0.05;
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

  // R(U) for conserved U (size() values, cell-major: U[c*Nv + v]).
  template <class T> void evaluate(const mesh::BlockMetrics& geom, const T* U, T* R, ResidualWorkspace<T>& ws) const;
  void evaluate(const mesh::BlockMetrics& geom, const double* U, double* R) const;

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
  };

  std::size_t padded(int i, int j, int k) const {
    return static_cast<std::size_t>(i + 2) +
           pdims_[0] * (static_cast<std::size_t>(j + 2) + pdims_[1] * static_cast<std::size_t>(Dim == 3 ? k + 2 : 0));
  }
  template <class T> void fillGhosts(const mesh::BlockMetrics& geom, T* W) const;
  // Primitive variables of every cell and ghost, in the workspace's padded layout.
  template <class T>
  const T* paddedPrimitive(const mesh::BlockMetrics& geom, const T* U, ResidualWorkspace<T>& ws) const;
  template <class T>
  void faceFlux(const mesh::BlockMetrics& geom, const T* W, int d, std::size_t f, std::size_t pl, T* F) const;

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
};

}  // namespace aeromol::flow
