#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>

// End-to-end checks of the aeromol command line ($AEROMOL_BIN): a small steady run and its output
// files, one-line error messages for bad input (unknown key, bad value, missing case file,
// truncated or folded Plot3D grid), and the round trip generated mesh -> Plot3D file -> run.

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/Setup.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "mesh/Metrics.hpp"
#include "mesh/Plot3D.hpp"

namespace fs = std::filesystem;
using aeromol::mesh::StructuredBlock;

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::string aeromolBin() { return env("AEROMOL_BIN"); }
std::string sourceDir() { return env("AEROMOL_SOURCE"); }
std::string caseFile() { return sourceDir() + "/models/naca0012_steady.toml"; }

// Small mesh for fast runs (< 1 s each).
const std::vector<std::string> kSmallMesh = {"mesh.ni=41", "mesh.nj=13", "mesh.airfoil_points=25"};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t lineCount(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("aeromol_test_cli_" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

struct Result {
  int code = -1;
  std::string out, err;
};

// Runs aeromol with the given arguments; stdout and stderr go to files in `dir`.
Result run(const TempDir& dir, const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string tag = std::to_string(counter++);
  const fs::path out = dir.path / ("stdout" + tag), err = dir.path / ("stderr" + tag);
  std::string cmd = quote(aeromolBin());
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " >" + quote(out.string()) + " 2>" + quote(err.string());
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  BOOST_TEST_MESSAGE("$ " << cmd << "\n  -> exit " << r.code << "; stderr: " << r.err);
  return r;
}

std::vector<std::string> withSets(std::vector<std::string> args, const std::vector<std::string>& sets) {
  for (const auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  BOOST_REQUIRE_MESSAGE(in.good(), "cannot open " << p);
  return nlohmann::json::parse(in);
}

StructuredBlock smallMesh() {
  aeromol::mesh::CMeshSpec spec;
  spec.ni = 41;
  spec.nj = 13;
  spec.airfoil_points = 25;
  return aeromol::mesh::generateCMesh(
      aeromol::mesh::Airfoil::byName("naca0012", aeromol::analysis::airfoilDataDirectory()), spec);
}

struct Setup {
  Setup() {
    BOOST_REQUIRE_MESSAGE(!aeromolBin().empty(), "AEROMOL_BIN is not set");
    BOOST_REQUIRE_MESSAGE(fs::exists(aeromolBin()), "AEROMOL_BIN does not exist: " << aeromolBin());
    BOOST_REQUIRE_MESSAGE(fs::exists(caseFile()), "case file not found (AEROMOL_SOURCE?): " << caseFile());
  }
};

// A one-line message on stderr, and nothing else.
void checkOneLineError(const Result& r) {
  BOOST_TEST(r.code != 0);
  BOOST_TEST(lineCount(r.err) == 1u, "stderr: [" << r.err << "]");
  BOOST_TEST(!r.err.empty());
  if (!r.err.empty()) BOOST_TEST(r.err.back() == '\n');
}

}  // namespace

BOOST_TEST_GLOBAL_FIXTURE(Setup);

BOOST_AUTO_TEST_CASE(small_steady_run_writes_all_outputs) {
  TempDir tmp;
  const fs::path out = tmp.path / "run";
  const auto r2 = run(tmp, withSets({"run", caseFile(), "--out", out.string()},
                                    {"mesh.ni=41", "mesh.nj=13", "mesh.airfoil_points=25", "flow.mach=0.5"}));
  BOOST_REQUIRE_EQUAL(r2.code, 0);
  BOOST_TEST(r2.err.empty(), "stderr: " << r2.err);
  BOOST_TEST(r2.out.find("converged") != std::string::npos);

  const auto s = readJson(out / "summary.json");
  for (const char* key : {"cl", "cd", "cm", "iterations", "residual_drop_orders", "wall_seconds", "case"})
    BOOST_TEST(s.contains(key), "summary.json lacks " << key);
  BOOST_TEST(std::fabs(s["cl"].get<double>()) < 1e-10);  // symmetric section at zero incidence
  BOOST_TEST(std::fabs(s["cm"].get<double>()) < 1e-10);
  BOOST_TEST(s["cd"].get<double>() > 0.0);  // spurious (numerical) drag on this coarse mesh
  BOOST_TEST(s["residual_drop_orders"].get<double>() >= 10.0);
  BOOST_TEST(s["iterations"].get<int>() > 0);
  BOOST_TEST(s["wall_seconds"].get<double>() > 0.0);
  BOOST_TEST(s["case"]["mesh"]["ni"].get<int>() == 41);
  BOOST_TEST(s["case"]["mesh"]["nj"].get<int>() == 13);
  BOOST_TEST(s["case"]["flow"]["mach"].get<double>() == 0.5);

  const std::string surface = slurp(out / "surface.csv");
  BOOST_TEST(surface.substr(0, surface.find('\n')) == "x,y,cp,cp_extrapolated");
  BOOST_TEST(lineCount(surface) == 1u + 24u);  // header + one row per wall face (airfoil_points - 1)
  const std::string residual = slurp(out / "residual.csv");
  BOOST_TEST(residual.rfind("iteration,", 0) == 0u);
  // Header, then one row per iteration 0 .. iterations.
  BOOST_TEST(lineCount(residual) == 2u + static_cast<std::size_t>(s["iterations"].get<int>()));
  const std::string vts = slurp(out / "flow.vts");
  BOOST_TEST(vts.find("<VTKFile") != std::string::npos);
  BOOST_TEST(vts.find("StructuredGrid") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(unknown_key_suggests_the_right_one) {
  TempDir tmp;
  const auto r = run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "o").string()}, {"flow.mahc=0.5"}));
  checkOneLineError(r);
  BOOST_TEST(r.err.find("did you mean") != std::string::npos, r.err);
  BOOST_TEST(r.err.find("flow.mach") != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(bad_value_is_one_line) {
  TempDir tmp;
  const auto r = run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "o").string()}, {"flow.mach=abc"}));
  checkOneLineError(r);
  BOOST_TEST(r.err.find("flow.mach") != std::string::npos, r.err);
}

// An unknown Butcher table is refused before the steady start (ARKODE itself would say so only when
// the transient starts, on stderr); a table of the wrong kind too; nothing is written.
BOOST_AUTO_TEST_CASE(unknown_butcher_table_is_refused_up_front) {
  TempDir tmp;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  for (const auto& [integrator, table] : std::vector<std::pair<std::string, std::string>>{
           {"arkode-dirk", "ARKODE_FOO"}, {"arkode-dirk", "ARKODE_HEUN_EULER_2_1_2"}, {"arkode-erk", "ARKODE_TRBDF2_3_3_2"}}) {
    const auto out = tmp.path / ("o_" + integrator + table);
    const auto r = run(tmp, withSets({"run", isogai, "--out", out.string()},
                                     {"time.integrator=" + integrator, "time.table=" + table}));
    checkOneLineError(r);
    BOOST_TEST(r.err.find("time.table = \"" + table + "\"") != std::string::npos, r.err);
    BOOST_TEST(!fs::exists(out));
  }
}

BOOST_AUTO_TEST_CASE(point_vortex_far_field_needs_a_subsonic_2d_case) {
  TempDir tmp;
  const auto r = run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "o").string()},
                                   {"flow.mach=1.2", "scheme.far_field=point-vortex"}));
  checkOneLineError(r);
  BOOST_TEST(r.err.find("scheme.far_field") != std::string::npos, r.err);
  BOOST_TEST(r.err.find(caseFile()) != std::string::npos, r.err);
  const auto r3 = run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "o3").string()},
                                    {"mesh.span_planes=3", "scheme.far_field=point-vortex"}));
  checkOneLineError(r3);
  BOOST_TEST(r3.err.find("2-D") != std::string::npos, r3.err);
}

BOOST_AUTO_TEST_CASE(sponge_layer_refuses_the_point_vortex_far_field) {
  TempDir tmp;
  const auto r = run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "o").string()},
                                   {"scheme.sponge_length=5", "scheme.far_field=point-vortex"}));
  checkOneLineError(r);
  BOOST_TEST(r.err.find("scheme.sponge_length") != std::string::npos, r.err);
  BOOST_TEST(r.err.find(caseFile()) != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(missing_case_file_is_named) {
  TempDir tmp;
  const std::string missing = (tmp.path / "no_such_case.toml").string();
  const auto r = run(tmp, {"run", missing, "--out", (tmp.path / "o").string()});
  checkOneLineError(r);
  BOOST_TEST(r.err.find(missing) != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(truncated_plot3d_file_is_named) {
  TempDir tmp;
  const fs::path grid = tmp.path / "truncated.x";
  aeromol::mesh::writePlot3D(grid.string(), {smallMesh()}, aeromol::mesh::Plot3DFormat::Unformatted, true);
  const auto size = fs::file_size(grid);
  fs::resize_file(grid, size / 2);
  const auto r =
      run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "o").string()}, {"mesh.file=" + grid.string()}));
  checkOneLineError(r);
  BOOST_TEST(r.err.find(grid.string()) != std::string::npos, r.err);

  // The same for a formatted file cut in the middle of the coordinates.
  const fs::path text = tmp.path / "truncated.fmt";
  aeromol::mesh::writePlot3D(text.string(), {smallMesh()}, aeromol::mesh::Plot3DFormat::Formatted, true);
  std::string content = slurp(text);
  content.resize(content.size() / 2);
  content = content.substr(0, content.find_last_of(" \n"));  // do not leave half a number
  std::ofstream(text, std::ios::binary | std::ios::trunc) << content << "\n";
  const auto r2 =
      run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "o").string()}, {"mesh.file=" + text.string()}));
  checkOneLineError(r2);
  BOOST_TEST(r2.err.find(text.string()) != std::string::npos, r2.err);
}

