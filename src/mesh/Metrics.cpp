#include "mesh/Metrics.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

namespace aeromol::mesh {
namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void compute2D(const StructuredBlock& b, const std::vector<Vec3>* vel, BlockMetrics& m) {
  const int nci = m.cells[0], ncj = m.cells[1];
  // i-faces: node line i from (i,j) to (i,j+1); normal (dy, -dx) points to +i.
  for (int d = 0; d < 2; ++d) {
    const auto fd = m.faceDims(d);
    m.face_area[d].assign(static_cast<std::size_t>(fd[0]) * fd[1], Vec3{0, 0, 0});
    m.face_center[d].assign(m.face_area[d].size(), Vec3{0, 0, 0});
    m.face_grid_flux[d].assign(m.face_area[d].size(), 0.0);
    for (int j = 0; j < fd[1]; ++j)
      for (int i = 0; i < fd[0]; ++i) {
        const Vec3& a = b.at(i, j);
        const Vec3& e = (d == 0) ? b.at(i, j + 1) : b.at(i + 1, j);
        const Vec3 t = sub(e, a);
        const std::size_t f = m.face(d, i, j);
        m.face_area[d][f] = (d == 0) ? Vec3{t[1], -t[0], 0.0} : Vec3{-t[1], t[0], 0.0};
        m.face_center[d][f] = {0.5 * (a[0] + e[0]), 0.5 * (a[1] + e[1]), 0.0};
        if (vel) {
          const Vec3& va = (*vel)[b.index(i, j)];
          const Vec3& ve = (*vel)[d == 0 ? b.index(i, j + 1) : b.index(i + 1, j)];
          const Vec3 vm{0.5 * (va[0] + ve[0]), 0.5 * (va[1] + ve[1]), 0.0};
          m.face_grid_flux[d][f] = dot(vm, m.face_area[d][f]);
        }
      }
  }
  m.volume.resize(m.cellCount());
  m.cell_center.resize(m.cellCount());
  for (int j = 0; j < ncj; ++j)
    for (int i = 0; i < nci; ++i) {
      const Vec3& p0 = b.at(i, j);
      const Vec3& p1 = b.at(i + 1, j);
      const Vec3& p2 = b.at(i + 1, j + 1);
      const Vec3& p3 = b.at(i, j + 1);
      // Half the cross product of the diagonals: exact area of a planar quadrilateral.
      const double area = 0.5 * ((p2[0] - p0[0]) * (p3[1] - p1[1]) - (p2[1] - p0[1]) * (p3[0] - p1[0]));
      const std::size_t c = m.cell(i, j);
      m.volume[c] = area;
      m.cell_center[c] = {0.25 * (p0[0] + p1[0] + p2[0] + p3[0]), 0.25 * (p0[1] + p1[1] + p2[1] + p3[1]), 0.0};
    }
}

void compute3D(const StructuredBlock& b, const std::vector<Vec3>* vel, BlockMetrics& m) {
  // Face area vector of a (possibly warped) quadrilateral: half the cross product of its diagonals.
  // This choice makes the six face vectors of every hexahedron sum to zero exactly (closure).
  for (int d = 0; d < 3; ++d) {
    const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
    const auto fd = m.faceDims(d);
    const std::size_t nf = static_cast<std::size_t>(fd[0]) * fd[1] * fd[2];
    m.face_area[d].assign(nf, Vec3{0, 0, 0});
    m.face_center[d].assign(nf, Vec3{0, 0, 0});
    m.face_grid_flux[d].assign(nf, 0.0);
    for (int k = 0; k < fd[2]; ++k)
      for (int j = 0; j < fd[1]; ++j)
        for (int i = 0; i < fd[0]; ++i) {
          std::array<int, 3> n0{i, j, k};
          auto corner = [&](int a, int c) {
            std::array<int, 3> n = n0;
            n[e1] += a;
            n[e2] += c;
            return b.index(n[0], n[1], n[2]);
          };
          const std::size_t q0 = corner(0, 0), q1 = corner(1, 0), q2 = corner(1, 1), q3 = corner(0, 1);
          const auto& X = b.nodes();
          const Vec3 s = cross(sub(X[q2], X[q0]), sub(X[q3], X[q1]));
          const std::size_t f = m.face(d, i, j, k);
          m.face_area[d][f] = {0.5 * s[0], 0.5 * s[1], 0.5 * s[2]};
          for (int c = 0; c < 3; ++c) m.face_center[d][f][c] = 0.25 * (X[q0][c] + X[q1][c] + X[q2][c] + X[q3][c]);
          if (vel) {
            Vec3 vm{0, 0, 0};
            for (int c = 0; c < 3; ++c) vm[c] = 0.25 * ((*vel)[q0][c] + (*vel)[q1][c] + (*vel)[q2][c] + (*vel)[q3][c]);
            m.face_grid_flux[d][f] = dot(vm, m.face_area[d][f]);
          }
        }
  }
  m.volume.assign(m.cellCount(), 0.0);
  m.cell_center.assign(m.cellCount(), Vec3{0, 0, 0});
  for (int k = 0; k < m.cells[2]; ++k)
    for (int j = 0; j < m.cells[1]; ++j)
      for (int i = 0; i < m.cells[0]; ++i) {
        const std::size_t c = m.cell(i, j, k);
        Vec3 xc{0, 0, 0};
        for (int a = 0; a < 8; ++a) {
          const Vec3& p = b.at(i + (a & 1), j + ((a >> 1) & 1), k + ((a >> 2) & 1));
          for (int q = 0; q < 3; ++q) xc[q] += 0.125 * p[q];
        }
        m.cell_center[c] = xc;
        // Divergence theorem with the face vectors above: V = (1/3) Σ S_f · (x_f - x_c).
        double v = 0.0;
        for (int d = 0; d < 3; ++d) {
          std::array<int, 3> lo{i, j, k}, hi{i, j, k};
          hi[d] += 1;
          const std::size_t fl = m.face(d, lo[0], lo[1], lo[2]), fh = m.face(d, hi[0], hi[1], hi[2]);
          v += dot(m.face_area[d][fh], sub(m.face_center[d][fh], xc));
          v -= dot(m.face_area[d][fl], sub(m.face_center[d][fl], xc));
        }
        m.volume[c] = v / 3.0;
      }
}

}  // namespace

