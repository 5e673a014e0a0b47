#include "analysis/Setup.hpp"

#include "mesh/CMeshGenerator.hpp"
#include "mesh/Plot3D.hpp"
#include "mesh/WingMeshGenerator.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#ifndef AEROMOL_DEFAULT_DATA_DIR
#define AEROMOL_DEFAULT_DATA_DIR "models/airfoils"
#endif

namespace aeromol::analysis {

std::string airfoilDataDirectory() {
  if (const char* env = std::getenv("AEROMOL_DATA_DIR")) return env;
  return AEROMOL_DEFAULT_DATA_DIR;
}

nlohmann::json MeshSetup::toJson() const {
  nlohmann::json j;
  j["origin"] = origin;
  j["ni"] = block.ni();
  j["nj"] = block.nj();
  j["nk"] = block.nk();
  j["cells"] = metrics.cellCount();
  j["airfoil_nodes"] = layout.te_upper_node - layout.te_lower_node + 1;
  j["trailing_edge_nodes"] = {layout.te_lower_node, layout.te_upper_node};
  j["min_volume"] = quality.min_volume;
  j["max_aspect_ratio"] = quality.max_aspect_ratio;
  j["max_skew_deg"] = quality.max_skew_deg;
  j["max_volume_ratio"] = quality.max_volume_ratio;
  j["boundaries"] = nlohmann::json::array();
  for (const auto& seg : layout.segments) {
    const char* dn[] = {"i", "j", "k"};
    j["boundaries"].push_back({{"face", fmt::format("{}-{}", dn[seg.dir], seg.side == 0 ? "min" : "max")},
                               {"kind", flow::toString(seg.kind)},
                               {"cells_lo", seg.lo},
                               {"cells_hi", seg.hi}});
  }
  return j;
}

mesh::StructuredBlock coarsen(const mesh::StructuredBlock& b, int n, const std::string& what) {
  for (int d = 0; d < b.dimension(); ++d)
    if ((b.dims()[d] - 1) % n != 0)
      throw std::runtime_error(
          fmt::format("{}: mesh.coarsening = {} needs (points - 1) divisible by {} in every "
                      "direction, but the mesh is {}x{}x{}",
                      what, n, n, b.ni(), b.nj(), b.nk()));
  const int nk = b.dimension() == 2 ? 1 : (b.nk() - 1) / n + 1;
  mesh::StructuredBlock r((b.ni() - 1) / n + 1, (b.nj() - 1) / n + 1, nk);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < r.nj(); ++j)
      for (int i = 0; i < r.ni(); ++i) r.at(i, j, k) = b.at(i * n, j * n, k * n);
  return r;
}

mesh::StructuredBlock extrude(const mesh::StructuredBlock& b, int planes, double span) {
  mesh::StructuredBlock r(b.ni(), b.nj(), planes);
  for (int k = 0; k < planes; ++k)
    for (int j = 0; j < b.nj(); ++j)
      for (int i = 0; i < b.ni(); ++i) r.at(i, j, k) = {b.at(i, j)[0], b.at(i, j)[1], span * k / (planes - 1)};
  return r;
}

double forceReferenceArea(const mesh::StructuredBlock& b) {
  if (b.dimension() == 2) return 1.0;
  double zmin = 1e300, zmax = -1e300;
  for (const auto& x : b.nodes()) {
    zmin = std::min(zmin, x[2]);
    zmax = std::max(zmax, x[2]);
  }
  return zmax - zmin;
}

mesh::CMeshSpec sectionSpecFromCase(const io::Case& c) {
  mesh::CMeshSpec spec;
  spec.ni = static_cast<int>(c.integer("mesh.ni"));
  spec.nj = static_cast<int>(c.integer("mesh.nj"));
  spec.airfoil_points = static_cast<int>(c.integer("mesh.airfoil_points"));
  if (spec.airfoil_points == 0) spec.airfoil_points = 2 * static_cast<int>(0.35 * spec.ni) + 1;
  spec.far_field = c.real("mesh.far_field_chords");
  spec.wall_spacing = c.real("mesh.wall_spacing");
  spec.smoothing_iterations = static_cast<int>(c.integer("mesh.smoothing_iterations"));
  spec.wake_max_spacing = c.real("mesh.wake_max_spacing");
  spec.normal_max_spacing = c.real("mesh.normal_max_spacing");
  spec.wake_cut_spacing = c.real("mesh.wake_cut_spacing");
  spec.trailing_edge_spacing = c.real("mesh.trailing_edge_spacing");
  spec.leading_edge_spacing = c.real("mesh.leading_edge_spacing");
  spec.leading_edge_surface_step = c.real("mesh.leading_edge_surface_step");
  spec.trailing_edge_surface_step = c.real("mesh.trailing_edge_surface_step");
  return spec;
}