BOOST_AUTO_TEST_CASE(plot3d_round_trip_gives_the_same_forces) {
  TempDir tmp;
  const fs::path grid = tmp.path / "g.x";
  const auto m = run(tmp, withSets({"mesh", caseFile(), "--write", grid.string()}, kSmallMesh));
  BOOST_REQUIRE_EQUAL(m.code, 0);
  BOOST_TEST(m.err.empty(), m.err);
  BOOST_REQUIRE(fs::exists(grid));
  // The file holds the generated mesh.
  const auto blocks = aeromol::mesh::readPlot3D(grid.string());
  BOOST_REQUIRE_EQUAL(blocks.size(), 1u);
  const auto ref = smallMesh();
  BOOST_REQUIRE_EQUAL(blocks[0].ni(), ref.ni());
  BOOST_REQUIRE_EQUAL(blocks[0].nj(), ref.nj());
  BOOST_TEST(blocks[0].nodes() == ref.nodes());

  const std::vector<std::string> flow = {"flow.mach=0.5", "flow.alpha_deg=2.0"};
  auto generated_sets = kSmallMesh;
  generated_sets.insert(generated_sets.end(), flow.begin(), flow.end());
  auto file_sets = flow;
  file_sets.push_back("mesh.file=" + grid.string());
  const auto a = run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "gen").string(), "-q"}, generated_sets));
  const auto b = run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "file").string(), "-q"}, file_sets));
  BOOST_REQUIRE_EQUAL(a.code, 0);
  BOOST_REQUIRE_EQUAL(b.code, 0);
  const auto sa = readJson(tmp.path / "gen" / "summary.json");
  const auto sb = readJson(tmp.path / "file" / "summary.json");
  for (const char* k : {"cl", "cd", "cm"}) {
    const double x = sa[k].get<double>(), y = sb[k].get<double>();
    BOOST_TEST_CONTEXT(k << ": generated " << x << ", from file " << y) {
      BOOST_TEST(std::fabs(x - y) <= 1e-12 * std::max(1.0, std::fabs(x)));
    }
  }
  BOOST_TEST(sa["cl"].get<double>() > 0.1);  // alpha = 2 deg: a real lift to compare
  BOOST_TEST(sa["iterations"].get<int>() == sb["iterations"].get<int>());
}

BOOST_AUTO_TEST_CASE(folded_cell_is_named) {
  TempDir tmp;
  StructuredBlock b = smallMesh();
  // Swap two neighbouring interior nodes: the cells between them fold (negative area).
  std::swap(b.at(20, 5), b.at(21, 5));
  const auto m = aeromol::mesh::computeMetrics(b);
  BOOST_REQUIRE(*std::min_element(m.volume.begin(), m.volume.end()) < 0.0);
  const fs::path grid = tmp.path / "folded.x";
  aeromol::mesh::writePlot3D(grid.string(), {b}, aeromol::mesh::Plot3DFormat::Unformatted, true);
  const auto r =
      run(tmp, withSets({"run", caseFile(), "--out", (tmp.path / "o").string()}, {"mesh.file=" + grid.string()}));
  checkOneLineError(r);
  BOOST_TEST(r.err.find("(i=") != std::string::npos, r.err);
  BOOST_TEST(r.err.find(grid.string()) != std::string::npos, r.err);
  // The mesh command refuses it the same way.
  const auto r2 = run(tmp, withSets({"mesh", caseFile()}, {"mesh.file=" + grid.string()}));
  checkOneLineError(r2);
  BOOST_TEST(r2.err.find("(i=") != std::string::npos, r2.err);
}

BOOST_AUTO_TEST_CASE(non_convergence_is_reported_and_keeps_the_state) {
  TempDir tmp;
  const fs::path out = tmp.path / "run";
  const auto r = run(tmp, withSets({"run", caseFile(), "--out", out.string(), "-q"},
                                   {"mesh.ni=41", "mesh.nj=13", "mesh.airfoil_points=25", "steady.max_iterations=2"}));
  BOOST_TEST(r.code == 2);
  BOOST_TEST(r.out.find("not converged") != std::string::npos, r.out);
  BOOST_TEST(lineCount(r.out) == 1u);
  BOOST_TEST(fs::exists(out / "state.bin"));
  const auto s = readJson(out / "summary.json");
  BOOST_TEST(s["converged"].get<bool>() == false);
  BOOST_TEST(s["iterations"].get<int>() == 2);
}

// Issue 12's row that must hold: the steady solver at M 0.95, alpha 0 on the paper's 159 x 49 mesh
// (15 chords). With the sharp far-field switch it stalls at 5.7 orders (docs/performance.md); with the
// blend it reaches the 10 orders in under 60 iterations (48 measured), cd 0.111390 (0.111391 with a
// band of 0.01, 0.111390 with 0.2: held to 0.1 %).
BOOST_AUTO_TEST_CASE(steady_m095_converges_with_the_far_field_blend) {
  TempDir tmp;
  const fs::path out = tmp.path / "m095";
  const auto r =
      run(tmp, {"run", caseFile(), "--out", out.string(), "-q", "--set", "flow.mach=0.95", "--set",
                "scheme.far_field_blend=0.05", "--set", "output.vtk=false", "--set", "steady.max_iterations=60"});
  BOOST_TEST_MESSAGE(r.out);
  BOOST_REQUIRE(r.code == 0);
  const auto s = readJson(out / "summary.json");
  BOOST_TEST(s["converged"].get<bool>());
  BOOST_TEST(s["iterations"].get<int>() <= 60);
  BOOST_TEST(s["cd"].get<double>() == 0.11139, boost::test_tools::tolerance(0.001));
}

BOOST_AUTO_TEST_CASE(non_physical_state_names_the_cell) {
  TempDir tmp;
  const fs::path out = tmp.path / "run";
  // A huge first pseudo-time step from the free stream at M = 3 drives the state non-physical.
  const auto r = run(tmp, withSets({"run", caseFile(), "--out", out.string(), "-q"},
                                   {"mesh.ni=81", "mesh.nj=25", "flow.mach=3", "steady.cfl_initial=1e6",
                                    "steady.max_iterations=30", "output.vtk=false"}));
  BOOST_TEST(r.code == 2);
  BOOST_TEST(r.out.find("cell (i=") != std::string::npos, r.out);
  BOOST_TEST(fs::exists(out / "state.bin"));
}

BOOST_AUTO_TEST_CASE(forced_analysis_writes_gaf_tables) {
  TempDir tmp;
  const fs::path out = tmp.path / "forced";
  const std::string harmonic = sourceDir() + "/models/naca0012_harmonic.toml";
  const auto r = run(tmp, withSets({"run", harmonic, "--out", out.string(), "-q"},
                                   {"mesh.ni=41", "mesh.nj=13", "mesh.airfoil_points=27", "flow.mach=0.5",
                                    "motion.mode=pitch", "motion.reduced_frequencies=0,0.5", "time.steps_per_cycle=16",
                                    "time.max_cycles=3", "time.cycle_tolerance=0.05"}));
  BOOST_REQUIRE_EQUAL(r.code, 0);
  const auto s = readJson(out / "summary.json");
  const auto& g = s["gaf"];
  BOOST_TEST(g["k"].size() == 2u);
  // Pitch: lift per radian of nose-up pitch is positive at k = 0 (steady lift slope) ...
  BOOST_TEST(g["A12_re"][0].get<double>() > 3.0);
  BOOST_TEST(g["A12_im"][0].get<double>() == 0.0);
  // ... and plunge was not run: its entries are null.
  BOOST_TEST(g["A11_re"][0].is_null());
  BOOST_TEST(fs::exists(out / "gaf.csv"));
  BOOST_TEST(fs::exists(out / "history_pitch_k0.5.csv"));
}

// Aeroelastic runs: SIGTERM writes a checkpoint and exits 130; --restart continues and gives the
// same history.csv, byte for byte, as an uninterrupted run; a restart with another dt is refused.
BOOST_AUTO_TEST_CASE(aeroelastic_signal_checkpoint_and_restart) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const std::vector<std::string> sets{"mesh.ni=41", "mesh.nj=13", "mesh.airfoil_points=25", "aeroelastic.dt=0.2",
                                      "aeroelastic.checkpoint_every=1000"};
  const auto cut_dir = (dir.path / "cut").string();
  std::string cmd = quote(aeromolBin()) + " run " + quote(isogai) + " --out " + quote(cut_dir) + " -q";
  for (const auto& s : sets) cmd += " --set " + quote(s);
  cmd += " --set aeroelastic.duration=100000 > /dev/null 2>&1 & pid=$!; sleep 2; kill -TERM $pid; wait $pid";
  const int status = std::system(("bash -c " + quote(cmd)).c_str());
  BOOST_TEST(WEXITSTATUS(status) == 130);
  BOOST_REQUIRE(fs::exists(fs::path(cut_dir) / "checkpoint.bin"));
  const auto stopped = readJson(fs::path(cut_dir) / "summary.json");
  BOOST_TEST(stopped.value("stopped", "") == "signal");
  const long at = stopped["steps"].get<long>();
  BOOST_TEST_MESSAGE("stopped at step " << at);
  const std::string duration = "aeroelastic.duration=" + std::to_string(0.2 * (at + 10));
  const auto cont =
      run(dir, withSets({"run", isogai, "--out", cut_dir, "--restart", cut_dir, "-q", "--set", duration}, sets));
  BOOST_TEST(cont.code == 0);
  const auto ref_dir = (dir.path / "ref").string();
  const auto ref = run(dir, withSets({"run", isogai, "--out", ref_dir, "-q", "--set", duration}, sets));
  BOOST_REQUIRE(ref.code == 0);
  const std::string h_ref = slurp(fs::path(ref_dir) / "history.csv"), h_cut = slurp(fs::path(cut_dir) / "history.csv");
  BOOST_TEST(lineCount(h_ref) == static_cast<std::size_t>(at + 12));  // header + steps 0..at+10
  BOOST_TEST((h_ref == h_cut));
  // A restart with another dt is refused with a one-line message.
  const auto bad = run(dir, withSets({"run", isogai, "--out", (dir.path / "bad").string(), "--restart", cut_dir, "-q"},
                                     {"mesh.ni=41", "mesh.nj=13", "mesh.airfoil_points=25", "aeroelastic.dt=0.1"}));
  BOOST_TEST(bad.code == 1);
  BOOST_TEST(bad.err.find("dt") != std::string::npos);
  BOOST_TEST(lineCount(bad.err) == 1u);
}

// aeromol sweep: bad --qbar text and a non-aeroelastic case are one-line errors (exit 1).
BOOST_AUTO_TEST_CASE(sweep_input_errors) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  for (const char* bad : {"0.2:abc:0.1", "0.5:0.2:0.1", "0.2,-1", "0.2:0.8"}) {
    const auto r = run(dir, {"sweep", isogai, "--qbar", bad, "--out", (dir.path / "s").string()});
    BOOST_TEST(r.code == 1);
    BOOST_TEST(r.err.find("--qbar") != std::string::npos);
    BOOST_TEST(lineCount(r.err) == 1u);
  }
  const auto r = run(dir, {"sweep", caseFile(), "--qbar", "0.2,0.3", "--out", (dir.path / "s").string()});
  BOOST_TEST(r.code == 1);
  BOOST_TEST(r.err.find("aeroelastic") != std::string::npos);
}

