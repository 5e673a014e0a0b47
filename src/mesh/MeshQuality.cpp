#include "mesh/MeshQuality.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aeromol::mesh {
namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

constexpr double kPi = 3.14159265358979323846;

// |angle(a, b) - 90 deg| in degrees; 0 if either edge is degenerate (that shows up as aspect ratio).
double angleDeviationDeg(const Vec3& a, const Vec3& b) {
  const double la = norm(a), lb = norm(b);
  if (!(la > 0.0) || !(lb > 0.0)) return 0.0;
  const double c = std::clamp(dot(a, b) / (la * lb), -1.0, 1.0);
  return std::abs(std::acos(c) * 180.0 / kPi - 90.0);
}

std::string cellText(const CellIndex& c, int dim) {
  return dim == 2 ? fmt::format("(i={}, j={})", c.i, c.j) : fmt::format("(i={}, j={}, k={})", c.i, c.j, c.k);
}

}  // namespace

MeshQualityReport assessMesh(const StructuredBlock& block, const BlockMetrics& m) {
  const int dim = block.dimension();
  const std::array<int, 3> cells{block.ni() - 1, block.nj() - 1, dim == 2 ? 1 : block.nk() - 1};
  if (block.nodeCount() == 0 || m.dim != dim || m.cells != cells || m.volume.size() != m.cellCount() ||
      m.cellCount() == 0)
    throw std::invalid_argument(
        fmt::format("assessMesh: metrics ({}-D, {}x{}x{} cells, {} volumes) do not belong to the {}x{}x{} block", m.dim,
                    m.cells[0], m.cells[1], m.cells[2], m.volume.size(), block.ni(), block.nj(), block.nk()));

  MeshQualityReport r;
  r.dim = dim;
  r.cells = m.cellCount();
  r.min_volume = std::numeric_limits<double>::infinity();
  r.max_volume = -std::numeric_limits<double>::infinity();
  r.max_aspect_ratio = 0.0;
  r.max_skew_deg = -1.0;
  r.max_volume_ratio = 1.0;

  const int corners = dim == 2 ? 4 : 8;
  for (int k = 0; k < cells[2]; ++k)
    for (int j = 0; j < cells[1]; ++j)
      for (int i = 0; i < cells[0]; ++i) {
        const std::size_t c = m.cell(i, j, k);
        const CellIndex here{i, j, k};
        const double v = m.volume[c];
        if (v < r.min_volume) {
          r.min_volume = v;
          r.min_volume_cell = here;
        }
        r.max_volume = std::max(r.max_volume, v);

        // Corner nodes: bit 0 -> +i, bit 1 -> +j, bit 2 -> +k.
        auto X = [&](int a) -> const Vec3& { return block.at(i + (a & 1), j + ((a >> 1) & 1), k + ((a >> 2) & 1)); };

        // Aspect ratio from the mean edge length per index direction.
        std::array<double, 3> len{0.0, 0.0, 0.0};
        for (int d = 0; d < dim; ++d) {
          int count = 0;
          for (int a = 0; a < corners; ++a)
            if (!(a & (1 << d))) {
              len[d] += norm(sub(X(a | (1 << d)), X(a)));
              ++count;
            }
          len[d] /= count;
        }
        const double lmax = *std::max_element(len.begin(), len.begin() + dim);
        const double lmin = *std::min_element(len.begin(), len.begin() + dim);
        const double aspect = lmin > 0.0 ? lmax / lmin : std::numeric_limits<double>::infinity();
        if (aspect > r.max_aspect_ratio) {
          r.max_aspect_ratio = aspect;
          r.max_aspect_cell = here;
        }

        // Skew: at each corner, the edges leaving it along each index direction.
        double skew = 0.0;
        for (int a = 0; a < corners; ++a) {
          std::array<Vec3, 3> e{};
          for (int d = 0; d < dim; ++d) e[d] = sub(X(a ^ (1 << d)), X(a));
          for (int d = 0; d < dim; ++d)
            for (int f = d + 1; f < dim; ++f) skew = std::max(skew, angleDeviationDeg(e[d], e[f]));
        }
        if (skew > r.max_skew_deg) {
          r.max_skew_deg = skew;
          r.max_skew_cell = here;
        }

        // Volume ratio with the +i, +j, +k neighbours (each pair counted once).
        for (int d = 0; d < dim; ++d) {
          std::array<int, 3> n{i, j, k};
          n[d] += 1;
          if (n[d] >= cells[d]) continue;
          const double w = m.volume[m.cell(n[0], n[1], n[2])];
          if (!(v > 0.0) || !(w > 0.0)) continue;
          r.max_volume_ratio = std::max(r.max_volume_ratio, std::max(v, w) / std::min(v, w));
        }
      }
  return r;
}

std::string MeshQualityReport::toText() const {
  const char* vol = dim == 2 ? "area" : "volume";
  std::string s = fmt::format("cells: {} ({}-D)\n", cells, dim);
  s += fmt::format("cell {}: min {:.6g} at cell {}, max {:.6g}{}\n", vol, min_volume, cellText(min_volume_cell, dim),
                   max_volume, min_volume > 0.0 ? "" : "  (NON-POSITIVE: folded or inverted cells)");
  s += fmt::format("max aspect ratio: {:.6g} at cell {}\n", max_aspect_ratio, cellText(max_aspect_cell, dim));
  s += fmt::format("max skew: {:.4g} deg from orthogonal at cell {}\n", max_skew_deg, cellText(max_skew_cell, dim));
  s += fmt::format("max neighbour {} ratio: {:.6g}\n", vol, max_volume_ratio);
  return s;
}

void requireDistinctNeighbours(const StructuredBlock& block, const std::string& what) {
  const int ni = block.ni(), nj = block.nj(), nk = block.nk();
  const int steps[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        for (const auto& d : steps) {
          const int i2 = i + d[0], j2 = j + d[1], k2 = k + d[2];
          if (i2 >= ni || j2 >= nj || k2 >= nk) continue;
          if (block.at(i, j, k) == block.at(i2, j2, k2))
            throw std::runtime_error(fmt::format("{}: nodes (i={}, j={}, k={}) and (i={}, j={}, k={}) coincide at ({}, "
                                                 "{}, {}): a grid edge of zero length (expected distinct neighbours)",
                                                 what, i, j, k, i2, j2, k2, block.at(i, j, k)[0], block.at(i, j, k)[1],
                                                 block.at(i, j, k)[2]));
        }
}

}  // namespace aeromol::mesh
