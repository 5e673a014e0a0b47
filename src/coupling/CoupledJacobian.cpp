#include "coupling/CoupledJacobian.hpp"

#include <map>

#include "coupling/MonolithicAeroelasticSystem.hpp"
#include "flow/Surface.hpp"
#include "time/Colouring.hpp"

#include <algorithm>
#include <map>
#include <cmath>
#include <stdexcept>

namespace aeromol::coupling {

namespace {
constexpr double kComplexStep = 1.0e-30;
// Central-difference steps. Node coordinates: a fraction of the node's shortest edge, so that the
// truncation error (h/edge)^2 ~ 1e-10 and the round-off eps |X| / h stay far below 1e-6. Modal
// amplitudes: the same displacement of the node that moves most; modal velocities: a grid speed of
// 1e-6 a_inf.
constexpr double kNodeStepFraction = 1.0e-5;
constexpr double kGridSpeedStep = 1.0e-6;

}  // namespace

template <int Dim>
CoupledJacobian<Dim>::CoupledJacobian(const MonolithicAeroelasticSystem<Dim>& system,
                                      const flow::EulerResidual<Dim>& flow_scheme)
    : system_(system), flow_scheme_(flow_scheme), assembler_(flow_scheme) {
  const auto& s = system_;
  const std::size_t ncells = s.ncells_, m = s.modes_, nslots = s.free_nodes_.size();
  const std::size_t n = s.size();
  const auto& ref = s.reference_;
  const std::array<int, 3> nd = ref.dims();
  const std::array<int, 3> cells{nd[0] - 1, nd[1] - 1, Dim == 3 ? nd[2] - 1 : 1};
  auto cellIndex = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(cells[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(k));
  };

  const int radius = s.residual_.scheme().reconstruction.stencilRadius();
  // Free-node slots: the cells around each of their nodes, and the shortest adjacent edge.
  slot_cells_.assign(nslots, {});
  slot_step_.assign(nslots, 1e300);
  double shortest_edge = 1e300;
  const auto& x0 = ref.nodes();
  for (int k = 0; k < nd[2]; ++k)
    for (int j = 0; j < nd[1]; ++j)
      for (int i = 0; i < nd[0]; ++i) {
        const std::size_t node = ref.index(i, j, k);
        double edge = 1e300;
        const int nb[3][2] = {{i - 1, i + 1}, {j - 1, j + 1}, {k - 1, k + 1}};
        for (int d = 0; d < Dim; ++d)
          for (int o : nb[d]) {
            if (o < 0 || o >= nd[d]) continue;
            std::array<int, 3> p{i, j, k};
            p[d] = o;
            const auto& a = x0[node];
            const auto& b = x0[ref.index(p[0], p[1], p[2])];
            const double len = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                         (a[2] - b[2]) * (a[2] - b[2]));
            if (len > 0) edge = std::min(edge, len);
          }
        shortest_edge = std::min(shortest_edge, edge);
        const long slot = s.free_slot_[node];
        if (slot < 0) continue;
        auto& sc = slot_cells_[static_cast<std::size_t>(slot)];
        const std::array<int, 3> at{i, j, k};
        for (int ck = (Dim == 3 ? k - 1 : 0); ck <= (Dim == 3 ? k : 0); ++ck)
          for (int cj = j - 1; cj <= j; ++cj)
            for (int ci = i - 1; ci <= i; ++ci) {
              if (ci < 0 || ci >= cells[0] || cj < 0 || cj >= cells[1] || ck < 0 || ck >= cells[2]) continue;
              sc.push_back(cellIndex(ci, cj, ck));
              // A free node on a boundary plane (a symmetry plane in 3-D, the wake cut in 2-D) also
              // moves that boundary's face normal, which mirror ghosts use: the cells that read
              // those ghosts, up to the stencil radius inwards, depend on it too.
              for (int d = 0; d < Dim; ++d) {
                if (at[d] != 0 && at[d] != nd[d] - 1) continue;
                const int inward = at[d] == 0 ? 1 : -1;
                for (int o = 1; o < radius; ++o) {
                  std::array<int, 3> c{ci, cj, ck};
                  c[d] += inward * o;
                  if (c[d] >= 0 && c[d] < cells[d]) sc.push_back(cellIndex(c[0], c[1], c[2]));
                }
              }
            }
        slot_step_[static_cast<std::size_t>(slot)] = std::min(slot_step_[static_cast<std::size_t>(slot)], edge);
      }
  std::vector<std::vector<std::size_t>> cell_slots(ncells);
  for (std::size_t k = 0; k < nslots; ++k) {
    auto& sc = slot_cells_[k];
    std::sort(sc.begin(), sc.end());
    sc.erase(std::unique(sc.begin(), sc.end()), sc.end());
    for (std::size_t c : sc) cell_slots[c].push_back(k);
    slot_step_[k] *= kNodeStepFraction;
  }
  std::size_t node_colours = 0;
  const std::vector<int> slot_colour = time::greedyColouring(slot_cells_, ncells, node_colours);
  for (std::size_t c = 0; c < node_colours; ++c)
    for (int a = 0; a < Dim; ++a) {
      NodeGroup g;
      g.component = a;
      for (std::size_t k = 0; k < nslots; ++k)
        if (slot_colour[k] == static_cast<int>(c)) g.slots.push_back(k);
      node_groups_.push_back(std::move(g));
    }

