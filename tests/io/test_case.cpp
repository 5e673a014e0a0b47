#define BOOST_TEST_MODULE case
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "analysis/CaseKeys.hpp"
#include "io/Case.hpp"

using aeromol::io::Case;
using aeromol::io::CaseError;
using aeromol::io::Value;

namespace {

// The message of the CaseError thrown by `f`; fails the test if nothing (or something else) is thrown.
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const CaseError& e) {
    return e.what();
  }
  BOOST_FAIL("expected a CaseError");
  return {};
}

std::string errorFromString(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return errorOf([&] { aeromol::analysis::readCaseString(text, "case.toml", overrides); });
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A scratch directory removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("aeromol_test_case_" + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const auto file = path / name;
    std::ofstream(file) << text;
    return file.string();
  }
};

}  // namespace

BOOST_AUTO_TEST_CASE(defaults) {
  const Case c = aeromol::analysis::readCaseString("", "case.toml");
  BOOST_TEST(c.source() == "case.toml");
  BOOST_TEST(c.text("analysis.type") == "steady");
  BOOST_TEST(c.text("mesh.file").empty());
  BOOST_TEST(c.text("mesh.airfoil") == "naca0012");
  BOOST_TEST(c.integer("mesh.ni") == 159);
  BOOST_TEST(c.integer("mesh.nj") == 49);
  BOOST_TEST(c.integer("mesh.airfoil_points") == 0);  // automatic
  BOOST_TEST(c.real("mesh.far_field_chords") == 15.0);
  BOOST_TEST(c.real("mesh.wall_spacing") == 0.004);
  BOOST_TEST(c.integer("mesh.smoothing_iterations") == 300);
  BOOST_TEST(c.real("flow.mach") == 0.8);
  BOOST_TEST(c.real("flow.alpha_deg") == 0.0);
  BOOST_TEST(c.real("flow.gamma") == 1.4);
  BOOST_TEST(c.text("scheme.flux") == "van-leer");
  BOOST_TEST(std::abs(c.real("scheme.kappa") - 1.0 / 3.0) < 1e-15);
  BOOST_TEST(c.text("scheme.limiter") == "van-albada");
  BOOST_TEST(c.integer("scheme.order") == 2);
  BOOST_TEST(c.real("scheme.entropy_fix") == 0.05);
  BOOST_TEST(c.integer("steady.max_iterations") == 300);
  BOOST_TEST(c.real("steady.residual_drop") == 10.0);
  BOOST_TEST(c.real("steady.cfl_initial") == 5.0);
  BOOST_TEST(c.real("steady.cfl_max") == 1.0e12);
  BOOST_TEST(c.real("steady.ser_exponent") == 1.0);
  BOOST_TEST(c.text("steady.linear_solver") == "newton-krylov");
  BOOST_TEST(c.real("steady.krylov_tolerance") == 0.01);
  BOOST_TEST(c.integer("steady.krylov_max_iterations") == 60);
  BOOST_TEST(c.integer("steady.preconditioner_lag") == 5);
  BOOST_TEST(c.flag("output.vtk") == true);
  BOOST_TEST(c.integer("output.residual_every") == 1);

  for (const auto& d : aeromol::analysis::caseSchema()) {
    BOOST_TEST_CONTEXT(d.key) {
      BOOST_TEST(!c.isSet(d.key));
      BOOST_TEST(d.default_value.index() == static_cast<std::size_t>(d.type));
      BOOST_TEST(!d.description.empty());
      BOOST_TEST(d.description.back() == '.');
      BOOST_TEST(d.key.find('.') != std::string::npos);
    }
  }
  BOOST_TEST(aeromol::io::findKeyDef(aeromol::analysis::caseSchema(), "mesh.file_planes") == nullptr);
}

BOOST_AUTO_TEST_CASE(file_values) {
  const Case c = aeromol::analysis::readCaseString(R"(
# a transonic case
[mesh]
airfoil = "naca2412"
ni = 201
airfoil_points = 121

[flow]
mach = 0.73
alpha_deg = -2.5

[scheme]
flux = "roe"
limiter = 'minmod'

[output]
vtk = false
)",
                                                   "case.toml");
  BOOST_TEST(c.text("mesh.airfoil") == "naca2412");
  BOOST_TEST(c.integer("mesh.ni") == 201);
  BOOST_TEST(c.integer("mesh.airfoil_points") == 121);
  BOOST_TEST(c.real("flow.mach") == 0.73);
  BOOST_TEST(c.real("flow.alpha_deg") == -2.5);
  BOOST_TEST(c.text("scheme.flux") == "roe");
  BOOST_TEST(c.text("scheme.limiter") == "minmod");
  BOOST_TEST(c.flag("output.vtk") == false);
  BOOST_TEST(c.isSet("flow.mach"));
  BOOST_TEST(c.isSet("output.vtk"));
  BOOST_TEST(!c.isSet("flow.gamma"));
  BOOST_TEST(c.real("flow.gamma") == 1.4);

  // The other accepted airfoil names, and dotted keys at the top level.
  BOOST_TEST(aeromol::analysis::readCaseString("mesh.airfoil = \"naca64a010\"", "c").text("mesh.airfoil") ==
             "naca64a010");
  BOOST_TEST(aeromol::analysis::readCaseString("[mesh]\nairfoil = \"naca65a004\"", "c").text("mesh.airfoil") ==
             "naca65a004");
}

BOOST_AUTO_TEST_CASE(integer_for_real) {
  const Case c =
      aeromol::analysis::readCaseString("[flow]\nmach = 1\nalpha_deg = -3\n[steady]\ncfl_max = 1000000\n", "case.toml");
  BOOST_TEST(c.real("flow.mach") == 1.0);
  BOOST_TEST(c.real("flow.alpha_deg") == -3.0);
  BOOST_TEST(c.real("steady.cfl_max") == 1.0e6);
  BOOST_TEST(c.toJson()["flow"]["mach"].is_number_float());

  // A real for an integer key is rejected even when it is integral.
  BOOST_TEST(errorFromString("[mesh]\nni = 97.0\n") == "case.toml: mesh.ni = 97.0: expected an integer");
  BOOST_TEST(errorFromString("[mesh]\nnj = \"49\"\n") == "case.toml: mesh.nj = \"49\": expected an integer");
  BOOST_TEST(errorFromString("[flow]\nmach = \"fast\"\n") == "case.toml: flow.mach = \"fast\": expected a real number");
  BOOST_TEST(errorFromString("[flow]\nmach = [0.5, 0.6]\n") == "case.toml: flow.mach = [...]: expected a real number");
  BOOST_TEST(errorFromString("[output]\nvtk = 1\n") == "case.toml: output.vtk = 1: expected a boolean (true or false)");
  BOOST_TEST(errorFromString("[scheme]\nflux = 3\n") == "case.toml: scheme.flux = 3: expected a quoted string");
}