// The assembled-Jacobian solvers exist only for the monolithic system: asking for them with a
// partitioned scheme is a one-line error naming the key, before the steady start.
BOOST_AUTO_TEST_CASE(coupled_jacobian_solvers_need_a_monolithic_scheme) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  for (const char* set : {"time.linear_solver=klu", "time.preconditioner=coupled-klu"}) {
    const auto r =
        run(dir, withSets({"run", isogai, "--out", (dir.path / "o").string()}, {set, "coupling.scheme=stm"}));
    checkOneLineError(r);
    BOOST_TEST(r.err.find(std::string(set).substr(0, std::string(set).find('='))) != std::string::npos, r.err);
    BOOST_TEST(r.err.find("monolithic") != std::string::npos, r.err);
    BOOST_TEST(r.err.find("steady") == std::string::npos, r.err);
  }
}

// Fill is a property of the block ILU: with KLU it would be silently ignored, so it is refused.
BOOST_AUTO_TEST_CASE(ilu_fill_needs_the_ilu_preconditioner) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const auto r = run(dir, withSets({"run", isogai, "--out", (dir.path / "o").string()},
                                   {"time.ilu_fill_level=2", "time.preconditioner=klu"}));
  checkOneLineError(r);
  BOOST_TEST(r.err.find("time.ilu_fill_level") != std::string::npos, r.err);
  BOOST_TEST(r.err.find("ilu0") != std::string::npos, r.err);
  const auto too_much = run(dir, withSets({"run", isogai, "--out", (dir.path / "p").string()}, {"time.ilu_fill_level=9"}));
  checkOneLineError(too_much);
  BOOST_TEST(too_much.err.find("time.ilu_fill_level") != std::string::npos, too_much.err);
}

// The multigrid smooths with block ILU(0): with fill or KLU it is refused, naming the key.
BOOST_AUTO_TEST_CASE(multigrid_needs_the_ilu0_preconditioner) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  for (const auto& sets : std::vector<std::vector<std::string>>{{"time.multigrid_levels=3", "time.preconditioner=klu"},
                                                                {"time.multigrid_levels=3", "time.ilu_fill_level=1"},
                                                                {"steady.multigrid_levels=2", "steady.ilu_fill_level=1"}}) {
    const auto r = run(dir, withSets({"run", isogai, "--out", (dir.path / "o").string()}, sets));
    checkOneLineError(r);
    const std::string key = sets[0].substr(0, sets[0].find('='));
    BOOST_TEST(r.err.find(key) != std::string::npos, r.err);
    BOOST_TEST(r.err.find("ILU(0)") != std::string::npos, r.err);
  }
}

// aeromol convergence / coupling: bad input is a one-line error before anything runs; a tiny
// coupling study writes the documented summary.json (per scheme: sigma, omega, error vs reference,
// wall time) and the monolithic scheme is closer to the reference than the staggered one.
BOOST_AUTO_TEST_CASE(coupling_study_end_to_end) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const auto unknown = run(dir, {"coupling", isogai, "--methods", "stm,magic", "--out", (dir.path / "u").string()});
  BOOST_TEST(unknown.code == 1);
  BOOST_TEST(unknown.err.find("magic") != std::string::npos);
  BOOST_TEST(lineCount(unknown.err) == 1u);
  const auto bad_dt = run(dir, {"convergence", isogai, "--dt", "0.1,x", "--out", (dir.path / "u").string()});
  BOOST_TEST(bad_dt.code == 1);
  BOOST_TEST(bad_dt.err.find("--dt") != std::string::npos);
  const auto bad_ref =
      run(dir, {"convergence", isogai, "--dt", "0.1", "--reference-dt", "0.03", "--out", (dir.path / "u").string()});
  BOOST_TEST(bad_ref.code == 1);
  BOOST_TEST(bad_ref.err.find("--reference-dt") != std::string::npos);

  const auto out = (dir.path / "study").string();
  const auto r = run(dir, withSets({"coupling", isogai, "--dt", "0.2", "--reference-dt", "0.05", "--methods",
                                    "staggered,monolithic-imex", "--out", out, "--jobs", "2"},
                                   {"mesh.ni=41", "mesh.nj=13", "mesh.airfoil_points=25", "aeroelastic.duration=4",
                                    "aeroelastic.fit_start=0"}));
  BOOST_TEST_MESSAGE(r.out);
  BOOST_REQUIRE(r.code == 0);
  const auto s = readJson(fs::path(out) / "summary.json");
  for (const char* m : {"staggered", "monolithic-imex"}) {
    const auto& e = s["schemes"][m];
    BOOST_TEST(e["sigma_over_omega_alpha"].size() == 2u);
    BOOST_TEST(e["omega_over_omega_alpha"].size() == 2u);
    BOOST_TEST(e["wall_seconds"].get<double>() > 0.0);
    BOOST_TEST(e["error_vs_reference"]["q"].get<double>() > 0.0);
  }
  BOOST_TEST(s["schemes"]["monolithic-imex"]["error_vs_reference"]["q"].get<double>() <
             s["schemes"]["staggered"]["error_vs_reference"]["q"].get<double>());
  BOOST_TEST(fs::exists(fs::path(out) / "coupling.csv"));
  BOOST_TEST(fs::exists(fs::path(out) / "coupling.svg"));

  // --reuse keeps the finished runs only if they are the runs asked for: the same study keeps all
  // three; another reference step reruns the reference alone (its directory has no step in its name).
  const std::vector<std::string> small = {"mesh.ni=41", "mesh.nj=13", "mesh.airfoil_points=25",
                                          "aeroelastic.duration=4", "aeroelastic.fit_start=0"};
  const auto same = run(dir, withSets({"coupling", isogai, "--dt", "0.2", "--reference-dt", "0.05", "--methods",
                                       "staggered,monolithic-imex", "--out", out, "--reuse"},
                                      small));
  BOOST_REQUIRE(same.code == 0);
  BOOST_TEST(same.out.find("3 runs (0 to do)") != std::string::npos);
  const auto other = run(dir, withSets({"coupling", isogai, "--dt", "0.2", "--reference-dt", "0.1", "--methods",
                                        "staggered,monolithic-imex", "--out", out, "--reuse"},
                                       small));
  BOOST_TEST_MESSAGE(other.out);
  BOOST_REQUIRE(other.code == 0);
  BOOST_TEST(other.out.find("3 runs (1 to do)") != std::string::npos);
  BOOST_TEST(other.out.find("reference: run again: its aeroelastic.dt differs") != std::string::npos);
  BOOST_TEST(readJson(fs::path(out) / "reference" / "summary.json")["case"]["aeroelastic"]["dt"].get<double>() == 0.1);
  // A run from before a key existed (its summary lacks it) is kept while the study leaves the key
  // at its default, and redone once the study sets it.
  const fs::path older = fs::path(out) / "staggered_dt0.2" / "summary.json";
  auto js = readJson(older);
  js["case"]["scheme"].erase("far_field_blend");
  std::ofstream(older) << js.dump();
  std::vector<std::string> same_args = {"coupling",       isogai, "--dt",      "0.2",
                                        "--reference-dt", "0.1",  "--methods", "staggered,monolithic-imex",
                                        "--out",          out,    "--reuse"};
  const auto kept = run(dir, withSets(same_args, small));
  BOOST_REQUIRE(kept.code == 0);
  BOOST_TEST(kept.out.find("3 runs (0 to do)") != std::string::npos, kept.out);
  js["case"]["scheme"].erase("far_field_blend");
  std::ofstream(older) << js.dump();
  auto with_key = small;
  with_key.push_back("scheme.far_field_blend=0");
  const auto redone = run(dir, withSets(same_args, with_key));
  BOOST_REQUIRE(redone.code == 0);
  BOOST_TEST(redone.out.find("staggered_dt0.2: run again: its scheme.far_field_blend differs") != std::string::npos,
             redone.out);
  // An empty time.table is resolved per scheme (partitioned: TRBDF2), so the summary records the
  // table; a partitioned run from before that (no flow_table) is redone, a monolithic one is kept.
  auto stag = readJson(older);
  BOOST_TEST(stag.value("flow_table", std::string()) == "ARKODE_TRBDF2_3_3_2");
  BOOST_TEST(!readJson(fs::path(out) / "monolithic-imex_dt0.2" / "summary.json").contains("flow_table"));
  stag.erase("flow_table");
  std::ofstream(older) << stag.dump();
  const auto table = run(dir, withSets(same_args, with_key));
  BOOST_REQUIRE(table.code == 0);
  BOOST_TEST(table.out.find("3 runs (1 to do)") != std::string::npos, table.out);
  BOOST_TEST(table.out.find("staggered_dt0.2: run again: its flow_table") != std::string::npos, table.out);
}

// A checkpoint is bound to its case: a restart with any key that the continuation depends on
// changed is refused in one line naming the key, before the steady start (no summary is written);
// the keys a continuation may change (the duration) are accepted, and a damaged file is refused.
BOOST_AUTO_TEST_CASE(restart_of_another_case_is_refused_naming_the_key) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const std::vector<std::string> small{"mesh.ni=41", "mesh.nj=13"};
  const std::string a = (dir.path / "a").string(), b = (dir.path / "b").string();
  auto sets = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), small.begin(), small.end());
    return extra;
  };
  BOOST_REQUIRE(run(dir, withSets({"run", isogai, "--out", a, "-q"}, sets({"aeroelastic.duration=0.3"}))).code == 0);
  const std::vector<std::pair<std::string, std::string>> changes{
      {"aeroelastic.qbar=0.8", "aeroelastic.qbar = 0.5"}, {"flow.mach=0.7", "flow.mach = 0.8"},
      {"mesh.airfoil=naca0010", "mesh.airfoil = \"naca0012\""}, {"scheme.flux=roe", "scheme.flux = \"van-leer\""},
      {"structure.mu=50", "structure.mu = 60.0"}, {"coupling.scheme=staggered", "coupling.scheme = \"stm\""},
      {"time.integrator=cvode-bdf", "time.integrator = \"arkode-dirk\""}};
  for (const auto& [set, named] : changes) {
    const auto r = run(dir, withSets({"run", isogai, "--restart", a, "--out", b, "-q"},
                                     sets({"aeroelastic.duration=0.4", set})));
    checkOneLineError(r);
    BOOST_TEST(r.err.find(named) != std::string::npos, set << ": " << r.err);
    BOOST_TEST(!fs::exists(fs::path(b) / "summary.json"));
  }
  const auto ok = run(dir, withSets({"run", isogai, "--restart", a, "--out", b, "-q"}, sets({"aeroelastic.duration=0.5"})));
  BOOST_TEST(ok.code == 0, ok.err);
  BOOST_TEST(readJson(fs::path(b) / "summary.json")["steps"].get<int>() == 5);
  // One flipped byte anywhere is caught by the checksum.
  std::string bytes = slurp(fs::path(a) / "checkpoint.bin");
  bytes[bytes.size() / 2] ^= 0x01;
  {
    std::ofstream f(fs::path(a) / "checkpoint.bin", std::ios::binary | std::ios::trunc);
    f << bytes;
  }
  const auto bad = run(dir, withSets({"run", isogai, "--restart", a, "--out", b, "-q"}, sets({"aeroelastic.duration=0.5"})));
  checkOneLineError(bad);
  BOOST_TEST(bad.err.find("checksum") != std::string::npos, bad.err);
}

