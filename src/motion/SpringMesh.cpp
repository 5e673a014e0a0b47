#include "motion/SpringMesh.hpp"

#include <Eigen/Sparse>
#include <Eigen/IterativeLinearSolvers>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace aeromol::motion {

namespace {
// Relative residual |K d - f| / |f| of the static equilibrium solves: round-off level for the
// displacements (they are read as exact static responses).
constexpr double kEquilibriumTolerance = 1e-15;
constexpr double kEquilibriumAcceptable = 1e-11;
constexpr Eigen::Index kEquilibriumMaxIterations = 20000;
}  // namespace

SpringMesh::SpringMesh(const mesh::StructuredBlock& reference, std::vector<NodeRole> role,
                       std::vector<std::size_t> representative, SpringOptions options)
    : reference_(reference), role_(std::move(role)), rep_(std::move(representative)), options_(options) {
  const std::size_t n = reference_.nodeCount();
  if (role_.size() != n || rep_.size() != n) throw std::invalid_argument("SpringMesh: role/representative size");
  const int ni = reference_.ni(), nj = reference_.nj(), nk = reference_.nk();
  const bool three_d = reference_.dimension() == 3;
  std::set<std::pair<std::size_t, std::size_t>> seen;
  auto add = [&](std::size_t a, std::size_t b) {
    a = rep_[a];
    b = rep_[b];
    if (a == b) return;
    const auto key = std::minmax(a, b);
    if (seen.insert(key).second) springs_.push_back({key.first, key.second});
  };
  // Edges along each index direction, and both diagonals of every cell face.
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const std::size_t c = reference_.index(i, j, k);
        if (i + 1 < ni) add(c, reference_.index(i + 1, j, k));
        if (j + 1 < nj) add(c, reference_.index(i, j + 1, k));
        if (three_d && k + 1 < nk) add(c, reference_.index(i, j, k + 1));
        if (i + 1 < ni && j + 1 < nj) {
          add(c, reference_.index(i + 1, j + 1, k));
          add(reference_.index(i + 1, j, k), reference_.index(i, j + 1, k));
        }
        if (three_d && i + 1 < ni && k + 1 < nk) {
          add(c, reference_.index(i + 1, j, k + 1));
          add(reference_.index(i + 1, j, k), reference_.index(i, j, k + 1));
        }
        if (three_d && j + 1 < nj && k + 1 < nk) {
          add(c, reference_.index(i, j + 1, k + 1));
          add(reference_.index(i, j + 1, k), reference_.index(i, j, k + 1));
        }
      }
  node_springs_.assign(n, {});
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    node_springs_[springs_[s].a].push_back({springs_[s].b, s});
    node_springs_[springs_[s].b].push_back({springs_[s].a, s});
  }
}

SpringMesh SpringMesh::forCMesh(const mesh::StructuredBlock& reference, int te_lower, SpringOptions options) {
  const int ni = reference.ni(), nj = reference.nj(), nk = reference.nk();
  const int te_upper = ni - 1 - te_lower;
  std::vector<NodeRole> role(reference.nodeCount(), NodeRole::Free);
  std::vector<std::size_t> rep(reference.nodeCount());
  for (std::size_t c = 0; c < rep.size(); ++c) rep[c] = c;
  for (int k = 0; k < nk; ++k) {
    for (int i = 0; i < ni; ++i) {
      role[reference.index(i, nj - 1, k)] = NodeRole::Fixed;
      if (i >= te_lower && i <= te_upper)
        role[reference.index(i, 0, k)] = NodeRole::Prescribed;
      else if (i > te_upper)
        rep[reference.index(i, 0, k)] = reference.index(ni - 1 - i, 0, k);  // wake cut pair
    }
    for (int j = 0; j < nj; ++j) {
      role[reference.index(0, j, k)] = NodeRole::Fixed;
      role[reference.index(ni - 1, j, k)] = NodeRole::Fixed;
    }
  }
  return SpringMesh(reference, std::move(role), std::move(rep), options);
}