mesh::WingPlanform planformFromCase(const io::Case& c) {
  mesh::WingPlanform p;
  p.semispan = c.real("wing.semispan");
  p.taper = c.real("wing.taper");
  p.sweep_quarter_chord_deg = c.real("wing.sweep_deg");
  return p;
}

bool isWingLayout(const flow::BoundaryLayout& layout) {
  for (const auto& seg : layout.segments)
    if (seg.dir == 2 && seg.side == 1) return seg.kind == flow::BoundaryKind::FarField;
  return false;
}

double forceReferenceArea(const MeshSetup& m) {
  if (!isWingLayout(m.layout)) return forceReferenceArea(m.block);
  // A wing's coefficients are per its planform area: half the wall's area projected on the
  // x-z plane (upper and lower surface) from the root to the tip plane. The last wall layer, which
  // closes the tip, is left out: the sum is then the trapezoid itself when the edges are straight.
  double area = 0.0;
  for (const auto& seg : m.layout.segments) {
    if (seg.kind != flow::BoundaryKind::Wall) continue;
    for (int k = seg.lo[2]; k + 1 < seg.hi[2]; ++k)
      for (int i = seg.lo[0]; i < seg.hi[0]; ++i)
        area += std::fabs(m.metrics.face_area[1][m.metrics.face(1, i, 0, k)][1]);
  }
  return 0.5 * area;
}

MeshSetup buildMesh(const io::Case& c) {
  MeshSetup m;
  const std::string file = c.resolvePath("mesh.file");
  if (!file.empty()) {
    auto blocks = mesh::readPlot3D(file);
    if (blocks.size() != 1)
      throw std::runtime_error(
          fmt::format("{}: {} blocks found; aeromol's 2-D cases expect one C-mesh block", file, blocks.size()));
    mesh::StructuredBlock b = std::move(blocks.front());
    if (b.nk() == 2 || b.ni() == 2 || b.nj() == 2) b = mesh::planarSliceFromCfl3d2D(b, file);
    m.block = std::move(b);
    m.origin = file;
  } else if (c.text("mesh.type") == "c-h") {
    const auto airfoil = mesh::Airfoil::byName(c.text("mesh.airfoil"), airfoilDataDirectory());
    mesh::CHMeshSpec spec;
    spec.section = sectionSpecFromCase(c);
    spec.nk = static_cast<int>(c.integer("mesh.nk"));
    spec.tip_plane = static_cast<int>(c.integer("mesh.tip_plane"));
    spec.root_spacing = c.real("mesh.root_spacing");
    spec.tip_spacing = c.real("mesh.tip_spacing");
    const mesh::WingPlanform planform = planformFromCase(c);
    try {
      m.block = mesh::generateCHMesh(airfoil, planform, spec);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("{}: mesh.type = \"c-h\", mesh.ni = {}, mesh.nj = {}, mesh.nk = {}, "
                                           "mesh.tip_plane = {}: {}", c.source(), spec.section.ni, spec.section.nj,
                                           spec.nk, spec.tip_plane, e.what()));
    }
    m.origin = fmt::format("generated c-h {} {}x{}x{}", airfoil.name(), spec.section.ni, spec.section.nj, spec.nk);
  } else {
    const auto airfoil = mesh::Airfoil::byName(c.text("mesh.airfoil"), airfoilDataDirectory());
    const mesh::CMeshSpec spec = sectionSpecFromCase(c);
    try {
      m.block = mesh::generateCMesh(airfoil, spec);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("{}: mesh.ni = {}, mesh.nj = {}, mesh.wall_spacing = {}, "
                                           "mesh.far_field_chords = {}: {}", c.source(), spec.ni, spec.nj,
                                           spec.wall_spacing, spec.far_field, e.what()));
    }
    m.origin = fmt::format("generated {} {}x{}", airfoil.name(), spec.ni, spec.nj);
  }
  const int coarsening = static_cast<int>(c.integer("mesh.coarsening"));
  if (coarsening > 1) {
    m.block = coarsen(m.block, coarsening, file.empty() ? c.source() : file);
    m.origin += fmt::format(" coarsened by {} to {}x{}{}", coarsening, m.block.ni(), m.block.nj(),
                            m.block.nk() > 1 ? fmt::format("x{}", m.block.nk()) : "");
  }
  const int planes = static_cast<int>(c.integer("mesh.span_planes"));
  if (planes > 1) {
    if (m.block.dimension() != 2)
      throw std::runtime_error(
          fmt::format("{}: mesh.span_planes = {} extrudes a 2-D mesh, but the mesh is 3-D", c.source(), planes));
    m.block = extrude(m.block, planes, c.real("mesh.span"));
    m.origin += fmt::format(" extruded to {} planes over {} chords", planes, c.real("mesh.span"));
  }
  const std::string what = file.empty() ? m.origin : file;
  mesh::requireDistinctNeighbours(m.block, what);
  m.metrics = mesh::computeMetrics(m.block);
  // A grid read from a file may be left-handed (e.g. a CFL3D 2-D slice): reversing i keeps the
  // C-mesh topology and makes every volume positive.
  bool all_negative = true;
  for (double v : m.metrics.volume) all_negative = all_negative && v < 0.0;
  if (!file.empty() && all_negative) {
    mesh::StructuredBlock r(m.block.ni(), m.block.nj(), m.block.nk());
    for (int k = 0; k < m.block.nk(); ++k)
      for (int j = 0; j < m.block.nj(); ++j)
        for (int i = 0; i < m.block.ni(); ++i) r.at(i, j, k) = m.block.at(m.block.ni() - 1 - i, j, k);
    m.block = std::move(r);
    m.metrics = mesh::computeMetrics(m.block);
  }
  mesh::requirePositiveVolumes(m.metrics, what);
  m.layout = flow::detectCMesh(m.block, what);
  m.quality = mesh::assessMesh(m.block, m.metrics);
  return m;
}