// The documented exit codes: a command-line mistake is bad input (1, not CLI11's own 106/109); a
// signal stops any run with 130 after writing what it has; a fold at the very first step is a
// failure of the run (2) that keeps the steady state, not bad input.
BOOST_AUTO_TEST_CASE(exit_codes_are_the_documented_ones) {
  TempDir dir;
  BOOST_TEST(run(dir, {"run"}).code == 1);
  BOOST_TEST(run(dir, {"no-such-command"}).code == 1);
  BOOST_TEST(run(dir, {"run", caseFile(), "--no-such-flag"}).code == 1);
  BOOST_TEST(run(dir, {"--help"}).code == 0);

  // SIGTERM during a steady solve on the default 159x49 mesh, asked for a drop it cannot reach (it
  // runs until stopped): exit 130, state kept.
  const fs::path out = dir.path / "stopped";
  const std::string cmd = "sh -c " + quote(quote(aeromolBin()) + " run " + quote(caseFile()) + " --out " +
                                           quote(out.string()) +
                                           " --set steady.residual_drop=30 --set steady.max_iterations=1000000"
                                           " -q >/dev/null 2>&1 & p=$!; sleep 2; kill -TERM $p; "
                                           "wait $p");
  const int status = std::system(cmd.c_str());
  BOOST_TEST((WIFEXITED(status) ? WEXITSTATUS(status) : -1) == 130);
  BOOST_TEST(fs::exists(out / "state.bin"));
  BOOST_TEST(readJson(out / "summary.json")["converged"].get<bool>() == false);

  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const fs::path fold = dir.path / "fold";
  const auto r = run(dir, withSets({"run", isogai, "--out", fold.string(), "-q"},
                                   {"mesh.ni=41", "mesh.nj=13", "aeroelastic.initial_velocity=400,0.01"}));
  BOOST_TEST(r.code == 2, r.out << r.err);
  BOOST_TEST(fs::exists(fold / "state.bin"));
  BOOST_TEST(readJson(fold / "summary.json")["failure"].get<std::string>().find("non-positive volume") !=
             std::string::npos);
}

// The hint printed after a signal is the whole command (case, --out, every --set, --restart), and
// running it continues the run.
BOOST_AUTO_TEST_CASE(restart_hint_is_the_full_command) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const fs::path out = dir.path / "hint";
  const fs::path log = dir.path / "hint.log";
  const std::string cmd = "sh -c " + quote(quote(aeromolBin()) + " run " + quote(isogai) + " --out " +
                                           quote(out.string()) + " --set mesh.ni=81 --set mesh.nj=25 -q >" +
                                           quote(log.string()) + " 2>&1 & p=$!; sleep 6; kill -INT $p; wait $p");
  const int status = std::system(cmd.c_str());
  BOOST_REQUIRE((WIFEXITED(status) ? WEXITSTATUS(status) : -1) == 130);
  const std::string text = slurp(log);
  const auto a = text.find('`'), b = text.rfind('`');
  BOOST_REQUIRE(a != std::string::npos && b > a);
  std::string hint = text.substr(a + 1, b - a - 1);
  BOOST_TEST(hint.find("--set mesh.ni=81 --set mesh.nj=25") != std::string::npos, hint);
  BOOST_TEST(hint.find("--out " + out.string()) != std::string::npos, hint);
  // Run it for 5 more steps (the duration is a key a continuation may change).
  const auto at = text.find("at step ");
  BOOST_REQUIRE(at != std::string::npos);
  const int stopped_at = std::stoi(text.substr(at + 8));
  hint.replace(0, std::string("aeromol").size(), quote(aeromolBin()));
  const std::string more = " --set aeroelastic.duration=" + std::to_string(0.1 * (stopped_at + 5));
  const int rerun = std::system((hint + more + " -q >/dev/null 2>&1").c_str());
  BOOST_TEST((WIFEXITED(rerun) ? WEXITSTATUS(rerun) : -1) == 0);
  BOOST_TEST(readJson(out / "summary.json")["steps"].get<int>() == stopped_at + 5);
}

// A sweep stops cleanly: SIGTERM is forwarded to its running points (each writes its checkpoint
// and summary), sweep.csv/json are written for what finished, exit 130. Points that would share a
// directory and lists longer than 1000 values are refused before anything runs.
BOOST_AUTO_TEST_CASE(sweeps_stop_cleanly_and_refuse_bad_lists) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const fs::path out = dir.path / "sweep";
  const std::string cmd = "sh -c " + quote(quote(aeromolBin()) + " sweep " + quote(isogai) +
                                           " --qbar 0.3,0.5 --jobs 2 --set mesh.ni=81 --set mesh.nj=25 --out " +
                                           quote(out.string()) + " >/dev/null 2>&1 & p=$!; sleep 4; kill -TERM $p; "
                                           "wait $p");
  const int status = std::system(cmd.c_str());
  BOOST_TEST((WIFEXITED(status) ? WEXITSTATUS(status) : -1) == 130);
  BOOST_TEST(fs::exists(out / "sweep.csv"));
  BOOST_TEST(readJson(out / "sweep.json")["stopped"].get<std::string>() == "signal");
  for (const char* point : {"qbar_0.3000", "qbar_0.5000"}) {
    const auto s = readJson(out / point / "summary.json");
    BOOST_TEST(s["stopped"].get<std::string>() == "signal", point);
    // Stopped in the march (the usual case): its checkpoint; in the steady start: its state.
    BOOST_TEST((fs::exists(out / point / "checkpoint.bin") || fs::exists(out / point / "state.bin")), point);
  }
  for (const char* bad : {"0.30001,0.30004", "0.3,0.3", "0.0001:1000:0.0001"}) {
    const auto r = run(dir, {"sweep", isogai, "--qbar", bad, "--out", (dir.path / "bad").string()});
    checkOneLineError(r);
    BOOST_TEST(r.err.find("--qbar") != std::string::npos, r.err);
  }
}

// One run per output folder: a second run into a folder that a live run uses is refused in one
// line naming the folder and the PID; once the first has ended the folder is free again.
BOOST_AUTO_TEST_CASE(second_run_into_one_folder_is_refused) {
  TempDir dir;
  const fs::path out = dir.path / "shared";
  const fs::path log = dir.path / "second.log";
  const std::string first = quote(aeromolBin()) + " run " + quote(caseFile()) + " --out " + quote(out.string()) + " -q";
  const std::string cmd =
      "sh -c " + quote(first + " >/dev/null 2>&1 & p=$!; sleep 1; " + first + " >/dev/null 2>" + quote(log.string()) +
                       "; echo $? >> " + quote(log.string()) + "; kill -TERM $p; wait $p");
  std::system(cmd.c_str());
  const std::string text = slurp(log);
  BOOST_TEST(text.find("in use by another aeromol run (PID") != std::string::npos, text);
  BOOST_TEST(text.find("\n1\n") != std::string::npos, text);
  const auto r = run(dir, withSets({"run", caseFile(), "--out", out.string(), "-q"}, kSmallMesh));
  BOOST_TEST(r.code == 0, r.err);
}

// Sizes and values are bounded before anything is allocated, each violation naming the key;
// values that are allowed but unvalidated give a warning, not an error.
BOOST_AUTO_TEST_CASE(bounded_inputs_name_the_key) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad{
      {{"mesh.ni=100001", "mesh.nj=100000"}, "mesh.ni"},
      {{"mesh.ni=2147483649"}, "mesh.ni"},
      {{"mesh.ni=9001", "mesh.nj=9001"}, "mesh.ni x mesh.nj"},
      {{"mesh.nj=2001"}, "mesh.nj = 2001"},
      {{"flow.mach=1e300"}, "flow.mach"},
      {{"aeroelastic.qbar=1000"}, "aeroelastic.qbar"}};
  for (const auto& [sets, key] : bad) {
    const auto r = run(dir, withSets({"run", isogai, "--out", (dir.path / "b").string()}, sets));
    checkOneLineError(r);
    BOOST_TEST(r.code == 1);
    BOOST_TEST(r.err.find(key) != std::string::npos, r.err);
  }
  const auto w = run(dir, withSets({"run", caseFile(), "--out", (dir.path / "w").string(), "-q"},
                                   {"mesh.ni=41", "mesh.nj=13", "flow.mach=3"}));
  BOOST_TEST(w.err.find("warning") != std::string::npos, w.err);
  BOOST_TEST(w.err.find("flow.mach = 3") != std::string::npos, w.err);
}

// Two neighbouring nodes at one place (a zero-length edge) are refused by `mesh` and `run`,
// naming both nodes, instead of a non-finite residual later.
BOOST_AUTO_TEST_CASE(coincident_neighbours_are_refused_naming_the_nodes) {
  TempDir dir;
  StructuredBlock b = smallMesh();
  b.at(20, 5) = b.at(20, 6);
  const fs::path grid = dir.path / "coincident.x";
  aeromol::mesh::writePlot3D(grid.string(), {b}, aeromol::mesh::Plot3DFormat::Unformatted, true);
  for (const std::string cmd : {"mesh", "run"}) {
    std::vector<std::string> args{cmd, caseFile()};
    if (cmd == "run") args.insert(args.end(), {"--out", (dir.path / "o").string()});
    const auto r = run(dir, withSets(args, {"mesh.file=" + grid.string()}));
    checkOneLineError(r);
    BOOST_TEST(r.err.find("(i=20, j=5, k=0) and (i=20, j=6, k=0) coincide") != std::string::npos, cmd << ": " << r.err);
  }
}

