#include "flow/Boundary.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aeromol::flow {

const char* toString(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::Wall:
      return "wall";
    case BoundaryKind::FarField:
      return "far-field";
    case BoundaryKind::CMeshCut:
      return "wake-cut";
    case BoundaryKind::Symmetry:
      return "symmetry";
  }
  return "?";
}

std::string BoundaryLayout::describe() const {
  std::string s;
  for (const auto& b : segments) {
    const char* dn[] = {"i", "j", "k"};
    s += fmt::format("{}-{} face", dn[b.dir], b.side == 0 ? "min" : "max");
    for (int d = 0; d < 3; ++d)
      if (d != b.dir && !(d == 2 && b.hi[2] <= 1)) s += fmt::format(" {}=[{},{})", dn[d], b.lo[d], b.hi[d]);
    s += fmt::format(": {}\n", toString(b.kind));
  }
  return s;
}

BoundaryLayout detectCMesh(const mesh::StructuredBlock& block, const std::string& what) {
  const int ni = block.ni(), nj = block.nj();
  const bool three_d = block.dimension() == 3;
  const int nck = three_d ? block.nk() - 1 : 1;
  // Length scale for the coincidence tolerance: the smallest spacing along j = 0.
  double hmin = 1e300;
  for (int i = 0; i + 1 < ni; ++i) {
    const auto& a = block.at(i, 0);
    const auto& b = block.at(i + 1, 0);
    hmin = std::min(hmin, std::hypot(b[0] - a[0], std::hypot(b[1] - a[1], b[2] - a[2])));
  }
  const double tol = 1e-6 * hmin;
  auto coincide = [&](int i) {
    const auto& a = block.at(i, 0);
    const auto& b = block.at(ni - 1 - i, 0);
    return std::hypot(b[0] - a[0], std::hypot(b[1] - a[1], b[2] - a[2])) <= tol;
  };
  int te = -1;
  for (int i = 0; i < ni / 2 && coincide(i); ++i) te = i;
  if (te < 1)
    throw std::runtime_error(fmt::format(
        "{}: not a C-mesh: nodes (i=0, j=0) and (i={}, j=0) do not coincide (expected a wake cut along j = 0)", what,
        ni - 1));
  if (te >= ni / 2 - 1)
    throw std::runtime_error(fmt::format("{}: j = 0 line closes on itself everywhere: no airfoil surface found", what));
  BoundaryLayout L;
  L.te_lower_node = te;
  L.te_upper_node = ni - 1 - te;
  const int nci = ni - 1, ncj = nj - 1;
  auto seg = [&](int dir, int side, int lo_i, int hi_i, int lo_j, int hi_j, BoundaryKind kind) {
    BoundarySegment s;
    s.dir = dir;
    s.side = side;
    s.lo = {lo_i, lo_j, 0};
    s.hi = {hi_i, hi_j, nck};
    s.kind = kind;
    L.segments.push_back(s);
  };
  seg(1, 0, 0, te, 0, 0, BoundaryKind::CMeshCut);
  seg(1, 0, te, nci - te, 0, 0, BoundaryKind::Wall);
  seg(1, 0, nci - te, nci, 0, 0, BoundaryKind::CMeshCut);
  seg(1, 1, 0, nci, 0, 0, BoundaryKind::FarField);
  seg(0, 0, 0, 0, 0, ncj, BoundaryKind::FarField);
  seg(0, 1, 0, 0, 0, ncj, BoundaryKind::FarField);
  if (three_d) {
    // C-H topology for wings is added with the 3-D cases; a one-block 3-D C-mesh extruded in k
    // gets symmetry planes at both k faces.
    BoundarySegment s;
    for (int side = 0; side < 2; ++side) {
      s.dir = 2;
      s.side = side;
      s.lo = {0, 0, 0};
      s.hi = {nci, ncj, 0};
      s.kind = BoundaryKind::Symmetry;
      L.segments.push_back(s);
    }
  }
  return L;
}

}  // namespace aeromol::flow
