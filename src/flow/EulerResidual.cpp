#include "flow/EulerResidual.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace aeromol::flow {

namespace {
// Calls f(t) for every cell index t of a boundary segment's tangential range (t[dir] = 0).
template <int Dim, class F> void forEachSegmentCell(const BoundarySegment& s, F&& f) {
  std::array<int, 3> lo = s.lo, hi = s.hi;
  lo[s.dir] = 0;
  hi[s.dir] = 1;
  for (int e = Dim; e < 3; ++e) {
    lo[e] = 0;
    hi[e] = 1;
  }
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) f(std::array<int, 3>{i, j, k});
}
}  // namespace

template <int Dim>
EulerResidual<Dim>::EulerResidual(const mesh::BlockMetrics& metrics, BoundaryLayout layout, FreeStream free_stream,
                                  SpatialScheme scheme)
    : layout_(std::move(layout)), free_stream_(free_stream), scheme_(scheme) {
  if (metrics.dim != Dim) throw std::invalid_argument(fmt::format("EulerResidual<{}>: mesh is {}-D", Dim, metrics.dim));
  cells_ = metrics.cells;
  ncells_ = metrics.cellCount();
  for (int d = 0; d < 3; ++d) pdims_[d] = d < Dim ? static_cast<std::size_t>(cells_[d] + 4) : 1;
  stride_ = {1, pdims_[0], pdims_[0] * pdims_[1]};
  npadded_ = pdims_[0] * pdims_[1] * pdims_[2];
  ghost_donor_.assign(npadded_, -1);
  interior_padded_.resize(ncells_);
  for (int k = 0; k < cells_[2]; ++k)
    for (int j = 0; j < cells_[1]; ++j)
      for (int i = 0; i < cells_[0]; ++i) interior_padded_[metrics.cell(i, j, k)] = padded(i, j, k);

  std::vector<int> covered(npadded_, 0);
  for (const auto& s : layout_.segments) {
    const int d = s.dir;
    if (d >= Dim) continue;
    forEachSegmentCell<Dim>(s, [&](const std::array<int, 3>& t) {
      std::array<int, 3> fidx = t;
      fidx[d] = s.side == 0 ? 0 : cells_[d];
      const std::size_t face = metrics.face(d, fidx[0], fidx[1], fidx[2]);
      if (s.kind == BoundaryKind::Wall) {
        std::array<int, 3> c = t;
        c[d] = s.side == 0 ? 0 : cells_[d] - 1;
        wall_faces_.push_back({d, s.side, face, metrics.cell(c[0], c[1], c[2])});
      }
      for (int g = 1; g <= 2; ++g) {
        std::array<int, 3> gi = t, di = t;
        gi[d] = s.side == 0 ? -g : cells_[d] - 1 + g;
        switch (s.kind) {
          case BoundaryKind::Wall:
          case BoundaryKind::Symmetry:
            di[d] = s.side == 0 ? g - 1 : cells_[d] - g;
            break;
          case BoundaryKind::FarField:
            di[d] = s.side == 0 ? 0 : cells_[d] - 1;
            break;
          case BoundaryKind::CMeshCut:
            if (d != 1 || s.side != 0) throw std::invalid_argument("wake cut must lie on the j-min face");
            di[0] = cells_[0] - 1 - t[0];
            di[1] = g - 1;
            break;
        }
        Ghost gh;
        gh.padded = padded(gi[0], gi[1], gi[2]);
        gh.donor = metrics.cell(di[0], di[1], di[2]);
        gh.kind = s.kind;
        gh.dir = d;
        gh.face = face;
        gh.outward = s.side == 0 ? -1.0 : 1.0;
        if (covered[gh.padded]++)
          throw std::invalid_argument(fmt::format("boundary segments overlap at a ghost of face {}", face));
        ghost_donor_[gh.padded] = static_cast<long>(gh.donor);
        ghosts_.push_back(gh);
      }
    });
  }
  // Wall ghosts' tangential neighbours (the curvature-corrected condition's stencil).
  {
    std::array<std::vector<char>, 3> is_wall;
    for (int d = 0; d < Dim; ++d) is_wall[d].assign(metrics.face_area[d].size(), 0);
    for (const WallFace& w : wall_faces_) is_wall[w.dir][w.face] = 1;
    for (Ghost& g : ghosts_) {
      if (g.kind != BoundaryKind::Wall) continue;
      const auto fd = metrics.faceDims(g.dir);
      const std::array<int, 3> fi = metrics.faceIjk(g.dir, g.face);
      int slot = 0;
      for (int e = 0; e < Dim; ++e) {
        if (e == g.dir) continue;
        auto neighbour = [&](int offset) {
          std::array<int, 3> n = fi;
          n[e] += offset;
          if (n[e] < 0 || n[e] >= fd[e]) return g.face;
          const std::size_t f = metrics.face(g.dir, n[0], n[1], n[2]);
          // A collapsed face (a wing tip's degenerate layer) has no normal to difference.
          const mesh::Vec3& S = metrics.face_area[g.dir][f];
          const mesh::Vec3& S0 = metrics.face_area[g.dir][g.face];
          const double a = S[0] * S[0] + S[1] * S[1] + S[2] * S[2], a0 = S0[0] * S0[0] + S0[1] * S0[1] + S0[2] * S0[2];
          return is_wall[g.dir][f] && a > 1e-16 * a0 ? f : g.face;
        };
        const std::size_t lo = neighbour(-1), hi = neighbour(+1);
        if (lo == hi) continue;  // the wall is one face wide in this direction
        g.tangent_lo[slot] = lo;
        g.tangent_hi[slot] = hi;
        ++slot;
      }
      g.tangents = slot;
      const mesh::Vec3& S = metrics.face_area[g.dir][g.face];
      const mesh::Vec3& xc = metrics.cell_center[g.donor];
      const mesh::Vec3& xf = metrics.face_center[g.dir][g.face];
      double area = 0.0, along = 0.0;
      for (int d = 0; d < Dim; ++d) {
        area += S[d] * S[d];
        along += (xc[d] - xf[d]) * S[d];
      }
      g.depth = -g.outward * along / std::sqrt(area);
    }
  }
  // Every boundary face must have been given a condition.
  for (int d = 0; d < Dim; ++d)
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < (Dim == 3 ? cells_[2] : 1); ++k)
        for (int j = 0; j < cells_[1]; ++j)
          for (int i = 0; i < cells_[0]; ++i) {
            std::array<int, 3> t{i, j, k};
            if (t[d] != 0) continue;
            t[d] = side == 0 ? -1 : cells_[d];
            if (!covered[padded(t[0], t[1], t[2])]) {
              const char* dn[] = {"i", "j", "k"};
              throw std::invalid_argument(
                  fmt::format("boundary layout: no condition on the {}-{} face at cell ({}, {}, {})", dn[d],
                              side == 0 ? "min" : "max", i, j, k));
            }
          }
  if (scheme_.far_field == FarFieldState::PointVortex) {
    if (Dim != 2) throw std::invalid_argument("scheme.far_field = point-vortex: the point vortex is a 2-D far field");
    if (!(free_stream_.mach > 0.0 && free_stream_.mach < 1.0))
      throw std::invalid_argument(
          fmt::format("scheme.far_field = point-vortex needs a subsonic free stream, 0 < flow.mach < 1 (got {})",
                      free_stream_.mach));
    if (wall_faces_.empty()) throw std::invalid_argument("scheme.far_field = point-vortex: the grid has no wall");
    // The circulation's derivatives are taken one wall-normal layer at a time: every wall face
    // must have its own cell.
    std::vector<std::size_t> cells;
    for (const WallFace& w : wall_faces_) {
      cells.push_back(w.cell);
      // The lift must not read far-field ghosts (it is computed before them).
      if (cells_[w.dir] < 2)
        throw std::invalid_argument(
            "scheme.far_field = point-vortex: the grid needs two cells between wall and far field");
    }
    std::sort(cells.begin(), cells.end());
    if (std::adjacent_find(cells.begin(), cells.end()) != cells.end())
      throw std::invalid_argument("scheme.far_field = point-vortex: two wall faces share a cell");
    // The vortex sits at the quarter chord of the wall as given (leading edge = smallest x, trailing
    // edge = largest x of the wall faces' centres); it stays there when the wall moves.
    const mesh::Vec3* le = nullptr;
    const mesh::Vec3* te = nullptr;
    for (const WallFace& w : wall_faces_) {
      const mesh::Vec3& x = metrics.face_center[w.dir][w.face];
      if (!le || x[0] < (*le)[0]) le = &x;
      if (!te || x[0] > (*te)[0]) te = &x;
    }
    vortex_.enabled = true;
    vortex_.x = (*le)[0] + 0.25 * ((*te)[0] - (*le)[0]);
    vortex_.y = (*le)[1] + 0.25 * ((*te)[1] - (*le)[1]);
    vortex_.beta = std::sqrt(1.0 - free_stream_.mach * free_stream_.mach);
  }
  {
    const auto w = free_stream_.template primitive<Dim>();
    primToCons<Dim>(w.data(), free_stream_.gamma, free_stream_conserved_.data());
  }
  if (scheme_.sponge.enabled()) buildSponge(metrics);
}

