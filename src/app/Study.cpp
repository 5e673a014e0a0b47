#include "app/Study.hpp"

#include "analysis/AeroelasticAnalysis.hpp"
#include "analysis/CaseKeys.hpp"
#include "analysis/ModalIdentification.hpp"
#include "analysis/StudyNumerics.hpp"
#include "app/ChildRuns.hpp"
#include "io/Output.hpp"
#include "io/SvgPlot.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace aeromol::app {

namespace {

// The study methods in one table: name, the case overrides that select it, its design order in
// dt (0: not stated, e.g. BDF of variable order).
struct StudyMethod {
  const char* name;
  std::vector<std::string> overrides;
  int design_order;
};

const std::vector<StudyMethod>& studyMethods() {
  static const std::vector<StudyMethod> methods{
      {"staggered", {"coupling.scheme=staggered", "coupling.mesh_trajectory=linear"}, 1},
      {"stm", {"coupling.scheme=stm", "coupling.mesh_trajectory=linear"}, 2},
      {"stm-hermite", {"coupling.scheme=stm", "coupling.mesh_trajectory=hermite"}, 2},
      {"subiterated-aitken", {"coupling.scheme=subiterated", "coupling.acceleration=aitken"}, 2},
      {"subiterated-iqn-ils", {"coupling.scheme=subiterated", "coupling.acceleration=iqn-ils"}, 2},
      {"monolithic-imex", {"coupling.scheme=monolithic-imex"}, 3},
      {"monolithic-implicit",
       {"coupling.scheme=monolithic-implicit", "time.integrator=arkode-dirk", "time.table=ARKODE_ESDIRK324L2SA_4_2_3"},
       3},
      {"monolithic-sdirk2",
       {"coupling.scheme=monolithic-implicit", "time.integrator=arkode-dirk", "time.table=ARKODE_SDIRK_2_1_2"},
       2},
      {"monolithic-trbdf2",
       {"coupling.scheme=monolithic-implicit", "time.integrator=arkode-dirk", "time.table=ARKODE_TRBDF2_3_3_2"},
       2},
      {"monolithic-bdf", {"coupling.scheme=monolithic-implicit", "time.integrator=cvode-bdf"}, 0},
      {"monolithic-erk", {"coupling.scheme=monolithic-implicit", "time.integrator=arkode-erk", "time.table="}, 3}};
  return methods;
}

const StudyMethod& studyMethod(const std::string& m) {
  for (const auto& method : studyMethods())
    if (m == method.name) return method;
  std::string known;
  for (const auto& k : knownMethods()) known += (known.empty() ? "" : ", ") + k;
  throw std::invalid_argument("unknown method '" + m + "' (known: " + known + ")");
}

}  // namespace

std::vector<std::string> knownMethods() {
  std::vector<std::string> v;
  for (const auto& m : studyMethods()) v.emplace_back(m.name);
  return v;
}

std::vector<std::string> methodOverrides(const std::string& m) { return studyMethod(m).overrides; }

int designOrder(const std::string& m) { return studyMethod(m).design_order; }