BOOST_AUTO_TEST_CASE(overrides) {
  const Case c = aeromol::analysis::readCaseString(
      "[flow]\nmach = 0.8\n", "case.toml",
      {"flow.mach=0.5", "flow.alpha_deg=1.25", "mesh.airfoil_points=61", "mesh.ni=97"});
  BOOST_TEST(c.real("flow.mach") == 0.5);
  BOOST_TEST(c.real("flow.alpha_deg") == 1.25);
  BOOST_TEST(c.integer("mesh.ni") == 97);
  BOOST_TEST(c.integer("mesh.airfoil_points") == 61);
  BOOST_TEST(c.isSet("flow.alpha_deg"));
  BOOST_TEST(c.isSet("mesh.ni"));

  // Integers are fine for reals, later overrides win, whitespace and quotes are stripped.
  const Case d = aeromol::analysis::readCaseString(
      "", "case.toml",
      {"flow.mach=1", "flow.mach = 0.6", "scheme.flux=\"roe\"", "scheme.limiter='none'", "steady.cfl_max=1e8",
       "mesh.file=grids/my grid.x", "steady.max_iterations=+50"});
  BOOST_TEST(d.real("flow.mach") == 0.6);
  BOOST_TEST(d.text("scheme.flux") == "roe");
  BOOST_TEST(d.text("scheme.limiter") == "none");
  BOOST_TEST(d.real("steady.cfl_max") == 1e8);
  BOOST_TEST(d.text("mesh.file") == "grids/my grid.x");
  BOOST_TEST(d.integer("steady.max_iterations") == 50);

  for (const std::string yes : {"true", "1", "yes", "True", "YES"}) {
    BOOST_TEST(
        aeromol::analysis::readCaseString("[output]\nvtk = false", "c", {"output.vtk=" + yes}).flag("output.vtk") ==
        true);
  }
  for (const std::string no : {"false", "0", "no", "FALSE"}) {
    BOOST_TEST(aeromol::analysis::readCaseString("", "c", {"output.vtk=" + no}).flag("output.vtk") == false);
  }

  BOOST_TEST(errorFromString("", {"mesh.ni=97.5"}) == "--set mesh.ni=97.5: expected an integer");
  BOOST_TEST(errorFromString("", {"mesh.ni=abc"}) == "--set mesh.ni=abc: expected an integer");
  BOOST_TEST(errorFromString("", {"flow.mach=abc"}) == "--set flow.mach=abc: expected a real number");
  BOOST_TEST(errorFromString("", {"flow.mach=0.5x"}) == "--set flow.mach=0.5x: expected a real number");
  BOOST_TEST(errorFromString("", {"flow.mach="}) == "--set flow.mach=: expected a real number");
  BOOST_TEST(errorFromString("", {"flow.mach=nan"}) == "--set flow.mach=nan: expected a finite real number");
  BOOST_TEST(errorFromString("", {"flow.mach=inf"}) == "--set flow.mach=inf: expected a finite real number");
  BOOST_TEST(errorFromString("", {"mesh.ni"}) == "--set mesh.ni: expected key=value");
  BOOST_TEST(errorFromString("", {"=3"}) == "--set =3: expected key=value");
  BOOST_TEST(contains(errorFromString("", {"output.vtk=maybe"}), "--set output.vtk=maybe: expected a boolean"));
  BOOST_TEST(errorFromString("", {"flow.mach=-0.5"}) == "--set flow.mach=-0.5 is out of range (expected > 0 and <= 10)");
  BOOST_TEST(errorFromString("", {"scheme.flux=upwind"}) == "--set scheme.flux=upwind is not one of: van-leer, roe");
  BOOST_TEST(errorFromString("", {"flow.mahc=0.5"}) ==
             "--set flow.mahc=0.5: unknown key 'flow.mahc' (did you mean 'flow.mach'?)");
  BOOST_TEST(errorFromString("", {"mach=0.5"}) == "--set mach=0.5: unknown key 'mach' (did you mean 'flow.mach'?)");
  // An override can break a file value only through a cross-key rule.
  BOOST_TEST(errorFromString("[mesh]\nairfoil_points = 111\n", {"mesh.ni=97"}) ==
             "case.toml: mesh.airfoil_points = 111 must be less than mesh.ni = 97 (from --set)");
  // With the automatic airfoil point count, mesh.ni alone can be changed.
  BOOST_TEST(aeromol::analysis::readCaseString("", "case.toml", {"mesh.ni=97"}).integer("mesh.ni") == 97);
}

BOOST_AUTO_TEST_CASE(unknown_key) {
  BOOST_TEST(errorFromString("[flow]\nmahc = 0.8\n") ==
             "case.toml: unknown key 'flow.mahc' (did you mean 'flow.mach'?)");
  // Same name in another section: the section was mixed up.
  BOOST_TEST(errorFromString("[flow]\nkappa = 0.5\n") ==
             "case.toml: unknown key 'flow.kappa' (did you mean 'scheme.kappa'?)");
  BOOST_TEST(errorFromString("[steady]\nni = 97\n") == "case.toml: unknown key 'steady.ni' (did you mean 'mesh.ni'?)");
  // Nothing close: no suggestion.
  BOOST_TEST(errorFromString("[flow]\nreynolds_number = 1e6\n") == "case.toml: unknown key 'flow.reynolds_number'");
  // Keys must be inside a section, and sections are not nested.
  BOOST_TEST(errorFromString("mach = 0.8\n") ==
             "case.toml: key 'mach' must be inside a section (did you mean 'flow.mach'?)");
  BOOST_TEST(
      contains(errorFromString("[flow.inlet]\nmach = 0.8\n"), "case.toml: nested table [flow.inlet] is not allowed"));
  BOOST_TEST(contains(errorFromString("flow = 3\n"), "case.toml: 'flow' must be a section [flow]"));
  BOOST_TEST(contains(errorFromString("[[flow]]\nmach = 0.8\n"), "case.toml: [[flow]] is not allowed"));
}

BOOST_AUTO_TEST_CASE(unknown_section) {
  BOOST_TEST(errorFromString("[flwo]\nmach = 0.8\n") == "case.toml: unknown section [flwo] (did you mean [flow]?)");
  BOOST_TEST(errorFromString("[meshes]\nni = 97\n") == "case.toml: unknown section [meshes] (did you mean [mesh]?)");
  BOOST_TEST(errorFromString("[turbulence]\nmodel = \"sa\"\n") == "case.toml: unknown section [turbulence]");
}

BOOST_AUTO_TEST_CASE(first_error_in_file_order) {
  // Tables iterate alphabetically; the message must still be about the first problem in the file.
  BOOST_TEST(errorFromString("[steady]\ncfl_initial = -1\n[flow]\nmach = -1\n") ==
             "case.toml: steady.cfl_initial = -1 is out of range (expected > 0)");
  BOOST_TEST(errorFromString("[flow]\nmach = 2\nzzz = 1\nalpha_deg = 90\n") == "case.toml: unknown key 'flow.zzz'");
}