  // Modal columns: steps that move the most-displaced node by a small fraction of the shortest edge.
  modal_columns_ = 2 * m;
  modal_step_.assign(2 * m, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    double smax = 0.0;
    for (const auto& v : s.shapes_[j]) smax = std::max(smax, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    if (!(smax > 0))
      throw std::invalid_argument("coupled Jacobian: mode " + std::to_string(j + 1) + " does not move the mesh");
    modal_step_[j] = kNodeStepFraction * shortest_edge / smax;
    modal_step_[m + j] = kGridSpeedStep / smax;
  }

  // Loads: the cells each wall face's flux depends on (the full scheme's stencil of its cell).
  const bool implicit_structure = s.options_.split == MonolithicSplit::FullyImplicit;
  if (implicit_structure) {
    for (std::size_t r = 0; r < 2 * m; ++r)
      if (s.B_.row(static_cast<Eigen::Index>(r)).cwiseAbs().maxCoeff() > 0) load_rows_.push_back(r);
    const auto stencil = s.residual_.dependencyStencil(s.residual_.scheme().reconstruction.stencilRadius());
    for (const auto& wf : s.residual_.wallFaces()) face_cells_.push_back(stencil[wf.cell]);
    std::vector<char> used(ncells, 0);
    for (const auto& fc : face_cells_)
      for (std::size_t c : fc) used[c] = 1;
    for (std::size_t c = 0; c < ncells; ++c)
      if (used[c]) wall_cells_.push_back(c);
    // Colour the wall cells so that no face depends on two cells of one colour.
    wall_index_.assign(ncells, -1);
    for (std::size_t i = 0; i < wall_cells_.size(); ++i) wall_index_[wall_cells_[i]] = static_cast<long>(i);
    std::vector<std::vector<std::size_t>> cell_faces(wall_cells_.size());
    for (std::size_t w = 0; w < face_cells_.size(); ++w)
      for (std::size_t c : face_cells_[w]) cell_faces[static_cast<std::size_t>(wall_index_[c])].push_back(w);
    const std::vector<int> colour = time::greedyColouring(cell_faces, face_cells_.size(), wall_colors_);
    wall_color_.assign(ncells, -1);
    for (std::size_t i = 0; i < wall_cells_.size(); ++i) wall_color_[wall_cells_[i]] = colour[i];
  }

  // Pattern, row by row.
  const std::size_t vo = s.volumeOffset(), mo = s.meshOffset(), so = s.structureOffset();
  std::vector<std::vector<std::int64_t>> rows(n);
  auto addModal = [&](std::vector<std::int64_t>& r) {
    for (std::size_t j = 0; j < 2 * m; ++j) r.push_back(static_cast<std::int64_t>(so + j));
  };
  const auto& blocks = assembler_.blockRows();
  for (std::size_t c = 0; c < ncells; ++c) {
    std::vector<std::int64_t> geometric;
    for (std::size_t k : cell_slots[c])
      for (int a = 0; a < Dim; ++a) geometric.push_back(static_cast<std::int64_t>(mo + k * Dim + a));
    for (int a = 0; a < Nv; ++a) {
      auto& r = rows[c * Nv + a];
      for (std::size_t b : blocks[c]) {
        for (int v = 0; v < Nv; ++v) r.push_back(static_cast<std::int64_t>(b * Nv + v));
        r.push_back(static_cast<std::int64_t>(vo + b));
      }
      r.insert(r.end(), geometric.begin(), geometric.end());
      addModal(r);
    }
    auto& rv = rows[vo + c];
    rv.push_back(static_cast<std::int64_t>(vo + c));
    rv.insert(rv.end(), geometric.begin(), geometric.end());
    addModal(rv);
  }
  for (std::size_t i = mo; i < so; ++i) {
    rows[i].push_back(static_cast<std::int64_t>(i));
    addModal(rows[i]);
  }
  for (std::size_t r = 0; r < 2 * m; ++r) addModal(rows[so + r]);
  for (std::size_t r : load_rows_)
    for (std::size_t c : wall_cells_) {
      for (int v = 0; v < Nv; ++v) rows[so + r].push_back(static_cast<std::int64_t>(c * Nv + v));
      rows[so + r].push_back(static_cast<std::int64_t>(vo + c));
    }
  pattern_.row_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    auto& r = rows[i];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    pattern_.row_start[i + 1] = pattern_.row_start[i] + static_cast<std::int64_t>(r.size());
  }
  pattern_.column.reserve(static_cast<std::size_t>(pattern_.row_start[n]));
  for (auto& r : rows) pattern_.column.insert(pattern_.column.end(), r.begin(), r.end());