// On a terminal, the progress line of an unsteady run shows the Newton and Krylov iterations of
// each step (script(1) provides the terminal).
BOOST_AUTO_TEST_CASE(progress_line_shows_solver_iterations_per_step) {
  if (std::system("command -v script > /dev/null 2>&1") != 0) return;  // util-linux missing: nothing to test
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const fs::path log = dir.path / "progress.log";
  const std::string inner = quote(aeromolBin()) + " run " + quote(isogai) + " --out " + quote((dir.path / "p").string()) +
                            " --set mesh.ni=41 --set mesh.nj=13 --set aeroelastic.duration=0.3";
  const std::string cmd = "script -qec " + quote(inner) + " /dev/null > " + quote(log.string()) + " 2>&1";
  BOOST_REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string text = slurp(log);
  BOOST_TEST(text.find("step 3/3") != std::string::npos, text);
  const auto at = text.find("newton ");
  BOOST_REQUIRE(at != std::string::npos);
  BOOST_TEST(std::atoi(text.c_str() + at + 7) >= 1);  // at least one Newton iteration per step
  BOOST_TEST(text.find("krylov ", at) != std::string::npos);
}

// Fixed-step transients that a stage Newton failure used to stop at step 1 (issue 13, item 10):
// the Roe flux and far fields at 20-100 chords from the paper's impulsive start, with the STM and
// the monolithic IMEX schemes. Their first step needs more than 4 Newton iterations, so with 4 and
// no step halving each fails (the cases stay hard); with the defaults each runs to the end and
// says how many steps it had to redo as substeps. (Until the difference products were scaled per
// cell, they failed with 8 iterations too.)
BOOST_AUTO_TEST_CASE(fixed_step_transients_survive_stage_newton_failures) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const std::vector<std::vector<std::string>> cases = {
      {"coupling.scheme=stm", "scheme.flux=roe", "mesh.far_field_chords=20"},
      {"coupling.scheme=stm", "scheme.flux=roe", "mesh.far_field_chords=100"},
      {"coupling.scheme=stm", "scheme.flux=van-leer", "mesh.far_field_chords=100"},
      {"coupling.scheme=monolithic-imex", "scheme.flux=roe", "mesh.far_field_chords=20"},
      {"coupling.scheme=monolithic-imex", "scheme.flux=roe", "mesh.far_field_chords=100"},
      {"coupling.scheme=monolithic-imex", "scheme.flux=van-leer", "mesh.far_field_chords=100"}};
  int k = 0;
  for (auto sets : cases) {
    sets.insert(sets.end(), {"mesh.ni=41", "mesh.nj=13", "aeroelastic.initial_velocity=2,2", "aeroelastic.duration=3"});
    const std::string label = sets[0] + " " + sets[1] + " " + sets[2];
    const fs::path old_out = dir.path / ("old" + std::to_string(k)), out = dir.path / ("new" + std::to_string(k));
    ++k;
    auto old_sets = sets;
    old_sets.insert(old_sets.end(), {"time.max_newton_iterations=4", "time.max_step_halvings=0"});
    const auto old_run = run(dir, withSets({"run", isogai, "--out", old_out.string(), "-q"}, old_sets));
    BOOST_TEST(old_run.code == 2, label << ": 4 Newton iterations without halving no longer fail; " << old_run.err);
    const auto r = run(dir, withSets({"run", isogai, "--out", out.string()}, sets));
    BOOST_TEST(r.code == 0, label << ": " << r.err);
    if (r.code != 0) continue;
    const auto summary = readJson(out / "summary.json");
    BOOST_TEST(summary["steps"].get<long>() == 30, label);
    const long halved = summary["statistics"]["halved_steps"].get<long>();
    if (halved > 0) BOOST_TEST((r.out + r.err).find("redone as") != std::string::npos, label << ": " << r.out);
  }
  // A step that fails even when redone names where its last Newton iteration changed the state most.
  const auto r = run(dir, withSets({"run", isogai, "--out", (dir.path / "fail").string(), "-q"},
                                   {"mesh.ni=41", "mesh.nj=13", "scheme.flux=roe", "mesh.far_field_chords=20",
                                    "aeroelastic.initial_velocity=2,2", "time.max_newton_iterations=2",
                                    "time.max_step_halvings=1"}));
  BOOST_TEST(r.code == 2, r.err);  // exit 2 prints its one line on stdout, as every outcome
  BOOST_TEST(r.out.find("largest change: cell (i=") != std::string::npos, r.out);
  BOOST_TEST(lineCount(r.out) == 1u, r.out);
}

// Issue 13 item 10's remaining combinations. Refused up front (exit 1, one line, before the steady
// start): minmod in an implicit analysis, and a fixed-step explicit integrator beyond its
// stability limit (CFL 36 here: it blew up at step 2). Run: the explicit integrator at CFL 1, the
// unlimited scheme and CVODE as the flow integrator of the partitioned schemes, and a steady start
// that reaches a non-physical state is restarted at a lower CFL number.
std::string shortReal(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

BOOST_AUTO_TEST_CASE(remaining_combinations_run_or_are_refused_up_front) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const std::vector<std::string> small = {"mesh.ni=41", "mesh.nj=13", "aeroelastic.initial_velocity=2,2"};
  auto sets = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), small.begin(), small.end());
    return extra;
  };
  const auto minmod = run(dir, withSets({"run", isogai, "--out", (dir.path / "minmod").string()},
                                        sets({"scheme.limiter=minmod"})));
  checkOneLineError(minmod);
  BOOST_TEST(minmod.err.find("scheme.limiter = \"minmod\"") != std::string::npos, minmod.err);
  BOOST_TEST(minmod.out.find("steady") == std::string::npos, minmod.out);
  // A steady run with minmod is allowed, with a warning.
  const auto steady = run(dir, withSets({"run", caseFile(), "--out", (dir.path / "steady").string(), "-q"},
                                        {"scheme.limiter=minmod", "mesh.ni=41", "mesh.nj=13",
                                         "steady.residual_drop=2"}));
  BOOST_TEST(steady.code == 0, steady.err);
  BOOST_TEST(steady.err.find("warning") == std::string::npos, steady.err);
  // Asked for more than minmod reaches, it warns first and stops at the iteration limit (exit 2).
  const auto stall = run(dir, withSets({"run", caseFile(), "--out", (dir.path / "stall").string(), "-q"},
                                       {"scheme.limiter=minmod", "mesh.ni=41", "mesh.nj=13"}));
  BOOST_TEST(stall.code == 2, stall.err);
  BOOST_TEST(stall.err.find("warning: ") != std::string::npos, stall.err);
  BOOST_TEST(stall.err.find("minmod is not differentiable") != std::string::npos, stall.err);

  const auto erk = run(dir, withSets({"run", isogai, "--out", (dir.path / "erk").string()},
                                     sets({"time.integrator=arkode-erk"})));
  checkOneLineError(erk);
  BOOST_TEST(erk.err.find("aeroelastic.dt = 0.1 is CFL") != std::string::npos, erk.err);
  BOOST_TEST(erk.out.find("steady") == std::string::npos, erk.out);
  // The limit it names is the step that runs (here 150 steps at CFL 1).
  const auto at = erk.err.find("at most ");
  BOOST_REQUIRE(at != std::string::npos);
  const double limit = std::stod(erk.err.substr(at + 8));
  BOOST_TEST((limit > 1e-4 && limit < 0.1), erk.err);
  const auto erk_ok = run(dir, withSets({"run", isogai, "--out", (dir.path / "erk_ok").string(), "-q"},
                                        sets({"time.integrator=arkode-erk", "aeroelastic.dt=" + shortReal(limit),
                                              "aeroelastic.duration=" + shortReal(150 * limit)})));
  BOOST_TEST(erk_ok.code == 0, erk_ok.err + erk_ok.out);
  // monolithic-imex integrates with ARKODE's IMEX pair: another integrator is refused, not ignored.
  const auto imex = run(dir, withSets({"run", isogai, "--out", (dir.path / "imex").string()},
                                      sets({"coupling.scheme=monolithic-imex", "time.integrator=cvode-bdf"})));
  checkOneLineError(imex);
  BOOST_TEST(imex.err.find("monolithic-implicit") != std::string::npos, imex.err);
  // Pulse runs are checked on their own step.
  const auto pulse = run(dir, withSets({"run", sourceDir() + "/models/naca0012_pulse.toml", "--out",
                                        (dir.path / "pulse").string()},
                                       {"time.integrator=arkode-erk", "mesh.ni=41", "mesh.nj=13"}));
  checkOneLineError(pulse);
  BOOST_TEST(pulse.err.find("time.pulse_dt") != std::string::npos, pulse.err);

  // The unlimited Roe scheme's impulsive start with the far field at 100 chords passes near vacuum
  // at cell (107, 0) of the paper's 159x49 mesh at CFL 5 (the transient stopped in its steady
  // start); restarted at CFL 1 it converges, and says so. That is with the ILU(0) preconditioner:
  // with the default two-level multigrid the same start converges directly (12.5 orders in 21
  // iterations), so the restart path is exercised with steady.multigrid_levels = 1.
  const std::vector<std::string> roe_none = {"scheme.flux=roe", "scheme.limiter=none", "mesh.far_field_chords=100",
                                             "steady.multigrid_levels=1"};
  auto no_restart = roe_none;
  no_restart.push_back("steady.positivity_restarts=0");
  const auto stuck = run(dir, withSets({"run", caseFile(), "--out", (dir.path / "stuck").string(), "-q"}, no_restart));
  BOOST_TEST(stuck.code == 2, stuck.err + stuck.out);
  BOOST_TEST(stuck.out.find("negative density or pressure") != std::string::npos, stuck.out);
  const auto restarted = run(dir, withSets({"run", caseFile(), "--out", (dir.path / "restarted").string(), "-q"},
                                           roe_none));
  BOOST_TEST(restarted.code == 0, restarted.err + restarted.out);
  BOOST_TEST(restarted.err.find("restarted from the initial state at steady.cfl_initial = 1") != std::string::npos,
             restarted.err);
  if (restarted.code == 0) BOOST_TEST(readJson(dir.path / "restarted" / "summary.json")["restarts"].size() == 1u);

  int n = 0;
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {"scheme.limiter=none", "coupling.scheme=stm", "scheme.flux=roe"},
           {"scheme.limiter=none", "coupling.scheme=monolithic-imex"},
           {"coupling.scheme=stm", "time.integrator=cvode-bdf"},
           {"coupling.scheme=staggered", "time.integrator=cvode-bdf", "mesh.far_field_chords=100"}}) {
    auto all = sets(extra);
    all.push_back("aeroelastic.duration=3");
    const fs::path out = dir.path / ("run" + std::to_string(n++));
    const auto r = run(dir, withSets({"run", isogai, "--out", out.string(), "-q"}, all));
    BOOST_TEST(r.code == 0, extra[0] << " " << extra[1] << ": " << r.err << r.out);
    if (r.code == 0) BOOST_TEST(readJson(out / "summary.json")["steps"].get<long>() == 30);
  }
}