BOOST_AUTO_TEST_CASE(out_of_range) {
  BOOST_TEST(errorFromString("[flow]\nmach = -1\n") == "case.toml: flow.mach = -1 is out of range (expected > 0 and <= 10)");
  BOOST_TEST(errorFromString("[flow]\nmach = 0\n") == "case.toml: flow.mach = 0 is out of range (expected > 0 and <= 10)");
  BOOST_TEST(errorFromString("[flow]\nmach = 0.0\n") == "case.toml: flow.mach = 0.0 is out of range (expected > 0 and <= 10)");
  BOOST_TEST(errorFromString("[flow]\nmach = -0.5\n") == "case.toml: flow.mach = -0.5 is out of range (expected > 0 and <= 10)");
  BOOST_TEST(errorFromString("[flow]\nmach = nan\n") == "case.toml: flow.mach = nan: expected a finite real number");
  BOOST_TEST(errorFromString("[flow]\nalpha_deg = 30.5\n") ==
             "case.toml: flow.alpha_deg = 30.5 is out of range (expected >= -30 and <= 30)");
  BOOST_TEST(errorFromString("[mesh]\nwall_spacing = 0.1\n") ==
             "case.toml: mesh.wall_spacing = 0.1 is out of range (expected > 0 and < 0.1)");
  BOOST_TEST(errorFromString("[mesh]\nni = 19\n") == "case.toml: mesh.ni = 19 is out of range (expected >= 21 and <= 20001)");
  BOOST_TEST(errorFromString("[scheme]\norder = 3\n") ==
             "case.toml: scheme.order = 3 is out of range (expected >= 1 and <= 2)");
  // Boundaries that are inclusive are accepted.
  const Case c = aeromol::analysis::readCaseString("[flow]\nalpha_deg = -30\n[scheme]\nkappa = -1\nentropy_fix = 0\n",
                                                   "case.toml");
  BOOST_TEST(c.real("flow.alpha_deg") == -30.0);
  BOOST_TEST(c.real("scheme.kappa") == -1.0);
  BOOST_TEST(c.real("scheme.entropy_fix") == 0.0);
}

BOOST_AUTO_TEST_CASE(bad_choice) {
  BOOST_TEST(errorFromString("[scheme]\nflux = \"upwind\"\n") ==
             "case.toml: scheme.flux = \"upwind\" is not one of: van-leer, roe");
  BOOST_TEST(errorFromString("[steady]\nlinear_solver = \"gmres\"\n") ==
             "case.toml: steady.linear_solver = \"gmres\" is not one of: newton-krylov, klu-direct, defect-correction");
  BOOST_TEST(errorFromString("[analysis]\ntype = \"unsteady\"\n") ==
             "case.toml: analysis.type = \"unsteady\" is not one of: steady, forced, pulse, aeroelastic");
  for (const std::string bad : {"naca12", "NACA0012", "naca00123", "clark-y", ""}) {
    BOOST_TEST_CONTEXT(bad) {
      const std::string msg = errorFromString("[mesh]\nairfoil = \"" + bad + "\"\n");
      BOOST_TEST(contains(msg, "case.toml: mesh.airfoil = \"" + bad + "\" is not accepted"));
      BOOST_TEST(contains(msg, "naca0012"));
      BOOST_TEST(contains(msg, "naca64a010"));
      BOOST_TEST(contains(msg, "naca65a004"));
    }
  }
}

BOOST_AUTO_TEST_CASE(odd_counts) {
  BOOST_TEST(errorFromString("[mesh]\nni = 160\n") == "case.toml: mesh.ni = 160: expected an odd integer");
  BOOST_TEST(errorFromString("[mesh]\nairfoil_points = 100\n") ==
             "case.toml: mesh.airfoil_points = 100: expected 0 (automatic) or an odd integer >= 11");
  BOOST_TEST(errorFromString("", {"mesh.ni=98"}) == "--set mesh.ni=98: expected an odd integer");
  BOOST_TEST(aeromol::analysis::readCaseString("[mesh]\nnj = 50\n", "case.toml").integer("mesh.nj") == 50);
}

BOOST_AUTO_TEST_CASE(cross_keys) {
  BOOST_TEST(errorFromString("[mesh]\nni = 159\nairfoil_points = 159\n") ==
             "case.toml: mesh.airfoil_points = 159 must be less than mesh.ni = 159");
  BOOST_TEST(errorFromString("[mesh]\nni = 101\nairfoil_points = 111\n") ==
             "case.toml: mesh.airfoil_points = 111 must be less than mesh.ni = 101");
  BOOST_TEST(aeromol::analysis::readCaseString("[mesh]\nni = 113\n", "case.toml").integer("mesh.ni") == 113);
}

BOOST_AUTO_TEST_CASE(parse_error) {
  const std::string msg = errorFromString("[flow]\nmach = 0.8\nalpha_deg = = 1\n");
  BOOST_TEST(contains(msg, "case.toml: parse error at line 3, column "));
  BOOST_TEST(msg.size() > std::string("case.toml: parse error at line 3, column 1: ").size());

  // Duplicate keys and unterminated strings are parse errors as well.
  BOOST_TEST(contains(errorFromString("[flow]\nmach = 0.8\nmach = 0.7\n"), "case.toml: parse error at line 3, column"));
  BOOST_TEST(contains(errorFromString("[scheme]\n\nflux = \"roe\n"), "case.toml: parse error at line 3, column"));
}

BOOST_AUTO_TEST_CASE(json_and_toml_round_trip) {
  const Case c = aeromol::analysis::readCaseString(
      "[flow]\nmach = 0.7\nalpha_deg = 1\n[mesh]\nfile = \"a \\\"quoted\\\" name.x\"\n", "case.toml",
      {"mesh.nj=65", "output.vtk=no", "scheme.flux=roe"});
  const nlohmann::json j = c.toJson();

  std::size_t count = 0;
  for (const auto& [section, keys] : j.items()) count += keys.size();
  BOOST_TEST(count == aeromol::analysis::caseSchema().size());

  BOOST_TEST(j["flow"]["mach"].is_number_float());
  BOOST_TEST(j["flow"]["mach"].get<double>() == 0.7);
  BOOST_TEST(j["flow"]["alpha_deg"].is_number_float());
  BOOST_TEST(j["flow"]["alpha_deg"].get<double>() == 1.0);
  BOOST_TEST(j["mesh"]["ni"].is_number_integer());
  BOOST_TEST(j["mesh"]["ni"].get<std::int64_t>() == 159);
  BOOST_TEST(j["mesh"]["nj"].get<std::int64_t>() == 65);
  BOOST_TEST(j["mesh"]["far_field_chords"].is_number_float());
  BOOST_TEST(j["output"]["vtk"].is_boolean());
  BOOST_TEST(j["output"]["vtk"].get<bool>() == false);
  BOOST_TEST(j["scheme"]["flux"].get<std::string>() == "roe");
  BOOST_TEST(j["mesh"]["file"].get<std::string>() == "a \"quoted\" name.x");
  BOOST_TEST(j.dump().find("\"far_field_chords\":15.0") != std::string::npos);

  // JSON -> text -> JSON is lossless, and so is the TOML written by toToml().
  BOOST_TEST(nlohmann::json::parse(j.dump()) == j);
  const std::string toml = c.toToml();
  const Case back = aeromol::analysis::readCaseString(toml, "written.toml");
  BOOST_TEST(back.toJson() == j);
  BOOST_TEST(back.real("scheme.kappa") == c.real("scheme.kappa"));
  BOOST_TEST(back.real("steady.cfl_max") == 1.0e12);
}