template <int Dim> void EulerResidual<Dim>::buildSponge(const mesh::BlockMetrics& metrics) {
  const SpongeLayer& sp = scheme_.sponge;
  if (!(sp.exponent >= 0.0))
    throw std::invalid_argument(fmt::format("sponge layer: exponent must be >= 0 (got {})", sp.exponent));
  if (scheme_.far_field == FarFieldState::PointVortex)
    throw std::invalid_argument(
        "sponge layer: it relaxes towards the uniform free stream, which the point-vortex far field does not impose");
  // Distance of each cell from the far field along the grid lines that end on a far-field face:
  // the face centre to the first cell centre, then centre to centre, inwards. The smallest over
  // the far-field faces whose lines reach the cell (on a C-mesh the outer boundary's j-lines and
  // the two outflow faces' i-lines).
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(ncells_, inf);
  auto length = [](const mesh::Vec3& a, const mesh::Vec3& b) {
    double s = 0.0;
    for (int d = 0; d < 3; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
    return std::sqrt(s);
  };
  for (const auto& s : layout_.segments) {
    if (s.kind != BoundaryKind::FarField || s.dir >= Dim) continue;
    const int d = s.dir;
    forEachSegmentCell<Dim>(s, [&](std::array<int, 3> t) {
      t[d] = s.side == 0 ? 0 : cells_[d];
      const mesh::Vec3* previous = &metrics.face_center[d][metrics.face(d, t[0], t[1], t[2])];
      double along = 0.0;
      for (int m = 0; m < cells_[d]; ++m) {
        t[d] = s.side == 0 ? m : cells_[d] - 1 - m;
        const std::size_t c = metrics.cell(t[0], t[1], t[2]);
        along += length(*previous, metrics.cell_center[c]);
        if (along >= sp.length) break;
        dist[c] = std::min(dist[c], along);
        previous = &metrics.cell_center[c];
      }
    });
  }
  for (std::size_t c = 0; c < ncells_; ++c)
    if (dist[c] < sp.length)
      sponge_cells_.emplace_back(
          c, sp.strength * std::pow((sp.length - dist[c]) / sp.length, sp.exponent) * metrics.volume[c]);
}

template <int Dim>
template <class T>
void EulerResidual<Dim>::curvatureCorrectGhost(const mesh::BlockMetrics& geom, const Ghost& g, const double* n,
                                               const T* Wd, const T& un, const T& urel, T* Wg) const {
  using std::pow;
  const double gamma = free_stream_.gamma;
  // Unit normal of a wall face of this ghost's side, pointing out of the domain (into the body).
  auto unit = [&](std::size_t f, double* out) {
    const mesh::Vec3& S = geom.face_area[g.dir][f];
    double a = 0.0;
    for (int d = 0; d < Dim; ++d) a += S[d] * S[d];
    a = std::sqrt(a);
    for (int d = 0; d < Dim; ++d) out[d] = g.outward * S[d] / a;
  };
  T vt[Dim];
  T vt2 = T(0.0);
  for (int d = 0; d < Dim; ++d) {
    vt[d] = Wd[1 + d] - un * n[d];
    vt2 += vt[d] * vt[d];
  }
  // Derivative of the normal along V_t from the neighbouring faces: V_t = sum_s a_s e_s over the
  // tangential centre differences e_s (least squares in 3-D), then D_{V_t} n = sum_s a_s dn_s.
  double e[2][Dim], dn[2][Dim];
  for (int s = 0; s < g.tangents; ++s) {
    double nl[Dim], nh[Dim];
    unit(g.tangent_lo[s], nl);
    unit(g.tangent_hi[s], nh);
    const mesh::Vec3& cl = geom.face_center[g.dir][g.tangent_lo[s]];
    const mesh::Vec3& ch = geom.face_center[g.dir][g.tangent_hi[s]];
    for (int d = 0; d < Dim; ++d) {
      e[s][d] = ch[d] - cl[d];
      dn[s][d] = nh[d] - nl[d];
    }
  }
  T coef[2] = {T(0.0), T(0.0)};
  if (g.tangents == 1) {
    double ee = 0.0;
    T ve = T(0.0);
    for (int d = 0; d < Dim; ++d) {
      ee += e[0][d] * e[0][d];
      ve += vt[d] * e[0][d];
    }
    coef[0] = ve / ee;
  } else {
    double m00 = 0.0, m01 = 0.0, m11 = 0.0;
    T b0 = T(0.0), b1 = T(0.0);
    for (int d = 0; d < Dim; ++d) {
      m00 += e[0][d] * e[0][d];
      m01 += e[0][d] * e[1][d];
      m11 += e[1][d] * e[1][d];
      b0 += vt[d] * e[0][d];
      b1 += vt[d] * e[1][d];
    }
    const double det = m00 * m11 - m01 * m01;
    coef[0] = (m11 * b0 - m01 * b1) / det;
    coef[1] = (m00 * b1 - m01 * b0) / det;
  }
  // n points into the body, so -D_{V_t} n . V_t is V_t^2 kappa (kappa > 0 on a convex wall), and
  // the normal-momentum balance gives dp/dn_fluid = rho V_t^2 kappa.
  T dpdn = T(0.0);
  for (int d = 0; d < Dim; ++d) {
    T dnd = T(0.0);
    for (int s = 0; s < g.tangents; ++s) dnd += coef[s] * dn[s][d];
    dpdn -= Wd[0] * dnd * vt[d];
  }
  // The ghost's pressure ratio, kept above kMinRatio: a transient that reaches it is far outside
  // the correction's (small-cell) range, and the floor only keeps the ghost state physical.
  constexpr double kMinRatio = 0.25;
  T ratio = 1.0 - 2.0 * g.depth * dpdn / Wd[Dim + 1];
  if (re(ratio) < kMinRatio) ratio = T(kMinRatio);
  const T pg = Wd[Dim + 1] * ratio;
  const T rhog = Wd[0] * pow(ratio, 1.0 / gamma);  // the donor's entropy
  // The donor's total enthalpy: the tangential speed takes up the change in enthalpy
  // gamma/(gamma-1) p/rho; the relative normal velocity stays mirrored.
  const T ung = un - 2.0 * urel;
  T vd2 = T(0.0);
  for (int d = 0; d < Dim; ++d) vd2 += Wd[1 + d] * Wd[1 + d];
  const T target = vd2 + 2.0 * gamma / (gamma - 1.0) * (Wd[Dim + 1] / Wd[0] - pg / rhog);
  T scale = T(1.0);
  const T scale2 = (target - ung * ung) / vt2;
  if (re(vt2) > 1e-24 && re(scale2) > 0.0) scale = csqrt(scale2);
  Wg[0] = rhog;
  for (int d = 0; d < Dim; ++d) Wg[1 + d] = ung * n[d] + scale * vt[d];
  Wg[Dim + 1] = pg;
}

template <int Dim>
template <class T>
void EulerResidual<Dim>::fillGhosts(const mesh::BlockMetrics& geom, T* W, bool far_field, const T& circulation) const {
  const double gamma = free_stream_.gamma;
  const auto winf = free_stream_.template primitive<Dim>();
  const double ainf = 1.0;
  const double entropy_inf = winf[Dim + 1] / std::pow(winf[0], gamma);
  // Ghosts are distinct cells that read only interior donors: independent of each other.
  const long nghosts = static_cast<long>(ghosts_.size());
#pragma omp parallel for schedule(static)
  for (long gi = 0; gi < nghosts; ++gi) {
    const Ghost& g = ghosts_[static_cast<std::size_t>(gi)];
    if ((g.kind == BoundaryKind::FarField) != far_field) continue;
    const T* Wd = W + interior_padded_[g.donor] * Nv;
    T* Wg = W + g.padded * Nv;
    if (g.kind == BoundaryKind::CMeshCut) {
      for (int v = 0; v < Nv; ++v) Wg[v] = Wd[v];
      continue;
    }
    const mesh::Vec3& S = geom.face_area[g.dir][g.face];
    double area = 0.0;
    for (int d = 0; d < Dim; ++d) area += S[d] * S[d];
    area = std::sqrt(area);
    double n[Dim];
    for (int d = 0; d < Dim; ++d) n[d] = g.outward * S[d] / area;
    const double vn = g.outward * geom.face_grid_flux[g.dir][g.face] / area;
    if (g.kind == BoundaryKind::Wall || g.kind == BoundaryKind::Symmetry) {
      // Mirror the velocity relative to the moving wall: the relative normal velocity changes sign.
      T un = T(0.0);
      for (int d = 0; d < Dim; ++d) un += Wd[1 + d] * n[d];
      const T urel = un - (g.kind == BoundaryKind::Wall ? vn : 0.0);
      Wg[0] = Wd[0];
      for (int d = 0; d < Dim; ++d) Wg[1 + d] = Wd[1 + d] - 2.0 * urel * n[d];
      Wg[Dim + 1] = Wd[Dim + 1];
      if (g.kind == BoundaryKind::Wall && scheme_.wall == WallCondition::CurvatureCorrected && g.tangents > 0)
        curvatureCorrectGhost(geom, g, n, Wd, un, urel, Wg);
      continue;
    }
    // Characteristic far field: Riemann invariants along the outward normal, relative to the grid,
    // against the exterior state `we` (primitive) with sound speed `ae`: the free stream (S =
    // double), or the free stream plus the point vortex (S = T, it depends on the circulation).
    // The exterior is isentropic in both cases, so its entropy is the free stream's.
    auto characteristic = [&](const auto* we, const auto ae) {
      using S = std::decay_t<decltype(ae)>;
      const T rho = Wd[0], p = Wd[Dim + 1];
      const T a = csqrt(gamma * p / rho);
      T un = T(0.0);
      S un_inf = S(0.0);
      for (int d = 0; d < Dim; ++d) {
        un += Wd[1 + d] * n[d];
        un_inf += we[1 + d] * n[d];
      }
      const T ur = un - vn;
      const S ur_inf = un_inf - vn;
      if (re(ur) <= -re(a)) {  // supersonic inflow
        for (int v = 0; v < Nv; ++v) Wg[v] = T(we[v]);
        return;
      }
      if (re(ur) >= re(a)) {  // supersonic outflow
        for (int v = 0; v < Nv; ++v) Wg[v] = Wd[v];
        return;
      }
      const T rplus = ur + 2.0 * a / (gamma - 1.0);
      const S rminus = ur_inf - 2.0 * ae / (gamma - 1.0);
      const T ub = 0.5 * (rplus + rminus);
      const T ab = 0.25 * (gamma - 1.0) * (rplus - rminus);
      // Entropy and tangential velocity: the exterior's where the flow enters, the interior's where
      // it leaves; within the blend band a C1 mix (weight of the interior 0 at ub = -width ab, 1 at
      // ub = +width ab).
      T outflow;
      const double width = scheme_.far_field_blend;
      if (width > 0.0 && re(ab) > 0.0) {
        const T t = 0.5 * (1.0 + ub / (width * ab));
        outflow = re(t) <= 0.0 ? T(0.0) : re(t) >= 1.0 ? T(1.0) : t * t * (3.0 - 2.0 * t);
      } else {
        outflow = re(ub) < 0.0 ? T(0.0) : T(1.0);
      }
      // Outside the band one side alone, so that the other's values are neither computed nor mixed in.
      auto side = [&](const auto& exterior, const auto& interior) -> T {
        if (re(outflow) == 0.0) return T(exterior());
        if (re(outflow) == 1.0) return T(interior());
        return (1.0 - outflow) * exterior() + outflow * interior();
      };
      const T entropy = side([&] { return T(entropy_inf); }, [&] { return T(p / pow(rho, gamma)); });
      T ut[Dim];
      for (int d = 0; d < Dim; ++d)
        ut[d] = side([&] { return T(we[1 + d] - un_inf * n[d]); }, [&] { return T(Wd[1 + d] - un * n[d]); });
      using std::pow;
      const T rhob = pow(ab * ab / (gamma * entropy), 1.0 / (gamma - 1.0));
      Wg[0] = rhob;
      for (int d = 0; d < Dim; ++d) Wg[1 + d] = ut[d] + (ub + vn) * n[d];
      Wg[Dim + 1] = rhob * ab * ab / gamma;
    };
    if constexpr (Dim == 2) {
      if (vortex_.enabled) {
        // Compressible point vortex of circulation Gamma (clockwise positive, lift = rho U Gamma) at
        // the quarter chord, in Prandtl-Glauert-stretched coordinates; the speed of sound from the
        // free stream's total enthalpy, density and pressure isentropic.
        const mesh::Vec3& xf = geom.face_center[g.dir][g.face];
        const double dx = xf[0] - vortex_.x, dy = xf[1] - vortex_.y;
        const double r = std::sqrt(dx * dx + dy * dy), theta = std::atan2(dy, dx);
        const double alpha = free_stream_.alpha_deg * M_PI / 180.0, mach = free_stream_.mach;
        const double st = std::sin(theta - alpha);
        const T k = circulation * (vortex_.beta / (2.0 * M_PI * r * (1.0 - mach * mach * st * st)));
        T we[Nv];
        we[1] = T(winf[1]) + k * std::sin(theta);
        we[2] = T(winf[2]) - k * std::cos(theta);
        const T a2 = 1.0 + 0.5 * (gamma - 1.0) * (mach * mach - (we[1] * we[1] + we[2] * we[2]));
        using std::pow;
        we[0] = pow(a2, 1.0 / (gamma - 1.0));
        we[3] = we[0] * a2 / gamma;
        characteristic(we, csqrt(a2));
        continue;
      }
    }
    characteristic(winf.data(), ainf);
  }
}

template <int Dim>
template <class T>
void EulerResidual<Dim>::circulationShares(const mesh::BlockMetrics& geom, const T* W, std::vector<T>& share) const {
  const double alpha = free_stream_.alpha_deg * M_PI / 180.0;
  const double p_inf = free_stream_.pressure();
  share.assign(wall_faces_.size(), T(0.0));
  for (std::size_t w = 0; w < wall_faces_.size(); ++w) {
    const WallFace& wf = wall_faces_[w];
    T F[Nv];
    wallFaceFlux(geom, W, w, F);
    // The wall pressure is the wall flux's normal momentum (the lift of flow::integrateForces);
    // the free-stream pressure is taken off (its integral vanishes only on a closed wall).
    const double outward = wf.side == 0 ? -1.0 : 1.0;
    const mesh::Vec3& S = geom.face_area[wf.dir][wf.face];
    double area = 0.0;
    for (int d = 0; d < Dim; ++d) area += S[d] * S[d];
    area = std::sqrt(area);
    const double nx = -outward * S[0] / area, ny = -outward * S[1] / area;  // out of the body
    const T pn = -(F[1] * nx + F[2] * ny);                                  // p_w |S|
    const T dp = pn - p_inf * area;
    share[w] = (dp * nx * std::sin(alpha) - dp * ny * std::cos(alpha)) / free_stream_.mach;  // rho_inf 1, U_inf M
  }
}

template <int Dim> double EulerResidual<Dim>::circulation(const mesh::BlockMetrics& geom, const double* U) const {
  if (!vortex_.enabled) return 0.0;
  ResidualWorkspace<double> ws;
  const double* W = paddedPrimitive(geom, U, ws, false);
  std::vector<double> share;
  circulationShares(geom, W, share);
  double sum = 0.0;
  for (double x : share) sum += x;
  return sum;
}

template <int Dim>
std::vector<double> EulerResidual<Dim>::circulationColumn(const mesh::BlockMetrics& geom, const double* U) const {
  std::vector<double> col(size(), 0.0);
  if (!vortex_.enabled) return col;
  constexpr double h = 1e-30;
  std::vector<Complex> Uc(U, U + size()), Rc(size());
  const Complex gamma(circulation(geom, U), h);
  ResidualWorkspace<Complex> ws;
  evaluate(geom, Uc.data(), Rc.data(), ws, &gamma);
  for (std::size_t i = 0; i < size(); ++i) col[i] = Rc[i].imag() / h;
  return col;
}

template <int Dim>
std::vector<std::pair<std::size_t, double>> EulerResidual<Dim>::circulationGradient(const mesh::BlockMetrics& geom,
                                                                                    const double* U) const {
  std::vector<std::pair<std::size_t, double>> grad;
  if (!vortex_.enabled) return grad;
  constexpr double h = 1e-30;
  // A wall face's flux reads the cells of its own wall-normal line only (layer 0 at first order,
  // layers 0 and 1 with MUSCL): perturbing one layer of every line at once gives each face's
  // derivative with respect to its own cell of that layer.
  const int layers = scheme_.reconstruction.order == 1 ? 1 : 2;
  std::vector<Complex> Uc(size());
  std::vector<Complex> share;
  ResidualWorkspace<Complex> ws;
  for (int l = 0; l < layers; ++l) {
    std::vector<std::size_t> cell(wall_faces_.size());
    for (std::size_t w = 0; w < wall_faces_.size(); ++w) {
      const WallFace& wf = wall_faces_[w];
      const auto ijk = geom.cellIjk(wf.cell);
      std::array<int, 3> c{ijk.i, ijk.j, ijk.k};
      c[wf.dir] += wf.side == 0 ? l : -l;
      cell[w] = geom.cell(c[0], c[1], c[2]);
    }
    for (int v = 0; v < Nv; ++v) {
      for (std::size_t i = 0; i < size(); ++i) Uc[i] = Complex(U[i], 0.0);
      for (std::size_t c : cell) Uc[c * Nv + v] += Complex(0.0, h);
      const Complex* W = paddedPrimitive(geom, Uc.data(), ws, false);
      circulationShares(geom, W, share);
      for (std::size_t w = 0; w < wall_faces_.size(); ++w) grad.emplace_back(cell[w] * Nv + v, share[w].imag() / h);
    }
  }
  return grad;
}

template <int Dim>
template <class T>
void EulerResidual<Dim>::faceFlux(const mesh::BlockMetrics& geom, const T* W, int d, std::size_t f, std::size_t pl,
                                  T* F) const {
  const std::size_t st = stride_[d];
  const std::size_t pr = pl + st;
  const auto& rec = scheme_.reconstruction;
  T WL[Nv], WR[Nv];
  const T* wl = W + pl * Nv;
  const T* wr = W + pr * Nv;
  if (rec.order == 1) {
    for (int v = 0; v < Nv; ++v) {
      WL[v] = wl[v];
      WR[v] = wr[v];
    }
  } else {
    const T* wll = W + (pl - st) * Nv;
    const T* wrr = W + (pr + st) * Nv;
    for (int v = 0; v < Nv; ++v) {
      WL[v] = rec.face(wll[v], wl[v], wr[v]);
      WR[v] = rec.face(wrr[v], wr[v], wl[v]);
    }
    // Keep density and pressure positive: fall back to first order on this face if needed.
    if (re(WL[0]) <= 0.0 || re(WR[0]) <= 0.0 || re(WL[Nv - 1]) <= 0.0 || re(WR[Nv - 1]) <= 0.0) {
      for (int v = 0; v < Nv; ++v) {
        WL[v] = wl[v];
        WR[v] = wr[v];
      }
    }
  }
  const auto fg = FaceGeometry<Dim>::make(geom.face_area[d][f].data(), geom.face_grid_flux[d][f]);
  if (scheme_.flux == FluxScheme::VanLeer)
    vanLeerFlux<Dim>(WL, WR, fg, free_stream_.gamma, F);
  else
    roeFlux<Dim>(WL, WR, fg, free_stream_.gamma, scheme_.entropy_fix, F);
}

template <int Dim>
template <class T>
const T* EulerResidual<Dim>::paddedPrimitive(const mesh::BlockMetrics& geom, const T* U, ResidualWorkspace<T>& ws,
                                             bool with_far_field, const T* frozen_circulation) const {
  ws.primitive.assign(npadded_ * Nv, T(1.0));
  T* W = ws.primitive.data();
  const long n = static_cast<long>(ncells_);
#pragma omp parallel for schedule(static)
  for (long c = 0; c < n; ++c) consToPrim<Dim>(U + c * Nv, free_stream_.gamma, W + interior_padded_[c] * Nv);
  fillGhosts(geom, W, false, T(0.0));
  if (with_far_field) {
    // The far-field ghosts come last: with the point vortex they depend on the wall's lift.
    T gamma = T(0.0);
    if (vortex_.enabled) {
      if (frozen_circulation) {
        gamma = *frozen_circulation;
      } else {
        std::vector<T> share;
        circulationShares(geom, W, share);
        for (const T& x : share) gamma += x;
      }
    }
    fillGhosts(geom, W, true, gamma);
  }
  return W;
}

template <int Dim>
template <class T>
void EulerResidual<Dim>::evaluate(const mesh::BlockMetrics& geom, const T* U, T* R, ResidualWorkspace<T>& ws,
                                  const T* frozen_circulation) const {
  const T* W = paddedPrimitive(geom, U, ws, true, frozen_circulation);
  std::fill(R, R + ncells_ * Nv, T(0.0));
  // Faces of direction d are visited line by line along d, the lines shared among the threads: a
  // line's faces touch only that line's cells, and each cell receives its fluxes in the same order
  // as a serial sweep, so the residual is bitwise the same for any number of threads.
  for (int d = 0; d < Dim; ++d) {
    const auto fd = geom.faceDims(d);
    const int a = (d + 1) % 3, b = (d + 2) % 3;
    const long nlines = static_cast<long>(fd[a]) * fd[b];
#pragma omp parallel for schedule(static)
    for (long line = 0; line < nlines; ++line) {
      std::array<int, 3> idx{0, 0, 0};
      idx[a] = static_cast<int>(line % fd[a]);
      idx[b] = static_cast<int>(line / fd[a]);
      T F[Nv];
      for (int m = 0; m < fd[d]; ++m) {
        idx[d] = m;
        std::array<int, 3> left = idx;
        left[d] -= 1;
        const std::size_t f = geom.face(d, idx[0], idx[1], idx[2]);
        faceFlux(geom, W, d, f, padded(left[0], left[1], left[2]), F);
        if (left[d] >= 0) {
          T* r = R + geom.cell(left[0], left[1], left[2]) * Nv;
          for (int v = 0; v < Nv; ++v) r[v] += F[v];
        }
        if (left[d] + 1 < cells_[d]) {
          std::array<int, 3> right = left;
          right[d] += 1;
          T* r = R + geom.cell(right[0], right[1], right[2]) * Nv;
          for (int v = 0; v < Nv; ++v) r[v] -= F[v];
        }
      }
    }
  }
  // The sponge layer's relaxation towards the free stream (SpongeLayer).
  for (const auto& [c, k] : sponge_cells_)
    for (int v = 0; v < Nv; ++v) R[c * Nv + v] += k * (U[c * Nv + v] - free_stream_conserved_[v]);
}

template <int Dim> void EulerResidual<Dim>::evaluate(const mesh::BlockMetrics& geom, const double* U, double* R) const {
  ResidualWorkspace<double> ws;
  evaluate(geom, U, R, ws);
}

template <int Dim>
template <class T>
void EulerResidual<Dim>::wallFluxes(const mesh::BlockMetrics& geom, const T* U, std::vector<T>& flux) const {
  ResidualWorkspace<T> ws;
  const T* W = paddedPrimitive(geom, U, ws);
  flux.assign(wall_faces_.size() * Nv, T(0.0));
  for (std::size_t w = 0; w < wall_faces_.size(); ++w) wallFaceFlux(geom, W, w, &flux[w * Nv]);
}

template <int Dim>
template <class T>
void EulerResidual<Dim>::wallFaceFlux(const mesh::BlockMetrics& geom, const T* W, std::size_t w, T* flux) const {
  const WallFace& wf = wall_faces_[w];
  const auto ijk = geom.cellIjk(wf.cell);
  std::array<int, 3> left{ijk.i, ijk.j, ijk.k};
  if (wf.side == 0) left[wf.dir] -= 1;
  T F[Nv];
  faceFlux(geom, W, wf.dir, wf.face, padded(left[0], left[1], left[2]), F);
  const double outward = wf.side == 0 ? -1.0 : 1.0;
  for (int v = 0; v < Nv; ++v) flux[v] = outward * F[v];
}

template <int Dim>
std::vector<double> EulerResidual<Dim>::boundaryFluxSum(const mesh::BlockMetrics& geom, const double* U) const {
  ResidualWorkspace<double> ws;
  const double* W = paddedPrimitive(geom, U, ws);
  std::vector<double> sum(Nv, 0.0);
  for (const Ghost& g : ghosts_) {
    if (g.kind == BoundaryKind::CMeshCut) continue;
    // One face per ghost column: take layer 1 only (the ghost adjacent to the face).
    std::array<int, 3> left = geom.faceIjk(g.dir, g.face);
    left[g.dir] -= 1;
    const std::size_t pl = padded(left[0], left[1], left[2]);
    const std::size_t layer1 = g.outward < 0 ? pl : pl + stride_[g.dir];
    if (g.padded != layer1) continue;
    double F[Nv];
    faceFlux(geom, W, g.dir, g.face, pl, F);
    for (int v = 0; v < Nv; ++v) sum[v] += g.outward * F[v];
  }
  return sum;
}

template <int Dim> std::vector<std::vector<std::size_t>> EulerResidual<Dim>::dependencyStencil(int radius) const {
  std::vector<std::vector<std::size_t>> dep(ncells_);
  mesh::BlockMetrics idx;
  idx.cells = cells_;
  for (std::size_t c = 0; c < ncells_; ++c) {
    const auto ijk = idx.cellIjk(c);
    auto& s = dep[c];
    s.push_back(c);
    for (int d = 0; d < Dim; ++d)
      for (int o = -radius; o <= radius; ++o) {
        if (o == 0) continue;
        std::array<int, 3> n{ijk.i, ijk.j, ijk.k};
        n[d] += o;
        if (n[d] >= 0 && n[d] < cells_[d]) {
          s.push_back(idx.cell(n[0], n[1], n[2]));
        } else if (n[d] >= -2 && n[d] < cells_[d] + 2) {
          const long donor = ghost_donor_[padded(n[0], n[1], n[2])];
          if (donor >= 0) s.push_back(static_cast<std::size_t>(donor));
        }
      }
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
  }
  return dep;
}

template <int Dim>
void EulerResidual<Dim>::spectralRadius(const mesh::BlockMetrics& geom, const double* U,
                                        std::vector<double>& lambda) const {
  lambda.assign(ncells_, 0.0);
  const double gamma = free_stream_.gamma;
  for (std::size_t c = 0; c < ncells_; ++c) {
    double W[Nv];
    consToPrim<Dim>(U + c * Nv, gamma, W);
    const double a = std::sqrt(gamma * W[Dim + 1] / W[0]);
    const auto ijk = geom.cellIjk(c);
    double lam = 0.0;
    for (int d = 0; d < Dim; ++d) {
      std::array<int, 3> lo{ijk.i, ijk.j, ijk.k}, hi = lo;
      hi[d] += 1;
      const std::size_t fl = geom.face(d, lo[0], lo[1], lo[2]), fh = geom.face(d, hi[0], hi[1], hi[2]);
      double un = 0.0, s2 = 0.0;
      for (int e = 0; e < Dim; ++e) {
        const double S = 0.5 * (geom.face_area[d][fl][e] + geom.face_area[d][fh][e]);
        un += W[1 + e] * S;
        s2 += S * S;
      }
      const double g = 0.5 * (geom.face_grid_flux[d][fl] + geom.face_grid_flux[d][fh]);
      lam += std::fabs(un - g) + a * std::sqrt(s2);
    }
    lambda[c] = lam;
  }
}

template <int Dim> std::vector<double> EulerResidual<Dim>::freeStreamState() const {
  std::vector<double> U(size());
  for (std::size_t c = 0; c < ncells_; ++c)
    for (int v = 0; v < Nv; ++v) U[c * Nv + v] = free_stream_conserved_[v];
  return U;
}

template class EulerResidual<2>;
template class EulerResidual<3>;
template void EulerResidual<2>::evaluate<double>(const mesh::BlockMetrics&, const double*, double*,
                                                 ResidualWorkspace<double>&, const double*) const;
template void EulerResidual<2>::evaluate<Complex>(const mesh::BlockMetrics&, const Complex*, Complex*,
                                                  ResidualWorkspace<Complex>&, const Complex*) const;
template void EulerResidual<3>::evaluate<double>(const mesh::BlockMetrics&, const double*, double*,
                                                 ResidualWorkspace<double>&, const double*) const;
template void EulerResidual<3>::evaluate<Complex>(const mesh::BlockMetrics&, const Complex*, Complex*,
                                                  ResidualWorkspace<Complex>&, const Complex*) const;
template void EulerResidual<2>::wallFluxes<double>(const mesh::BlockMetrics&, const double*,
                                                   std::vector<double>&) const;
template void EulerResidual<2>::wallFluxes<Complex>(const mesh::BlockMetrics&, const Complex*,
                                                    std::vector<Complex>&) const;
template void EulerResidual<3>::wallFluxes<double>(const mesh::BlockMetrics&, const double*,
                                                   std::vector<double>&) const;
template void EulerResidual<3>::wallFluxes<Complex>(const mesh::BlockMetrics&, const Complex*,
                                                    std::vector<Complex>&) const;

}  // namespace aeromol::flow
