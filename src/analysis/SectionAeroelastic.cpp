#include "analysis/SectionAeroelastic.hpp"

#include "analysis/Setup.hpp"
#include "flow/Surface.hpp"
#include "structure/ModeShapes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aeromol::analysis {

SectionModes sectionModes(const structure::TypicalSection& section, double qbar, double mach) {
  if (!(qbar > 0)) throw std::invalid_argument("aeroelastic: qbar must be > 0");
  SectionModes s;
  s.modes = structure::freeVibration(section);
  s.omega_alpha_flow = 2.0 * mach / std::sqrt(qbar * section.mu);
  s.seconds_per_flow_time = s.omega_alpha_flow / section.omega_alpha;
  return s;
}

SectionStructure sectionStructure(const structure::TypicalSection& section, const std::vector<double>& damping_ratio,
                                  double qbar, double mach) {
  const SectionModes sm = sectionModes(section, qbar, mach);
  std::vector<double> w, zeta(sm.modes.size(), 0.0);
  for (std::size_t i = 0; i < sm.modes.size(); ++i) {
    w.push_back(sm.modes[i].omega * sm.seconds_per_flow_time);
    if (i < damping_ratio.size()) zeta[i] = damping_ratio[i];
  }
  SectionStructure s;
  s.state_space = structure::stateSpace(structure::ModalModel::uncoupled(w, zeta));
  // w_alpha^2 (2 Qbar / pi) = 8 M^2 / (pi mu): independent of Qbar.
  s.load_scale = sm.omega_alpha_flow * sm.omega_alpha_flow * 2.0 * qbar / M_PI;
  s.omega_alpha_flow = sm.omega_alpha_flow;
  return s;
}

template <int Dim>
coupling::AeroelasticProblem<Dim> sectionProblem(const flow::EulerResidual<Dim>& residual,
                                                 const flow::EulerResidual<Dim>& first_order,
                                                 const mesh::StructuredBlock& block, const flow::BoundaryLayout& layout,
                                                 const std::vector<double>& steady_state,
                                                 const SectionAeroelasticOptions& o) {
  const SectionModes sm = sectionModes(o.section, o.qbar, residual.freeStream().mach);
  const std::size_t m = sm.modes.size();
  if (o.initial_velocity.size() != m)
    throw std::invalid_argument(fmt::format("aeroelastic: initial conditions need {} values (one per mode)", m));
  coupling::AeroelasticProblem<Dim> p(motion::SpringMesh::forCMesh(block, layout.te_lower_node, o.springs));
  p.residual = &residual;
  p.first_order = &first_order;
  const SectionStructure st = sectionStructure(o.section, o.damping_ratio, o.qbar, residual.freeStream().mach);
  p.structure = st.state_space;
  const double x_ea = 0.5 * (1.0 + o.section.a);
  std::vector<bool> wall(block.nodeCount());
  for (std::size_t n = 0; n < wall.size(); ++n) wall[n] = p.springs.roles()[n] == motion::NodeRole::Prescribed;
  p.node_shapes = structure::sectionModeShapes(block.nodes(), sm.modes, x_ea, wall);
  std::vector<mesh::Vec3> faces;
  for (const auto& f : flow::surfacePressure<Dim>(residual, mesh::computeMetrics(block), steady_state.data()))
    faces.push_back(f.x);
  p.face_shapes = structure::sectionModeShapes(faces, sm.modes, x_ea);
  p.load_scale = st.load_scale;
  p.initial_state = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * m));
  for (std::size_t i = 0; i < m; ++i)
    p.initial_state(static_cast<Eigen::Index>(m + i)) = o.initial_velocity[i] * sm.seconds_per_flow_time;
  p.force_reference_area = forceReferenceArea(block);  // coefficients per unit span
  p.excitation_amplitude = o.excitation_amplitude;
  p.excitation_width = o.excitation_width;
  return p;
}

template <int Dim>
std::unique_ptr<coupling::AeroelasticScheme<Dim>> makeSectionScheme(const flow::EulerResidual<Dim>& residual,
                                                                    const flow::EulerResidual<Dim>& first_order,
                                                                    const mesh::StructuredBlock& block,
                                                                    const flow::BoundaryLayout& layout,
                                                                    const std::vector<double>& steady_state,
                                                                    const SectionAeroelasticOptions& o) {
  return coupling::makeAeroelasticScheme<Dim>(
      o.scheme, sectionProblem<Dim>(residual, first_order, block, layout, steady_state, o), steady_state, o.march,
      o.partitioned, o.subiteration, o.monolithic);
}

#define AEROMOL_INSTANTIATE(D)                                                                    \
  template coupling::AeroelasticProblem<D> sectionProblem<D>(                                     \
      const flow::EulerResidual<D>&, const flow::EulerResidual<D>&, const mesh::StructuredBlock&, \
      const flow::BoundaryLayout&, const std::vector<double>&, const SectionAeroelasticOptions&); \
  template std::unique_ptr<coupling::AeroelasticScheme<D>> makeSectionScheme<D>(                  \
      const flow::EulerResidual<D>&, const flow::EulerResidual<D>&, const mesh::StructuredBlock&, \
      const flow::BoundaryLayout&, const std::vector<double>&, const SectionAeroelasticOptions&);
AEROMOL_INSTANTIATE(2)
AEROMOL_INSTANTIATE(3)
#undef AEROMOL_INSTANTIATE

}  // namespace aeromol::analysis