BOOST_AUTO_TEST_CASE(forced_motion_defaults) {
  const Case c = aeromol::analysis::readCaseString("", "case.toml");
  BOOST_TEST(c.text("motion.mode") == "both");
  BOOST_TEST(c.text("motion.mesh") == "deforming");
  BOOST_TEST(c.reals("motion.reduced_frequencies") == (std::vector<double>{0.0, 0.125, 0.25, 0.5, 0.75, 1.0}),
             boost::test_tools::per_element());
  BOOST_TEST(c.real("motion.plunge_amplitude") == 0.01);
  BOOST_TEST(c.real("motion.pitch_amplitude_deg") == 0.1);
  BOOST_TEST(c.real("motion.spring_power") == 2.0);
  BOOST_TEST(c.text("time.integrator") == "arkode-dirk");
  BOOST_TEST(c.text("time.table").empty());
  BOOST_TEST(c.flag("time.adaptive") == false);
  BOOST_TEST(c.integer("time.steps_per_cycle") == 64);
  BOOST_TEST(c.integer("time.max_cycles") == 8);
  BOOST_TEST(c.real("time.cycle_tolerance") == 0.005);
  BOOST_TEST(c.real("time.rtol") == 1e-6);
  BOOST_TEST(c.real("time.atol") == 1e-9);
  BOOST_TEST(!c.isSet("motion.reduced_frequencies"));

  const aeromol::io::KeyDef* k = aeromol::io::findKeyDef(aeromol::analysis::caseSchema(), "motion.reduced_frequencies");
  BOOST_REQUIRE(k != nullptr);
  BOOST_TEST(k->min_size == 1u);
  BOOST_TEST(k->max_size.value_or(0) == 10u);
  BOOST_TEST(aeromol::io::findKeyDef(aeromol::analysis::caseSchema(), "mesh.ni")->min_size == 0u);
  BOOST_TEST(!aeromol::io::findKeyDef(aeromol::analysis::caseSchema(), "mesh.ni")->max_size);
}

BOOST_AUTO_TEST_CASE(forced_analysis_and_motion_keys) {
  const Case c = aeromol::analysis::readCaseString(R"(
[analysis]
type = "forced"
[motion]
mode = "pitch"
mesh = "rigid"
pitch_amplitude_deg = 0.5
spring_power = 0
[time]
integrator = "cvode-bdf"
table = "ARKODE_SDIRK_2_1_2"
adaptive = true
steps_per_cycle = 4
max_cycles = 2
rtol = 1e-5
)",
                                                   "case.toml");
  BOOST_TEST(c.text("analysis.type") == "forced");
  BOOST_TEST(c.text("motion.mode") == "pitch");
  BOOST_TEST(c.text("motion.mesh") == "rigid");
  BOOST_TEST(c.real("motion.pitch_amplitude_deg") == 0.5);
  BOOST_TEST(c.real("motion.spring_power") == 0.0);
  BOOST_TEST(c.text("time.integrator") == "cvode-bdf");
  BOOST_TEST(c.text("time.table") == "ARKODE_SDIRK_2_1_2");
  BOOST_TEST(c.flag("time.adaptive"));
  BOOST_TEST(c.integer("time.steps_per_cycle") == 4);
  BOOST_TEST(c.integer("time.max_cycles") == 2);
  BOOST_TEST(c.real("time.rtol") == 1e-5);
  BOOST_TEST(aeromol::analysis::readCaseString("", "c", {"analysis.type=forced"}).text("analysis.type") == "forced");

  BOOST_TEST(errorFromString("[motion]\nmode = \"heave\"\n") ==
             "case.toml: motion.mode = \"heave\" is not one of: plunge, pitch, both");
  BOOST_TEST(errorFromString("", {"time.integrator=rk4"}) ==
             "--set time.integrator=rk4 is not one of: arkode-dirk, arkode-erk, cvode-bdf");
  BOOST_TEST(errorFromString("[motion]\nplunge_amplitude = 0\n") ==
             "case.toml: motion.plunge_amplitude = 0 is out of range (expected > 0 and <= 0.5)");
  BOOST_TEST(errorFromString("[motion]\npitch_amplitude_deg = 5.5\n") ==
             "case.toml: motion.pitch_amplitude_deg = 5.5 is out of range (expected > 0 and <= 5)");
  BOOST_TEST(errorFromString("[motion]\nspring_power = 4.5\n") ==
             "case.toml: motion.spring_power = 4.5 is out of range (expected >= 0 and <= 4)");
  BOOST_TEST(errorFromString("[time]\nsteps_per_cycle = 3\n") ==
             "case.toml: time.steps_per_cycle = 3 is out of range (expected >= 4)");
  BOOST_TEST(errorFromString("[time]\nmax_cycles = 1\n") ==
             "case.toml: time.max_cycles = 1 is out of range (expected >= 2)");
  BOOST_TEST(errorFromString("[time]\ncycle_tolerance = 1\n") ==
             "case.toml: time.cycle_tolerance = 1 is out of range (expected > 0 and < 1)");
  BOOST_TEST(errorFromString("[time]\natol = 0\n") == "case.toml: time.atol = 0 is out of range (expected > 0)");
}