  // Where each entry of the flow Jacobian goes.
  flow_jacobian_ = assembler_.createMatrix(ctx_);
  const sunindextype* rp = flow_jacobian_->rowPointers();
  const sunindextype* ci = flow_jacobian_->columnIndices();
  const std::size_t fnnz = static_cast<std::size_t>(flow_jacobian_->nnz());
  flow_to_w_.resize(fnnz);
  flow_to_v_.resize(fnnz);
  for (std::size_t row = 0; row < ncells * Nv; ++row)
    for (sunindextype k = rp[row]; k < rp[row + 1]; ++k) {
      const auto col = static_cast<std::size_t>(ci[k]);
      flow_to_w_[static_cast<std::size_t>(k)] = position(row, col);
      flow_to_v_[static_cast<std::size_t>(k)] = position(row, vo + col / Nv);
    }
}

template <int Dim> CoupledJacobian<Dim>::~CoupledJacobian() = default;

template <int Dim> std::size_t CoupledJacobian<Dim>::position(std::size_t row, std::size_t col) const {
  const auto b = pattern_.column.begin() + pattern_.row_start[row];
  const auto e = pattern_.column.begin() + pattern_.row_start[row + 1];
  const auto it = std::lower_bound(b, e, static_cast<std::int64_t>(col));
  if (it == e || *it != static_cast<std::int64_t>(col))
    throw std::logic_error("coupled Jacobian: entry (" + std::to_string(row) + ", " + std::to_string(col) +
                           ") is not in the pattern");
  return static_cast<std::size_t>(it - pattern_.column.begin());
}

