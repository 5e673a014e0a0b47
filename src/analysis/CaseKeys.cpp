// The case-file schema of aeromol: every key, its type, default, constraints and meaning. The
// allowed values of an enumerated option come from the name table of the module that owns it.
#include "analysis/CaseKeys.hpp"

#include "analysis/ForcedMotion.hpp"
#include "analysis/Setup.hpp"
#include "analysis/SteadySolver.hpp"
#include "coupling/AeroelasticScheme.hpp"
#include "coupling/AleFlowSystem.hpp"
#include "flow/EulerResidual.hpp"
#include "flow/Flux.hpp"
#include "flow/Reconstruction.hpp"
#include "time/Integrator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace aeromol::analysis {

namespace {

using io::Def;
constexpr io::ValueType kBool = io::ValueType::Boolean;
constexpr io::ValueType kInt = io::ValueType::Integer;
constexpr io::ValueType kReal = io::ValueType::Real;
constexpr io::ValueType kText = io::ValueType::String;
constexpr io::ValueType kList = io::ValueType::RealList;

template <class E> std::vector<std::string> namesOf(const std::vector<std::pair<E, const char*>>& table) {
  std::vector<std::string> v;
  for (const auto& e : table) v.emplace_back(e.second);
  return v;
}

// time.integrator: IMEX is not chosen here but by coupling.scheme = monolithic-imex.
std::vector<std::string> caseIntegratorNames() {
  std::vector<std::string> v;
  for (const auto& [k, n] : time::integratorNames().entries())
    if (k != time::IntegratorKind::ArkodeImex) v.emplace_back(n);
  return v;
}

// The rules between keys: combinations that cannot work are refused when the case is read,
// before any mesh is built, each in one line naming the case file and the keys.
void crossKeyRules(const io::Case& c) {
  const std::string& src = c.source();
  const std::int64_t ni = c.integer("mesh.ni");
  const std::int64_t airfoil_points = c.integer("mesh.airfoil_points");
  if (airfoil_points != 0 && (airfoil_points % 2 == 0 || airfoil_points < 11))
    throw io::CaseError(fmt::format("{}: mesh.airfoil_points = {}{}: expected 0 (automatic) or an odd integer >= 11",
                                    src, airfoil_points, c.describeOrigin("mesh.airfoil_points")));
  // A memory bound before anything is allocated.
  for (const char* prefix : {"flutter.qbar", "flutter.q_ratio"}) {
    const std::string first = std::string(prefix) + "_first", last = std::string(prefix) + "_last";
    if (c.real(last) < c.real(first))
      throw io::CaseError(fmt::format("{}: {} = {} is below {} = {}: expected an ascending range", src, last,
                                      c.real(last), first, c.real(first)));
  }
  if (c.integer("flutter.krylov_deflation") >= c.integer("flutter.krylov_restart"))
    throw io::CaseError(fmt::format("{}: flutter.krylov_deflation = {}{} must be below flutter.krylov_restart = {}",
                                    src, c.integer("flutter.krylov_deflation"),
                                    c.describeOrigin("flutter.krylov_deflation"), c.integer("flutter.krylov_restart")));
  const bool wing_mesh = c.text("mesh.type") == "c-h";
  const char* planes_key = wing_mesh ? "mesh.nk" : "mesh.span_planes";
  const double points = double(ni) * double(c.integer("mesh.nj")) * double(c.integer(planes_key));
  if (points > 2e7)
    throw io::CaseError(fmt::format("{}: mesh.ni x mesh.nj x {} = {} x {} x {} = {:.3g} grid points{}: "
                                    "expected at most 2e7 (the sparse Jacobians of a larger mesh do not fit in "
                                    "memory: 159x49 already needs 4.65 M LU non-zeros for its 7584 cells)",
                                    src, planes_key, ni, c.integer("mesh.nj"), c.integer(planes_key), points,
                                    c.describeOrigin("mesh.ni")));
  // The typical section has two modes; a wing read from a Plot3D file is checked when its modes
  // are built (the topology is known only then).
  if (!wing_mesh && c.text("mesh.file").empty() && c.reals("aeroelastic.initial_velocity").size() != 2)
    throw io::CaseError(fmt::format("{}: aeroelastic.initial_velocity has {} values{}: the typical section expects 2 "
                                    "(one per mode)", src, c.reals("aeroelastic.initial_velocity").size(),
                                    c.describeOrigin("aeroelastic.initial_velocity")));
  if (wing_mesh) {
    if (!c.text("mesh.file").empty())
      throw io::CaseError(fmt::format("{}: mesh.type = \"c-h\" generates the wing mesh, but mesh.file is given too "
                                      "(a Plot3D grid's topology is recognised from the file: leave mesh.type out)",
                                      src));
    if (c.integer("mesh.span_planes") > 1)
      throw io::CaseError(fmt::format("{}: mesh.span_planes = {} extrudes a 2-D mesh, but mesh.type = \"c-h\" is "
                                      "already 3-D", src, c.integer("mesh.span_planes")));
    const std::string& type_name = c.text("analysis.type");
    if (type_name == "forced" || type_name == "pulse")
      throw io::CaseError(fmt::format("{}: analysis.type = \"{}\" moves a typical section rigidly; on the wing mesh "
                                      "(mesh.type = \"c-h\") run \"steady\" or \"aeroelastic\"", src, type_name));
    if (type_name == "aeroelastic") {
      const std::size_t modes = static_cast<std::size_t>(c.integer("wing.modes"));
      if (c.text("wing.modes_file").empty())
        throw io::CaseError(fmt::format("{}: analysis.type = \"aeroelastic\" on the wing mesh needs wing.modes_file "
                                        "(the finite-element mode table)", src));
      for (const char* key : {"wing.generalized_mass", "wing.generalized_stiffness", "aeroelastic.initial_velocity"})
        if (c.reals(key).size() != modes)
          throw io::CaseError(fmt::format("{}: {} has {} values{}: expected wing.modes = {} (one per mode)", src, key,
                                          c.reals(key).size(), c.describeOrigin(key), modes));
      const std::size_t nd = c.reals("wing.damping_ratios").size();
      if (nd != 0 && nd != modes)
        throw io::CaseError(fmt::format("{}: wing.damping_ratios has {} values: expected none or wing.modes = {}", src,
                                        nd, modes));
      for (const char* key : {"wing.generalized_mass", "wing.generalized_stiffness"})
        for (double v : c.reals(key))
          if (!(v > 0.0))
            throw io::CaseError(fmt::format("{}: {} = {}: expected positive values", src, key, v));
    }
    const std::int64_t nk = c.integer("mesh.nk"), tip = c.integer("mesh.tip_plane");
    if (tip > nk - 3)
      throw io::CaseError(fmt::format("{}: mesh.tip_plane = {}{} must be at most mesh.nk - 3 = {} (two spanwise "
                                      "intervals beyond the tip at least)", src, tip,
                                      c.describeOrigin("mesh.tip_plane"), nk - 3));
    const std::int64_t n = c.integer("mesh.coarsening");
    const std::int64_t te = airfoil_points == 0 ? -1 : (ni - airfoil_points) / 2;
    if (n > 1 && (tip % n != 0 || (te >= 0 && te % n != 0)))
      throw io::CaseError(fmt::format("{}: mesh.coarsening = {} needs the tip plane ({}) and the trailing-edge "
                                      "index (mesh.ni - mesh.airfoil_points) / 2 = {} divisible by {}, so that the "
                                      "coarse mesh keeps the wing's tip and trailing edge", src, n, tip, te, n));
  }
  if (airfoil_points >= ni)
    throw io::CaseError(fmt::format("{}: mesh.airfoil_points = {}{} must be less than mesh.ni = {}{}", src,
                                    airfoil_points, c.describeOrigin("mesh.airfoil_points"), ni,
                                    c.describeOrigin("mesh.ni")));
  const AnalysisType type = analysisTypeNames().parse(c.text("analysis.type"), "analysis.type");
  const auto scheme = coupling::couplingSchemeFromString(c.text("coupling.scheme"));
  const bool klu_direct = time::linearSolverNames().parse(c.text("time.linear_solver"), "time.linear_solver") ==
                          time::LinearSolverKind::KluDirect;
  const bool coupled = stagePreconditionerNames().parse(c.text("time.preconditioner"), "time.preconditioner") ==
                       StagePreconditioner::CoupledKlu;
  const auto integrator = time::integratorNames().parse(c.text("time.integrator"), "time.integrator");
  if (const std::string& name = c.text("time.table"); !name.empty() && integrator != time::IntegratorKind::CvodeBdf) {
    const bool erk = integrator == time::IntegratorKind::ArkodeErk;
    const auto& known = erk ? time::arkodeErkTableNames() : time::arkodeDirkTableNames();
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw io::CaseError(fmt::format("{}: time.table = \"{}\"{}: not an {} table of ARKODE (one of {})", src, name,
                                      c.describeOrigin("time.table"), erk ? "explicit (ERK)" : "implicit (DIRK)",
                                      fmt::join(known, ", ")));
  }
  // Minmod's kinks (at every sign change and wherever |a| = b|b|) make R piecewise smooth, and at
  // the shocks and extrema some are active at the solution: the steady Newton iteration stalls at
  // 3-6 orders and every implicit step fails its first Newton iteration (docs/reliability.md).
  if (type != AnalysisType::Steady && c.text("scheme.limiter") == "minmod")
    throw io::CaseError(fmt::format("{}: scheme.limiter = \"minmod\"{} with analysis.type = \"{}\": minmod is not "
                                    "differentiable, so the steady start stalls and every implicit step fails its "
                                    "Newton iteration; use van-albada (docs/reliability.md)",
                                    src, c.describeOrigin("scheme.limiter"), c.text("analysis.type")));
  if ((type == AnalysisType::Forced || type == AnalysisType::Pulse) && (klu_direct || coupled))
    throw io::CaseError(src + ": " +
                        (klu_direct ? "time.linear_solver = \"klu\"" : "time.preconditioner = \"coupled-klu\"") +
                        " needs analysis.type = \"aeroelastic\" with a monolithic coupling.scheme");
  if (c.integer("time.ilu_fill_level") > 0 &&
      stagePreconditionerNames().parse(c.text("time.preconditioner"), "time.preconditioner") != StagePreconditioner::Ilu0)
    throw io::CaseError(fmt::format("{}: time.ilu_fill_level = {}{} is the fill of the block ILU and needs "
                                    "time.preconditioner = \"ilu0\", not \"{}\"",
                                    src, c.integer("time.ilu_fill_level"), c.describeOrigin("time.ilu_fill_level"),
                                    c.text("time.preconditioner")));
  if (c.integer("steady.multigrid_levels") > 1 && c.integer("steady.ilu_fill_level") > 0)
    throw io::CaseError(fmt::format("{}: steady.multigrid_levels = {}{} smooths with block ILU(0) and needs "
                                    "steady.ilu_fill_level = 0",
                                    src, c.integer("steady.multigrid_levels"), c.describeOrigin("steady.multigrid_levels")));
  if (c.integer("time.multigrid_levels") > 1 &&
      (c.integer("time.ilu_fill_level") > 0 ||
       stagePreconditionerNames().parse(c.text("time.preconditioner"), "time.preconditioner") != StagePreconditioner::Ilu0))
    throw io::CaseError(fmt::format("{}: time.multigrid_levels = {}{} smooths with block ILU(0) and needs "
                                    "time.preconditioner = \"ilu0\" with time.ilu_fill_level = 0",
                                    src, c.integer("time.multigrid_levels"), c.describeOrigin("time.multigrid_levels")));
  if (type != AnalysisType::Aeroelastic) return;
  if (!coupling::isMonolithic(scheme) && (coupled || klu_direct))
    throw io::CaseError(src + ": " +
                        (coupled ? "time.preconditioner = \"coupled-klu\"" : "time.linear_solver = \"klu\"") +
                        " needs a monolithic coupling.scheme (monolithic-imex or monolithic-implicit), not \"" +
                        c.text("coupling.scheme") + "\"");
  if (scheme == coupling::CouplingSchemeKind::Subiterated && integrator == time::IntegratorKind::CvodeBdf)
    throw io::CaseError(src +
                        ": coupling.scheme = \"subiterated\" repeats each flow step and needs an "
                        "ARKODE time.integrator, not \"cvode-bdf\"");
  // monolithic-imex always integrates with ARKODE's additive (IMEX) pair; another integrator
  // would be silently replaced.
  if (scheme == coupling::CouplingSchemeKind::MonolithicImex && integrator != time::IntegratorKind::ArkodeDirk)
    throw io::CaseError(fmt::format("{}: time.integrator = \"{}\"{} with coupling.scheme = \"monolithic-imex\": that "
                                    "scheme integrates with ARKODE's IMEX pair (its implicit half is the DIRK table, "
                                    "time.table); for another integrator use coupling.scheme = \"monolithic-implicit\"",
                                    src, c.text("time.integrator"), c.describeOrigin("time.integrator")));
  const std::string& table = c.text("time.table");
  if (scheme == coupling::CouplingSchemeKind::MonolithicImex && !table.empty() &&
      (table.rfind("ARKODE_ARK", 0) != 0 || table.find("_DIRK_") == std::string::npos))
    throw io::CaseError(src + ": time.table = \"" + table +
                        "\": coupling.scheme = \"monolithic-imex\" needs the DIRK table of an ARK pair "
                        "(e.g. ARKODE_ARK324L2SA_DIRK_4_2_3) or an empty time.table");
}

io::Schema buildSchema() {
  io::Schema s;
  auto add = [&s](const io::KeyDef& d) { s.push_back(d); };
  using I = std::int64_t;
  using List = std::vector<double>;

  // [analysis]
  add(Def("analysis.type", kText, std::string("steady"),
          "Analysis to run: steady solves the steady Euler equations, forced also runs forced "
          "harmonic rigid-body motions about that steady solution (see [motion] and [time]) and "
          "computes the generalized aerodynamic forces, pulse obtains them for all reduced "
          "frequencies from one exponentially shaped pulse of motion per mode (FFT transfer function), "
          "aeroelastic marches the typical section of [structure] in time with the flow from that "
          "steady solution and identifies its modal damping and frequencies ([aeroelastic], [coupling]).")
          .oneOf(analysisTypeNames().names()));
  add(Def("analysis.threads", kInt, I{0},
          "Threads of this run for the residual and the vector operations (0: OMP_NUM_THREADS if set, else "
          "every core; the children of a sweep or study get the cores divided among them). Results are "
          "bitwise the same for any count.")
          .atLeast(0)
          .atMost(1024));

  // [mesh]
  add(Def("mesh.file", kText, std::string(""),
          "Plot3D grid file to use instead of the built-in C-mesh generator (relative paths are "
          "relative to the case file's directory, to the working directory when given with --set; empty "
          "means generate the mesh)."));
  add(Def("mesh.type", kText, std::string("c"),
          "Built-in mesh generator: \"c\", the 2-D C-mesh about the section; \"c-h\", the 3-D C-H mesh "
          "about a semispan wing on a symmetry wall (the [wing] planform, C-type about each section, "
          "H-type spanwise, collapsed to a cut beyond the tip; mesh.ni, mesh.nj and "
          "mesh.airfoil_points default to the paper's 193, 33 and 129 then). A Plot3D mesh.file is "
          "recognised by its own topology.")
          .oneOf({"c", "c-h"}));
  add(Def("mesh.airfoil", kText, std::string("naca0012"), "Airfoil section used by the built-in mesh generators.")
          .matching("naca####|naca64a010|naca65a004|naca65a004-agard765",
                    "'naca' followed by 4 digits such as naca0012 or naca2412, or one of "
                    "naca64a010, naca65a004 (NACA TN 3047), naca65a004-agard765 (AGARD R-765, the AGARD "
                    "445.6 wing's table)"));
  add(Def("mesh.ni", kInt, I{159},
          "Number of grid points in the wrap-around direction of the C-mesh (along the wake cut, "
          "around the airfoil and back).")
          .atLeast(21)
          .atMost(20001)
          .odd());
  add(Def("mesh.nj", kInt, I{49},
          "Number of grid points in the normal direction, from the airfoil to the outer boundary.")
          .atLeast(5)
          .atMost(20001));
  add(Def("mesh.airfoil_points", kInt, I{0},
          "Number of the wrap-around points that lie on the airfoil surface (odd, at least 11, less "
          "than mesh.ni); 0 chooses 2 floor(0.35 mesh.ni) + 1 (111 for 159).")
          .atLeast(0));
  add(Def("mesh.far_field_chords", kReal, 15.0, "Distance of the outer boundary from the airfoil, in chords.")
          .above(1));
  add(Def("mesh.wall_spacing", kReal, 0.004, "Height of the first cell at the wall, in chords.").above(0).below(0.1));
  add(Def("mesh.wake_max_spacing", kReal, 0.0,
          "Largest step along the wake cut of the generated C-mesh, in chords: the wake nodes grow "
          "geometrically from the trailing-edge step up to this and then stay uniform, so that the shed "
          "vorticity stays resolved out to the outflow (0: a plain geometric series to the far field, "
          "whose last steps are several chords). Needs mesh.ni large enough; the error says how large.")
          .atLeast(0));
  add(Def("mesh.wake_cut_spacing", kReal, 0.0,
          "Height of the first cells across the wake cut of the generated C-mesh (and of the C-H mesh's "
          "sections), in chords: the cross-stream resolution of the shed vortex sheet, reached over the "
          "first 4 wake nodes behind the trailing edge (0: mesh.wall_spacing, one height along the whole "
          "cut; from mesh.trailing_edge_spacing if that is set). For studies that separate the wake's first cells from the wall's.")
          .atLeast(0)
          .below(0.1));
  add(Def("mesh.trailing_edge_spacing", kReal, 0.0,
          "Height of the first cell at the trailing edge of the generated C-mesh (and of the C-H mesh's "
          "sections), in chords, reached geometrically from mesh.wall_spacing over the last 0.1 chord of both "
          "surfaces; the wake cut's blend then starts from it (0: mesh.wall_spacing). For studies that "
          "separate the trailing edge's first cells from the rest of the wall's.")
          .atLeast(0)
          .below(0.1));
  add(Def("mesh.leading_edge_spacing", kReal, 0.0,
          "Height of the first cell at the leading edge of the generated C-mesh (and of the C-H mesh's "
          "sections), in chords, reached geometrically from mesh.wall_spacing over the first 0.1 chord of "
          "both surfaces (0: mesh.wall_spacing). For studies that separate the leading edge's first cells "
          "from the rest of the wall's.")
          .atLeast(0)
          .below(0.1));
  add(Def("mesh.leading_edge_surface_step", kReal, 0.0,
          "Arc length of the first surface interval at the leading edge of the generated C-mesh (and of the "
          "C-H mesh's sections), in chords. With this or mesh.trailing_edge_surface_step set, each surface's "
          "mesh.airfoil_points are placed by arc length with a two-sided tanh stretching between the two "
          "steps (an unset one keeps the default distribution's step there); 0 and 0: the default, cosine "
          "in x (about 0.0048 at the leading edge and 0.0064 at the trailing edge with 111 points on the "
          "NACA 0012). For chordwise studies that refine an edge without changing the point count.")
          .atLeast(0)
          .below(0.1));
  add(Def("mesh.trailing_edge_surface_step", kReal, 0.0,
          "The same at the trailing edge: arc length of the last surface interval, in chords (0: the "
          "default distribution's; see mesh.leading_edge_surface_step).")
          .atLeast(0)
          .below(0.1));
  add(Def("mesh.normal_max_spacing", kReal, 0.0,
          "Largest step along the outward lines of the generated C-mesh (and of the C-H mesh's sections), in chords: the nodes grow "
          "geometrically from mesh.wall_spacing up to this (by arc length along each line) and then stay "
          "uniform, so that waves stay resolved out to the far field (0: a plain geometric series, whose "
          "outer cells are several chords). For far-field distance studies; needs mesh.nj large enough, "
          "the error says how large.")
          .atLeast(0));
  add(Def("mesh.smoothing_iterations", kInt, I{300},
          "Number of elliptic smoothing sweeps applied to the interior of the generated mesh (0 "
          "keeps the algebraic mesh); if cells are still folded, sweeps are added until all are valid.")
          .atLeast(0));
  add(Def("mesh.coarsening", kInt, I{1},
          "Keep every n-th grid line in each direction of the generated or read mesh (1 keeps all): "
          "exactly nested meshes for grid-convergence studies.")
          .atLeast(1));
  add(Def("mesh.nk", kInt, I{41},
          "Spanwise grid planes of the C-H wing mesh (mesh.type = \"c-h\"), from the root to the outer "
          "span boundary.")
          .atLeast(5)
          .atMost(4097));
  add(Def("mesh.tip_plane", kInt, I{24},
          "Index of the spanwise plane at the wing tip (mesh.type = \"c-h\"): planes 0 to mesh.tip_plane "
          "carry the wing, the planes beyond are collapsed sections out to mesh.far_field_chords past "
          "the tip.")
          .atLeast(2));
  add(Def("mesh.root_spacing", kReal, 0.04,
          "Spanwise step of the C-H mesh at the root, in root chords.")
          .above(0));
  add(Def("mesh.tip_spacing", kReal, 0.015,
          "Spanwise step of the C-H mesh on both sides of the wing tip, in root chords (the tip "
          "closes over one such step).")
          .above(0));
  add(Def("mesh.span_planes", kInt, I{1},
          "Spanwise planes of a 3-D mesh made by extruding the generated or read 2-D mesh along z "
          "(1: the 2-D mesh itself). The extruded block has symmetry planes at both ends; the "
          "analyses run in 3-D on it (a check of the 3-D path against the 2-D answer).")
          .atLeast(1)
          .atMost(4096));
  add(Def("mesh.span", kReal, 1.0,
          "Spanwise extent of the extruded 3-D mesh (mesh.span_planes > 1), chords; the force "
          "coefficients are per unit span.")
          .above(0));

  // [wing]
  add(Def("wing.semispan", kReal, 0.762 / 0.5587,
          "Semispan of the wing from the root (symmetry) plane to the tip, in root chords (the C-H "
          "mesh's length unit; AGARD 445.6: 0.762 m over a 0.5587 m root chord).")
          .above(0));
  add(Def("wing.taper", kReal, 0.3682 / 0.5587, "Tip chord over root chord (AGARD 445.6: 0.3682 m / 0.5587 m).")
          .above(0)
          .atMost(1));
  add(Def("wing.sweep_deg", kReal, 45.0, "Sweep angle of the wing's quarter-chord line, degrees.")
          .above(-80)
          .below(80));
  add(Def("wing.modes_file", kText, std::string(""),
          "Finite-element mode table of the wing (CSV: index, x, y, z, then dX, dY, dZ per mode; x "
          "chordwise, y spanwise, z normal, metres; relative to the case file's directory, to the working "
          "directory when given with --set), e.g. "
          "agard445.6/agard_modes.csv. Needed by a wing's aeroelastic analysis."));
  add(Def("wing.modes", kInt, I{4}, "Number of the table's modes (the first ones) in the wing's modal model.")
          .atLeast(1)
          .atMost(64));
  add(Def("wing.generalized_mass", kList, List{},
          "Generalized mass of each of the wing.modes modes, in the table's units (AGARD 445.6: "
          "2.9107e-4, 8.3181e-5, 1.7447e-4, 3.4281e-5)."));
  add(Def("wing.generalized_stiffness", kList, List{},
          "Generalized stiffness of each mode, in the table's units (AGARD 445.6: 1.0468, 5.3468, 17.3717, "
          "12.9114)."));
  add(Def("wing.damping_ratios", kList, List{},
          "Structural damping ratio of each mode (empty: undamped)."));
  add(Def("wing.root_chord_m", kReal, 0.5587, "Root chord in metres: the mesh's length unit in the table's.").above(0));
  add(Def("wing.density", kReal, 1.93e-4 * 515.3788,
          "Reference free-stream density, kg/m^3 (default: the AGARD 445.6 flutter point at M 0.901, "
          "1.93e-4 slug/ft^3).")
          .above(0));
  add(Def("wing.speed_of_sound", kReal, 973.4 * 0.3048 / 0.901,
          "Free-stream speed of sound, m/s (default: that of the AGARD 445.6 flutter point, 973.4 ft/s at "
          "M 0.901).")
          .above(0));
  add(Def("wing.q_ratio", kReal, 1.0,
          "Dynamic pressure as a multiple of the reference one (1/2 wing.density V^2, V = flow.mach "
          "wing.speed_of_sound): the density is scaled, the Mach number and speed of sound kept.")
          .above(0)
          .atMost(100));
  add(Def("wing.omega_alpha", kReal, 239.3,
          "Reference frequency omega_alpha of the wing, rad/s (the speed index V* = V / (b_r omega_alpha "
          "sqrt(mass ratio)) and omega / omega_alpha are reported with it; AGARD 445.6: 239.3).")
          .above(0));
  add(Def("wing.mass_ratio", kReal, 143.92,
          "Mass ratio at the reference density (AGARD 445.6 at M 0.901: 143.92); it scales as 1 / "
          "density. 0: V* is not reported.")
          .atLeast(0));

  // [flow]
  add(Def("flow.mach", kReal, 0.8,
          "Free-stream Mach number (validated 0.5 to 1.2; outside that a warning is printed).")
          .above(0)
          .atMost(10));
  add(Def("flow.alpha_deg", kReal, 0.0, "Angle of attack, in degrees.").atLeast(-30).atMost(30));
  add(Def("flow.gamma", kReal, 1.4, "Ratio of specific heats of the gas.").above(1));

  // [scheme]
  add(Def("scheme.flux", kText, std::string("van-leer"),
          "Inviscid flux function: van Leer flux-vector splitting or Roe's approximate Riemann "
          "solver.")
          .oneOf(flow::fluxSchemeNames().names()));
  add(Def("scheme.kappa", kReal, 1.0 / 3.0,
          "MUSCL reconstruction parameter: 1/3 gives the third-order upwind-biased scheme, -1 the "
          "second-order fully upwind scheme and 0 Fromm's scheme.")
          .atLeast(-1)
          .atMost(1));
  add(Def("scheme.limiter", kText, std::string("van-albada"),
          "Slope limiter applied to the MUSCL reconstruction (none gives the unlimited scheme, "
          "suitable only for flows without shocks; minmod is not differentiable, which defeats Newton's "
          "method, so only steady analyses accept it).")
          .oneOf(flow::limiterNames().names()));
  add(Def("scheme.limiter_epsilon", kReal, 1.0e-6,
          "Constant of the smooth van Albada limiter, added to the slope products: larger values make "
          "the limiter smoother (better Newton convergence) and less active. It acts on differences of the "
          "primitive variables (free-stream units) and is off where they are well below its square root. At 1e-6 "
          "it clips the smooth leading-edge peak of meshes with 225 and more surface points, which scatters their "
          "linear flutter point by 0.01-0.02 in Qbar; with 1e-4 they agree within 0.004 (models/"
          "isogai_case_a_resolved.toml uses it). But 1e-4 stalls Newton at the weak shock of the 81 x 25 mesh "
          "at M 0.8, alpha 1.25, so the default stays 1e-6 (docs/linear-flutter.md, \"Why the limiter's "
          "constant matters\").")
          .above(0)
          .below(1));
  add(Def("scheme.order", kInt, I{2},
          "Spatial order: 1 is first order without reconstruction, 2 is second-order MUSCL.")
          .atLeast(1)
          .atMost(2));
  add(Def("scheme.entropy_fix", kReal, 0.05,
          "Width of Harten's entropy fix for the Roe flux, as a fraction of the spectral radius.")
          .atLeast(0)
          .below(1));
  add(Def("scheme.far_field", kText, std::string("free-stream"),
          "Exterior state of the characteristic far field: the uniform free stream, or the free "
          "stream plus the compressible point vortex of the airfoil's lift at its quarter chord "
          "(2-D, subsonic; the circulation is taken from the current wall pressures, its Jacobian "
          "included). It reduces the dependence of the lift on the far-field distance "
          "(docs/verification.md, \"Point-vortex far field\").")
          .oneOf(flow::farFieldStateNames().names()));
  add(Def("scheme.far_field_blend", kReal, 0.0,
          "Width of the band of normal velocity, as a fraction of the boundary's sound speed, over which the "
          "characteristic far field takes its entropy and tangential velocity smoothly (C1) from the exterior "
          "(inflow) to the interior (outflow). 0: the sharp switch at zero normal velocity. The switch is not "
          "differentiable where the flow runs along the boundary, and it stalls the steady Newton iteration "
          "once shocks carry entropy there (159 x 49 at 15 chords: M 0.9 and 0.95, alpha 0); a band makes "
          "them converge (docs/performance.md, \"The far field's inflow-outflow switch\").")
          .atLeast(0)
          .below(1));
  add(Def("scheme.wall_condition", kText, std::string("mirror"),
          "Ghost state of the slip wall. mirror: the donor cell's state with its relative normal "
          "velocity reflected (zero normal pressure gradient at the wall, an O(h) pressure error "
          "where the wall is curved). curvature-corrected: the ghost pressure follows the normal-"
          "momentum balance dp/dn = rho V_t^2 kappa of the wall's curvature, with the donor's "
          "entropy and total enthalpy (Dadone & Grossman 1994); it reduces the spurious entropy of "
          "the leading edge (docs/linear-flutter.md, \"Leading-edge resolution\").")
          .oneOf(flow::wallConditionNames().names()));
  add(Def("scheme.sponge_length", kReal, 0.0,
          "Thickness of the absorbing (sponge) layer in front of the far field, in chords (root chords "
          "for a wing), measured along the grid lines from the far-field faces; 0: no layer. In the "
          "layer the residual gains sigma(d) V (U - U_inf) with sigma = scheme.sponge_strength "
          "((L - d) / L)^scheme.sponge_exponent, which damps the outgoing waves the characteristic "
          "condition partly reflects (oblique incidence, the wake outflow). The free stream stays "
          "an exact solution, but a steady field is relaxed towards it in the layer: keep the layer "
          "well outside the region of interest (docs/linear-flutter.md, \"Sponge layer\"). Not with "
          "scheme.far_field = point-vortex.")
          .atLeast(0));
  add(Def("scheme.sponge_strength", kReal, 0.5,
          "Relaxation rate sigma of the sponge layer at the far-field faces, in a_inf / chord "
          "(scheme.sponge_length > 0).")
          .above(0));
  add(Def("scheme.sponge_exponent", kReal, 2.0,
          "Exponent of the sponge layer's ramp sigma ~ ((L - d) / L)^p: a smooth ramp (p >= 2) "
          "reflects less at the layer's inner edge.")
          .atLeast(0)
          .atMost(8));

  // [steady]
  add(Def("steady.max_iterations", kInt, I{300}, "Maximum number of nonlinear (pseudo-time) iterations.").atLeast(1));
  add(Def("steady.residual_drop", kReal, 10.0,
          "Target drop of the residual L2 norm, in orders of magnitude, at which the solution "
          "counts as converged.")
          .above(0));
  add(Def("steady.cfl_initial", kReal, 5.0, "CFL number of the first iteration.").above(0));
  add(Def("steady.positivity_restarts", kInt, I{2},
          "Restarts from the initial state, each with steady.cfl_initial divided by 5, after an update that "
          "leaves a cell's density or pressure negative even when relaxed (the output says so).")
          .atLeast(0)
          .atMost(5));
  add(Def("steady.cfl_max", kReal, 1.0e12, "Upper limit of the CFL number as it grows.").above(0));
  add(Def("steady.ser_exponent", kReal, 1.0,
          "Switched-evolution-relaxation exponent p in CFL = cfl_initial * (R0/R)^p, with R0 the "
          "first and R the current residual norm (0 keeps the CFL fixed).")
          .atLeast(0));
  add(Def("steady.linear_solver", kText, std::string("newton-krylov"),
          "Linear solver of each Newton step: newton-krylov runs GMRES preconditioned by the "
          "first-order Jacobian (steady.preconditioner, steady.jacobian_product), klu-direct "
          "factors the full second-order Jacobian with KLU, defect-correction factors only the "
          "first-order Jacobian with KLU.")
          .oneOf(steadyLinearSolverNames().names()));
  add(Def("steady.krylov_tolerance", kReal, 0.01,
          "Relative tolerance of each linear solve (reduction of the GMRES residual).")
          .above(0)
          .below(1));
  add(Def("steady.krylov_forcing", kText, std::string("eisenstat-walker"),
          "Linear tolerance of each Newton step: constant (steady.krylov_tolerance) or eisenstat-walker "
          "(0.9 (R_k/R_k-1)^2, safeguarded, between krylov_tolerance/10 and 0.5).")
          .oneOf(krylovForcingNames().names()));
  add(Def("steady.krylov_max_iterations", kInt, I{60}, "Maximum number of GMRES iterations per linear solve.")
          .atLeast(1));
  add(Def("steady.preconditioner_lag", kInt, I{5},
          "Number of Newton iterations between refactorizations of the preconditioner (1 "
          "refactors it every iteration).")
          .atLeast(1));
  add(Def("steady.preconditioner", kText, std::string("ilu0"),
          "Preconditioner of newton-krylov: ilu0 factors the first-order Jacobian system incompletely by "
          "block ILU(0) (cost linear in the cells; 4x faster than klu on 159x49), klu exactly (fill grows "
          "faster than the mesh). The other linear solvers always use KLU.")
          .oneOf(steadyPreconditionerNames().names()));
  add(Def("steady.ilu_fill_level", kInt, I{0},
          "Level of fill k of steady.preconditioner = ilu0 (block ILU(k) of the first-order Jacobian system; "
          "0: no fill).")
          .atLeast(0)
          .atMost(4));
  add(Def("steady.multigrid_levels", kInt, I{2},
          "Levels of the agglomeration multigrid V-cycle around steady.preconditioner = ilu0 (1: block ILU(0) "
          "alone; the cycle as time.multigrid_levels, one ILU(0) smoothing before and after each coarse "
          "correction). Two levels cut the GMRES iterations by 45-75 % and the time by 1.1-2.5x on 159x49, "
          "1.3x on the paper's wing mesh (docs/performance.md). Needs steady.ilu_fill_level = 0; with a fill "
          "level set, set this to 1.")
          .atLeast(1)
          .atMost(8));
  add(Def("steady.jacobian_product", kText, std::string("finite-difference"),
          "Jacobian-vector products of newton-krylov: finite-difference (one residual evaluation) or "
          "complex-step (exact, about 5 residual evaluations).")
          .oneOf(coupling::exactJacobianProductNames().names()));

  // [motion]
  add(Def("motion.mode", kText, std::string("both"),
          "Rigid-body mode(s) forced: plunge (mode 1), pitch about the quarter chord (mode 2), or "
          "both (two runs, one per mode).")
          .oneOf(forcedModeNames().names()));
  add(Def("motion.mesh", kText, std::string("deforming"),
          "How the mesh follows the body: deforming moves the interior nodes by the static response "
          "of a spring mesh to the displaced wall, rigid moves the whole mesh with the body.")
          .oneOf(meshMovementNames().names()));
  add(Def("motion.reduced_frequencies", kList, List{0.0, 0.125, 0.25, 0.5, 0.75, 1.0},
          "Reduced frequencies k = omega c / (2 U) of the harmonic runs; k = 0 gives the steady "
          "derivative from two statically displaced steady solutions.")
          .atLeast(0)
          .sizeBetween(1, 10));
  add(Def("motion.plunge_amplitude", kReal, 0.01, "Amplitude of the plunge motion, in chords.").above(0).atMost(0.5));
  add(Def("motion.pitch_amplitude_deg", kReal, 0.1,
          "Amplitude of the pitch motion about the quarter chord, in degrees.")
          .above(0)
          .atMost(5));
  add(Def("motion.spring_power", kReal, 2.0,
          "Exponent p of the spring stiffness 1/L^p of a mesh edge of length L in the deforming "
          "mesh (paper eq. 2).")
          .atLeast(0)
          .atMost(4));
  add(Def("motion.pulse_width", kReal, 1.0,
          "Width w of the pulse a(t) = A exp(-((t - 4w)/w)^2), in time units c/a_inf; its spectrum "
          "exp(-(omega w/2)^2) must cover the reduced frequencies of interest.")
          .above(0)
          .atMost(20));

  // [time]
  add(Def("time.integrator", kText, std::string("arkode-dirk"),
          "SUNDIALS time integrator: arkode-dirk (ARKODE, diagonally implicit Runge-Kutta), "
          "arkode-erk (ARKODE, explicit Runge-Kutta; with fixed steps refused beyond CFL 4 in the smallest "
          "cell) or cvode-bdf (CVODE, variable-order BDF). coupling.scheme = monolithic-imex takes only "
          "arkode-dirk (the implicit half of its IMEX pair).")
          .oneOf(caseIntegratorNames()));
  add(Def("time.table", kText, std::string(""),
          "ARKODE Butcher table name (e.g. ARKODE_ESDIRK324L2SA_4_2_3, ARKODE_SDIRK_2_1_2, "
          "ARKODE_BOGACKI_SHAMPINE_4_2_3); empty chooses the default: for the flow of the partitioned "
          "aeroelastic schemes (coupling.scheme = staggered, stm, subiterated) ARKODE_TRBDF2_3_3_2, second order "
          "like the coupling itself and with two implicit stages instead of three (1.64 times faster per STM step "
          "on 159x49, the damping unchanged to 2.2e-6 omega_alpha, docs/performance.md); otherwise ARKODE_ESDIRK324L2SA_4_2_3 (third "
          "order), ARKODE_ARK324L2SA_DIRK_4_2_3 for monolithic-imex, ARKODE_BOGACKI_SHAMPINE_4_2_3 for "
          "arkode-erk."));
  add(Def("time.adaptive", kBool, false,
          "Take adaptive time steps controlled by time.rtol and time.atol instead of fixed steps "
          "(CVODE is always adaptive, with the step limited to 1/time.steps_per_cycle of a cycle)."));
  add(Def("time.steps_per_cycle", kInt, I{64}, "Number of time steps per cycle of the forced motion.").atLeast(4));
  add(Def("time.max_cycles", kInt, I{8}, "Maximum number of cycles simulated per reduced frequency.").atLeast(2));
  add(Def("time.pulse_duration", kReal, 60.0,
          "Simulated time of a pulse run (c/a_inf); the forces must have decayed by its end.")
          .above(0));
  add(Def("time.pulse_dt", kReal, 0.05, "Time step of a pulse run (c/a_inf).").above(0));
  add(Def("time.bdf_max_order", kInt, I{2},
          "Highest order of CVODE's BDF method; above 2 BDF is not A-stable and amplifies round-off in "
          "these flows (see docs/unsteady.md).")
          .atLeast(1)
          .atMost(5));
  add(Def("time.cycle_tolerance", kReal, 0.005,
          "Relative change of the generalized forces between two successive cycles below which "
          "the motion counts as periodic and the run stops.")
          .above(0)
          .below(1));
  add(Def("time.preconditioner", kText, std::string("ilu0"),
          "Preconditioner of the Newton-Krylov stage solves, built on the first-order Jacobian: ilu0 "
          "(block incomplete LU without fill, cheap per solve) or klu (exact sparse LU, SuiteSparse KLU) "
          "of the flow block (inside block Gauss-Seidel for the monolithic schemes), or coupled-klu "
          "(monolithic schemes only: KLU of the assembled Jacobian of every block, flow, mesh and "
          "structure, with the first-order flow block; docs/monolithic.md).")
          .oneOf(stagePreconditionerNames().names()));
  add(Def("time.ilu_fill_level", kInt, I{0},
          "Level of fill k of time.preconditioner = ilu0: block ILU(k) of the first-order flow block (0: no "
          "fill, the Jacobian's pattern). Fill costs memory and factorization time and buys fewer GMRES "
          "iterations where ILU(0) is weak: the 3-D wing (docs/performance.md).")
          .atLeast(0)
          .atMost(4));
  add(Def("time.multigrid_levels", kInt, I{1},
          "Levels of the agglomeration multigrid V-cycle that preconditions the flow block with "
          "time.preconditioner = ilu0 (1: block ILU(0) alone). Each level lumps 2 cells along every mesh "
          "index direction; the coarse operators are Galerkin sums of the fine blocks, every level is "
          "smoothed by block ILU(0) (docs/performance.md). Needs time.ilu_fill_level = 0.")
          .atLeast(1)
          .atMost(8));
  add(Def("time.multigrid_pre_smoothings", kInt, I{1},
          "ILU(0) smoothings before each coarse-grid correction of time.multigrid_levels > 1.")
          .atLeast(0)
          .atMost(4));
  add(Def("time.multigrid_post_smoothings", kInt, I{1},
          "ILU(0) smoothings after each coarse-grid correction of time.multigrid_levels > 1.")
          .atLeast(1)
          .atMost(4));
  add(Def("time.linear_solver", kText, std::string("gmres"),
          "Linear solver of the Newton iterations: gmres (matrix-free Jacobian products with "
          "time.preconditioner) or klu (monolithic schemes only: the exact assembled sparse Jacobian of "
          "the whole coupled system, factored by KLU and reused for aeroelastic.jacobian_refresh_steps "
          "steps; a modified Newton method, given at least 30 iterations per stage; for small meshes, "
          "docs/monolithic.md).")
          .oneOf(time::linearSolverNames().names()));
  add(Def("time.jacobian_product", kText, std::string("finite-difference"),
          "Jacobian-vector products of the Newton-Krylov stage solves: finite-difference (one real "
          "residual evaluation, its increment sized per cell) or complex-step (exact, about 4.5 times "
          "as costly).")
          .oneOf(coupling::exactJacobianProductNames().names()));
  add(Def("time.max_newton_iterations", kInt, I{20},
          "Newton iterations allowed per implicit stage before the stage counts as a convergence failure. "
          "Stages usually converge in 2-3; the Roe flux, an impulsive start on a large domain or tight "
          "tolerances can need 10-20, and a fixed-step run cannot recover from a failed stage (8, the "
          "old default, stopped the Roe and 100-chord Isogai transients).")
          .atLeast(1)
          .atMost(100));
  add(Def("time.max_step_halvings", kInt, I{3},
          "Fixed steps: a step whose implicit-stage Newton fails is redone from its start as 2, 4, ... "
          "2^n equal substeps, n up to this (0: the run stops at the first failure). The count is "
          "reported in summary.json (statistics.halved_steps) and the final message.")
          .atLeast(0)
          .atMost(6));
  add(Def("time.stage_extrapolation", kInt, I{1},
          "ARKODE transients: the first Newton iterate of every implicit stage. 0: the state at the step's "
          "start (ARKODE's trivial predictor; its better ones need the previous step, which the reset at "
          "each step boundary discards). p = 1 or 2: the polynomial of degree p through the states at the "
          "last p + 1 step boundaries, evaluated at the stage time (fewer at the start), of which "
          "time.stage_extrapolation_weight is taken. The answer moves within the stage tolerance, and the "
          "uniform-flow (GCL) invariant holds to that tolerance instead of round-off (docs/unsteady.md). "
          "Kept in checkpoints, so restarts stay bitwise. Measured: docs/performance.md, \"Extrapolated "
          "stage predictor\".")
          .atLeast(0)
          .atMost(2));
  add(Def("time.stage_extrapolation_weight", kReal, 0.7,
          "The fraction of the extrapolated change (time.stage_extrapolation) that the first Newton "
          "iterate takes: y_n + w (P(t) - y_n). With 1 the sub-tolerance errors the stage solves leave grow "
          "from step to step (on the coarse wing the GMRES iterations per step tripled within 40 steps); "
          "below 1 they stay bounded. 0.7 took 17 % fewer GMRES iterations than the trivial predictor on "
          "the 81x25 Isogai transient and 14 % fewer on the coarse wing over 100 steps.")
          .above(0)
          .atMost(1));
  add(Def("time.linear_tolerance_factor", kReal, 0.0,
          "GMRES tolerance of each Newton iteration as a fraction of the Newton tolerance (SUNDIALS' "
          "eplifac). 0 chooses per integrator: 0.5 for ARKODE (30 % less wall time than SUNDIALS' 0.05 "
          "at unchanged Newton counts, docs/performance.md), 0.05 for CVODE BDF (0.5 made it take "
          "more steps).")
          .atLeast(0)
          .atMost(1));
  add(Def("time.rtol", kReal, 1e-6,
          "Relative tolerance of the time integration: the error test of adaptive steps and the stage "
          "Newton test of fixed steps.")
          .above(0)
          .below(1));
  add(Def("time.atol", kReal, 1e-9,
          "Absolute tolerance of the time integration (error test of adaptive steps, stage Newton test "
          "of fixed steps), per unknown as time.atol_scaling says.")
          .above(0));
  add(Def("time.atol_scaling", kText, std::string("none"),
          "none: time.atol is one absolute tolerance for every unknown, so for W = V U it bounds U only to "
          "atol / V, which is loose in the smallest cells of a fine mesh (docs/wing.md, transients need "
          "a tighter atol). per-unknown: each unknown's tolerance is time.atol times its size at the "
          "start (the cell volume for a cell's W and V, the shortest grid edge for a mesh node's "
          "displacement, 1 for modal unknowns), so time.atol bounds U itself in every cell.")
          .oneOf(time::atolScalingNames().names()));

  // [structure]
  add(Def("structure.a", kReal, -2.0,
          "Elastic-axis position of the typical section, semichords aft of mid-chord (Isogai Case A: -2)."));
  add(Def("structure.x_alpha", kReal, 1.8, "Centre of mass aft of the elastic axis, semichords (Isogai Case A: 1.8)."));
  add(Def("structure.r_alpha", kReal, 1.865,
          "Radius of gyration about the elastic axis, semichords (Isogai Case A: 1.865, which gives the "
          "paper's wind-off frequencies 71.33 and 535.65 rad/s).")
          .above(0));
  add(Def("structure.omega_h", kReal, 100.0, "Uncoupled plunge frequency, rad/s.").above(0));
  add(Def("structure.omega_alpha", kReal, 100.0, "Uncoupled pitch frequency, rad/s.").above(0));
  add(Def("structure.mu", kReal, 60.0, "Mass ratio m / (pi rho b^2).").above(0));
  add(Def("structure.damping_ratios", kList, List{0.0, 0.0},
          "Structural damping ratio of each coupled mode (modal damping 2 zeta omega).")
          .sizeBetween(2, 2));

  // [aeroelastic]
  add(Def("aeroelastic.qbar", kReal, 0.5,
          "Nondimensional dynamic pressure Qbar = (U / (b omega_alpha sqrt(mu)))^2 (validated up to 2; above, a "
          "warning).")
          .above(0)
          .atMost(100));
  add(Def("aeroelastic.initial_velocity", kList, List{2.0, 0.01},
          "Initial generalized velocities dq_i/dt of the modes, in 1/s: two for the typical section (the "
          "paper's 2.0 and 0.01; modes of unit generalized mass, see docs/aeroelastic.md), wing.modes "
          "values for a wing (docs/wing.md).")
          .sizeBetween(1, 64));
  add(Def("aeroelastic.dt", kReal, 0.1,
          "Time step, c/a_inf (a warning is printed when it gives fewer than 20 steps per period of the "
          "highest wind-off mode).")
          .above(0));
  add(Def("aeroelastic.duration", kReal, 100.0, "Simulated time, c/a_inf.").above(0));
  add(Def("aeroelastic.identify_modes", kInt, I{2},
          "Number of damped sinusoids in the modal identification fit (eq. 9).")
          .atLeast(1)
          .atMost(6));
  add(Def("aeroelastic.fit_start", kReal, 5.0,
          "Start of the identification window in tau = omega_alpha t (radians of the uncoupled pitch "
          "frequency); the default skips the aerodynamic start-up transient, which two damped sinusoids "
          "cannot represent (docs/aeroelastic.md).")
          .atLeast(0));
  add(Def("aeroelastic.jacobian_refresh_steps", kInt, I{10},
          "Rebuild the preconditioner's Jacobian (or, with time.linear_solver = klu, the assembled "
          "Jacobian) every this many steps (it is reused in between).")
          .atLeast(1));
  add(Def("aeroelastic.checkpoint_every", kInt, I{100},
          "Write DIR/checkpoint.bin every this many steps (also on failure, SIGINT and SIGTERM); "
          "`aeromol run CASE --restart DIR` continues from it.")
          .atLeast(1));
  add(Def("aeroelastic.jacobi_sweeps", kInt, I{4},
          "Jacobi sweeps of the spring-mesh corrector per step (eqs. 4; the paper: 2-4).")
          .atLeast(0)
          .atMost(100));

  add(Def("aeroelastic.excitation_amplitude", kList, List{0.0, 0.0},
          "External generalized force per mode, a smooth pulse A_i exp(-((t - 4w)/w)^2) added to the "
          "aerodynamic one (A_i in flow units, d2q/dt2 per (c/a_inf)^2). With initial_velocity = [0, 0] it "
          "starts the transient without the impulsive initial velocity, whose stiff aerodynamic "
          "initial layer limits every fixed-step method to first order (docs/monolithic.md).")
          .sizeBetween(2, 2));
  add(Def("aeroelastic.excitation_width", kReal, 1.0, "Width w of the excitation pulse (c/a_inf).").above(0));
  add(Def("aeroelastic.mesh_motion", kText, std::string("spring-jacobi"),
          "Partitioned schemes: interior mesh motion: spring-jacobi (the paper: predictor 2d^n - d^{n-1} "
          "and aeroelastic.jacobi_sweeps Jacobi sweeps with current stiffness) or static-modes "
          "(d = sum S_j q_j, the static spring response to each mode with the reference stiffness, as "
          "the monolithic schemes).")
          .oneOf(coupling::staticModeMeshNames().names()));

  // [coupling]
  add(Def("coupling.scheme", kText, std::string("stm"),
          "Fluid-structure coupling: stm (the paper's state-transition-matrix predictor-corrector, "
          "eqs. 8a-b); staggered (conventional serial staggered: the structure advanced with the "
          "load of the previous step, no corrector); subiterated (strongly coupled: the flow step and "
          "the structural corrector repeated until the interface displacement converges, see "
          "coupling.acceleration); monolithic-imex (fluid, mesh and structure in one state vector, "
          "ARKODE additive Runge-Kutta with the structure explicit); monolithic-implicit (the same "
          "state, fully implicit with time.integrator: arkode-dirk, cvode-bdf or arkode-erk).")
          .oneOf(namesOf(coupling::couplingSchemeNames())));
  add(Def("coupling.mesh_trajectory", kText, std::string("linear"),
          "Partitioned schemes: mesh path within a step: linear (constant grid speed (X^{n+1} - X^n)/dt, "
          "as the paper) or hermite (cubic, the wall moving with the structure's velocity at both ends).")
          .oneOf(coupling::hermiteMeshMotionNames().names()));
  add(Def("coupling.load_wall_velocity", kText, std::string("grid"),
          "Partitioned schemes: wall velocity in the wall pressure of the end-of-step load u^{n+1}: grid "
          "(the step's mean grid speed (X^{n+1} - X^n)/dt, as the paper; lags by half a step) or "
          "structure (the structure's predicted dq/dt at t^{n+1}).")
          .oneOf(coupling::wallVelocityFromStructureNames().names()));
  add(Def("coupling.mesh_relaxation", kReal, 1.0,
          "Monolithic schemes: rate lambda (per c/a_inf) at which the mesh returns to its spring "
          "equilibrium (d' = S q' - lambda (d - S q)).")
          .atLeast(0));
  add(Def("coupling.acceleration", kText, std::string("iqn-ils"),
          "Subiterated scheme: acceleration of the fixed-point iteration on the modal displacements: "
          "none (plain fixed point), aitken (dynamic Aitken relaxation) or iqn-ils (interface "
          "quasi-Newton with inverse least-squares Jacobian).")
          .oneOf(namesOf(coupling::interfaceAccelerationNames())));
  add(Def("coupling.tolerance", kReal, 1e-6,
          "Subiterated scheme: convergence tolerance of the interface residual, relative to the "
          "size of the structural state.")
          .above(0));
  add(Def("coupling.max_subiterations", kInt, I{20},
          "Subiterated scheme: maximum subiterations per step (a step that does not converge is an error).")
          .atLeast(1)
          .atMost(1000));

  // [flutter]
  add(Def("flutter.qbar_first", kReal, 0.1,
          "aeromol flutter: first Qbar of the root locus (the branches start from the wind-off modes there).")
          .above(0));
  add(Def("flutter.qbar_last", kReal, 1.0, "aeromol flutter: last Qbar of the root locus.").above(0));
  add(Def("flutter.qbar_step", kReal, 0.05,
          "aeromol flutter: spacing of the root-locus points (each crossing of the imaginary axis is then "
          "located exactly by Newton on Re lambda(Qbar) = 0).")
          .above(0));
  add(Def("flutter.q_ratio_first", kReal, 0.5,
          "aeromol flutter, wing cases: first dynamic pressure of the root locus as a multiple of the case's "
          "reference one (wing.density at wing.speed_of_sound and flow.mach), where the branches start from "
          "the wind-off modes.")
          .above(0));
  add(Def("flutter.q_ratio_last", kReal, 1.5, "aeromol flutter, wing cases: last Q/Q_ref of the root locus.").above(0));
  add(Def("flutter.q_ratio_step", kReal, 0.05,
          "aeromol flutter, wing cases: spacing of the root-locus points in Q/Q_ref.")
          .above(0));
  add(Def("flutter.reduced_model", kBool, true,
          "aeromol flutter: follow the root locus on a reduced aerodynamic model (Galerkin projection of "
          "the flow block on the responses at a few frequencies: one sparse LU each) and refine every "
          "crossing with its own frequency until it is that of the full model; false: the full model "
          "(one sparse LU) at every Newton iteration."));
  add(Def("flutter.shift_ratio", kReal, 1.5,
          "aeromol flutter: largest ratio between neighbouring frequencies of the reduced model's shifts.")
          .above(1.05)
          .atMost(10));
  add(Def("flutter.reduced_moments", kInt, I{4},
          "aeromol flutter: moments matched per shift of the reduced model (Gamma and its derivatives; "
          "2m solves each with the shift's LU).")
          .atLeast(1)
          .atMost(8));
  add(Def("flutter.reduced_basis", kText, std::string("auto"),
          "aeromol flutter: how the reduced model's basis is built: moments (shifts on the imaginary axis "
          "flutter.shift_ratio apart, 2m responses times flutter.reduced_moments at each), greedy (one solve per "
          "tangent: the responses to the wind-off eigenvectors at the first and last point, then round by "
          "round at the root-locus points of largest predicted error, full-system residual times the eigenvalue "
          "change per unit residual seen so far, until enriching a branch moves its eigenvalue by at most "
          "flutter.greedy_tolerance), auto (moments with direct solves, greedy with iterative ones).")
          .oneOf({"auto", "moments", "greedy"}));
  add(Def("flutter.greedy_tolerance", kReal, 1e-4,
          "aeromol flutter, greedy basis: a branch is done when enriching the model at its worst point moves "
          "that eigenvalue by at most this (the change of lambda in modulus, per omega_alpha).")
          .above(0)
          .atMost(0.1));
  add(Def("flutter.greedy_damping_ratio_limit", kReal, 0.2,
          "aeromol flutter, greedy basis: root-locus points whose damping ratio -Re(lambda)/abs(lambda) exceeds "
          "this are neither enrichment targets nor held to flutter.greedy_tolerance (they are still followed "
          "and reported, less accurately). So damped a branch is not near a crossing, and a strongly damped "
          "branch merged with the fluid's own modes has no single eigenvalue to converge to; 1 holds every point.")
          .above(0)
          .atMost(1));
  add(Def("flutter.greedy_max_solves", kInt, I{120},
          "aeromol flutter, greedy basis: most solves spent on the basis before the crossings are refined (the "
          "rounds stop there and flutter.json says not converged).")
          .atLeast(1)
          .atMost(100000));
  add(Def("flutter.greedy_stall_enrichments", kInt, I{20},
          "aeromol flutter, greedy basis and the moments model's refinement: a branch whose last this many "
          "enrichments all left its largest full-system residual above half the residual before them ends the "
          "analysis (exit 2, naming the mode and Qbar; flutter.json: failure, statistics.greedy.stalled, the "
          "locus so far): its solves stopped improving the model, whose root locus there is then not the full "
          "system's. Measured: a converging basis held a residual plateau for up to 16 enrichments "
          "(docs/linear-flutter.md). 0: never (a run so stopped can be continued with --restart and 0).")
          .atLeast(0)
          .atMost(1000));
  add(Def("flutter.greedy_window", kInt, I{0},
          "aeromol flutter, greedy basis: > 0 builds the basis on a growing window of the root locus: the "
          "first this many Qbar points until the rounds converge there, then twice as many, up to all of them. "
          "Where a wider window stalls or reaches flutter.greedy_max_solves after a narrower one has shown an "
          "onset, the root locus ends at the narrower one (flutter.json: window_truncated; exit 0). A model "
          "built over a wide range at once can carry the first point onto another eigenvalue on a large, "
          "resolved domain (docs/linear-flutter.md, \"The growing window\"). 0: all points at once.")
          .atLeast(0)
          .atMost(100000));
  add(Def("flutter.start_steps", kInt, I{4},
          "aeromol flutter: the first root-locus point is reached from the wind-off modes by switching the "
          "aerodynamic coupling on in this many steps (halved where Newton fails), so that each branch is the "
          "eigenvalue continuous from its structural mode. 0: Newton from the wind-off eigenvalue at once, which "
          "on a resolved outer field can land on a weakly damped fluid eigenvalue next to the mode "
          "(docs/linear-flutter.md, \"Starting the root locus\").")
          .atLeast(0)
          .atMost(1000));
  add(Def("flutter.start_check", kBool, false,
          "aeromol flutter, greedy basis: once the basis has converged, find the first Qbar point again on the "
          "full system (the same homotopy, full solves) and, where a branch differs from the model's by more "
          "than flutter.greedy_tolerance, enrich the model there and start the branch from the full system's "
          "eigenvalue (flutter.json: start_check). Next to a weakly damped fluid mode the model can converge on "
          "the other eigenvalue. Measured on a 200-chord section mesh: it corrects the first point, but the "
          "next Qbar step fell back onto the other eigenvalue, and the run took 2.8 times as long "
          "(docs/linear-flutter.md, \"Starting the root locus\"). Off: a diagnostic, not a cure yet."));
  add(Def("flutter.spectrum_watch", kBool, true,
          "aeromol flutter, reduced model: at every root-locus point, look at the model's whole coupled spectrum "
          "for an unstable eigenvalue other than the followed branches, between half the lowest branch's frequency "
          "and twice the highest. The lowest point with one: that eigenvalue is followed back in Qbar to where it "
          "is stable, and its crossing located and refined like a branch's (flutter.json: crossings[].followed "
          "false; spectrum_watch). Where a branch passes a weakly damped fluid eigenvalue closely the two exchange "
          "character, and the one that goes unstable may be the one no branch follows (docs/linear-flutter.md, "
          "\"The spectrum watch\"). Its failure is reported and does not end the analysis."));
  add(Def("flutter.checkpoint_interval", kReal, 600.0,
          "aeromol flutter, greedy basis: seconds of wall time between writes of DIR/flutter_checkpoint.bin (the "
          "steady state, the basis and its progress; also written when the analysis ends, a stop or a failure "
          "included), which `aeromol flutter --restart DIR` continues from. 0: never written. On the paper's wing "
          "the file holds 16 bytes per flow unknown and basis column (about 35 MB per column).")
          .atLeast(0));
  add(Def("flutter.linear_solver", kText, std::string("auto"),
          "aeromol flutter: how the shifted flow systems (lambda I - J) are solved: direct (one complex sparse "
          "LU each, exact), iterative (GMRES on the fluid block with its block ILU(0), after eliminating the "
          "mesh and volume rows: memory and cost linear in the cells), auto (direct in 2-D, iterative in 3-D).")
          .oneOf({"auto", "direct", "iterative"}));
  add(Def("flutter.linear_tolerance", kReal, 1e-9,
          "aeromol flutter, iterative solves: relative residual norm(b - A x) / norm(b) each GMRES solve must reach "
          "(else the analysis stops, naming the shift).")
          .above(0)
          .atMost(1e-3));
  add(Def("flutter.krylov_preconditioner", kText, std::string("auto"),
          "aeromol flutter, iterative solves: the matrix the block ILU(k) factors, lambda I - J_WW on the full "
          "scheme's stencil with the exact Jacobian's values (ilu0-muscl) or on the first-order stencil with the "
          "first-order Jacobian (ilu0: far less fill, more iterations); auto: ilu0-muscl in 2-D, ilu0 in 3-D, "
          "the faster of the two in each (at fill level 2: Isogai 159x49 12 s against 25 s; the coarse wing "
          "1.5 times faster with ilu0 and 4.3 times less memory for the factors, docs/performance.md).")
          .oneOf({"auto", "ilu0", "ilu0-muscl"}));
  add(Def("flutter.krylov_fill_level", kInt, I{2},
          "aeromol flutter, iterative solves: level of fill k of the block ILU(k) preconditioner (0: ILU(0) on "
          "the stencil of flutter.krylov_preconditioner; each level keeps more of the coupling across the "
          "cell order's slower directions, at more memory and cost per iteration). With "
          "flutter.krylov_pseudo_cfl = 300, level 2 took the coarse wing at M 0.499 from 2750 to 63 GMRES "
          "iterations per solve (docs/performance.md).")
          .atLeast(0)
          .atMost(4));
  add(Def("flutter.krylov_preconditioner_precision", kText, std::string("double"),
          "aeromol flutter, iterative solves: precision the block ILU factors are stored in (computed in double "
          "either way): single halves their memory and the bandwidth of each preconditioner solve.")
          .oneOf({"double", "single"}));
  add(Def("flutter.krylov_pseudo_cfl", kReal, 300.0,
          "aeromol flutter, iterative solves: the preconditioner factors lambda I - J_WW + diag(1/dtau), with "
          "dtau the local pseudo-time step at this CFL number (the residual's spectral radius): more diagonal "
          "dominance, hence stabler incomplete factors (fill without it made GMRES fail); 0: no such term.")
          .atLeast(0));
  add(Def("flutter.krylov_products", kText, std::string("assembled"),
          "aeromol flutter, iterative solves: the flow block's products from the assembled exact Jacobian "
          "(assembled) or from one-sided differences of the right-hand side with per-cell increments, as the "
          "time-marching Newton iterations use them (differences; two residual evaluations per GMRES iteration).")
          .oneOf({"assembled", "differences"}));
  add(Def("flutter.krylov_restart", kInt, I{100}, "aeromol flutter, iterative solves: GMRES restart length.")
          .atLeast(5)
          .atMost(1000));
  add(Def("flutter.krylov_deflation", kInt, I{0},
          "aeromol flutter, iterative solves: harmonic Ritz vectors kept at each GMRES restart (GMRES-DR; "
          "0: plain restarted GMRES). Must be below flutter.krylov_restart.")
          .atLeast(0)
          .atMost(500));
  add(Def("flutter.krylov_max_iterations", kInt, I{4000},
          "aeromol flutter, iterative solves: GMRES iterations allowed per right-hand side.")
          .atLeast(10)
          .atMost(1000000));
  add(Def("flutter.arnoldi_check", kBool, true,
          "aeromol flutter: confirm the flutter eigenvalue by shift-invert Arnoldi on the full coupled "
          "Jacobian (one more sparse LU of every unknown) and list the eigenvalues nearest to it."));
  add(Def("flutter.moments_residual_tolerance", kReal, 1e-6,
          "aeromol flutter, moments basis: after the covering shifts, a branch with a root-locus point whose "
          "model residual (the full flow system's relative residual of the reduced flow response) exceeds "
          "this is refined by a shift at that point, round after round until its last refinement moved it "
          "by at most flutter.greedy_tolerance (one LU per shift, at most flutter.greedy_max_solves shifts). "
          "Negative: no refinement (the covering shifts alone)."));
  add(Def("flutter.eigenvalue_checks", kList, List{},
          "aeromol flutter: root-locus points (Qbar, or Q/Q_ref for wing cases; each one of the locus' points) "
          "at which every branch's eigenvalue is checked against the full coupled Jacobian by shift-invert "
          "Arnoldi (one shifted flow factorization or preconditioner per branch and point): the nearest "
          "eigenvalues, their distance and modal fraction go to flutter.json, and a branch whose eigenvalue "
          "is not one of the full Jacobian's is reported on stderr."));
  add(Def("flutter.gaf_reduced_frequencies", kList, List{},
          "aeromol flutter: reduced frequencies k = omega c / (2 U) > 0 at which the linear frequency-domain GAFs "
          "of plunge (up, per chord) and pitch (nose up, per radian, about flutter.gaf_pitch_axis) are written "
          "to gaf_plunge_pitch.csv in the format of the forced analysis' gaf.csv (the full model: one sparse LU "
          "each, so none by default; k = 0 itself is singular, the cell volumes being integrals of the mesh "
          "motion). E.g. [0.01, 0.125, 0.25, 0.5, 0.75, 1.0] for the paper's Fig. 4.")
          .above(0)
          .sizeBetween(0, 100));
  add(Def("flutter.gaf_pitch_axis", kReal, 0.25,
          "aeromol flutter: pitch axis of gaf_plunge_pitch.csv and of the plunge/pitch tables read by "
          "flutter.gaf_tables, chords from the leading edge (0.25: the paper's Fig. 4 and the forced and pulse "
          "analyses)."));
  add(Def("flutter.gaf_tables", kText, std::string(""),
          "aeromol flutter: GAF tables computed elsewhere, comma-separated paths (relative to the case file's "
          "directory, to the working directory when given with --set): "
          "the flutter point by the p-k and g methods on them alone, with no flow solve. Either the section's "
          "plunge and pitch A_ij(k) (the forced or pulse analysis' gaf.csv, a pulse run's transfer_plunge.csv "
          "and transfer_pitch.csv, the flutter analysis' gaf_plunge_pitch.csv; merged, keeping the k given for "
          "both modes, at the case's Mach number) or one flutter run's gaf_table.csv of the case's own modes. "
          "Empty: the linearized system's eigenvalues (the default)."));
  add(Def("flutter.sensitivities", kBool, true,
          "aeromol flutter: derivatives of the flutter point (Qbar_f, V_f, omega_f/omega_alpha) with respect to "
          "x_alpha, r_alpha, a, omega_h/omega_alpha and mu from the flutter eigenvalue's left and right "
          "eigenvectors (no flow solve: only the structural rows and the mode combination change)."));
  add(Def("flutter.classical", kBool, true,
          "aeromol flutter: also the p-k and g methods on the linear frequency-domain GAFs tabulated from the "
          "same aerodynamic model (gaf_table.csv), with V-g and V-f plots of all three methods (vg.svg, vg.csv)."));
  add(Def("flutter.gaf_points", kInt, I{1201},
          "aeromol flutter: frequencies of the GAF table, uniform from 0 to 1.5 times the highest wind-off "
          "frequency over the Qbar range (cubic Hermite interpolation between them).")
          .atLeast(4)
          .atMost(100000));
  add(Def("flutter.gaf_table_block_shifts", kInt, I{-1},
          "aeromol flutter: most block shifts on the imaginary axis (2m solves each, all modal directions) "
          "added to the reduced model before the GAF table is tabulated from it, each at the table frequency "
          "where the model's relative residual in the full flow system is largest, until it is at most 1e-3 "
          "at 32 frequencies of the table. The greedy basis (the iterative path) holds only along the "
          "root-locus eigenvectors, so its table is otherwise 15-30 % off (41x13); the moments basis needs "
          "none. -1: 16 for a section, 0 for a wing (where a shift costs 8 solves of minutes each; a table "
          "that is not covered is reported with a warning).")
          .atLeast(-1)
          .atMost(100));
  add(Def("flutter.sensitivity_check", kBool, true,
          "aeromol flutter: check each sensitivity by central differences of the crossing located again for "
          "the perturbed structure (on the same aerodynamic model)."));

  // [output]
  add(Def("output.vtk", kBool, true, "Write the flow field as a VTK structured grid."));
  add(Def("output.snapshot_every", kInt, I{0},
          "Unsteady runs: write the flow on the moving mesh every this many steps as "
          "snapshots/flow_<step>.vts, listed with their times in snapshots/flow.pvd for ParaView "
          "(0: no snapshots).")
          .atLeast(0));
  add(Def("output.residual_every", kInt, I{1}, "Log the residual every n iterations.").atLeast(1));
  return s;
}

}  // namespace