flow::FreeStream freeStreamFromCase(const io::Case& c) {
  flow::FreeStream fs;
  fs.mach = c.real("flow.mach");
  fs.alpha_deg = c.real("flow.alpha_deg");
  fs.gamma = c.real("flow.gamma");
  return fs;
}

flow::SpatialScheme schemeFromCase(const io::Case& c) {
  flow::SpatialScheme s;
  s.flux = flow::fluxSchemeNames().parse(c.text("scheme.flux"), "scheme.flux");
  s.reconstruction.order = static_cast<int>(c.integer("scheme.order"));
  s.reconstruction.kappa = c.real("scheme.kappa");
  s.reconstruction.limiter = flow::limiterNames().parse(c.text("scheme.limiter"), "scheme.limiter");
  s.entropy_fix = c.real("scheme.entropy_fix");
  s.reconstruction.epsilon = c.real("scheme.limiter_epsilon");
  s.wall = flow::wallConditionNames().parse(c.text("scheme.wall_condition"), "scheme.wall_condition");
  s.far_field = flow::farFieldStateNames().parse(c.text("scheme.far_field"), "scheme.far_field");
  s.far_field_blend = c.real("scheme.far_field_blend");
  s.sponge.length = c.real("scheme.sponge_length");
  s.sponge.strength = c.real("scheme.sponge_strength");
  s.sponge.exponent = c.real("scheme.sponge_exponent");
  if (s.sponge.enabled() && s.far_field == flow::FarFieldState::PointVortex)
    throw std::invalid_argument(fmt::format("{}: scheme.sponge_length > 0 relaxes the outer field towards the uniform "
                                            "free stream: it cannot be combined with scheme.far_field = point-vortex",
                                            c.source()));
  const double mach = c.real("flow.mach");
  if (s.far_field == flow::FarFieldState::PointVortex && !(mach > 0.0 && mach < 1.0))
    throw std::invalid_argument(fmt::format("{}: scheme.far_field = point-vortex needs a subsonic free stream, "
                                            "0 < flow.mach < 1 (got {})", c.source(), mach));
  return s;
}