BOOST_AUTO_TEST_CASE(real_list_from_toml) {
  using List = std::vector<double>;
  BOOST_TEST(aeromol::analysis::readCaseString("[motion]\nreduced_frequencies = [0, 0.125, 0.5]\n", "c")
                     .reals("motion.reduced_frequencies") == (List{0.0, 0.125, 0.5}),
             boost::test_tools::per_element());
  // Integers only, reals only, a single element, several lines with a trailing comma, a dotted key.
  BOOST_TEST(aeromol::analysis::readCaseString("[motion]\nreduced_frequencies = [1, 2, 3]\n", "c")
                     .reals("motion.reduced_frequencies") == (List{1.0, 2.0, 3.0}),
             boost::test_tools::per_element());
  BOOST_TEST(aeromol::analysis::readCaseString("[motion]\nreduced_frequencies = [0.25, 1e-3]\n", "c")
                     .reals("motion.reduced_frequencies") == (List{0.25, 1e-3}),
             boost::test_tools::per_element());
  BOOST_TEST(aeromol::analysis::readCaseString("[motion]\nreduced_frequencies = [0.75]\n", "c")
                     .reals("motion.reduced_frequencies") == (List{0.75}),
             boost::test_tools::per_element());
  const Case c =
      aeromol::analysis::readCaseString("[motion]\nreduced_frequencies = [\n  0.0,  # steady\n  0.5,\n  2,\n]\n", "c");
  BOOST_TEST(c.reals("motion.reduced_frequencies") == (List{0.0, 0.5, 2.0}), boost::test_tools::per_element());
  BOOST_TEST(c.isSet("motion.reduced_frequencies"));
  BOOST_TEST(aeromol::analysis::readCaseString("motion.reduced_frequencies = [0.1]", "c")
                     .reals("motion.reduced_frequencies") == (List{0.1}),
             boost::test_tools::per_element());
  // Ten elements is the limit.
  BOOST_TEST(aeromol::analysis::readCaseString("[motion]\nreduced_frequencies = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n", "c")
                 .reals("motion.reduced_frequencies")
                 .size() == 10u);
}

BOOST_AUTO_TEST_CASE(real_list_from_set) {
  using List = std::vector<double>;
  const std::string key = "motion.reduced_frequencies";
  BOOST_TEST(aeromol::analysis::readCaseString("", "c", {key + "=0,0.25,0.5"}).reals(key) == (List{0.0, 0.25, 0.5}),
             boost::test_tools::per_element());
  BOOST_TEST(aeromol::analysis::readCaseString("", "c", {key + "=[0, 0.25, 0.5]"}).reals(key) == (List{0.0, 0.25, 0.5}),
             boost::test_tools::per_element());
  BOOST_TEST(
      aeromol::analysis::readCaseString("", "c", {key + " = [ 0 ,0.25 , 0.5 ] "}).reals(key) == (List{0.0, 0.25, 0.5}),
      boost::test_tools::per_element());
  BOOST_TEST(aeromol::analysis::readCaseString("", "c", {key + "=0, 0.25, 1e-2, +2"}).reals(key) ==
                 (List{0.0, 0.25, 0.01, 2.0}),
             boost::test_tools::per_element());
  BOOST_TEST(aeromol::analysis::readCaseString("", "c", {key + "=0.5"}).reals(key) == (List{0.5}),
             boost::test_tools::per_element());
  BOOST_TEST(aeromol::analysis::readCaseString("", "c", {key + "=[1]"}).reals(key) == (List{1.0}),
             boost::test_tools::per_element());
  // An override replaces the list of the file as a whole.
  const Case c =
      aeromol::analysis::readCaseString("[motion]\nreduced_frequencies = [0, 0.1, 0.2]\n", "c", {key + "=0.3"});
  BOOST_TEST(c.reals(key) == (List{0.3}), boost::test_tools::per_element());
  BOOST_TEST(c.isSet(key));
}

BOOST_AUTO_TEST_CASE(real_list_bad_elements) {
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = [0, \"a\"]\n") ==
             "case.toml: motion.reduced_frequencies = [0, \"a\"]: expected a list of real numbers");
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = [true, 0.5]\n") ==
             "case.toml: motion.reduced_frequencies = [true, 0.5]: expected a list of real numbers");
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = [0, [0.5]]\n") ==
             "case.toml: motion.reduced_frequencies = [0, [...]]: expected a list of real numbers");
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = 0.5\n") ==
             "case.toml: motion.reduced_frequencies = 0.5: expected a list of real numbers");
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = \"0, 0.5\"\n") ==
             "case.toml: motion.reduced_frequencies = \"0, 0.5\": expected a list of real numbers");
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = [0, nan]\n") ==
             "case.toml: motion.reduced_frequencies = [0, nan]: element nan is not a finite real number");

  const std::string key = "motion.reduced_frequencies";
  BOOST_TEST(errorFromString("", {key + "=0,a"}) ==
             "--set motion.reduced_frequencies=0,a: expected a list of real numbers ('a' is not a number)");
  BOOST_TEST(errorFromString("", {key + "=[0, 0.5x]"}) ==
             "--set motion.reduced_frequencies=[0, 0.5x]: expected a list of real numbers ('0.5x' is not a number)");
  BOOST_TEST(contains(errorFromString("", {key + "=0,,1"}), "--set motion.reduced_frequencies=0,,1: expected a list"));
  BOOST_TEST(contains(errorFromString("", {key + "=0,1,"}), "--set motion.reduced_frequencies=0,1,: expected a list"));
  BOOST_TEST(contains(errorFromString("", {key + "=[0,1"}), "unbalanced brackets"));
  BOOST_TEST(contains(errorFromString("", {key + "=0,1]"}), "unbalanced brackets"));
  BOOST_TEST(contains(errorFromString("", {key + "=["}), "unbalanced brackets"));
  BOOST_TEST(errorFromString("", {key + "=0,inf"}) ==
             "--set motion.reduced_frequencies=0,inf: element inf is not a finite real number");
  BOOST_TEST(errorFromString("", {key + "=1e999"}) ==
             "--set motion.reduced_frequencies=1e999: element 1e999 is not a finite real number");
}

BOOST_AUTO_TEST_CASE(real_list_out_of_range) {
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = [0, -1]\n") ==
             "case.toml: motion.reduced_frequencies = [0, -1]: element -1 is out of range (expected >= 0)");
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = [0.5, -0.25, -1]\n") ==
             "case.toml: motion.reduced_frequencies = [0.5, -0.25, -1]: element -0.25 is out of range (expected >= 0)");
  BOOST_TEST(errorFromString("", {"motion.reduced_frequencies=0,-1"}) ==
             "--set motion.reduced_frequencies=0,-1: element -1 is out of range (expected >= 0)");
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n") ==
             "case.toml: motion.reduced_frequencies = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]: expected at most 10 real "
             "numbers (got 11)");
  // The first problem in the file is reported, also when it is inside a list.
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = [-1]\n[flow]\nmach = -1\n") ==
             "case.toml: motion.reduced_frequencies = [-1]: element -1 is out of range (expected >= 0)");
}

BOOST_AUTO_TEST_CASE(real_list_empty_rejected) {
  // motion.reduced_frequencies has min_size 1.
  BOOST_TEST(errorFromString("[motion]\nreduced_frequencies = []\n") ==
             "case.toml: motion.reduced_frequencies = []: expected at least one real number");
  BOOST_TEST(errorFromString("", {"motion.reduced_frequencies=[]"}) ==
             "--set motion.reduced_frequencies=[]: expected at least one real number");
  BOOST_TEST(errorFromString("", {"motion.reduced_frequencies=[ ]"}) ==
             "--set motion.reduced_frequencies=[ ]: expected at least one real number");
  BOOST_TEST(errorFromString("", {"motion.reduced_frequencies="}) ==
             "--set motion.reduced_frequencies=: expected at least one real number");
  Case c = aeromol::analysis::readCaseString("", "c");
  BOOST_TEST(errorOf([&] { c.set("motion.reduced_frequencies", std::vector<double>{}); }) ==
             "Case::set: motion.reduced_frequencies = []: expected at least one real number");
}