// A grid that is not a CFL3D 2-D grid (a 2x2 block, two planes that are not a constant offset
// apart) is refused in one line that names the file, with exit 1.
BOOST_AUTO_TEST_CASE(bad_two_plane_grids_name_the_file) {
  TempDir dir;
  auto writeCase = [&](const std::string& grid, const std::string& text) {
    std::ofstream(dir.path / grid) << text;
    const fs::path c = dir.path / (grid + ".toml");
    std::ofstream(c) << "[mesh]\nfile = \"" << grid << "\"\n";
    return c.string();
  };
  // 5 x 4 x 2 nodes: x = 0.1 i, y = 0.1 k (the plane offset), z = 0.1 j; one node of the second
  // plane is moved, so the planes are no longer a constant offset apart.
  std::ostringstream planes;
  planes << "1\n5 4 2\n";
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 5; ++i) {
          const double x[3] = {0.1 * i, 0.1 * k + (k == 1 && i == 2 ? 0.05 : 0.0), 0.1 * j};
          planes << x[c] << " ";
        }
    planes << "\n";
  }
  for (const auto& [grid, text] : std::vector<std::pair<std::string, std::string>>{
           {"two_by_two.x", "1\n2 2\n0 1 0 1\n0 0 1 1\n"}, {"planes.x", planes.str()}}) {
    const auto r = run(dir, {"run", writeCase(grid, text), "--out", (dir.path / ("o_" + grid)).string()});
    BOOST_TEST(r.code == 1, grid << ": " << r.err);
    BOOST_TEST(r.err.find(grid + ": block") != std::string::npos, grid << ": " << r.err);
    BOOST_TEST(r.err.find("not a CFL3D 2-D grid") != std::string::npos, r.err);
    BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1, r.err);
  }
}

// SIGTERM stops a pulse run (forced motion) and a convergence study cleanly: exit 130, what has
// finished is written (summary.json marked "stopped"), and no child of the study keeps running.
BOOST_AUTO_TEST_CASE(pulse_runs_and_studies_stop_cleanly) {
  TempDir dir;
  const fs::path pulse_out = dir.path / "pulse";
  const std::string pulse = quote(aeromolBin()) + " run " + quote(sourceDir() + "/models/naca0012_pulse.toml") +
                            " --set mesh.ni=41 --set mesh.nj=13 --out " + quote(pulse_out.string());
  int status = std::system(
      ("sh -c " + quote(pulse + " >/dev/null 2>&1 & p=$!; sleep 3; kill -TERM $p; wait $p")).c_str());
  BOOST_TEST((WIFEXITED(status) ? WEXITSTATUS(status) : -1) == 130);
  BOOST_TEST(readJson(pulse_out / "summary.json")["stopped"].get<std::string>() == "signal");

  const fs::path study_out = dir.path / "study";
  const std::string study = quote(aeromolBin()) + " convergence " +
                            quote(sourceDir() + "/models/isogai_case_a.toml") +
                            " --dt 0.1,0.05 --set mesh.ni=81 --set mesh.nj=25 --out " + quote(study_out.string());
  status = std::system(("sh -c " + quote(study + " >/dev/null 2>&1 & p=$!; sleep 4; kill -TERM $p; wait $p")).c_str());
  BOOST_TEST((WIFEXITED(status) ? WEXITSTATUS(status) : -1) == 130);
  // The children got the signal and exited before the study did: no aeromol process whose command
  // line names the study's folder is left.
  int running = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    std::ifstream f(e.path() / "cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (cmdline.rfind(aeromolBin(), 0) == 0 && cmdline.find(study_out.string()) != std::string::npos) ++running;
  }
  BOOST_TEST(running == 0, running << " children of the study are still running");
  int stopped_children = 0;
  for (const auto& e : fs::recursive_directory_iterator(study_out))
    if (e.path().filename() == "summary.json" && readJson(e.path()).contains("stopped")) ++stopped_children;
  BOOST_TEST(stopped_children >= 1);
}

// `aeromol flutter`: the linear flutter analysis on the small mesh writes flutter.json with the
// documented keys and a root locus per mode; with --mach one folder per Mach number and the
// boundary; a case that is not aeroelastic is refused in one line; SIGTERM stops it with exit 130
// and what was computed written.
BOOST_AUTO_TEST_CASE(flutter_command_writes_the_documented_outputs) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  const std::vector<std::string> small = {"mesh.ni=41", "mesh.nj=13", "flutter.qbar_step=0.1"};
  const fs::path out = dir.path / "flutter";
  std::vector<std::string> first = small;
  first.push_back("flutter.gaf_reduced_frequencies=0.25,0.5");
  first.push_back("flutter.eigenvalue_checks=0.3,0.5");
  const Result r = run(dir, withSets({"flutter", isogai, "-q", "--out", out.string()}, first));
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = readJson(out / "flutter.json");
  // Every branch's eigenvalue at the checked points is one of the full Jacobian's (the reduced
  // model of this mesh is converged there: measured 2.5e-12 at most).
  BOOST_TEST_REQUIRE(j["eigenvalue_checks"]["points"].size() == 4u);
  for (const auto& p : j["eigenvalue_checks"]["points"]) {
    BOOST_TEST(p["confirmed"].get<bool>());
    BOOST_TEST(p["distance_over_omega_alpha"].get<double>() < 1e-8);
    BOOST_TEST(p["nearest"].size() == 6u);
  }
  BOOST_TEST(r.err.find("not to be trusted") == std::string::npos);
  for (const char* k : {"qbar_flutter", "speed_index_flutter", "omega_flutter_over_omega_alpha", "wall_seconds",
                        "modes", "method", "crossings"})
    BOOST_TEST(j.contains(k), "flutter.json lacks " << k);
  BOOST_TEST_REQUIRE(j["modes"].size() == 2u);
  BOOST_TEST(j["modes"][0]["qbar"].size() == 10u);
  BOOST_TEST(j["modes"][0]["sigma_over_omega_alpha"].size() == 10u);
  BOOST_TEST(fs::exists(out / "root_locus.csv"));
  BOOST_TEST(fs::exists(out / "root_locus.svg"));
  if (j["qbar_flutter"].is_number()) {
    BOOST_TEST(std::abs(j["speed_index_flutter"].get<double>() - std::sqrt(j["qbar_flutter"].get<double>())) < 1e-12);
    // The Arnoldi check on the full Jacobian finds the same eigenvalue.
    BOOST_TEST(j["arnoldi_check"]["distance_over_omega_alpha"].get<double>() < 1e-8);
    // Sensitivities with their check, and the p-k and g methods at the same flutter point.
    for (const char* p : {"x_alpha", "r_alpha", "a", "omega_h_over_omega_alpha", "mu"}) {
      BOOST_TEST_REQUIRE(j["sensitivities"].contains(p), "no sensitivity to " << p);
      const double d = j["sensitivities"][p]["dqbar_flutter"].get<double>();
      const double c = j["sensitivities"][p]["check_dqbar_flutter"].get<double>();
      BOOST_TEST(std::abs(d - c) <= 1e-6 * std::abs(d) + 1e-9, p << ": " << d << " vs check " << c);
    }
    for (const char* m : {"p-k", "g"})
      BOOST_TEST(std::abs(j["classical"][m]["difference_from_eigenvalues"]["qbar"].get<double>()) < 1e-4, m);
  }
  // The moments model holds along the whole table (measured 2.3e-7 at most at 16 samples), so no warning.
  BOOST_TEST(j["classical"]["gaf_table"]["model_residual"]["max"].get<double>() < 1e-5);
  BOOST_TEST(j["classical"]["gaf_table"]["model_residual"]["omega_flow_units"].size() == 32u);
  BOOST_TEST(r.err.find("gaf_table.csv comes from the reduced model") == std::string::npos, r.err);
  // The greedy basis is exact only along the root-locus eigenvectors: without block shifts its
  // table is flagged (41x13: residual 0.23 at most, against the moments model's 2.3e-7); with the
  // section's default block shifts it is covered and p-k and g give the eigenvalues' point.
  {
    std::vector<std::string> greedy = small;
    greedy.push_back("flutter.linear_solver=iterative");
    greedy.push_back("flutter.arnoldi_check=false");
    greedy.push_back("flutter.sensitivities=false");
    std::vector<std::string> uncovered = greedy;
    uncovered.push_back("flutter.gaf_table_block_shifts=0");
    const fs::path uout = dir.path / "greedy_uncovered";
    const Result u = run(dir, withSets({"flutter", isogai, "-q", "--out", uout.string()}, uncovered));
    BOOST_TEST_REQUIRE(u.code == 0, u.err);
    BOOST_TEST(readJson(uout / "flutter.json")["classical"]["gaf_table"]["model_residual"]["max"].get<double>() > 1e-3);
    BOOST_TEST(u.err.find("gaf_table.csv comes from the reduced model (greedy basis)") != std::string::npos, u.err);
    const fs::path gout = dir.path / "greedy";
    const Result g = run(dir, withSets({"flutter", isogai, "-q", "--out", gout.string()}, greedy));
    BOOST_TEST_REQUIRE(g.code == 0, g.err);
    const auto jg = readJson(gout / "flutter.json");
    BOOST_TEST(jg["classical"]["gaf_table"]["model_residual"]["max"].get<double>() <= 1e-3);
    BOOST_TEST(jg["classical"]["gaf_table"]["model_residual"]["block_shifts_added"].get<long>() > 0);
    BOOST_TEST(g.err.find("gaf_table.csv comes from the reduced model") == std::string::npos, g.err);
    if (jg["qbar_flutter"].is_number())
      for (const char* m : {"p-k", "g"}) {
        BOOST_TEST_REQUIRE(jg["classical"][m]["difference_from_eigenvalues"].is_object(), m);
        BOOST_TEST(std::abs(jg["classical"][m]["difference_from_eigenvalues"]["qbar"].get<double>()) < 1e-4, m);
      }
  }
  BOOST_TEST(fs::exists(out / "gaf_table.csv"));
  BOOST_TEST(fs::exists(out / "vg.csv"));
  BOOST_TEST(fs::exists(out / "vg.svg"));
  // Plunge and pitch GAFs at the two reduced frequencies, in gaf.csv's format.
  {
    std::ifstream gaf(out / "gaf_plunge_pitch.csv");
    std::string header, line;
    std::getline(gaf, header);
    BOOST_TEST(header == "k,mode,A1j_re,A1j_im,A2j_re,A2j_im,cycles,converged");
    int rows = 0;
    while (std::getline(gaf, line)) ++rows;
    BOOST_TEST(rows == 4);
  }
  BOOST_TEST(j["gaf_plunge_pitch"]["values"].size() == 4u);

  const fs::path bout = dir.path / "boundary";
  const Result b = run(dir, withSets({"flutter", isogai, "-q", "--mach", "0.7,0.85", "--out", bout.string()},
                                     {"mesh.ni=41", "mesh.nj=13", "flutter.qbar_step=0.2", "flutter.arnoldi_check=false"}));
  BOOST_TEST_REQUIRE(b.code == 0, b.err);
  const auto jb = readJson(bout / "flutter.json");
  BOOST_TEST_REQUIRE(jb["points"].size() == 2u);
  BOOST_TEST(jb["points"][1]["mach"].get<double>() == 0.85);
  BOOST_TEST(jb["points"][1]["qbar_flutter"].is_number());
  BOOST_TEST(fs::exists(bout / "mach_0.7000" / "flutter.json"));
  BOOST_TEST(fs::exists(bout / "boundary.svg"));

  checkOneLineError(run(dir, {"flutter", caseFile(), "--out", (dir.path / "steady").string()}));
  // An eigenvalue check off the locus' points is refused before the steady solve, naming the key.
  const Result off = run(dir, withSets({"flutter", isogai, "--out", (dir.path / "off_locus").string()},
                                       {"mesh.ni=41", "mesh.nj=13", "flutter.eigenvalue_checks=0.33"}));
  checkOneLineError(off);
  BOOST_TEST(off.err.find("flutter.eigenvalue_checks") != std::string::npos);
  // An overdamped mode has no branch to follow: refused before the steady solve, naming the key.
  const Result od = run(dir, withSets({"flutter", isogai, "--out", (dir.path / "overdamped").string()},
                                      {"mesh.ni=41", "mesh.nj=13", "structure.damping_ratios=2,0"}));
  checkOneLineError(od);
  BOOST_TEST(od.err.find("structure.damping_ratios") != std::string::npos);

  const fs::path sout = dir.path / "stopped";
  const std::string cmd = quote(aeromolBin()) + " flutter " + quote(isogai) +
                          " --set mesh.ni=81 --set mesh.nj=25 --set flutter.reduced_model=false --out " +
                          quote(sout.string());
  const int status =
      std::system(("sh -c " + quote(cmd + " >/dev/null 2>&1 & p=$!; sleep 4; kill -TERM $p; wait $p")).c_str());
  BOOST_TEST((WIFEXITED(status) ? WEXITSTATUS(status) : -1) == 130);
  BOOST_TEST(readJson(sout / "flutter.json")["stopped"].get<std::string>() == "signal");
}

