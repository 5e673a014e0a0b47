#include "app/Sweep.hpp"

#include "analysis/Flutter.hpp"
#include "analysis/ModalIdentification.hpp"
#include "app/ChildRuns.hpp"
#include "io/Output.hpp"
#include "io/SvgPlot.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace aeromol::app {

namespace {
constexpr std::size_t kMaxListLength = 1000;
}  // namespace

std::vector<double> parseNumberList(const std::string& text, const std::string& option, bool positive) {
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used != s.size() || !std::isfinite(v) || (positive && !(v > 0)))
      throw std::invalid_argument(option + " '" + text + "': '" + s + "' is not a " + (positive ? "positive " : "") +
                                  "number");
    return v;
  };
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() != 3) throw std::invalid_argument(option + " '" + text + "': a range is FIRST:LAST:STEP");
    const double a = number(parts[0]), b = number(parts[1]), st = number(parts[2]);
    if (b < a) throw std::invalid_argument(option + " '" + text + "': LAST must not be below FIRST");
    // Counted before anything is allocated: 0.0001:1000:0.0001 would be 10^7 runs.
    if ((b - a) / st + 1 > kMaxListLength)
      throw std::invalid_argument(fmt::format("{} '{}': {:.0f} values, more than the {} a list may have", option, text,
                                              std::floor((b - a) / st + 1), kMaxListLength));
    for (int k = 0; a + k * st <= b + 1e-9 * st; ++k) out.push_back(std::round((a + k * st) * 1e9) / 1e9);
  } else {
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ',');) out.push_back(number(p));
  }
  if (out.empty()) throw std::invalid_argument(option + " '" + text + "': no values");
  if (out.size() > kMaxListLength)
    throw std::invalid_argument(fmt::format("{} '{}': {} values, more than the {} a list may have", option, text,
                                            out.size(), kMaxListLength));
  return out;
}

std::vector<double> parseQbarList(const std::string& text) { return parseNumberList(text, "--qbar"); }

namespace {

// The swept parameter's names: the case key, the column and JSON name, the label.
const char* parameterKey(const SweepRequest& r) { return r.q_ratio ? "wing.q_ratio" : "aeroelastic.qbar"; }
const char* parameterName(const SweepRequest& r) { return r.q_ratio ? "q_ratio" : "qbar"; }
const char* parameterLabel(const SweepRequest& r) { return r.q_ratio ? "Q/Q_ref" : "Qbar"; }
const char* parameterOption(const SweepRequest& r) { return r.q_ratio ? "--q-ratio" : "--qbar"; }

struct PointResult {
  double qbar = 0.0;
  double speed_index = NAN;  // V* of a wing point (its summary's)
  int exit_code = -1;
  std::vector<double> sigma, omega;  // per identified mode, ascending frequency
  double wall_seconds = NAN, fit_residual = NAN;
  std::string failure;
};

std::string pointDir(const SweepRequest& r, double q) {
  return fmt::format("{}/{}_{:.4f}", r.out_dir, parameterName(r), q);
}

ChildRun pointRun(const SweepRequest& r, double q) {
  ChildRun c{pointDir(r, q), r.overrides};
  c.overrides.push_back(fmt::format("{}={:.10g}", parameterKey(r), q));
  return c;
}

PointResult collect(const SweepRequest& r, double q, int exit_code) {
  PointResult p;
  p.qbar = q;
  p.exit_code = exit_code;
  const std::string path = pointDir(r, q) + "/summary.json";
  std::ifstream f(path);
  if (!f) {
    p.failure = "no summary.json (see " + pointDir(r, q) + "/log.txt)";
    return p;
  }
  try {
    const auto s = nlohmann::json::parse(f, nullptr, false);
    if (s.is_discarded() || !s.is_object()) {
      p.failure = path + ": not a valid summary (damaged JSON)";
      return p;
    }
    if (s.contains("failure")) p.failure = s["failure"].get<std::string>();
    if (s.contains("stopped")) p.failure = "stopped by a signal";
    p.wall_seconds = s.value("march_wall_seconds", NAN);
    p.speed_index = s.value("speed_index", NAN);
    // Identified here from history.csv with the sweep's window, so that every point uses the same
    // one and --collect can re-identify without rerunning.
    const auto h = io::readCsvColumns(pointDir(r, q) + "/history.csv", {"tau", r.signal});
    const auto fit = analysis::identifyModesFrom(h[0], h[1], r.fit_start, r.fit_modes);
    for (const auto& m : fit.modes) {
      p.sigma.push_back(m.sigma);
      p.omega.push_back(m.omega);
    }
    p.fit_residual = fit.relative_residual;
  } catch (const std::exception& e) {
    // The run's own failure (e.g. ARK_CONV_FAILURE) says more than the fit of its short history.
    if (p.failure.empty()) p.failure = path + ": " + e.what();
  }
  return p;
}

// Runs the given points, at most `jobs` at a time; false if a signal stopped them.
bool runPoints(const SweepRequest& r, const std::vector<double>& qs, int jobs, std::map<double, PointResult>& results) {
  std::vector<ChildRun> runs;
  for (double q : qs) {
    fmt::print("sweep: {} = {} queued\n", parameterLabel(r), q);
    runs.push_back(pointRun(r, q));
  }
  std::fflush(stdout);
  return !runChildren(r.executable, r.case_path, runs, jobs, [&](std::size_t i, int code) {
    PointResult p = collect(r, qs[i], code);
    fmt::print("sweep: {} = {} done (exit {}){}\n", parameterLabel(r), qs[i], code,
               p.sigma.empty() ? "" : fmt::format(": sigma/w_a = {:+.4f}, w/w_a = {:.4f}", p.sigma[0], p.omega[0]));
    std::fflush(stdout);
    results[qs[i]] = std::move(p);
  }, r.stop);
}

}  // namespace

