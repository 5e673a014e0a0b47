#include "analysis/WingAeroelastic.hpp"

#include "flow/Surface.hpp"
#include "io/Output.hpp"
#include "structure/FiniteElementModes.hpp"

#include <fmt/format.h>
#include <array>
#include <cmath>
#include <stdexcept>

namespace aeromol::analysis {

WingScales wingScales(const WingStructure& w, double mach, double planform_area) {
  const std::size_t n = w.modes;
  if (w.mass.size() != n || w.stiffness.size() != n)
    throw std::invalid_argument(fmt::format("wing: {} modes need {} generalized masses and stiffnesses (got {} and {})",
                                            n, n, w.mass.size(), w.stiffness.size()));
  if (!(w.density > 0.0 && w.speed_of_sound > 0.0 && w.root_chord_m > 0.0 && w.q_ratio > 0.0))
    throw std::invalid_argument("wing: density, speed of sound, root chord and q ratio must be positive");
  WingScales s;
  s.seconds_per_flow_time = w.root_chord_m / w.speed_of_sound;
  s.velocity = mach * w.speed_of_sound;
  s.density = w.q_ratio * w.density;
  s.dynamic_pressure = 0.5 * s.density * s.velocity * s.velocity;
  // (1/2) rho M^2 c_r^5 S: Q_i = q_inf c_r^3 S C_Q,i, times (c_r / a_inf)^2 from the time unit.
  s.load_scale = 0.5 * s.density * mach * mach * std::pow(w.root_chord_m, 5) * planform_area;
  s.omega_alpha_flow = w.omega_alpha * s.seconds_per_flow_time;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(w.mass[i] > 0.0 && w.stiffness[i] > 0.0))
      throw std::invalid_argument(fmt::format("wing: mode {}: generalized mass and stiffness must be positive", i + 1));
    s.omega.push_back(std::sqrt(w.stiffness[i] / w.mass[i]));
  }
  if (w.mass_ratio > 0.0) {
    s.mass_ratio = w.mass_ratio / w.q_ratio;  // mass ratio ~ 1 / density
    s.speed_index = s.velocity / (0.5 * w.root_chord_m * w.omega_alpha * std::sqrt(s.mass_ratio));
  }
  return s;
}

structure::StateSpace wingStateSpace(const WingStructure& w, const WingScales& scales) {
  const auto n = static_cast<Eigen::Index>(w.modes);
  structure::ModalModel m;
  m.mass = Eigen::MatrixXd::Zero(n, n);
  m.stiffness = Eigen::MatrixXd::Zero(n, n);
  m.damping = Eigen::MatrixXd::Zero(n, n);
  const double T = scales.seconds_per_flow_time;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    m.mass(i, i) = w.mass[u];
    m.stiffness(i, i) = w.stiffness[u] * T * T;
    const double zeta = u < w.damping_ratio.size() ? w.damping_ratio[u] : 0.0;
    m.damping(i, i) = 2.0 * zeta * scales.omega[u] * w.mass[u] * T;
  }
  return structure::stateSpace(m);
}

namespace {

// Cell layers of the wall (the wing's and the one that closes the tip).
int wallLayers(const flow::BoundaryLayout& layout) {
  int layers = 0;
  for (const auto& seg : layout.segments)
    if (seg.kind == flow::BoundaryKind::Wall) layers = std::max(layers, seg.hi[2]);
  return layers;
}

motion::SpringMesh wingSprings(const MeshSetup& mesh, const motion::SpringOptions& options) {
  return motion::SpringMesh::forWing(mesh.block, mesh.layout.te_lower_node, wallLayers(mesh.layout) + 1, options);
}

// The modes at every node of the block: the transfer's at the prescribed (wall) nodes, zero at the
// others (only the prescribed ones are read).
structure::ModeShapes nodeShapes(const motion::SpringMesh& springs, const structure::ModeTransfer& transfer) {
  const auto& nodes = springs.reference().nodes();
  std::vector<structure::Vec3> wall;
  std::vector<std::size_t> index;
  for (std::size_t v = 0; v < springs.roles().size(); ++v)
    if (springs.roles()[v] == motion::NodeRole::Prescribed) {
      wall.push_back(nodes[v]);
      index.push_back(v);
    }
  const auto at_wall = transfer.at(wall);
  std::vector<structure::PointField> fields(transfer.modeCount(), structure::PointField(nodes.size(), {0.0, 0.0, 0.0}));
  for (std::size_t m = 0; m < fields.size(); ++m)
    for (std::size_t w = 0; w < index.size(); ++w) fields[m][index[w]] = at_wall[m][w];
  return structure::ModeShapes(std::move(fields));
}

}  // namespace