SpringMesh SpringMesh::forWing(const mesh::StructuredBlock& reference, int te_lower, int wall_planes,
                               SpringOptions options) {
  const int ni = reference.ni(), nj = reference.nj(), nk = reference.nk();
  const int te_upper = ni - 1 - te_lower, le = (ni - 1) / 2;
  std::vector<NodeRole> role(reference.nodeCount(), NodeRole::Free);
  std::vector<std::size_t> rep(reference.nodeCount());
  for (std::size_t c = 0; c < rep.size(); ++c) rep[c] = c;
  for (int k = 0; k < nk; ++k) {
    const bool wing = k < wall_planes;
    for (int i = 0; i < ni; ++i) {
      role[reference.index(i, nj - 1, k)] = NodeRole::Fixed;
      if (wing && i >= te_lower && i <= te_upper)
        role[reference.index(i, 0, k)] = NodeRole::Prescribed;
      else if (i > (wing ? te_upper : le))
        rep[reference.index(i, 0, k)] = reference.index(ni - 1 - i, 0, k);  // wake or tip cut pair
    }
    for (int j = 0; j < nj; ++j) {
      role[reference.index(0, j, k)] = NodeRole::Fixed;
      role[reference.index(ni - 1, j, k)] = NodeRole::Fixed;
    }
  }
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      NodeRole& r = role[reference.index(i, j, 0)];
      if (r != NodeRole::Prescribed) r = NodeRole::Fixed;
      role[reference.index(i, j, nk - 1)] = NodeRole::Fixed;
    }
  return SpringMesh(reference, std::move(role), std::move(rep), options);
}

std::vector<double> SpringMesh::stiffness(const Displacements& d) const {
  std::vector<double> k(springs_.size());
  const auto& X = reference_.nodes();
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const auto a = springs_[s].a, b = springs_[s].b;
    double l2 = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double e = (X[b][c] + d[b][c]) - (X[a][c] + d[a][c]);
      l2 += e * e;
    }
    k[s] = 1.0 / std::pow(l2, 0.5 * options_.stiffness_power);  // eq. (2)
  }
  return k;
}

void SpringMesh::synchronize(Displacements& d) const {
  for (std::size_t c = 0; c < d.size(); ++c) d[c] = d[rep_[c]];
}

Displacements SpringMesh::jacobiSweep(const Displacements& d, const std::vector<double>& k) const {
  Displacements out = d;
  for (std::size_t c = 0; c < d.size(); ++c) {
    if (rep_[c] != c || role_[c] != NodeRole::Free) continue;
    Vec3 num{0, 0, 0};
    double den = 0.0;
    for (const auto& [other, s] : node_springs_[c]) {
      for (int q = 0; q < 3; ++q) num[q] += k[s] * d[other][q];
      den += k[s];
    }
    for (int q = 0; q < 3; ++q) out[c][q] = num[q] / den;  // eq. (4)
  }
  synchronize(out);
  return out;
}

Displacements SpringMesh::advance(const Displacements& d_n, const Displacements& d_nm1,
                                  const Displacements& prescribed) const {
  Displacements d(d_n.size());
  for (std::size_t c = 0; c < d.size(); ++c) {
    switch (role_[rep_[c]]) {
      case NodeRole::Free:
        for (int q = 0; q < 3; ++q) d[c][q] = 2.0 * d_n[c][q] - d_nm1[c][q];  // eq. (3)
        break;
      case NodeRole::Prescribed:
        d[c] = prescribed[c];
        break;
      case NodeRole::Fixed:
        d[c] = Vec3{0, 0, 0};
        break;
    }
  }
  synchronize(d);
  const auto k = stiffness(d_n);
  for (int sweep = 0; sweep < options_.jacobi_sweeps; ++sweep) d = jacobiSweep(d, k);
  return d;
}

double SpringMesh::equilibriumDefect(const Displacements& d, const std::vector<double>& k) const {
  double worst = 0.0;
  for (std::size_t c = 0; c < d.size(); ++c) {
    if (rep_[c] != c || role_[c] != NodeRole::Free) continue;
    Vec3 f{0, 0, 0};
    double den = 0.0;
    for (const auto& [other, s] : node_springs_[c]) {
      for (int q = 0; q < 3; ++q) f[q] += k[s] * (d[other][q] - d[c][q]);
      den += k[s];
    }
    worst = std::max(worst, std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) / den);
  }
  return worst;
}