int runSweep(const SweepRequest& r) {
  const int jobs = r.jobs > 0 ? r.jobs : coreCount();
  // Every point has a directory of its own (named to 4 decimals): equal or too close points are
  // refused before anything runs.
  std::map<std::string, double> dirs;
  for (double q : r.qbar) {
    const auto [it, fresh] = dirs.emplace(pointDir(r, q), q);
    if (!fresh)
      throw std::invalid_argument(fmt::format("{}: {} and {} would share the directory {} (points must differ by "
                                              "at least 1e-4)", parameterOption(r), it->second, q, it->first));
  }
  io::ensureDirectory(r.out_dir);
  bool stopped = false;
  std::map<double, PointResult> results;
  if (r.collect_only) {
    for (double q : r.qbar) {
      std::ifstream sj(pointDir(r, q) + "/summary.json");
      int code = 1;
      if (sj) {
        const auto j = nlohmann::json::parse(sj, nullptr, false);
        code = !j.is_object() ? 1 : j.contains("failure") ? 2 : 0;
      }
      results[q] = collect(r, q, code);
    }
  } else {
    stopped = !runPoints(r, r.qbar, jobs, results);
  }
  auto series = [&](int mode, bool sigma) {
    std::vector<double> q, v;
    for (const auto& [qb, p] : results) {
      q.push_back(qb);
      const auto& src = sigma ? p.sigma : p.omega;
      v.push_back(static_cast<int>(src.size()) > mode ? src[static_cast<std::size_t>(mode)] : NAN);
    }
    return std::pair{q, v};
  };
  if (r.auto_refine && !r.collect_only && !stopped) {
    while (static_cast<int>(results.size()) < r.max_points) {
      const auto [q, s] = series(0, true);
      const auto nxt = analysis::nextSweepPoint(q, s, r.resolution);
      if (!nxt) break;
      const double next_q = std::round(*nxt * 1e6) / 1e6;  // 0.4, not 0.39999999999999997
      if (results.count(next_q)) break;
      if (dirs.count(pointDir(r, next_q))) break;  // closer than the directory names resolve
      dirs.emplace(pointDir(r, next_q), next_q);
      fmt::print("sweep: adding {} = {} to bracket/refine the crossing\n", parameterLabel(r), next_q);
      if (!runPoints(r, {next_q}, 1, results)) {
        stopped = true;
        break;
      }
    }
  }
  const auto [q, s1] = series(0, true);
  const auto flutter = analysis::flutterByQuadraticInterpolation(q, s1);

  io::CsvWriter csv(r.out_dir + "/sweep.csv", {parameterName(r), "sigma1_over_omega_alpha", "omega1_over_omega_alpha",
                                               "sigma2_over_omega_alpha", "omega2_over_omega_alpha", "exit_code"});
  nlohmann::json points = nlohmann::json::array();
  bool all_ok = true;
  for (const auto& [qb, p] : results) {
    auto at = [](const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : NAN; };
    csv.row({qb, at(p.sigma, 0), at(p.omega, 0), at(p.sigma, 1), at(p.omega, 1), double(p.exit_code)});
    nlohmann::json pj{{parameterName(r), qb},
                      {"exit_code", p.exit_code},
                      {"sigma_over_omega_alpha", p.sigma},
                      {"omega_over_omega_alpha", p.omega},
                      {"wall_seconds", p.wall_seconds},
                      {"fit_relative_residual", p.fit_residual},
                      {"directory", pointDir(r, qb)}};
    if (r.q_ratio) pj["speed_index"] = p.speed_index;
    if (!p.failure.empty()) pj["failure"] = p.failure;
    points.push_back(pj);
    all_ok = all_ok && p.exit_code == 0;
  }
  csv.close();
  nlohmann::json out{{"case", r.case_path},
                     {"signal", r.signal},
                     {"fit_start_tau", r.fit_start},
                     {"fit_modes", r.fit_modes},
                     {"points", points}};
  if (stopped) out["stopped"] = "signal";
  const auto [qo1, o1] = series(0, false);
  // The frequency at the crossing, interpolated linearly between the bracketing points.
  double w_flutter = NAN;
  if (flutter)
    for (std::size_t k = 1; k < qo1.size(); ++k)
      if (qo1[k - 1] <= flutter->qbar && flutter->qbar <= qo1[k])
        w_flutter = o1[k - 1] + (o1[k] - o1[k - 1]) * (flutter->qbar - qo1[k - 1]) / (qo1[k] - qo1[k - 1]);
  if (flutter) {
    out["flutter"] = {{parameterName(r), flutter->qbar},
                      {"bracket", {flutter->lo, flutter->hi}},
                      {"points_used", flutter->used},
                      {"method", "quadratic interpolation of the mode-1 damping through zero"}};
    if (r.q_ratio) {
      // V* grows as sqrt(Q) at a fixed Mach number and speed of sound (the density scales).
      double v_ref = NAN;
      for (const auto& [qb, p] : results)
        if (std::isfinite(p.speed_index)) v_ref = p.speed_index / std::sqrt(qb);
      out["flutter"]["speed_index"] = std::isfinite(v_ref) ? nlohmann::json(v_ref * std::sqrt(flutter->qbar)) : nullptr;
      out["flutter"]["omega_over_omega_alpha"] = std::isfinite(w_flutter) ? nlohmann::json(w_flutter) : nullptr;
    }
  } else {
    out["flutter"] = nullptr;
  }
  io::writeJson(r.out_dir + "/sweep.json", out);
  const auto [qs2, s2] = series(1, true);
  const auto [qo2, o2] = series(1, false);
  // Each mode's damping on its own scale (so that its own sign change shows), the flutter crossing
  // marked, the case and the method in the titles.
  const std::string name = std::filesystem::path(r.case_path).stem().string() + " (transients, " + r.signal + " fit)";
  const std::string axis = parameterLabel(r);
  io::SvgPanel d1{name + ": mode 1 damping", axis, "sigma / omega_alpha", {{"mode 1", q, s1, "#1f77b4"}}, true, {}};
  io::SvgPanel f1{"Frequency, mode 1", axis, "omega / omega_alpha", {{"mode 1", qo1, o1, "#1f77b4"}}, false, {}};
  if (flutter) {
    const std::string label = std::isfinite(w_flutter)
                                  ? fmt::format("flutter {} {:.4f}, w/w_a {:.4f}", axis, flutter->qbar, w_flutter)
                                  : fmt::format("flutter {} {:.4f}", axis, flutter->qbar);
    d1.markers.push_back({flutter->qbar, 0.0, label});
    if (std::isfinite(w_flutter)) f1.markers.push_back({flutter->qbar, w_flutter, label});
  }
  io::writeSvgPlot(
      r.out_dir + "/sweep.svg",
      {d1, {"mode 2 damping", axis, "sigma / omega_alpha", {{"mode 2", qs2, s2, "#d62728"}}, true, {}}, f1,
       {"Frequency, mode 2", axis, "omega / omega_alpha", {{"mode 2", qo2, o2, "#d62728"}}, false, {}}});
  if (flutter)
    fmt::print("sweep: flutter at {} = {:.4f} (crossing between {} and {}); results in {}\n", axis, flutter->qbar,
               flutter->lo, flutter->hi, r.out_dir);
  else
    fmt::print("sweep: no stable-to-unstable crossing of the mode-1 damping in the points computed; results in {}\n",
               r.out_dir);
  if (stopped) {
    fmt::print(stderr, "sweep: stopped by a signal; the points that finished are in {}/sweep.csv\n", r.out_dir);
    return 130;
  }
  return all_ok ? 0 : 2;
}

}  // namespace aeromol::app