namespace {

struct RunResult {
  std::string method, dir;
  double dt = 0.0;
  int exit_code = -1;
  std::string failure;
  double wall = NAN;
  nlohmann::json statistics;
  std::vector<double> t;
  std::vector<std::vector<double>> q;  // per mode
  std::vector<double> sigma, omega;    // identified, ascending omega
  std::string fit_failure;             // the run is fine but its history could not be identified
  // Errors against the reference
  double err_q = NAN;
  std::vector<double> err_qi, err_sigma, err_omega;
};

void load(RunResult& r, const StudyRequest& req) {
  std::ifstream f(r.dir + "/summary.json");
  if (!f) {
    r.failure = "no summary.json (see " + r.dir + "/log.txt)";
    return;
  }
  std::vector<std::vector<double>> h;  // t, tau, the signal, q1 ... qm
  try {
    const auto s = nlohmann::json::parse(f);
    if (s.contains("failure")) r.failure = s["failure"].get<std::string>();
    r.wall = s.value("march_wall_seconds", NAN);
    if (s.contains("statistics")) r.statistics = s["statistics"];
    const std::size_t modes = s.contains("wind_off_modes") ? s["wind_off_modes"].size() : 0;
    std::vector<std::string> columns{"t", "tau", req.signal};
    for (std::size_t i = 1; i <= modes; ++i) columns.push_back(fmt::format("q{}", i));
    h = io::readCsvColumns(r.dir + "/history.csv", columns);
    r.t = h[0];
    r.q.assign(h.begin() + 3, h.end());
  } catch (const std::exception& e) {
    if (r.failure.empty()) r.failure = r.dir + ": " + e.what();
    return;
  }
  try {
    const auto fit = analysis::identifyModesFrom(h[1], h[2], req.fit_start, req.fit_modes);
    for (const auto& m : fit.modes) {
      r.sigma.push_back(m.sigma);
      r.omega.push_back(m.omega);
    }
  } catch (const std::exception& e) {
    r.fit_failure = e.what();
  }
}

void compare(RunResult& r, const RunResult& ref) {
  if (r.t.empty() || ref.t.empty()) return;
  std::size_t matched = 0;
  r.err_qi = analysis::relativeHistoryErrors(r.t, r.q, ref.t, ref.q, matched);
  r.err_q = matched >= 2 ? *std::max_element(r.err_qi.begin(), r.err_qi.end()) : NAN;
  for (std::size_t j = 0; j < std::min(r.sigma.size(), ref.sigma.size()); ++j) {
    r.err_sigma.push_back(std::fabs(r.sigma[j] - ref.sigma[j]));
    r.err_omega.push_back(std::fabs(r.omega[j] - ref.omega[j]) / ref.omega[j]);
  }
}

double at(const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : NAN; }
double order(double e_coarse, double e_fine, double h_coarse, double h_fine) {
  return analysis::observedOrder(e_coarse, e_fine, h_coarse, h_fine);
}
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json nums(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(num(x));
  return a;
}

// The first case key (section.name) whose value in a finished run's summary differs from what the
// run would be given now, or "" if none does. A run kept by --reuse must be the run the study asks
// for: the reference's directory has no step in its name, and a case file may have been edited. A
// key the summary lacks (one added to aeromol after that run) counts as differing only if the case
// or the study sets it; left at its default it is what the older run did.
std::string firstDifferingKey(const io::Case& wanted_case, const nlohmann::json& had) {
  if (!had.is_object()) return "case";
  const nlohmann::json wanted = wanted_case.toJson();  // kept alive: items() only refers to it
  for (const auto& [section, keys] : wanted.items())
    for (const auto& [name, value] : keys.items()) {
      const std::string key = section + "." + name;
      const auto s = had.find(section);
      if (s == had.end() || !s->is_object() || !s->contains(name)) {
        if (wanted_case.isSet(key)) return key;
        continue;
      }
      if ((*s)[name] != value) return key;
    }
  return "";
}

}  // namespace