std::vector<std::string> caseWarnings(const io::Case& c) {
  std::vector<std::string> w;
  const double mach = c.real("flow.mach"), alpha = c.real("flow.alpha_deg"), qbar = c.real("aeroelastic.qbar");
  if (mach < 0.5 || mach > 1.2)
    w.push_back(fmt::format("{}: flow.mach = {} is outside the validated range 0.5 to 1.2 (the steady and unsteady "
                            "verification cases, docs/verification.md)", c.source(), mach));
  if (std::abs(alpha) > 10)
    w.push_back(fmt::format("{}: flow.alpha_deg = {}: beyond 10 degrees the inviscid (Euler) answer is rarely "
                            "physical", c.source(), alpha));
  if (c.text("scheme.limiter") == "minmod" && c.real("steady.residual_drop") > 4)
    w.push_back(fmt::format("{}: scheme.limiter = minmod is not differentiable: Newton's method typically stalls "
                            "at 3-6 orders with it (steady.residual_drop = {}; docs/reliability.md)",
                            c.source(), c.real("steady.residual_drop")));
  if (c.text("analysis.type") == "aeroelastic" && qbar > 2)
    w.push_back(fmt::format("{}: aeroelastic.qbar = {} is above the validated range (up to 2)", c.source(), qbar));
  return w;
}