void writeWallModes(const std::string& path, const MeshSetup& mesh, const WingStructure& wing) {
  if (!isWingLayout(mesh.layout)) throw std::invalid_argument(path + ": the mesh is not a wing (C-H) mesh");
  const auto& b = mesh.block;
  const int te = mesh.layout.te_lower_node, planes = wallLayers(mesh.layout) + 1;
  std::vector<structure::Vec3> nodes;
  std::vector<std::array<int, 3>> ijk;
  for (int k = 0; k < planes; ++k)
    for (int i = te; i <= b.ni() - 1 - te; ++i) {
      nodes.push_back(b.at(i, 0, k));
      ijk.push_back({i, 0, k});
    }
  const auto shapes =
      structure::interpolateModes(structure::readModeTable(wing.modes_file), wing.modes, wing.root_chord_m, nodes);
  std::string out = "i,j,k,x,y,z";
  for (std::size_t m = 0; m < wing.modes; ++m) out += fmt::format(",dx{0},dy{0},dz{0}", m + 1);
  out += "\n";
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    out += fmt::format("{},{},{},{:.12g},{:.12g},{:.12g}", ijk[n][0], ijk[n][1], ijk[n][2], nodes[n][0], nodes[n][1],
                       nodes[n][2]);
    for (std::size_t m = 0; m < wing.modes; ++m)
      out += fmt::format(",{:.12g},{:.12g},{:.12g}", shapes[m][n][0], shapes[m][n][1], shapes[m][n][2]);
    out += "\n";
  }
  io::writeFileAtomically(path, out);
}

mesh::StructuredBlock deformedWing(const MeshSetup& mesh, const WingAeroelasticOptions& o,
                                   const std::vector<double>& q) {
  if (!isWingLayout(mesh.layout)) throw std::invalid_argument("deformed wing: the mesh is not a wing (C-H) mesh");
  if (q.size() != o.wing.modes)
    throw std::invalid_argument(fmt::format("deformed wing: {} modal amplitudes for {} modes", q.size(), o.wing.modes));
  const auto springs = wingSprings(mesh, o.springs);
  const structure::ModeTransfer transfer(structure::readModeTable(o.wing.modes_file), o.wing.modes, o.wing.root_chord_m);
  // The wall displacement Σ q_j S_j (the interior entries are not read).
  const auto d = nodeShapes(springs, transfer).superpose(q.data());
  return springs.displaced(springs.staticResponse(d));
}

template <int Dim>
coupling::AeroelasticProblem<Dim> wingProblem(const flow::EulerResidual<Dim>& residual,
                                              const flow::EulerResidual<Dim>& first_order, const MeshSetup& mesh,
                                              const std::vector<double>& steady_state,
                                              const WingAeroelasticOptions& o) {
  if (!isWingLayout(mesh.layout)) throw std::invalid_argument("wing problem: the mesh is not a wing (C-H) mesh");
  const std::size_t n = o.wing.modes;
  if (o.initial_velocity.size() != n)
    throw std::invalid_argument(fmt::format("aeroelastic: initial conditions need {} values (one per mode)", n));
  coupling::AeroelasticProblem<Dim> p(wingSprings(mesh, o.springs));
  p.residual = &residual;
  p.first_order = &first_order;
  p.force_reference_area = forceReferenceArea(mesh);
  const WingScales sc = wingScales(o.wing, residual.freeStream().mach, p.force_reference_area);
  p.structure = wingStateSpace(o.wing, sc);
  p.load_scale = sc.load_scale;

  // One spline for the wall nodes (the mesh motion) and the wall faces (the generalized forces).
  const structure::ModeTransfer transfer(structure::readModeTable(o.wing.modes_file), n, o.wing.root_chord_m);
  p.node_shapes = nodeShapes(p.springs, transfer);
  std::vector<structure::Vec3> faces;
  for (const auto& f : flow::surfacePressure<Dim>(residual, mesh.metrics, steady_state.data())) faces.push_back(f.x);
  p.face_shapes = transfer.at(faces);
  p.initial_state = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * n));
  for (std::size_t i = 0; i < n; ++i)
    p.initial_state(static_cast<Eigen::Index>(n + i)) = o.initial_velocity[i] * sc.seconds_per_flow_time;
  return p;
}

template coupling::AeroelasticProblem<2> wingProblem<2>(const flow::EulerResidual<2>&, const flow::EulerResidual<2>&,
                                                        const MeshSetup&, const std::vector<double>&,
                                                        const WingAeroelasticOptions&);
template coupling::AeroelasticProblem<3> wingProblem<3>(const flow::EulerResidual<3>&, const flow::EulerResidual<3>&,
                                                        const MeshSetup&, const std::vector<double>&,
                                                        const WingAeroelasticOptions&);

}  // namespace aeromol::analysis
