#pragma once
// Spring-analogy mesh deformation exactly as the paper's "Deforming Mesh Algorithm":
//  - a linear spring on every cell edge and on both diagonals of every cell face (the diagonals
//    resist shearing), stiffness k = 1 / L^p (eq. 2) from the current edge length L;
//  - wall nodes prescribed by the body motion, outer-boundary nodes fixed;
//  - predictor: linear extrapolation of the interior displacements from the two previous time
//    levels, d~ = 2 d^n - d^{n-1} (eqs. 3a-c);
//  - corrector: a few Jacobi sweeps of the static equilibrium  d_i = Σ k_ij d_j / Σ k_ij (eqs. 4a-c).
// `solveEquilibrium` solves the same equilibrium exactly (preconditioned conjugate gradients to
// round-off), to measure what the Jacobi shortcut costs. Coinciding nodes (the two sides of a C-mesh wake cut) are one node.
// Works for 2-D (quadrilateral) and 3-D (hexahedral) blocks.
#include "mesh/StructuredBlock.hpp"

#include <cstddef>
#include <vector>

namespace aeromol::motion {

using mesh::Vec3;
using Displacements = std::vector<Vec3>;  // one per node of the block

enum class NodeRole { Free, Prescribed, Fixed };

struct SpringOptions {
  double stiffness_power = 2.0;  // p in eq. (2); the paper used 2 or 3
  int jacobi_sweeps = 4;         // the paper found 2-4 sufficient
};

struct Spring {
  std::size_t a = 0, b = 0;  // representative node indices
};

class SpringMesh {
public:
  // role: per node; representative: per node, the node index that stands for it (itself unless it
  // coincides with another node, e.g. across a wake cut).
  SpringMesh(const mesh::StructuredBlock& reference, std::vector<NodeRole> role,
             std::vector<std::size_t> representative, SpringOptions options);

  // C-mesh roles: j = 0 nodes from te_lower to te_upper (inclusive) are the wall (prescribed); the
  // wake-cut nodes are free and paired with their mirror (ni-1-i); j = nj-1 and the i = 0, ni-1
  // outflow lines are fixed. A 3-D block gets the same roles on every k plane.
  static SpringMesh forCMesh(const mesh::StructuredBlock& reference, int te_lower_node, SpringOptions options);

  // C-H wing roles: the wall is the j = 0 nodes from te_lower to te_upper on the node planes
  // k < wall_planes (the wing and the edge of its tip-closing layer), prescribed; beyond them the
  // whole j = 0 line is a cut whose upper and lower nodes are paired, as the wake cut everywhere.
  // Fixed: j = nj-1, the outflow lines, the root (symmetry) plane k = 0 apart from its wall nodes,
  // which keeps that plane flat, and the far span plane k = nk-1.
  static SpringMesh forWing(const mesh::StructuredBlock& reference, int te_lower_node, int wall_planes,
                            SpringOptions options);

  const mesh::StructuredBlock& reference() const { return reference_; }
  const std::vector<NodeRole>& roles() const { return role_; }
  const std::vector<std::size_t>& representatives() const { return rep_; }
  const std::vector<Spring>& springs() const { return springs_; }
  const SpringOptions& options() const { return options_; }

  // Spring stiffnesses 1/L^p for the mesh X = reference + d.
  std::vector<double> stiffness(const Displacements& d) const;

  // One time level of the paper's algorithm: predictor from d^n, d^{n-1} (eqs. 3), prescribed
  // nodes set from `prescribed` (full-size array; only prescribed entries are read), fixed nodes
  // zero, then `jacobi_sweeps` Jacobi sweeps (eqs. 4) with stiffness from the mesh at level n.
  Displacements advance(const Displacements& d_n, const Displacements& d_nm1, const Displacements& prescribed) const;

  // One Jacobi sweep of eqs. (4) for the free nodes, with the given stiffnesses.
  Displacements jacobiSweep(const Displacements& d, const std::vector<double>& k) const;

  // Exact static equilibrium for the free nodes (prescribed and fixed nodes from `d`), stiffness
  // from `stiffness_mesh` displacements.
  Displacements solveEquilibrium(const Displacements& d, const Displacements& stiffness_mesh) const;

  // Static response to a wall displacement with the reference stiffness: prescribed nodes from
  // `prescribed` (other entries ignored), fixed nodes zero, free nodes in exact equilibrium.
  Displacements staticResponse(const Displacements& prescribed) const;

  // Largest force imbalance |Σ k_ij (d_j - d_i)| / Σ k_ij over the free nodes (a length).
  double equilibriumDefect(const Displacements& d, const std::vector<double>& k) const;

  // Applies the representative map: every node takes its representative's displacement.
  void synchronize(Displacements& d) const;

  mesh::StructuredBlock displaced(const Displacements& d) const;

private:
  mesh::StructuredBlock reference_;
  std::vector<NodeRole> role_;
  std::vector<std::size_t> rep_;
  std::vector<Spring> springs_;
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> node_springs_;  // rep node -> (other, spring)
  SpringOptions options_;
};

// Rigid motion of the whole mesh: rotation by theta (radians, about z through pivot) then translation.
Displacements rigidMotion(const mesh::StructuredBlock& reference, const Vec3& translation, double theta,
                          const Vec3& pivot);

}  // namespace aeromol::motion