// `aeromol flutter` with flutter.gaf_tables: the p-k and g methods on GAF tables alone (no flow
// solve). The linear analysis' own plunge/pitch GAFs, tabulated at 100 reduced frequencies, give its
// flutter point back to the table's interpolation error (measured on 41x13: 9e-6 in Qbar, 5e-6 in
// omega); the same table split into a pulse run's two transfer files, and the modal gaf_table.csv
// written by the run, give the same point. Tables that cannot be used are refused in one line.
BOOST_AUTO_TEST_CASE(flutter_on_gaf_tables_reproduces_the_eigenvalue_flutter_point) {
  TempDir dir;
  const std::string isogai = sourceDir() + "/models/isogai_case_a.toml";
  std::string k_list;
  for (int i = 1; i <= 100; ++i) {
    std::ostringstream k;
    k << (i > 1 ? "," : "") << 0.015 * i;
    k_list += k.str();
  }
  const std::vector<std::string> small = {"mesh.ni=41", "mesh.nj=13", "flutter.qbar_first=0.3",
                                          "flutter.arnoldi_check=false", "flutter.sensitivities=false"};
  std::vector<std::string> sets = small;
  sets.push_back("flutter.gaf_reduced_frequencies=" + k_list);
  const fs::path lin = dir.path / "linear";
  const Result r = run(dir, withSets({"flutter", isogai, "-q", "--out", lin.string()}, sets));
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto jl = readJson(lin / "flutter.json");
  BOOST_TEST_REQUIRE(jl["qbar_flutter"].is_number());
  const double q_eig = jl["qbar_flutter"].get<double>(), w_eig = jl["omega_flutter_over_omega_alpha"].get<double>();

  auto tables = [&](const std::string& name, const std::string& files, std::vector<std::string> extra = {}) {
    std::vector<std::string> t = small;
    t.push_back("flutter.gaf_tables=" + files);
    t.insert(t.end(), extra.begin(), extra.end());
    return run(dir, withSets({"flutter", isogai, "-q", "--out", (dir.path / name).string()}, t));
  };
  const Result pp = tables("plunge_pitch", (lin / "gaf_plunge_pitch.csv").string());
  BOOST_TEST_REQUIRE(pp.code == 0, pp.err);
  const auto jt = readJson(dir.path / "plunge_pitch" / "flutter.json");
  BOOST_TEST_REQUIRE(jt["qbar_flutter"].is_number());
  const double q_tab = jt["qbar_flutter"].get<double>(), w_tab = jt["omega_flutter_over_omega_alpha"].get<double>();
  BOOST_TEST(std::abs(q_tab - q_eig) < 1e-4, q_tab << " vs eigenvalues " << q_eig);
  BOOST_TEST(std::abs(w_tab - w_eig) < 1e-4, w_tab << " vs eigenvalues " << w_eig);
  BOOST_TEST(std::abs(jt["classical"]["g"]["qbar_flutter"].get<double>() - q_tab) < 1e-6);
  BOOST_TEST(jt["classical"]["gaf_table"]["points"].get<int>() == 100);
  BOOST_TEST(jt["classical"]["gaf_table"]["format"].get<std::string>() == "plunge-pitch");
  for (const char* f : {"root_locus.csv", "root_locus.svg", "vg.csv", "vg.svg", "gaf_table.csv"})
    BOOST_TEST(fs::exists(dir.path / "plunge_pitch" / f), f);
  BOOST_TEST(!fs::exists(dir.path / "plunge_pitch" / "state.bin"));  // no flow solve

  // The same rows as a pulse run's two transfer files (no mode column: the mode from the name).
  {
    std::ifstream in(lin / "gaf_plunge_pitch.csv");
    std::string line;
    std::getline(in, line);
    std::ofstream plunge(dir.path / "transfer_plunge.csv"), pitch(dir.path / "transfer_pitch.csv"),
        unnamed(dir.path / "transfer.csv");
    for (auto* o : {&plunge, &pitch, &unnamed}) *o << "k,A1j_re,A1j_im,A2j_re,A2j_im,input_magnitude\n";
    while (std::getline(in, line)) {
      std::vector<std::string> v;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, ',');) v.push_back(x);
      const std::string row = v[0] + "," + v[2] + "," + v[3] + "," + v[4] + "," + v[5] + ",1\n";
      (std::stod(v[1]) == 1.0 ? plunge : pitch) << row;
      unnamed << row;
    }
  }
  const Result tr = tables("transfer", (dir.path / "transfer_plunge.csv").string() + ", " +
                                           (dir.path / "transfer_pitch.csv").string());
  BOOST_TEST_REQUIRE(tr.code == 0, tr.err);
  BOOST_TEST(readJson(dir.path / "transfer" / "flutter.json")["qbar_flutter"].get<double>() == q_tab);
  const Result modal = tables("modal", (dir.path / "plunge_pitch" / "gaf_table.csv").string());
  BOOST_TEST_REQUIRE(modal.code == 0, modal.err);
  BOOST_TEST(std::abs(readJson(dir.path / "modal" / "flutter.json")["qbar_flutter"].get<double>() - q_tab) < 1e-9);

  // Refused in one line, exit 1: a table that does not reach the branches' frequencies (mode 2
  // starts at k 2.19 at Qbar 0.1), a file that is no GAF table, a transfer file of no named mode,
  // a frequency given twice, the eigenvalue checks (they need the linearized system).
  const std::string pp_file = (lin / "gaf_plunge_pitch.csv").string();
  const std::vector<std::pair<Result, std::string>> refused{
      {tables("range", pp_file, {"flutter.qbar_first=0.1"}), "flutter.qbar_first"},
      {tables("not_a_table", (lin / "root_locus.csv").string()), "root_locus.csv"},
      {tables("unnamed", (dir.path / "transfer_plunge.csv").string() + "," + (dir.path / "transfer.csv").string()),
       "transfer.csv"},
      {tables("twice", pp_file + "," + pp_file), "also in"},
      {tables("checks", pp_file, {"flutter.eigenvalue_checks=0.5"}), "flutter.eigenvalue_checks"},
      {tables("missing", (dir.path / "none.csv").string()), "none.csv"}};
  for (const auto& [res, word] : refused) {
    checkOneLineError(res);
    BOOST_TEST(res.code == 1, res.err);
    BOOST_TEST(res.err.find(word) != std::string::npos, res.err);
  }
}