BOOST_AUTO_TEST_CASE(real_list_set_and_accessors) {
  Case c = aeromol::analysis::readCaseString("", "c");
  c.set("motion.reduced_frequencies", std::vector<double>{0.0, 0.5});
  BOOST_TEST(c.reals("motion.reduced_frequencies") == (std::vector<double>{0.0, 0.5}),
             boost::test_tools::per_element());
  BOOST_TEST(c.isSet("motion.reduced_frequencies"));
  BOOST_TEST(errorOf([&] {
               c.set("motion.reduced_frequencies", std::vector<double>{0.0, -1.0});
             }) == "Case::set: motion.reduced_frequencies = [0.0, -1.0]: element -1.0 is out of range (expected >= 0)");
  BOOST_TEST(c.reals("motion.reduced_frequencies").size() == 2u);  // unchanged

  BOOST_CHECK_THROW(c.set("motion.reduced_frequencies", 0.5), std::logic_error);
  BOOST_CHECK_THROW(c.set("flow.mach", std::vector<double>{0.5}), std::logic_error);
  BOOST_CHECK_THROW(c.reals("flow.mach"), std::logic_error);
  BOOST_CHECK_THROW(c.real("motion.reduced_frequencies"), std::logic_error);
  BOOST_CHECK_THROW(c.reals("motion.reduced_frequency"), std::logic_error);
  try {
    c.real("motion.reduced_frequencies");
  } catch (const std::logic_error& e) {
    BOOST_TEST(contains(e.what(), "list of reals"));
    BOOST_TEST(contains(e.what(), "Case::reals"));
  }
}