const io::Schema& caseSchema() {
  static const io::Schema schema = [] {
    io::Schema s = buildSchema();
    s.cross_key_rules = crossKeyRules;
    return s;
  }();
  return schema;
}

namespace {

// Defaults that depend on another key: the wing mesh's sizes are the paper's 193 x 33 (x 41) with
// 129 points on each section (trailing edge at i = 32, so the mesh nests by 2, 4 and 8), where the
// case does not give them.
io::Case withTypeDefaults(io::Case c) {
  if (c.text("mesh.type") == "c-h") {
    if (!c.isSet("mesh.ni")) c.set("mesh.ni", std::int64_t{193});
    if (!c.isSet("mesh.nj")) c.set("mesh.nj", std::int64_t{33});
    if (!c.isSet("mesh.airfoil_points") && c.integer("mesh.ni") == 193) c.set("mesh.airfoil_points", std::int64_t{129});
  }
  return c;
}

}  // namespace

io::Case readCase(const std::string& path, const std::vector<std::string>& overrides) {
  return withTypeDefaults(io::Case::fromFile(caseSchema(), path, overrides));
}

io::Case readCaseString(const std::string& toml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides) {
  return withTypeDefaults(io::Case::fromString(caseSchema(), toml_text, source_name, overrides));
}

}  // namespace aeromol::analysis
