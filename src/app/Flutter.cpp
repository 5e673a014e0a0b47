#include "app/Flutter.hpp"

#include "analysis/CaseKeys.hpp"
#include "analysis/Discretization.hpp"
#include "analysis/FlutterAnalysis.hpp"
#include "io/Output.hpp"
#include "io/SvgPlot.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace aeromol::app {

namespace {

analysis::FlutterOutcome runOne(const io::Case& c, const std::string& dir, const FlutterRequest& r) {
  analysis::RunControl control;
  control.stop = r.stop;
  control.restart_dir = r.restart_dir;
  return analysis::withDiscretization(
      c, [&](const auto& disc) { return analysis::runFlutterAnalysis(c, disc, dir, r.verbose, control); });
}

}  // namespace

int runFlutter(const FlutterRequest& r) {
  const auto t0 = std::chrono::steady_clock::now();
  if (r.mach.empty()) {
    const io::Case c = analysis::readCase(r.case_path, r.overrides);
    const auto out = runOne(c, r.out_dir, r);
    fmt::print("{}\n", out.run.message);
    return out.run.exit_code;
  }
  nlohmann::json points = nlohmann::json::array();
  int exit_code = 0;
  std::vector<double> m_ok, q_ok, v_ok, w_ok;
  std::string parameter_name = "qbar";
  auto writeBoundary = [&] {
    nlohmann::json s{{"analysis", "flutter-boundary"},
                     {"points", points},
                     {"wall_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
    io::writeJson(r.out_dir + "/flutter.json", s);
    io::CsvWriter w(r.out_dir + "/boundary.csv",
                    {"mach", parameter_name + "_flutter", "speed_index_flutter", "omega_flutter_over_omega_alpha"});
    for (std::size_t k = 0; k < m_ok.size(); ++k) w.row({m_ok[k], q_ok[k], v_ok[k], w_ok[k]});
    w.close();
    const std::string name = std::filesystem::path(r.case_path).stem().string();
    io::SvgPanel pv{name + ": flutter boundary (linear)", "Mach", "speed index U/(b w_a sqrt(mu))",
                    {{"linear flutter", m_ok, v_ok, "#1f77b4"}}, false, {}};
    io::SvgPanel pw{name + ": flutter frequency", "Mach", "omega_f / omega_alpha",
                    {{"linear flutter", m_ok, w_ok, "#ff7f0e"}}, false, {}};
    io::writeSvgPlot(r.out_dir + "/boundary.svg", {pv, pw});
  };
  for (std::size_t k = 0; k < r.mach.size(); ++k) {
    std::vector<std::string> ov = r.overrides;
    ov.push_back(fmt::format("flow.mach={}", r.mach[k]));
    const io::Case c = analysis::readCase(r.case_path, ov);
    const std::string dir = fmt::format("{}/mach_{:.4f}", r.out_dir, r.mach[k]);
    const auto out = runOne(c, dir, r);
    fmt::print("[{}/{}] {}\n", k + 1, r.mach.size(), out.run.message);
    // Qbar for a section, Q/Q_ref for a wing (flutter.json's "parameter").
    const std::string parameter = out.summary.value("parameter", std::string("qbar"));
    parameter_name = parameter;
    nlohmann::json p{{"mach", r.mach[k]},
                     {"parameter", parameter},
                     {parameter + "_flutter", out.summary.value(parameter + "_flutter", nlohmann::json())},
                     {"speed_index_flutter", out.summary.value("speed_index_flutter", nlohmann::json())},
                     {"omega_flutter_over_omega_alpha",
                      out.summary.value("omega_flutter_over_omega_alpha", nlohmann::json())},
                     {"directory", dir}};
    if (out.summary.contains("failure")) p["failure"] = out.summary["failure"];
    points.push_back(p);
    if (p[parameter + "_flutter"].is_number()) {
      m_ok.push_back(r.mach[k]);
      q_ok.push_back(p[parameter + "_flutter"].get<double>());
      v_ok.push_back(p["speed_index_flutter"].is_number() ? p["speed_index_flutter"].get<double>() : NAN);
      w_ok.push_back(p["omega_flutter_over_omega_alpha"].get<double>());
    }
    writeBoundary();  // after every point: a stop or a failure keeps what is done
    if (out.run.exit_code != 0) {
      exit_code = out.run.exit_code;
      if (exit_code == 130) break;
    }
  }
  fmt::print("flutter boundary: {} of {} Mach numbers with a flutter point; results in {}\n", m_ok.size(),
             r.mach.size(), r.out_dir);
  return exit_code;
}

}  // namespace aeromol::app