int runStudy(const StudyRequest& req) {
  const std::vector<double> dts = req.dt.empty() ? std::vector<double>{req.case_dt} : req.dt;
  for (double d : dts)
    if (!(d > 0)) throw std::invalid_argument("--dt: steps must be positive");
  for (const auto& m : req.methods) methodOverrides(m);  // unknown names fail before anything runs
  const double dt_ref = req.reference_dt > 0 ? req.reference_dt : *std::min_element(dts.begin(), dts.end()) / 4.0;
  for (double d : dts) {
    const double ratio = d / dt_ref;
    if (std::fabs(ratio - std::round(ratio)) > 1e-9 * ratio)
      throw std::invalid_argument(fmt::format("--reference-dt {} must divide every step (not {})", dt_ref, d));
  }
  io::ensureDirectory(req.out_dir);

  std::vector<RunResult> runs;
  std::vector<ChildRun> children;
  auto add = [&](const std::string& method, double dt, std::vector<std::string> extra, const std::string& dir) {
    RunResult r;
    r.method = method;
    r.dt = dt;
    r.dir = dir;
    runs.push_back(r);
    ChildRun c{dir, req.overrides};
    c.overrides.insert(c.overrides.end(), extra.begin(), extra.end());
    c.overrides.push_back(fmt::format("aeroelastic.dt={:.12g}", dt));
    children.push_back(c);
  };
  add("reference", dt_ref,
      {"coupling.scheme=monolithic-implicit", "time.integrator=arkode-dirk", "time.table=ARKODE_ESDIRK324L2SA_4_2_3",
       fmt::format("time.rtol={:.3g}", req.reference_rtol), fmt::format("time.atol={:.3g}", req.reference_rtol)},
      req.out_dir + "/reference");
  for (const auto& m : req.methods)
    for (double d : dts) add(m, d, methodOverrides(m), fmt::format("{}/{}_dt{:.6g}", req.out_dir, m, d));

  std::vector<ChildRun> todo;
  std::vector<std::size_t> todo_index;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    bool done = false;
    if (req.reuse) {
      std::ifstream f(runs[k].dir + "/summary.json");
      if (f) {
        const auto j = nlohmann::json::parse(f, nullptr, false);
        done = j.is_object() && !j.contains("failure") && !j.contains("stopped");
        if (done) {
          const io::Case wanted = analysis::readCase(req.case_path, children[k].overrides);
          std::string key = firstDifferingKey(wanted, j.value("case", nlohmann::json()));
          // An empty time.table resolves per scheme, and that choice has changed between versions.
          if (key.empty() &&
              j.value("flow_table", std::string()) != analysis::sectionOptionsFromCase(wanted).march.integrator.table)
            key = "flow_table (the flow integrator's table)";
          if (!key.empty()) {
            done = false;
            fmt::print("{}: {}: run again: its {} differs from this study's\n", req.kind, runs[k].dir, key);
          }
        }
      }
      if (done) runs[k].exit_code = 0;
    }
    if (!done) {
      todo.push_back(children[k]);
      todo_index.push_back(k);
    }
  }
  fmt::print("{}: {} runs ({} to do), reference dt = {}\n", req.kind, runs.size(), todo.size(), dt_ref);
  std::fflush(stdout);
  const bool stopped = runChildren(
      req.executable, req.case_path, todo, req.jobs > 0 ? req.jobs : coreCount(),
      [&](std::size_t i, int code) {
        auto& r = runs[todo_index[i]];
        r.exit_code = code;
        fmt::print("{}: {} dt = {} done (exit {})\n", req.kind, r.method, r.dt, code);
        std::fflush(stdout);
      },
      req.stop);
  if (stopped) {
    // The finished runs stay in their directories; rerun the study with --reuse to go on.
    fmt::print(stderr, "{}: stopped by a signal; finished runs are kept in {} (rerun with --reuse)\n", req.kind,
               req.out_dir);
    return 130;
  }
  for (auto& r : runs) load(r, req);
  const RunResult& ref = runs.front();
  if (!ref.failure.empty() || ref.exit_code != 0)
    throw std::runtime_error(
        fmt::format("{}: the reference run failed (exit {}): {}", req.kind, ref.exit_code, ref.failure));
  for (std::size_t k = 1; k < runs.size(); ++k) compare(runs[k], ref);

  // Per method: observed orders between successive steps, Richardson estimates from the two finest.
  nlohmann::json methods = nlohmann::json::object(), schemes = nlohmann::json::object();
  std::map<std::pair<std::string, double>, double> order_q, order_s1;
  for (const auto& m : req.methods) {
    std::vector<const RunResult*> mr;
    for (const auto& r : runs)
      if (r.method == m) mr.push_back(&r);
    std::sort(mr.begin(), mr.end(), [](auto* a, auto* b) { return a->dt > b->dt; });
    nlohmann::json mj{{"design_order", designOrder(m)}, {"overrides", methodOverrides(m)}};
    std::vector<double> oq, os1, ds;
    for (std::size_t k = 0; k < mr.size(); ++k) ds.push_back(mr[k]->dt);
    for (std::size_t k = 1; k < mr.size(); ++k) {
      oq.push_back(order(mr[k - 1]->err_q, mr[k]->err_q, mr[k - 1]->dt, mr[k]->dt));
      os1.push_back(order(at(mr[k - 1]->err_sigma, 0), at(mr[k]->err_sigma, 0), mr[k - 1]->dt, mr[k]->dt));
      order_q[{m, mr[k]->dt}] = oq.back();
      order_s1[{m, mr[k]->dt}] = os1.back();
    }
    mj["dt"] = ds;
    mj["observed_order_q"] = nums(oq);
    mj["observed_order_sigma1"] = nums(os1);
    if (mr.size() >= 2) {
      const auto* c = mr[mr.size() - 2];
      const auto* f = mr.back();
      const double p = designOrder(m) > 0 ? designOrder(m) : (oq.empty() ? NAN : oq.back());
      nlohmann::json rich{{"order_used", num(p)}};
      std::vector<double> rs, ro;
      for (std::size_t j = 0; j < std::min(c->sigma.size(), f->sigma.size()); ++j) {
        rs.push_back(analysis::richardson(c->sigma[j], f->sigma[j], c->dt, f->dt, p));
        ro.push_back(analysis::richardson(c->omega[j], f->omega[j], c->dt, f->dt, p));
      }
      rich["sigma_over_omega_alpha"] = nums(rs);
      rich["omega_over_omega_alpha"] = nums(ro);
      rich["estimated_error_sigma"] = nlohmann::json::array();
      for (std::size_t j = 0; j < rs.size(); ++j)
        rich["estimated_error_sigma"].push_back(num(std::fabs(f->sigma[j] - rs[j])));
      mj["richardson"] = rich;
    }
    methods[m] = mj;
    if (!mr.empty()) {
      // The scheme's entry: its run at the first requested step.
      const RunResult* r0 = mr.front();
      for (const auto* r : mr)
        if (r->dt == dts.front()) r0 = r;
      schemes[m] = {{"dt", r0->dt},
                    {"sigma_over_omega_alpha", nums(r0->sigma)},
                    {"omega_over_omega_alpha", nums(r0->omega)},
                    {"error_vs_reference",
                     {{"q", num(r0->err_q)},
                      {"q_per_mode", nums(r0->err_qi)},
                      {"sigma_over_omega_alpha", nums(r0->err_sigma)},
                      {"omega_relative", nums(r0->err_omega)}}},
                    {"wall_seconds", num(r0->wall)},
                    {"exit_code", r0->exit_code}};
      if (!r0->failure.empty()) schemes[m]["failure"] = r0->failure;
    }
  }

  // Columns: error_q<i> per structural mode (as many as the reference history has), then sigma<j>,
  // omega<j> and their errors per identified mode of the signal (aeroelastic.identify_modes).
  const std::size_t nq = ref.q.size(), nf = static_cast<std::size_t>(std::max(req.fit_modes, 1));
  std::vector<std::string> header{
      "method", "dt", "exit_code", "wall_seconds", "newton_iterations", "linear_iterations", "flow_steps", "error_q"};
  for (std::size_t i = 1; i <= nq; ++i) header.push_back(fmt::format("error_q{}", i));
  for (std::size_t j = 1; j <= nf; ++j) {
    header.push_back(fmt::format("sigma{}", j));
    header.push_back(fmt::format("omega{}", j));
  }
  for (std::size_t j = 1; j <= nf; ++j) {
    header.push_back(fmt::format("error_sigma{}", j));
    header.push_back(fmt::format("error_omega{}", j));
  }
  header.insert(header.end(), {"order_q", "order_sigma1"});
  io::CsvWriter csv(req.out_dir + "/" + req.kind + ".csv", header);
  nlohmann::json rj = nlohmann::json::array();
  for (const auto& r : runs) {
    auto stat = [&](const char* k) { return r.statistics.contains(k) ? r.statistics[k].get<double>() : NAN; };
    const auto oq = order_q.count({r.method, r.dt}) ? order_q[{r.method, r.dt}] : NAN;
    const auto os = order_s1.count({r.method, r.dt}) ? order_s1[{r.method, r.dt}] : NAN;
    std::vector<std::string> row{r.method,
                                 fmt::format("{:.6g}", r.dt),
                                 std::to_string(r.exit_code),
                                 fmt::format("{:.4g}", r.wall),
                                 fmt::format("{:.0f}", stat("nonlinear_iterations")),
                                 fmt::format("{:.0f}", stat("linear_iterations")),
                                 fmt::format("{:.0f}", stat("flow_steps")),
                                 fmt::format("{:.6e}", r.err_q)};
    for (std::size_t i = 0; i < nq; ++i) row.push_back(fmt::format("{:.6e}", at(r.err_qi, i)));
    for (std::size_t j = 0; j < nf; ++j) {
      row.push_back(fmt::format("{:.8f}", at(r.sigma, j)));
      row.push_back(fmt::format("{:.8f}", at(r.omega, j)));
    }
    for (std::size_t j = 0; j < nf; ++j) {
      row.push_back(fmt::format("{:.6e}", at(r.err_sigma, j)));
      row.push_back(fmt::format("{:.6e}", at(r.err_omega, j)));
    }
    row.push_back(fmt::format("{:.3f}", oq));
    row.push_back(fmt::format("{:.3f}", os));
    csv.row(row);
    nlohmann::json j{{"method", r.method},
                     {"dt", r.dt},
                     {"directory", r.dir},
                     {"exit_code", r.exit_code},
                     {"wall_seconds", num(r.wall)},
                     {"statistics", r.statistics},
                     {"sigma_over_omega_alpha", nums(r.sigma)},
                     {"omega_over_omega_alpha", nums(r.omega)},
                     {"error_q", num(r.err_q)},
                     {"error_q_per_mode", nums(r.err_qi)},
                     {"error_sigma", nums(r.err_sigma)},
                     {"error_omega_relative", nums(r.err_omega)}};
    if (!r.failure.empty()) j["failure"] = r.failure;
    if (!r.fit_failure.empty()) j["identification_failure"] = r.fit_failure;
    rj.push_back(j);
  }
  csv.close();
  nlohmann::json out{{"kind", req.kind},
                     {"case", req.case_path},
                     {"overrides", req.overrides},
                     {"signal", req.signal},
                     {"fit_start_tau", req.fit_start},
                     {"reference",
                      {{"dt", dt_ref},
                       {"rtol", req.reference_rtol},
                       {"method", "monolithic-implicit"},
                       {"sigma_over_omega_alpha", nums(ref.sigma)},
                       {"omega_over_omega_alpha", nums(ref.omega)},
                       {"wall_seconds", num(ref.wall)}}},
                     {"methods", methods},
                     {"schemes", schemes},
                     {"runs", rj}};
  io::writeJson(req.out_dir + "/summary.json", out);

  // Plots (log10 axes).
  const std::vector<std::string> colors{"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                        "#8c564b", "#e377c2", "#7f7f7f", "#17becf"};
  io::SvgPanel pq{"Displacement error vs step", "log10 dt", "log10 max |q - q_ref| / max |q_ref|", {}, false, {}};
  io::SvgPanel ps{"Damping error vs step", "log10 dt", "log10 |sigma1 - sigma1_ref| / omega_alpha", {}, false, {}};
  io::SvgPanel pw{"Displacement error vs cost", "log10 wall seconds", "log10 displacement error", {}, false, {}};
  for (std::size_t k = 0; k < req.methods.size(); ++k) {
    io::SvgSeries a{req.methods[k], {}, {}, colors[k % colors.size()]}, b = a, c = a;
    std::vector<const RunResult*> mr;
    for (const auto& r : runs)
      if (r.method == req.methods[k]) mr.push_back(&r);
    std::sort(mr.begin(), mr.end(), [](auto* x, auto* y) { return x->dt > y->dt; });
    for (const auto* r : mr) {
      if (r->err_q > 0) {
        a.x.push_back(std::log10(r->dt));
        a.y.push_back(std::log10(r->err_q));
        if (r->wall > 0) {
          c.x.push_back(std::log10(r->wall));
          c.y.push_back(std::log10(r->err_q));
        }
      }
      if (at(r->err_sigma, 0) > 0) {
        b.x.push_back(std::log10(r->dt));
        b.y.push_back(std::log10(r->err_sigma[0]));
      }
    }
    pq.series.push_back(a);
    ps.series.push_back(b);
    pw.series.push_back(c);
  }
  io::writeSvgPlot(req.out_dir + "/" + req.kind + ".svg", {pq, ps, pw});

  bool ok = true;
  fmt::print("{:<22} {:>8} {:>10} {:>11} {:>7} {:>10} {:>9} {:>10}\n", "method", "dt", "wall [s]", "error q", "order",
             "sigma1", "omega1", "err sigma1");
  fmt::print("{:<22} {:>8.4g} {:>10.1f} {:>11} {:>7} {:>+10.5f} {:>9.5f}\n", "reference", dt_ref, ref.wall, "-", "-",
             at(ref.sigma, 0), at(ref.omega, 0));
  for (const auto& r : runs) {
    if (r.method == "reference") continue;
    ok = ok && r.exit_code == 0;
    const auto oq = order_q.count({r.method, r.dt}) ? order_q[{r.method, r.dt}] : NAN;
    fmt::print("{:<22} {:>8.4g} {:>10.1f} {:>11.3e} {:>7.2f} {:>+10.5f} {:>9.5f} {:>10.2e}{}\n", r.method, r.dt, r.wall,
               r.err_q, oq, at(r.sigma, 0), at(r.omega, 0), at(r.err_sigma, 0),
               !r.failure.empty()       ? "  FAILED: " + r.failure
               : !r.fit_failure.empty() ? "  (no fit: " + r.fit_failure + ")"
                                        : "");
  }
  fmt::print("{}: results in {}\n", req.kind, req.out_dir);
  return ok ? 0 : 2;
}

}  // namespace aeromol::app
