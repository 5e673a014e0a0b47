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
  const int nk = three_d ? block.nk() : 1;
  const int nck = three_d ? block.nk() - 1 : 1;
  // Length scale for the coincidence tolerance: the smallest spacing along j = 0.
  double hmin = 1e300;
  for (int k = 0; k < nk; ++k)
    for (int i = 0; i + 1 < ni; ++i) {
      const auto& a = block.at(i, 0, k);
      const auto& b = block.at(i + 1, 0, k);
      hmin = std::min(hmin, std::hypot(b[0] - a[0], std::hypot(b[1] - a[1], b[2] - a[2])));
    }
  const double tol = 1e-6 * hmin;
  auto coincide = [&](int i, int k) {
    const auto& a = block.at(i, 0, k);
    const auto& b = block.at(ni - 1 - i, 0, k);
    return std::hypot(b[0] - a[0], std::hypot(b[1] - a[1], b[2] - a[2])) <= tol;
  };
  // te[k]: the last node of the wake cut in node plane k (counted from i = 0). A plane whose
  // j = 0 line closes on itself everywhere (a collapsed section beyond a wing tip) has
  // te = (ni - 1) / 2: all of it is cut.
  const int all_cut = (ni - 1) / 2;
  std::vector<int> te(nk, -1);
  for (int k = 0; k < nk; ++k) {
    for (int i = 0; i <= all_cut && coincide(i, k); ++i) te[k] = i;
    if (te[k] < 1)
      throw std::runtime_error(fmt::format(
          "{}: not a C-mesh: nodes (i=0, j=0{}) and (i={}, j=0{}) do not coincide (expected a wake cut along j = 0)",
          what, three_d ? fmt::format(", k={}", k) : "", ni - 1, three_d ? fmt::format(", k={}", k) : ""));
    if (te[k] >= all_cut - 1) te[k] = all_cut;
  }
  if (te[0] == all_cut)
    throw std::runtime_error(fmt::format("{}: j = 0 line closes on itself everywhere{}: no airfoil surface found", what,
                                         three_d ? " in the root plane k = 0" : ""));
  // A cell layer's j = 0 face is cut where the nodes coincide with their mirror in both of its
  // planes; the wing must run from the root (k = 0) and, once its sections are collapsed, stay so.
  std::vector<int> layer_te(nck);
  for (int k = 0; k < nck; ++k) layer_te[k] = three_d ? std::min(te[k], te[k + 1]) : te[0];
  for (int k = 1; k < nck; ++k)
    if (layer_te[k - 1] == all_cut && layer_te[k] != all_cut)
      throw std::runtime_error(fmt::format("{}: not a C-H mesh: the wall reappears at k = {} after collapsed sections "
                                           "(expected the wing from the root plane k = 0 to its tip)",
                                           what, k));
  BoundaryLayout L;
  L.te_lower_node = te[0];
  L.te_upper_node = ni - 1 - te[0];
  const int nci = ni - 1, ncj = nj - 1;
  auto seg = [&](int dir, int side, int lo_i, int hi_i, int lo_j, int hi_j, int lo_k, int hi_k, BoundaryKind kind) {
    BoundarySegment s;
    s.dir = dir;
    s.side = side;
    s.lo = {lo_i, lo_j, lo_k};
    s.hi = {hi_i, hi_j, hi_k};
    s.kind = kind;
    L.segments.push_back(s);
  };
  // j = 0: runs of cell layers with the same trailing edge (one run for a 2-D or extruded mesh).
  for (int k0 = 0; k0 < nck;) {
    int k1 = k0 + 1;
    while (k1 < nck && layer_te[k1] == layer_te[k0]) ++k1;
    const int t = layer_te[k0];
    if (t == all_cut) {
      seg(1, 0, 0, nci, 0, 0, k0, k1, BoundaryKind::CMeshCut);
    } else {
      seg(1, 0, 0, t, 0, 0, k0, k1, BoundaryKind::CMeshCut);
      seg(1, 0, t, nci - t, 0, 0, k0, k1, BoundaryKind::Wall);
      seg(1, 0, nci - t, nci, 0, 0, k0, k1, BoundaryKind::CMeshCut);
    }
    k0 = k1;
  }
  seg(1, 1, 0, nci, 0, 0, 0, nck, BoundaryKind::FarField);
  seg(0, 0, 0, 0, 0, ncj, 0, nck, BoundaryKind::FarField);
  seg(0, 1, 0, 0, 0, ncj, 0, nck, BoundaryKind::FarField);
  if (three_d) {
    // The root plane is a symmetry plane (the wall the wing is mounted on, or one end of an
    // extruded section); the far end is the far field beyond a wing tip (C-H), or the other
    // symmetry plane of an extruded section whose wall spans the block (told apart by the last
    // node plane: a collapsed section, or the airfoil).
    seg(2, 0, 0, nci, 0, ncj, 0, 0, BoundaryKind::Symmetry);
    seg(2, 1, 0, nci, 0, ncj, 0, 0, te[nk - 1] == all_cut ? BoundaryKind::FarField : BoundaryKind::Symmetry);
  }
  return L;
}

}  // namespace aeromol::flow