CellIndex BlockMetrics::cellIjk(std::size_t c) const {
  CellIndex r;
  r.i = static_cast<int>(c % cells[0]);
  c /= cells[0];
  r.j = static_cast<int>(c % cells[1]);
  r.k = static_cast<int>(c / cells[1]);
  return r;
}

BlockMetrics computeMetrics(const StructuredBlock& block, const std::vector<Vec3>* node_velocity) {
  BlockMetrics m;
  m.dim = block.dimension();
  m.cells = {block.ni() - 1, block.nj() - 1, m.dim == 2 ? 1 : block.nk() - 1};
  if (node_velocity && node_velocity->size() != block.nodeCount())
    throw std::invalid_argument("computeMetrics: node velocity array does not match the block");
  if (m.dim == 2)
    compute2D(block, node_velocity, m);
  else
    compute3D(block, node_velocity, m);
  return m;
}

void requirePositiveVolumes(const BlockMetrics& m, const std::string& what) {
  for (std::size_t c = 0; c < m.volume.size(); ++c) {
    if (!(m.volume[c] > 0.0)) {
      const CellIndex ijk = m.cellIjk(c);
      throw std::runtime_error(fmt::format(
          "{}: cell (i={}, j={}, k={}) has non-positive volume {:.3e} (expected > 0; check the mesh orientation "
          "and for folded cells)",
          what, ijk.i, ijk.j, ijk.k, m.volume[c]));
    }
  }
}

void cellVolumeRates(const BlockMetrics& g, double* rate) {
  for (std::size_t c = 0; c < g.cellCount(); ++c) {
    const auto ijk = g.cellIjk(c);
    double r = 0.0;
    for (int d = 0; d < g.dim; ++d) {
      std::array<int, 3> lo{ijk.i, ijk.j, ijk.k}, hi = lo;
      hi[d] += 1;
      r += g.face_grid_flux[d][g.face(d, hi[0], hi[1], hi[2])] - g.face_grid_flux[d][g.face(d, lo[0], lo[1], lo[2])];
    }
    rate[c] = r;
  }
}

}  // namespace aeromol::mesh