template <int Dim> void CoupledJacobian<Dim>::assemble(double t, const double* y, double* values) const {
  const auto& s = system_;
  const std::size_t m = s.modes_, n = s.size();
  const std::size_t vo = s.volumeOffset(), mo = s.meshOffset(), so = s.structureOffset();
  const bool implicit_structure = s.options_.split == MonolithicSplit::FullyImplicit;
  std::fill(values, values + pattern_.nonzeros(), 0.0);
  const mesh::BlockMetrics g = s.geometry(y);
  const std::vector<double> U = s.conserved(y);
  const double* V = y + vo;

  // Fluid-fluid: -J_R diag(1/V) on W, J_R (U/V) on V.
  assembler_.assemble(g, U.data(), nullptr, *flow_jacobian_);
  {
    const sunindextype* ci = flow_jacobian_->columnIndices();
    const double* jv = flow_jacobian_->values();
    for (std::size_t k = 0; k < flow_to_w_.size(); ++k) {
      const auto col = static_cast<std::size_t>(ci[k]);
      const double vb = V[col / Nv];
      values[flow_to_w_[k]] = -jv[k] / vb;
      values[flow_to_v_[k]] += jv[k] * U[col] / vb;
    }
  }

  std::vector<double> yp(y, y + n), ym(y, y + n), fp(n), fm(n);
  mesh::BlockMetrics gt;
  auto implicitRates = [&](const double* yy, double* ff) {
    s.flowAndMeshRates(yy, ff, gt);
    if (implicit_structure) s.structureRates(t, yy, gt, ff);
  };

  // Fluid and volumes - mesh: one pair of evaluations per colour group of free nodes.
  const double lambda = s.options_.mesh_relaxation;
  for (const NodeGroup& grp : node_groups_) {
    for (std::size_t k : grp.slots) {
      const std::size_t i = mo + k * Dim + grp.component;
      yp[i] = y[i] + slot_step_[k];
      ym[i] = y[i] - slot_step_[k];
    }
    s.flowAndMeshRates(yp.data(), fp.data(), gt);
    s.flowAndMeshRates(ym.data(), fm.data(), gt);
    for (std::size_t k : grp.slots) {
      const std::size_t col = mo + k * Dim + grp.component;
      const double inv = 1.0 / (2.0 * slot_step_[k]);
      for (std::size_t c : slot_cells_[k]) {
        for (int a = 0; a < Nv; ++a) values[position(c * Nv + a, col)] = (fp[c * Nv + a] - fm[c * Nv + a]) * inv;
        values[position(vo + c, col)] = (fp[vo + c] - fm[vo + c]) * inv;
      }
      values[position(col, col)] = -lambda;
      yp[col] = ym[col] = y[col];
    }
  }

  // Modal columns (dense).
  for (std::size_t j = 0; j < 2 * m; ++j) {
    const std::size_t col = so + j;
    yp[col] = y[col] + modal_step_[j];
    ym[col] = y[col] - modal_step_[j];
    implicitRates(yp.data(), fp.data());
    implicitRates(ym.data(), fm.data());
    const double inv = 1.0 / (2.0 * modal_step_[j]);
    for (std::size_t row = 0; row < n; ++row) {
      if (row >= so && !implicit_structure) break;
      values[position(row, col)] = (fp[row] - fm[row]) * inv;
    }
    yp[col] = ym[col] = y[col];
  }

  // Structure - fluid: u = scale C_Q(p_wall(U)), dp/dU exactly by complex step per colour.
  if (!load_rows_.empty()) {
    const auto surface = flow::surfacePressure<Dim>(s.residual_, g, U.data());
    const auto weights = flow::modalForcePressureWeights(surface, s.face_shapes_.fields(), s.residual_.freeStream(),
                                                         s.options_.force_reference_area);
    std::vector<double> G(wall_cells_.size() * m * Nv, 0.0);  // [wall_index_][mode][variable]
    std::vector<flow::Complex> Uc(U.size()), flux;
    for (std::size_t colour = 0; colour < wall_colors_; ++colour)
      for (int v = 0; v < Nv; ++v) {
        for (std::size_t i = 0; i < U.size(); ++i) Uc[i] = flow::Complex(U[i], 0.0);
        for (std::size_t c : wall_cells_)
          if (wall_color_[c] == static_cast<int>(colour)) Uc[c * Nv + v] += flow::Complex(0.0, kComplexStep);
        s.residual_.wallFluxes(g, Uc.data(), flux);
        for (std::size_t w = 0; w < face_cells_.size(); ++w) {
          double dp = 0.0;
          for (int d = 0; d < Dim; ++d) dp -= flux[w * Nv + 1 + d].imag() * surface[w].normal[d];
          dp /= surface[w].area * kComplexStep;
          for (std::size_t c : face_cells_[w])
            if (wall_color_[c] == static_cast<int>(colour))
              for (std::size_t i = 0; i < m; ++i)
                G[(static_cast<std::size_t>(wall_index_[c]) * m + i) * Nv + v] += weights[i][w] * dp;
        }
      }
    for (std::size_t r : load_rows_) {
      const std::size_t row = so + r;
      for (std::size_t l = 0; l < wall_cells_.size(); ++l) {
        const std::size_t c = wall_cells_[l];
        double dv = 0.0;
        for (int v = 0; v < Nv; ++v) {
          double du = 0.0;
          for (std::size_t i = 0; i < m; ++i)
            du += s.B_(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(i)) * s.load_scale_ *
                  G[(l * m + i) * Nv + v];
          values[position(row, c * Nv + v)] = du / V[c];
          dv -= du * U[c * Nv + v] / V[c];
        }
        values[position(row, vo + c)] = dv;
      }
    }
  }
}

template <int Dim>
std::vector<typename CoupledJacobian<Dim>::RankOneTerm> CoupledJacobian<Dim>::lowRankTerms(double, const double* y) const {
  if (!flow_scheme_.pointVortex()) return {};
  const auto& s = system_;
  const mesh::BlockMetrics g = s.geometry(y);
  const std::vector<double> U = s.conserved(y);
  const double* V = y + s.volumeOffset();
  RankOneTerm term;
  // f_W = -R(U): the column is -dR/dGamma.
  term.column = flow_scheme_.circulationColumn(g, U.data());
  for (double& x : term.column) x = -x;
  term.column.resize(s.size(), 0.0);
  // U = W / V: dGamma/dW = dGamma/dU / V, dGamma/dV = -sum_v dGamma/dU_v U_v / V.
  std::map<std::size_t, double> dv;
  for (const auto& [i, d] : flow_scheme_.circulationGradient(g, U.data())) {
    const std::size_t c = i / Nv;
    term.row.emplace_back(i, d / V[c]);
    dv[s.volumeOffset() + c] -= d * U[i] / V[c];
  }
  for (const auto& [i, d] : dv) term.row.emplace_back(i, d);
  return {term};
}

template class CoupledJacobian<2>;
template class CoupledJacobian<3>;

}  // namespace aeromol::coupling