SteadyOptions steadyOptionsFromCase(const io::Case& c) {
  SteadyOptions o;
  o.max_iterations = static_cast<int>(c.integer("steady.max_iterations"));
  o.residual_drop = c.real("steady.residual_drop");
  o.cfl_initial = c.real("steady.cfl_initial");
  o.positivity_restarts = static_cast<int>(c.integer("steady.positivity_restarts"));
  o.cfl_max = c.real("steady.cfl_max");
  o.ser_exponent = c.real("steady.ser_exponent");
  o.linear_solver = steadyLinearSolverNames().parse(c.text("steady.linear_solver"), "steady.linear_solver");
  o.krylov_tolerance = c.real("steady.krylov_tolerance");
  o.eisenstat_walker = krylovForcingNames().parse(c.text("steady.krylov_forcing"), "steady.krylov_forcing");
  o.krylov_max_iterations = static_cast<int>(c.integer("steady.krylov_max_iterations"));
  o.preconditioner_lag = static_cast<int>(c.integer("steady.preconditioner_lag"));
  o.preconditioner = steadyPreconditionerNames().parse(c.text("steady.preconditioner"), "steady.preconditioner");
  o.ilu_fill_level = static_cast<int>(c.integer("steady.ilu_fill_level"));
  o.multigrid_levels = static_cast<int>(c.integer("steady.multigrid_levels"));
  o.exact_jacobian_products =
      coupling::exactJacobianProductNames().parse(c.text("steady.jacobian_product"), "steady.jacobian_product");
  return o;
}

time::IntegratorOptions integratorOptionsFromCase(const io::Case& c) {
  time::IntegratorOptions o;
  o.kind = time::integratorNames().parse(c.text("time.integrator"), "time.integrator");
  o.table = c.text("time.table");
  o.fixed_step = !c.flag("time.adaptive") && o.kind != time::IntegratorKind::CvodeBdf;
  o.rtol = c.real("time.rtol");
  o.atol = c.real("time.atol");
  o.atol_per_unknown = time::atolScalingNames().parse(c.text("time.atol_scaling"), "time.atol_scaling");
  o.max_order = static_cast<int>(c.integer("time.bdf_max_order"));
  o.max_nonlinear_iterations = static_cast<int>(c.integer("time.max_newton_iterations"));
  o.max_step_halvings = static_cast<int>(c.integer("time.max_step_halvings"));
  o.stage_extrapolation_order = static_cast<int>(c.integer("time.stage_extrapolation"));
  o.stage_extrapolation_weight = c.real("time.stage_extrapolation_weight");
  o.linear_tolerance_factor = c.real("time.linear_tolerance_factor");  // 0: per integrator (Integrator.hpp)
  o.linear_solver = time::linearSolverNames().parse(c.text("time.linear_solver"), "time.linear_solver");
  return o;
}

coupling::FlowPreconditionerOptions preconditionerFromCase(const io::Case& c) {
  // The flow block's factorization (coupled-klu: block ILU of the flow block, unused then).
  const bool klu = stagePreconditionerNames().parse(c.text("time.preconditioner"), "time.preconditioner") ==
                   StagePreconditioner::Klu;
  if (klu) return {coupling::PreconditionerKind::Klu, 0};
  coupling::FlowPreconditionerOptions o{coupling::PreconditionerKind::BlockIlu0,
                                        static_cast<int>(c.integer("time.ilu_fill_level"))};
  o.multigrid_levels = static_cast<int>(c.integer("time.multigrid_levels"));
  o.multigrid_cycle.pre_smoothings = static_cast<int>(c.integer("time.multigrid_pre_smoothings"));
  o.multigrid_cycle.post_smoothings = static_cast<int>(c.integer("time.multigrid_post_smoothings"));
  return o;
}

bool exactJacobianProductsFromCase(const io::Case& c) {
  return coupling::exactJacobianProductNames().parse(c.text("time.jacobian_product"), "time.jacobian_product");
}

bool coupledPreconditionerFromCase(const io::Case& c) {
  return stagePreconditionerNames().parse(c.text("time.preconditioner"), "time.preconditioner") ==
         StagePreconditioner::CoupledKlu;
}

AnalysisType analysisTypeFromCase(const io::Case& c) {
  return analysisTypeNames().parse(c.text("analysis.type"), "analysis.type");
}

}  // namespace aeromol::analysis