BOOST_AUTO_TEST_CASE(real_list_json_and_toml) {
  const Case c = aeromol::analysis::readCaseString("[motion]\nreduced_frequencies = [0, 0.1, 1e-7, 2]\n", "case.toml");
  const nlohmann::json j = c.toJson();
  const nlohmann::json& list = j["motion"]["reduced_frequencies"];
  BOOST_REQUIRE(list.is_array());
  BOOST_TEST(list.size() == 4u);
  for (const auto& x : list) BOOST_TEST(x.is_number_float());
  BOOST_TEST(list.get<std::vector<double>>() == (std::vector<double>{0.0, 0.1, 1e-7, 2.0}),
             boost::test_tools::per_element());
  BOOST_TEST(contains(j.dump(), "\"reduced_frequencies\":[0.0,0.1,1e-07,2.0]"));
  BOOST_TEST(contains(aeromol::analysis::readCaseString("", "c").toJson().dump(),
                      "\"reduced_frequencies\":[0.0,0.125,0.25,0.5,0.75,1.0]"));

  const std::string toml = c.toToml();
  BOOST_TEST(contains(toml, "\nreduced_frequencies = [0.0, 0.1, 1e-07, 2.0]\n"));
  const Case back = aeromol::analysis::readCaseString(toml, "written.toml");
  BOOST_TEST(back.reals("motion.reduced_frequencies") == c.reals("motion.reduced_frequencies"),
             boost::test_tools::per_element());
  BOOST_TEST(back.toJson() == j);

  // Values that need all their digits read back exactly as well.
  Case d = aeromol::analysis::readCaseString("", "c");
  d.set("motion.reduced_frequencies", std::vector<double>{1.0 / 3.0, 0.1, 123456789.125, 2.5e-6});
  BOOST_TEST(aeromol::analysis::readCaseString(d.toToml(), "c").reals("motion.reduced_frequencies") ==
                 d.reals("motion.reduced_frequencies"),
             boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(files_and_paths) {
  const std::string missing = "no/such/dir/case.toml";
  BOOST_TEST(errorOf([&] { aeromol::analysis::readCase(missing); }) == "no/such/dir/case.toml: cannot open case file");

  TempDir dir;
  const std::string path = dir.write("case.toml", "[mesh]\nfile = \"grids/naca.x\"\n[flow]\nmach = 0.5\n");
  const Case c = aeromol::analysis::readCase(path, {"flow.alpha_deg=2"});
  BOOST_TEST(c.source() == path);
  BOOST_TEST(c.real("flow.mach") == 0.5);
  BOOST_TEST(c.real("flow.alpha_deg") == 2.0);
  BOOST_TEST(c.resolvePath("mesh.file") == (dir.path / "grids" / "naca.x").string());

  BOOST_TEST(aeromol::analysis::readCase(path, {"mesh.file=/abs/grid.x"}).resolvePath("mesh.file") == "/abs/grid.x");
  // A relative path from the command line is the working directory's, as the shell's own paths.
  BOOST_TEST(aeromol::analysis::readCase(path, {"mesh.file=grids/other.x"}).resolvePath("mesh.file") == "grids/other.x");
  const std::string listed = dir.write("listed.toml", "[flutter]\ngaf_tables = \"a.csv, /abs/b.csv,,\"\n");
  const auto paths = aeromol::analysis::readCase(listed).resolvePathList("flutter.gaf_tables");
  BOOST_TEST_REQUIRE(paths.size() == 2u);
  BOOST_TEST(paths[0] == (dir.path / "a.csv").string());
  BOOST_TEST(paths[1] == "/abs/b.csv");
  const auto typed = aeromol::analysis::readCase(listed, {"flutter.gaf_tables=x/a.csv,b.csv"}).resolvePathList("flutter.gaf_tables");
  BOOST_TEST_REQUIRE(typed.size() == 2u);
  BOOST_TEST(typed[0] == "x/a.csv");
  BOOST_TEST(typed[1] == "b.csv");
  BOOST_TEST(aeromol::analysis::readCase(path, {"mesh.file="}).resolvePath("mesh.file").empty());
  BOOST_TEST(aeromol::analysis::readCaseString("[mesh]\nfile = \"g.x\"\n", "mem").resolvePath("mesh.file") == "g.x");

  // Errors from a file name the path as given.
  const std::string bad = dir.write("bad.toml", "[flow]\nmach = -2\n");
  BOOST_TEST(errorOf([&] { aeromol::analysis::readCase(bad); }) ==
             bad + ": flow.mach = -2 is out of range (expected > 0 and <= 10)");
  BOOST_TEST(errorOf([&] { aeromol::analysis::readCase(dir.path.string()); }) ==
             dir.path.string() + ": cannot open case file");
}

BOOST_AUTO_TEST_CASE(programmatic_set) {
  Case c = aeromol::analysis::readCaseString("", "case.toml");
  c.set("flow.mach", 0.3);
  c.set("flow.alpha_deg", std::int64_t{4});  // integers are fine for reals
  c.set("mesh.airfoil_points", std::int64_t{51});
  c.set("mesh.ni", std::int64_t{81});
  c.set("scheme.flux", std::string("roe"));
  c.set("output.vtk", false);
  BOOST_TEST(c.real("flow.mach") == 0.3);
  BOOST_TEST(c.real("flow.alpha_deg") == 4.0);
  BOOST_TEST(c.integer("mesh.ni") == 81);
  BOOST_TEST(c.text("scheme.flux") == "roe");
  BOOST_TEST(!c.flag("output.vtk"));
  BOOST_TEST(c.isSet("flow.mach"));

  BOOST_TEST(errorOf([&] { c.set("flow.mach", -1.0); }) ==
             "Case::set: flow.mach = -1.0 is out of range (expected > 0 and <= 10)");
  BOOST_TEST(errorOf([&] { c.set("mesh.ni", std::int64_t{80}); }) ==
             "Case::set: mesh.ni = 80: expected an odd integer");
  BOOST_TEST(errorOf([&] { c.set("flow.mach", std::nan("")); }) ==
             "Case::set: flow.mach = nan: expected a finite real number");
  // A cross-key violation leaves the case unchanged.
  BOOST_TEST(contains(errorOf([&] { c.set("mesh.ni", std::int64_t{51}); }), "mesh.airfoil_points = 51"));
  BOOST_TEST(c.integer("mesh.ni") == 81);
  BOOST_TEST(c.real("flow.mach") == 0.3);

  BOOST_CHECK_THROW(c.set("flow.mach", std::string("fast")), std::logic_error);
  BOOST_CHECK_THROW(c.set("mesh.ni", 97.0), std::logic_error);
  BOOST_CHECK_THROW(c.set("flow.mahc", 0.5), std::logic_error);
}

BOOST_AUTO_TEST_CASE(programming_errors) {
  const Case c = aeromol::analysis::readCaseString("", "case.toml");
  BOOST_CHECK_THROW(c.real("flow.mahc"), std::logic_error);
  BOOST_CHECK_THROW(c.isSet("nope"), std::logic_error);
  BOOST_CHECK_THROW(c.integer("flow.mach"), std::logic_error);
  BOOST_CHECK_THROW(c.real("mesh.ni"), std::logic_error);
  BOOST_CHECK_THROW(c.flag("scheme.flux"), std::logic_error);
  BOOST_CHECK_THROW(c.text("output.vtk"), std::logic_error);
  BOOST_CHECK_THROW(c.resolvePath("mesh.ni"), std::logic_error);
  try {
    c.real("flow.mahc");
  } catch (const std::logic_error& e) {
    BOOST_TEST(contains(e.what(), "flow.mach"));
  }
  // Programming errors are not case errors.
  try {
    c.integer("flow.mach");
  } catch (const CaseError&) {
    BOOST_FAIL("wrong accessor must not throw CaseError");
  } catch (const std::logic_error&) {
  }
}

BOOST_AUTO_TEST_CASE(messages_are_one_line_and_name_source_and_key) {
  struct Bad {
    std::string text;
    std::vector<std::string> overrides;
    std::string source;  // expected in the message
    std::string key;     // expected in the message
  };
  const std::vector<Bad> cases = {
      {"[flow]\nmahc = 0.8\n", {}, "case.toml", "flow.mahc"},
      {"[flwo]\nmach = 0.8\n", {}, "case.toml", "flwo"},
      {"[flow]\nmach = \"fast\"\n", {}, "case.toml", "flow.mach"},
      {"[flow]\nmach = -1\n", {}, "case.toml", "flow.mach"},
      {"[flow]\nmach = 0\n", {}, "case.toml", "flow.mach"},
      {"[scheme]\nflux = \"upwind\"\n", {}, "case.toml", "scheme.flux"},
      {"[scheme]\nflux = \"up\\nwind\"\n", {}, "case.toml", "scheme.flux"},
      {"[mesh]\nni = 160\n", {}, "case.toml", "mesh.ni"},
      {"[mesh]\nni = 97.5\n", {}, "case.toml", "mesh.ni"},
      {"[mesh]\nairfoil = \"naca12\"\n", {}, "case.toml", "mesh.airfoil"},
      {"[mesh]\nairfoil_points = 161\n", {}, "case.toml", "mesh.airfoil_points"},
      {"[mesh]\nairfoil_points = 161\n", {}, "case.toml", "mesh.ni"},
      {"[flow.x]\ny = 1\n", {}, "case.toml", "flow.x"},
      {"", {"mesh.ni=97.5"}, "--set", "mesh.ni"},
      {"", {"flow.mach=abc"}, "--set", "flow.mach"},
      {"", {"mesh.ni"}, "--set", "mesh.ni"},
      {"", {"flow.mahc=1"}, "--set", "flow.mahc"},
      {"", {"scheme.limiter=superbee"}, "--set", "scheme.limiter"},
      {"", {"output.vtk=maybe"}, "--set", "output.vtk"},
      {"", {"mesh.airfoil=naca\n12"}, "--set", "mesh.airfoil"},
      {"[motion]\nreduced_frequencies = [0, \"a\"]\n", {}, "case.toml", "motion.reduced_frequencies"},
      {"[motion]\nreduced_frequencies = [\n  0,\n  -1,\n]\n", {}, "case.toml", "motion.reduced_frequencies"},
      {"[motion]\nreduced_frequencies = [\"a\\nb\"]\n", {}, "case.toml", "motion.reduced_frequencies"},
      {"", {"motion.reduced_frequencies=0,\n-1"}, "--set", "motion.reduced_frequencies"},
      {"", {"motion.reduced_frequencies=0,x\ny"}, "--set", "motion.reduced_frequencies"},
  };
  for (const Bad& b : cases) {
    BOOST_TEST_CONTEXT(b.text << " / " << (b.overrides.empty() ? "" : b.overrides[0])) {
      const std::string msg = errorFromString(b.text, b.overrides);
      BOOST_TEST(msg.find('\n') == std::string::npos);
      BOOST_TEST(msg.find('\r') == std::string::npos);
      BOOST_TEST(contains(msg, b.source));
      BOOST_TEST(contains(msg, b.key));
    }
  }
  // A parse error names the source and the line.
  const std::string parse = errorFromString("[flow]\nmach = 0.8\nalpha_deg = = 1\n");
  BOOST_TEST(parse.find('\n') == std::string::npos);
  BOOST_TEST(contains(parse, "case.toml"));
  BOOST_TEST(contains(parse, "line 3"));
}

BOOST_AUTO_TEST_CASE(reference_markdown) {
  const std::string md = aeromol::io::caseReferenceMarkdown(aeromol::analysis::caseSchema());
  for (const std::string section : {"analysis", "mesh", "flow", "scheme", "steady", "motion", "time", "output"}) {
    BOOST_TEST(contains(md, "## `[" + section + "]`"));
  }
  std::set<std::string> sections;
  for (const auto& d : aeromol::analysis::caseSchema()) {
    BOOST_TEST_CONTEXT(d.key) {
      const std::string name = d.key.substr(d.key.find('.') + 1);
      BOOST_TEST(contains(md, "| `" + name + "` | " + aeromol::io::typeName(d.type) + " | `" +
                                  aeromol::io::formatValue(d.default_value) + "` |"));
      BOOST_TEST(contains(md, d.description));
    }
  }
  BOOST_TEST(contains(md, "| `mach` | real | `0.8` | > 0 and <= 10 | Free-stream Mach number (validated 0.5 to 1.2; outside that a warning is printed). |"));
  BOOST_TEST(contains(md, "| `ni` | integer | `159` | odd; >= 21 and <= 20001 |"));
  BOOST_TEST(contains(md, "`van-leer`, `roe`"));
  BOOST_TEST(contains(md,
                      "| `reduced_frequencies` | list of reals | `[0.0, 0.125, 0.25, 0.5, 0.75, 1.0]` | "
                      "each >= 0; 1 to 10 values |"));
  BOOST_TEST(contains(md, "| `type` | string | `\"steady\"` | `steady`, `forced`, `pulse`, `aeroelastic` |"));
}

BOOST_AUTO_TEST_CASE(value_formatting) {
  using aeromol::io::formatValue;
  BOOST_TEST(formatValue(Value(15.0)) == "15.0");
  BOOST_TEST(formatValue(Value(0.004)) == "0.004");
  BOOST_TEST(formatValue(Value(1.0e12)) == "1e+12");
  BOOST_TEST(formatValue(Value(2.5e-6)) == "2.5e-06");
  BOOST_TEST(formatValue(Value(std::int64_t{-7})) == "-7");
  BOOST_TEST(formatValue(Value(true)) == "true");
  BOOST_TEST(formatValue(Value(std::string("a\"b\\c\nd"))) == "\"a\\\"b\\\\c\\nd\"");
  BOOST_TEST(formatValue(Value(std::vector<double>{0.0, 0.125, 2.5e-6})) == "[0.0, 0.125, 2.5e-06]");
  BOOST_TEST(formatValue(Value(std::vector<double>{})) == "[]");
  BOOST_TEST(aeromol::io::typeName(aeromol::io::ValueType::RealList) == "list of reals");
  // Values written this way read back exactly.
  for (const double x : {1.0 / 3.0, 1e12, 2.5e-6, 0.1, 123456789.125}) {
    Case c = aeromol::analysis::readCaseString("", "c");
    c.set("steady.cfl_max", x);
    BOOST_TEST(aeromol::analysis::readCaseString(c.toToml(), "c").real("steady.cfl_max") == x);
  }
}

BOOST_AUTO_TEST_CASE(patterns) {
  using aeromol::io::matchesPattern;
  BOOST_TEST(matchesPattern("anything", ""));
  BOOST_TEST(matchesPattern("naca0012", "naca####|naca64a010"));
  BOOST_TEST(matchesPattern("naca64a010", "naca####|naca64a010"));
  BOOST_TEST(!matchesPattern("naca001", "naca####|naca64a010"));
  BOOST_TEST(!matchesPattern("naca00a2", "naca####|naca64a010"));
  BOOST_TEST(!matchesPattern("", "naca####|naca64a010"));
  BOOST_TEST(matchesPattern("", "naca####|"));
}

BOOST_AUTO_TEST_CASE(wing_mesh_keys) {
  const std::string wing = "[analysis]\ntype = \"steady\"\n[mesh]\ntype = \"c-h\"\n";
  // The paper's 193 x 33 x 41 unless the case says otherwise.
  const auto c = aeromol::analysis::readCaseString(wing, "case.toml");
  BOOST_TEST(c.integer("mesh.ni") == 193);
  BOOST_TEST(c.integer("mesh.nj") == 33);
  BOOST_TEST(c.integer("mesh.nk") == 41);
  BOOST_TEST(c.integer("mesh.airfoil_points") == 129);
  BOOST_TEST(aeromol::analysis::readCaseString(wing, "case.toml", {"mesh.ni=97"}).integer("mesh.ni") == 97);
  BOOST_TEST(aeromol::analysis::readCaseString("[mesh]\n", "case.toml").integer("mesh.ni") == 159);  // 2-D as before
  const std::string aeroelastic = "[analysis]\ntype = \"aeroelastic\"\n[mesh]\ntype = \"c-h\"\n";
  BOOST_TEST(contains(errorFromString(aeroelastic), "case.toml: analysis.type = \"aeroelastic\" on the wing mesh needs "
                                                    "wing.modes_file"));
  const std::string with_table = aeroelastic + "[wing]\nmodes_file = \"t.csv\"\nmodes = 2\n";
  BOOST_TEST(contains(errorFromString(with_table), "case.toml: wing.generalized_mass has 0 values (default): expected "
                                                   "wing.modes = 2 (one per mode)"));
  BOOST_TEST(contains(errorFromString(with_table + "generalized_mass = [1, 2]\ngeneralized_stiffness = [1, 2]\n",
                                      {"aeroelastic.initial_velocity=1,0,0"}),
                      "aeroelastic.initial_velocity has 3 values (from --set): expected wing.modes = 2"));
  BOOST_TEST(contains(errorFromString(with_table + "generalized_mass = [1, -2]\ngeneralized_stiffness = [1, 2]\n"),
                      "wing.generalized_mass = -2: expected positive values"));
  BOOST_TEST(aeromol::analysis::readCaseString(with_table + "generalized_mass = [1, 2]\ngeneralized_stiffness = [1, 2]\n",
                                               "case.toml")
                 .reals("aeroelastic.initial_velocity")
                 .size() == 2u);
  BOOST_TEST(contains(errorFromString("[analysis]\ntype = \"pulse\"\n[mesh]\ntype = \"c-h\"\n"),
                      "analysis.type = \"pulse\" moves a typical section rigidly"));
  BOOST_TEST(contains(errorFromString("", {"aeroelastic.initial_velocity=1,2,3"}),
                      "aeroelastic.initial_velocity has 3 values (from --set): the typical section expects 2"));
  BOOST_TEST(contains(errorFromString(wing + "file = \"grid.x\"\n"),
                      "case.toml: mesh.type = \"c-h\" generates the wing mesh, but mesh.file is given too"));
  BOOST_TEST(contains(errorFromString(wing + "span_planes = 4\n"), "mesh.span_planes = 4 extrudes a 2-D mesh"));
  BOOST_TEST(contains(errorFromString(wing + "tip_plane = 39\n"),
                      "case.toml: mesh.tip_plane = 39 must be at most mesh.nk - 3 = 38"));
  BOOST_TEST(contains(errorFromString(wing + "tip_plane = 26\ncoarsening = 4\n"),
                      "mesh.coarsening = 4 needs the tip plane (26) and the trailing-edge index"));
  BOOST_TEST(contains(errorFromString("[mesh]\ntype = \"o\"\n"), "mesh.type = \"o\" is not one of: c, c-h"));
}