// A wing sweep over Q/Q_ref (--q-ratio): one directory per point named by it, the case's
// wing.q_ratio set per point, V* per point in sweep.json, q1 as the signal; --qbar and --q-ratio
// exclude each other, and one of them is needed.
BOOST_AUTO_TEST_CASE(wing_sweep_over_the_dynamic_pressure_ratio) {
  TempDir dir;
  const std::string wing = sourceDir() + "/models/agard445_6.toml";
  const fs::path out = dir.path / "wing_sweep";
  const auto r = run(dir, {"sweep", wing, "--q-ratio", "0.9,1.1", "--jobs", "2", "--set", "mesh.coarsening=4", "--set",
                           "aeroelastic.duration=0.6", "--out", out.string()});
  const auto s = readJson(out / "sweep.json");
  BOOST_TEST(s["signal"].get<std::string>() == "q1");
  BOOST_REQUIRE(s["points"].size() == 2u);
  const double v0 = s["points"][0]["speed_index"].get<double>(), v1 = s["points"][1]["speed_index"].get<double>();
  BOOST_TEST(s["points"][0]["q_ratio"].get<double>() == 0.9);
  BOOST_TEST(std::fabs(v0 - 0.3700 * std::sqrt(0.9)) < 1e-4);
  BOOST_TEST(std::fabs(v1 / v0 - std::sqrt(1.1 / 0.9)) < 1e-7);  // as summary.json prints them
  for (const char* point : {"q_ratio_0.9000", "q_ratio_1.1000"}) {
    const auto p = readJson(out / point / "summary.json");
    BOOST_TEST(p["steps"].get<int>() == 2, point);
  }
  BOOST_TEST(slurp(out / "sweep.csv").rfind("q_ratio,", 0) == 0u);
  (void)r;  // two steps are too few to identify: the sweep reports the points' failure (exit 2)
  const auto both = run(dir, {"sweep", wing, "--qbar", "0.5", "--q-ratio", "1", "--out", (dir.path / "b").string()});
  BOOST_TEST(both.code == 1);
  const auto none = run(dir, {"sweep", wing, "--out", (dir.path / "n").string()});
  checkOneLineError(none);
  BOOST_TEST(none.err.find("--q-ratio") != std::string::npos, none.err);
}

// `aeromol mesh --deform`: the wing mesh deformed by modal amplitudes through the springs, with its
// quality; a wrong count or a non-number is refused in one line.
BOOST_AUTO_TEST_CASE(wing_mesh_deformed_by_the_modes) {
  TempDir dir;
  const std::string wing = sourceDir() + "/models/agard445_6.toml";
  const auto r = run(dir, {"mesh", wing, "--set", "mesh.coarsening=4", "--deform", "0.2,-0.1,0.05,0"});
  BOOST_TEST(r.code == 0, r.err);
  const auto at = r.out.find("smallest ratio of a cell's volume to its undeformed one ");
  BOOST_REQUIRE(at != std::string::npos);
  const double ratio = std::stod(r.out.substr(at + 56));
  BOOST_TEST(ratio > 0.5);  // a 7.5 mm tip deflection of the 0.76 m wing folds nothing
  BOOST_TEST(ratio < 1.0);  // but the mesh did move
  for (const char* bad : {"0.1,0,0", "0.1,x,0,0"}) {
    const auto e = run(dir, {"mesh", wing, "--set", "mesh.coarsening=4", "--deform", bad});
    checkOneLineError(e);
  }
}

// `aeromol flutter` on a wing (issue 15 item 9): the root locus in Q/Q_ref of the four
// finite-element modes by the iterative shifted solves and the greedy reduced model (the 3-D
// defaults), with the speed index V* = 0.37 sqrt(Q/Q_ref) and the documented outputs. (Iterative
// against direct solves, greedy against the full model: tests/analysis/test_linear_flutter.cpp.)
// The small wing's mode-1 damping at Q_ref is the one the moment-matching model gave on
// 2026-12-17 (-0.0013 omega_alpha, docs/linear-flutter.md), an independent basis.
BOOST_AUTO_TEST_CASE(wing_linear_flutter_root_locus) {
  TempDir dir;
  const std::string wing = sourceDir() + "/models/agard445_6.toml";
  const fs::path out = dir.path / "wing_flutter";
  const auto r = run(dir, withSets({"flutter", wing, "--out", out.string()},
                                   {"mesh.coarsening=4", "flutter.q_ratio_first=0.8", "flutter.q_ratio_last=1.2",
                                    "flutter.q_ratio_step=0.2", "flutter.classical=false"}));
  BOOST_TEST(r.code == 0, r.err);
  const auto s = readJson(out / "flutter.json");
  BOOST_TEST(s["parameter"].get<std::string>() == "q_ratio");
  BOOST_TEST(s.contains("q_ratio_flutter"));
  BOOST_TEST(s["statistics"]["linear_solver"].get<std::string>() == "iterative");
  BOOST_TEST(s["statistics"]["krylov"]["solves"].get<long>() > 0);
  BOOST_TEST(s["statistics"]["krylov"]["worst_relative_residual"].get<double>() <= 1e-8);
  BOOST_TEST(s["statistics"]["reduced_basis_kind"].get<std::string>() == "greedy");
  BOOST_TEST(s["statistics"]["greedy"]["converged"].get<bool>());
  BOOST_TEST(std::fabs(s["modes"][0]["sigma_over_omega_alpha"][1].get<double>() - (-0.0013)) < 5e-4);
  BOOST_REQUIRE(s["q_ratio_flutter"].is_number());
  BOOST_TEST(s["q_ratio_flutter"].get<double>() > 1.0);
  BOOST_TEST(s["q_ratio_flutter"].get<double>() < 1.2);
  BOOST_TEST(fs::exists(out / "root_locus.svg"));
  BOOST_TEST(slurp(out / "root_locus.csv").rfind("q_ratio,", 0) == 0u);
  BOOST_REQUIRE(s["modes"].size() == 4u);
  for (std::size_t m = 0; m < 4; ++m) {
    const auto& b = s["modes"][m];
    BOOST_REQUIRE(b["q_ratio"].size() == 3u);
    BOOST_TEST(b["q_ratio"][1].get<double>() == 1.0);
    // Each branch is followed from its wind-off mode (the table's 9.545, 40.35, 50.22, 97.67 Hz;
    // omega_alpha 239.3 rad/s) and keeps the branches' order.
    const double wind_off[] = {0.2506, 1.0594, 1.3186, 2.5644};
    const double w = b["omega_over_omega_alpha"][0].get<double>();
    BOOST_TEST_INFO("mode " << m + 1);
    BOOST_TEST(std::fabs(w / wind_off[m] - 1.0) < 0.8);
    if (m > 0) BOOST_TEST(w > s["modes"][m - 1]["omega_over_omega_alpha"][0].get<double>());
  }
  for (const auto& x : s["crossings"])
    BOOST_TEST(std::fabs(x["speed_index"].get<double>() - 0.3700 * std::sqrt(x["q_ratio"].get<double>())) < 1e-4);
  BOOST_TEST(s["statistics"]["greedy"]["checkpoints_written"].get<long>() == 1);  // the final one
  BOOST_TEST(s["statistics"]["greedy"]["resumed_rounds"].get<long>() == 0);

  // The greedy basis continued from a checkpoint (aeromol flutter --restart): a first run limited
  // to 8 solves ends unconverged (its crossings are refined on a poor model and may fail, exit 2)
  // but writes DIR/flutter_checkpoint.bin; the second continues its rounds with the checkpoint's
  // steady state (no steady solve) and ends at the uninterrupted run's flutter point. Only the
  // crossings' refinement tangents of the first run make the two paths differ, by less than the
  // refinement tolerance of 1e-7 Qbar (measured 1.2e-7 in Q/Q_ref and 2.6e-8 in omega_f/omega_alpha).
  const std::vector<std::string> locus{"mesh.coarsening=4", "flutter.q_ratio_first=0.8", "flutter.q_ratio_last=1.2",
                                       "flutter.q_ratio_step=0.2", "flutter.classical=false"};
  std::vector<std::string> limited = locus;
  limited.push_back("flutter.greedy_max_solves=8");
  const fs::path first = dir.path / "wing_flutter_limited", second = dir.path / "wing_flutter_resumed";
  const auto a = run(dir, withSets({"flutter", wing, "--out", first.string()}, limited));
  BOOST_TEST((a.code == 0 || a.code == 2), a.err);
  BOOST_TEST_REQUIRE(fs::exists(first / "flutter_checkpoint.bin"));
  const auto sa = readJson(first / "flutter.json");
  BOOST_TEST(!sa["statistics"]["greedy"]["converged"].get<bool>());
  const auto b = run(dir, withSets({"flutter", wing, "--out", second.string(), "--restart", first.string()}, locus));
  BOOST_TEST_REQUIRE(b.code == 0, b.err);
  const auto sb = readJson(second / "flutter.json");
  BOOST_TEST(sb.contains("restart"));
  BOOST_TEST(!sb.contains("steady"));  // the steady state came from the checkpoint
  BOOST_TEST(sb["restart"]["rounds"].get<std::size_t>() == sa["statistics"]["greedy"]["rounds"].size());
  BOOST_TEST(sb["statistics"]["greedy"]["resumed_rounds"].get<std::size_t>() == sb["restart"]["rounds"].get<std::size_t>());
  BOOST_TEST(sb["statistics"]["greedy"]["converged"].get<bool>());
  BOOST_REQUIRE(sb["q_ratio_flutter"].is_number());
  BOOST_TEST(std::fabs(sb["q_ratio_flutter"].get<double>() - s["q_ratio_flutter"].get<double>()) < 1e-6);
  BOOST_TEST(std::fabs(sb["omega_flutter_over_omega_alpha"].get<double>() -
                       s["omega_flutter_over_omega_alpha"].get<double>()) < 1e-6);
  // Refused with one line and exit 1, before any work: a checkpoint of another case (the key
  // named), a folder without one, and --restart with --mach.
  std::vector<std::string> other = locus;
  other.push_back("flow.mach=0.85");
  const auto foreign = run(dir, withSets({"flutter", wing, "--out", (dir.path / "x").string(), "--restart",
                                          first.string()}, other));
  checkOneLineError(foreign);
  BOOST_TEST(foreign.code == 1);
  BOOST_TEST(foreign.err.find("flow.mach") != std::string::npos, foreign.err);
  const auto none = run(dir, withSets({"flutter", wing, "--out", (dir.path / "y").string(), "--restart",
                                       (dir.path / "nowhere").string()}, locus));
  checkOneLineError(none);
  BOOST_TEST(none.code == 1);
  BOOST_TEST(none.err.find("flutter_checkpoint.bin") != std::string::npos, none.err);
  const auto sweep = run(dir, withSets({"flutter", wing, "--mach", "0.9,0.95", "--out", (dir.path / "z").string(),
                                        "--restart", first.string()}, locus));
  checkOneLineError(sweep);
  BOOST_TEST(sweep.code == 1);
}