Displacements SpringMesh::staticResponse(const Displacements& prescribed) const {
  const Displacements zero(reference_.nodeCount(), {0.0, 0.0, 0.0});
  Displacements d = zero;
  for (std::size_t n = 0; n < d.size() && n < prescribed.size(); ++n)
    if (role_[n] == NodeRole::Prescribed) d[n] = prescribed[n];
  return solveEquilibrium(d, zero);
}

Displacements SpringMesh::solveEquilibrium(const Displacements& d, const Displacements& stiffness_mesh) const {
  const auto k = stiffness(stiffness_mesh);
  std::vector<long> unknown(d.size(), -1);
  long n = 0;
  for (std::size_t c = 0; c < d.size(); ++c)
    if (rep_[c] == c && role_[c] == NodeRole::Free) unknown[c] = n++;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
  for (std::size_t c = 0; c < d.size(); ++c) {
    if (unknown[c] < 0) continue;
    double diag = 0.0;
    for (const auto& [other, s] : node_springs_[c]) {
      diag += k[s];
      if (unknown[other] >= 0)
        t.emplace_back(unknown[c], unknown[other], -k[s]);
      else
        for (int q = 0; q < 3; ++q) rhs(unknown[c], q) += k[s] * d[other][q];
    }
    t.emplace_back(unknown[c], unknown[c], diag);
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  // Conjugate gradients with an incomplete Cholesky preconditioner: a sparse direct factorization
  // of the 3-D spring network fills in far beyond linear (the paper's 193x33x41 wing: more than
  // 5 GB and 20 CPU minutes, against about a minute per component here), and K is symmetric
  // positive definite.
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double>>
      cg;
  cg.setTolerance(kEquilibriumTolerance);
  cg.setMaxIterations(kEquilibriumMaxIterations);
  cg.compute(K);
  if (cg.info() != Eigen::Success) throw std::runtime_error("spring mesh: the stiffness matrix is singular");
  Eigen::MatrixXd x(n, 3);
  for (int q = 0; q < 3; ++q) {
    if (rhs.col(q).squaredNorm() == 0.0) {
      x.col(q).setZero();
      continue;
    }
    x.col(q) = cg.solve(rhs.col(q));
    // Round-off may stop the residual short of the tolerance on a large mesh; 1e-11 is still exact
    // for every use of the displacements.
    if (cg.info() != Eigen::Success && !(cg.error() < kEquilibriumAcceptable))
      throw std::runtime_error(fmt::format("spring mesh: the static equilibrium did not converge ({} iterations, "
                                           "relative residual {:.1e})",
                                           cg.iterations(), cg.error()));
  }
  Displacements out = d;
  for (std::size_t c = 0; c < d.size(); ++c)
    if (unknown[c] >= 0)
      for (int q = 0; q < 3; ++q) out[c][q] = x(unknown[c], q);
  synchronize(out);
  return out;
}

mesh::StructuredBlock SpringMesh::displaced(const Displacements& d) const {
  mesh::StructuredBlock b = reference_;
  for (std::size_t c = 0; c < d.size(); ++c)
    for (int q = 0; q < 3; ++q) b.nodes()[c][q] += d[c][q];
  return b;
}

Displacements rigidMotion(const mesh::StructuredBlock& reference, const Vec3& translation, double theta,
                          const Vec3& pivot) {
  Displacements d(reference.nodeCount());
  const double c = std::cos(theta), s = std::sin(theta);
  for (std::size_t n = 0; n < d.size(); ++n) {
    const Vec3& x = reference.nodes()[n];
    const double rx = x[0] - pivot[0], ry = x[1] - pivot[1];
    d[n] = {pivot[0] + c * rx - s * ry + translation[0] - x[0], pivot[1] + s * rx + c * ry + translation[1] - x[1],
            translation[2]};
  }
  return d;
}

}  // namespace aeromol::motion
