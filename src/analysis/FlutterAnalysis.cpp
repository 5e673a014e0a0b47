#include "analysis/FlutterAnalysis.hpp"

#include "analysis/AeroelasticAnalysis.hpp"
#include "analysis/CaseBinding.hpp"
#include "analysis/ClassicalFlutter.hpp"
#include "analysis/LinearFlutter.hpp"
#include "analysis/SectionAeroelastic.hpp"
#include "analysis/SteadySolver.hpp"
#include "analysis/WingAeroelastic.hpp"
#include "coupling/AeroelasticScheme.hpp"
#include "flow/Jacobian.hpp"
#include "io/Checkpoint.hpp"
#include "io/Output.hpp"
#include "io/SvgPlot.hpp"
#include "time/Threads.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>

namespace aeromol::analysis {

namespace {

// Largest relative residual of the reduced model along the GAF table's frequencies before the
// table is reported as not trustworthy away from the root locus (the moments model: <= 2e-7).
constexpr double kGafTableResidualLimit = 1e-3;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The greedy basis' checkpoint in the output folder (aeromol flutter --restart DIR reads DIR/...).
constexpr const char* kFlutterCheckpoint = "flutter_checkpoint.bin";

// Keys a continued flutter run may change: how it runs (threads, the solve limit, checkpointing),
// what it writes, and what it computes after the root locus. The steady state comes from the
// checkpoint, so the [steady] keys no longer matter, and the [time] keys set the transients'
// integrator and stage preconditioner, which the exact Jacobian does not use. Every key that
// shapes the linearized system, the root-locus points or the greedy rounds binds the checkpoint.
const ContinuationRule& flutterContinuation() {
  static const ContinuationRule rule{
      [](const std::string& key) {
        for (const char* k : {"analysis.threads", "aeroelastic.duration", "aeroelastic.checkpoint_every",
                              "aeroelastic.fit_start", "aeroelastic.identify_modes", "flutter.greedy_max_solves",
                              "flutter.greedy_stall_enrichments",
                              "flutter.checkpoint_interval", "flutter.sensitivities", "flutter.sensitivity_check",
                              "flutter.arnoldi_check", "flutter.eigenvalue_checks", "flutter.classical",
                              "flutter.gaf_reduced_frequencies",
                              "flutter.gaf_pitch_axis", "flutter.gaf_points"})
          if (key == k) return true;
        return key.rfind("output.", 0) == 0 || key.rfind("steady.", 0) == 0 || key.rfind("time.", 0) == 0;
      },
      "only analysis.threads, flutter.greedy_max_solves, greedy_stall_enrichments, checkpoint_interval, sensitivities, sensitivity_check, "
      "arnoldi_check, eigenvalue_checks, classical, the gaf_ keys, the transient-only aeroelastic keys and the [output], [steady] "
      "and [time] keys may change"};
  return rule;
}

// The steady state and the greedy basis with its progress: what `aeromol flutter --restart`
// continues from.
void writeFlutterCheckpoint(const std::string& path, const io::Case& c, const mesh::StructuredBlock& block,
                            const std::vector<double>& steady_state, const ReducedAeroTransfer& rom,
                            const GreedyProgress& p) {
  io::CheckpointWriter w;
  writeCaseBinding(w, c, block, flutterContinuation());
  w.reals("steady_state", steady_state);
  const Eigen::MatrixXcd& V = rom.basis();
  w.integer("flow_unknowns", V.rows());
  w.integer("basis_columns", V.cols());
  // std::complex<double> is two doubles (real, imaginary) in memory: the basis as 2 nf r reals.
  w.reals("basis", reinterpret_cast<const double*>(V.data()), static_cast<std::size_t>(2 * V.size()));
  std::vector<double> shifts;
  for (const Complex& z : rom.shifts()) {
    shifts.push_back(z.real());
    shifts.push_back(z.imag());
  }
  w.reals("shifts", shifts);
  w.integer("solves", rom.solves());
  // (Per residual times load scale, LinearFlutter.cpp's loadScale; checkpoints before it wrote
  // "gain", per plain residual, which a resumed run does not take: it measures the gain again.)
  w.reals("load_scaled_gain", p.gain);
  w.reals("last_change", p.last_change);
  std::vector<std::int64_t> basis;
  std::vector<double> residual, change;
  for (const auto& g : p.rounds) {
    basis.push_back(static_cast<std::int64_t>(g.basis));
    residual.push_back(g.worst_residual);
    change.push_back(g.worst_change);
  }
  std::vector<std::int64_t> counts;
  std::vector<double> enrichment_residuals;
  for (const auto& b : p.enrichment_residuals) {
    counts.push_back(static_cast<std::int64_t>(b.size()));
    enrichment_residuals.insert(enrichment_residuals.end(), b.begin(), b.end());
  }
  w.integers("enrichment_counts", counts);
  w.reals("enrichment_residuals", enrichment_residuals);
  w.integers("round_basis", basis);
  w.reals("round_worst_residual", residual);
  w.reals("round_worst_change", change);
  w.write(path);
}

// The greedy basis and its progress as written by writeFlutterCheckpoint (the case and the mesh
// already checked), for `modes` branches.
std::shared_ptr<GreedyResume> readGreedyResume(const io::CheckpointReader& r, std::size_t modes) {
  auto g = std::make_shared<GreedyResume>();
  const auto rows = r.integer("flow_unknowns"), cols = r.integer("basis_columns");
  if (rows <= 0 || cols <= 0)
    throw std::runtime_error(fmt::format("{}: checkpoint basis of {} x {} is empty or corrupt", r.path(), rows, cols));
  g->basis.resize(rows, cols);
  r.reals("basis", reinterpret_cast<double*>(g->basis.data()), static_cast<std::size_t>(2 * rows * cols));
  const auto shifts = r.reals("shifts");
  if (shifts.size() % 2 != 0) throw std::runtime_error(r.path() + ": checkpoint shifts are corrupt (odd count)");
  for (std::size_t k = 0; k < shifts.size(); k += 2) g->shifts.emplace_back(shifts[k], shifts[k + 1]);
  g->solves = r.integer("solves");
  g->progress.started = true;
  g->progress.gain = r.has("load_scaled_gain") ? r.reals("load_scaled_gain", modes) : std::vector<double>(modes, NAN);
  g->progress.last_change = r.reals("last_change", modes);
  const auto basis = r.integers("round_basis");
  const auto residual = r.reals("round_worst_residual", basis.size());
  const auto change = r.reals("round_worst_change", basis.size());
  for (std::size_t k = 0; k < basis.size(); ++k)
    g->progress.rounds.push_back({static_cast<std::size_t>(basis[k]), residual[k], change[k]});
  // The stall guard's history (absent from checkpoints written before it: it starts afresh then).
  if (r.has("enrichment_counts")) {
    const auto counts = r.integers("enrichment_counts", modes);
    std::size_t total = 0;
    for (const auto n : counts) {
      if (n < 0) throw std::runtime_error(r.path() + ": checkpoint enrichment counts are corrupt (negative)");
      total += static_cast<std::size_t>(n);
    }
    const auto all = r.reals("enrichment_residuals", total);
    std::size_t at = 0;
    for (const auto n : counts) {
      g->progress.enrichment_residuals.emplace_back(all.begin() + static_cast<std::ptrdiff_t>(at),
                                                    all.begin() + static_cast<std::ptrdiff_t>(at + static_cast<std::size_t>(n)));
      at += static_cast<std::size_t>(n);
    }
  }
  return g;
}

// The root-locus points of `prefix`_first .. _last in steps of _step (prefix "flutter.qbar" or
// "flutter.q_ratio"; an ascending range is already required when the case is read, CaseKeys).
std::vector<double> locusPoints(const io::Case& c, const std::string& prefix) {
  const double first = c.real(prefix + "_first"), last = c.real(prefix + "_last"), step = c.real(prefix + "_step");
  const long n = std::lround(std::floor((last - first) / step + 1e-9));
  if (n > 10000)
    throw std::invalid_argument(fmt::format("{}: {}_first..{}_last in steps of {}_step gives {} points: expected at "
                                            "most 10000", c.source(), prefix, prefix, prefix, n + 1));
  std::vector<double> q;
  // Rounded to 1e-9 as the command-line lists are, so that 0.1 + 13 x 0.1 prints as 1.4.
  for (long k = 0; k <= n; ++k) q.push_back(std::round((first + static_cast<double>(k) * step) * 1e9) / 1e9);
  if (last - q.back() > 1e-9 * step) q.push_back(last);
  return q;
}

// What the linear analysis needs of the structure: the typical section (parameter Qbar) or a wing's
// finite-element modes (parameter Q/Q_ref, the dynamic pressure over the case's reference one).
// Everything else in runFlutterAnalysis is the same for both.
struct LocusAxis {
  std::string parameter;    // JSON and CSV name of the root-locus parameter: "qbar" or "q_ratio"
  std::string label;        // its name on plots
  std::string speed_label;  // the speed index' definition, on plots
  std::function<double(double)> speed_index;  // at a parameter value (NaN: unknown)
};

template <int Dim> struct FlutterStructure {
  LocusAxis axis;
  std::vector<double> points;
  std::vector<double> damping_ratio;
  StructuralFamily family;
  std::function<coupling::AeroelasticProblem<Dim>(const std::vector<double>& steady_state)> problem;
  std::vector<StructuralParameter> parameters;  // flutter.sensitivities (the section's)
  std::optional<Eigen::MatrixXd> plunge_pitch;  // the section's plunge/pitch basis of the Fig. 4 GAFs
  coupling::MonolithicOptions monolithic;
};

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Eigenvalues of the full coupled Jacobian (shift-invert Arnoldi) in flutter.json, per omega_alpha.
nlohmann::json ritzJson(const std::vector<LinearizedAeroelasticSystem::RitzValue>& ritz, double omega_alpha) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& v : ritz)
    a.push_back({{"sigma_over_omega_alpha", v.lambda.real() / omega_alpha},
                 {"omega_over_omega_alpha", v.lambda.imag() / omega_alpha},
                 {"relative_residual", v.residual},
                 {"modal_fraction", v.modal_fraction}});
  return a;
}

// The greedy rounds (of the greedy basis or of the moments basis' refinement) in flutter.json.
nlohmann::json roundsJson(const std::vector<GreedyRound>& rounds) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& g : rounds)
    a.push_back({{"basis", g.basis},
                 {"worst_residual", finiteOrNull(g.worst_residual)},
                 {"worst_change", finiteOrNull(g.worst_change)}});
  return a;
}

nlohmann::json stallsJson(const std::vector<GreedyStall>& stalls) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& st : stalls)
    a.push_back({{"mode", st.branch + 1}, {"qbar", finiteOrNull(st.qbar)}, {"residuals", st.residuals}});
  return a;
}

nlohmann::json crossingJson(const FlutterCrossing& x, const LocusAxis& axis) {
  return {{"mode", x.branch + 1},
          {axis.parameter, x.qbar},
          {"speed_index", finiteOrNull(axis.speed_index(x.qbar))},
          {"omega_over_omega_alpha", x.omega},
          {"onset", x.onset},
          {"followed", x.followed},
          {"newton_iterations", x.iterations},
          {"last_refinement_change",
           {{axis.parameter, x.refinement_qbar_change}, {"omega_over_omega_alpha", x.refinement_omega_change}}},
          {"modal_content", x.modal_content}};
}

void writeLocus(const std::string& out_dir, const LinearFlutterResult& r, const std::string& title, const LocusAxis& axis) {
  std::vector<std::string> cols{axis.parameter};
  const std::size_t m = r.branches.size();
  for (std::size_t b = 1; b <= m; ++b) {
    cols.push_back(fmt::format("sigma{}_over_omega_alpha", b));
    cols.push_back(fmt::format("omega{}_over_omega_alpha", b));
  }
  io::CsvWriter w(out_dir + "/root_locus.csv", cols);
  const std::size_t n = m ? r.branches[0].size() : 0;
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> row{r.branches[0][k].qbar};
    for (std::size_t b = 0; b < m; ++b) {
      const bool have = k < r.branches[b].size();
      row.push_back(have ? r.branches[b][k].sigma : NAN);
      row.push_back(have ? r.branches[b][k].omega : NAN);
    }
    w.row(row);
  }
  w.close();
  // One damping panel per branch (each on its own scale, so that its sign change is visible), and
  // the frequencies; every crossing marked with its Qbar and frequency.
  const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"};
  std::vector<io::SvgPanel> panels;
  io::SvgPanel freq{title + ": frequencies", axis.label, "omega / omega_alpha", {}, false, {}};
  for (std::size_t b = 0; b < m; ++b) {
    io::SvgSeries s{fmt::format("mode {}", b + 1), {}, {}, colors[b % 6]};
    io::SvgSeries f = s;
    for (const auto& p : r.branches[b]) {
      s.x.push_back(p.qbar);
      s.y.push_back(p.sigma);
      f.x.push_back(p.qbar);
      f.y.push_back(p.omega);
    }
    io::SvgPanel d{fmt::format("{}: mode {} damping", title, b + 1), axis.label, "sigma / omega_alpha", {s}, true, {}};
    for (const auto& x : r.crossings)
      if (x.branch == b) {
        const std::string label = fmt::format("{} {} {:.4f}, w/w_a {:.4f}", x.onset ? "flutter" : "stable again",
                                              axis.label, x.qbar, x.omega);
        d.markers.push_back({x.qbar, 0.0, label});
        freq.markers.push_back({x.qbar, x.omega, label});
      }
    panels.push_back(d);
    freq.series.push_back(f);
  }
  panels.push_back(freq);
  io::writeSvgPlot(out_dir + "/root_locus.svg", panels);
}

// The lowest and highest wind-off frequency (flow units) over the root locus: the structural
// frequencies ∝ 1/sqrt(Qbar) at a fixed Mach number, so the ends of the locus bound them.
std::pair<double, double> windOffFrequencyRange(const StructuralFamily& family, const std::vector<double>& qbar) {
  double lo = INFINITY, hi = 0.0;
  for (double q : {qbar.front(), qbar.back()}) {
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(family(q).A).eigenvalues();
    for (Eigen::Index i = 0; i < ev.size(); ++i)
      if (ev(i).imag() > 0) {
        lo = std::min(lo, ev(i).imag());
        hi = std::max(hi, ev(i).imag());
      }
  }
  return {lo, hi};
}

// One tabulated method's root locus and flutter point in flutter.json ("classical"); with the
// eigenvalue method's result, the difference of the flutter points.
nlohmann::json tabulatedMethodJson(const LinearFlutterResult& rc, const LocusAxis& axis,
                                   const LinearFlutterResult* eigenvalues) {
  const std::string& P = axis.parameter;
  nlohmann::json jm{{P + "_flutter", nullptr}, {"speed_index_flutter", nullptr}, {"omega_flutter_over_omega_alpha", nullptr}};
  if (rc.flutter) {
    jm[P + "_flutter"] = rc.flutter->qbar;
    jm["speed_index_flutter"] = finiteOrNull(axis.speed_index(rc.flutter->qbar));
    jm["omega_flutter_over_omega_alpha"] = rc.flutter->omega;
    if (eigenvalues && eigenvalues->flutter)
      jm["difference_from_eigenvalues"] = {{P, rc.flutter->qbar - eigenvalues->flutter->qbar},
                                           {"omega_over_omega_alpha", rc.flutter->omega - eigenvalues->flutter->omega}};
  }
  if (!rc.failure.empty()) jm["failure"] = rc.failure;
  jm["modes"] = nlohmann::json::array();
  for (const auto& br : rc.branches) {
    nlohmann::json b{{P, nlohmann::json::array()}, {"g", nlohmann::json::array()},
                     {"sigma_over_omega_alpha", nlohmann::json::array()}, {"omega_over_omega_alpha", nlohmann::json::array()}};
    for (const auto& p : br) {
      b[P].push_back(p.qbar);
      b["g"].push_back(2.0 * p.sigma / p.omega);
      b["sigma_over_omega_alpha"].push_back(p.sigma);
      b["omega_over_omega_alpha"].push_back(p.omega);
    }
    jm["modes"].push_back(b);
  }
  return jm;
}

// V-g and V-f (against the speed index, g = 2 sigma / omega) of every method on the same axes.
void writeVg(const std::string& out_dir, const std::vector<std::pair<std::string, const LinearFlutterResult*>>& methods,
             const std::string& title, const LocusAxis& axis) {
  const std::size_t m = methods.front().second->branches.size();
  std::vector<std::string> cols{axis.parameter, "speed_index"};
  for (const auto& [name, r] : methods)
    for (std::size_t b = 1; b <= m; ++b) {
      cols.push_back(fmt::format("g{}_{}", b, name));
      cols.push_back(fmt::format("omega{}_over_omega_alpha_{}", b, name));
    }
  io::CsvWriter w(out_dir + "/vg.csv", cols);
  const auto& ref = methods.front().second->branches[0];
  for (std::size_t k = 0; k < ref.size(); ++k) {
    std::vector<double> row{ref[k].qbar, axis.speed_index(ref[k].qbar)};
    for (const auto& [name, r] : methods)
      for (std::size_t b = 0; b < m; ++b) {
        const bool have = b < r->branches.size() && k < r->branches[b].size();
        row.push_back(have ? 2.0 * r->branches[b][k].sigma / r->branches[b][k].omega : NAN);
        row.push_back(have ? r->branches[b][k].omega : NAN);
      }
    w.row(row);
  }
  w.close();
  const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"};
  std::vector<io::SvgPanel> panels;
  io::SvgPanel vf{title + ": V-f", axis.speed_label, "omega / omega_alpha", {}, false, {}};
  for (std::size_t b = 0; b < m; ++b) {
    io::SvgPanel vg{fmt::format("{}: mode {} V-g", title, b + 1), axis.speed_label,
                    "g = 2 sigma / omega", {}, true, {}};
    for (std::size_t j = 0; j < methods.size(); ++j) {
      const auto& [name, r] = methods[j];
      if (b >= r->branches.size()) continue;
      io::SvgSeries g{fmt::format("{}{}", name, m > 1 ? fmt::format(", mode {}", b + 1) : ""), {}, {}, colors[j % 4]};
      io::SvgSeries f = g;
      for (const auto& p : r->branches[b]) {
        g.x.push_back(axis.speed_index(p.qbar));
        g.y.push_back(2.0 * p.sigma / p.omega);
        f.x.push_back(axis.speed_index(p.qbar));
        f.y.push_back(p.omega);
      }
      vg.series.push_back(g);
      vf.series.push_back(f);
      if (j == 0)
        for (const auto& x : r->crossings)
          if (x.branch == b && x.onset) {
            const double v = axis.speed_index(x.qbar);
            const std::string label = fmt::format("flutter V {:.4f} ({} {:.4f}), w/w_a {:.4f}", v, axis.label,
                                                  x.qbar, x.omega);
            vg.markers.push_back({v, 0.0, label});
            vf.markers.push_back({v, x.omega, label});
          }
    }
    panels.push_back(vg);
  }
  panels.push_back(vf);
  io::writeSvgPlot(out_dir + "/vg.svg", panels);
}

// The coupled Jacobian's terms outside its pattern, restricted to the flow block (they have no
// structural rows or columns).
template <class Term> LowRankFlow flowLowRank(const std::vector<Term>& terms, std::size_t nf) {
  LowRankFlow lr;
  const auto n = static_cast<Eigen::Index>(nf), r = static_cast<Eigen::Index>(terms.size());
  lr.P = Eigen::MatrixXd::Zero(n, r);
  lr.Q = Eigen::MatrixXd::Zero(n, r);
  for (Eigen::Index k = 0; k < r; ++k) {
    const Term& t = terms[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < t.column.size(); ++i) {
      if (i >= nf && t.column[i] != 0.0) throw std::logic_error("linear flutter: a low-rank term in a structural row");
      if (i < nf) lr.P(static_cast<Eigen::Index>(i), k) = t.column[i];
    }
    for (const auto& [i, v] : t.row) {
      if (i >= nf) throw std::logic_error("linear flutter: a low-rank term in a structural column");
      lr.Q(static_cast<Eigen::Index>(i), k) += v;
    }
  }
  return lr;
}

// The section's coupled modes as columns [h/b; alpha] (plunge positive down at the elastic axis).
Eigen::MatrixXd modeMatrix(const structure::TypicalSection& s) {
  const auto modes = structure::freeVibration(s);
  Eigen::MatrixXd psi(2, static_cast<Eigen::Index>(modes.size()));
  for (std::size_t j = 0; j < modes.size(); ++j) {
    psi(0, static_cast<Eigen::Index>(j)) = modes[j].h_over_b;
    psi(1, static_cast<Eigen::Index>(j)) = modes[j].alpha;
  }
  return psi;
}

}  // namespace

StructuralRows structuralRows(const SectionStructure& s) {
  StructuralRows r;
  r.A = s.state_space.A;
  r.L = s.state_space.B * s.load_scale;
  r.omega_alpha_flow = s.omega_alpha_flow;
  return r;
}

std::vector<StructuralParameter> sectionParameters(const structure::TypicalSection& section,
                                                   const std::vector<double>& damping_ratio, double mach) {
  const Eigen::MatrixXd psi0_inverse = modeMatrix(section).inverse();
  using Setter = std::function<void(structure::TypicalSection&, double)>;
  const std::vector<std::tuple<std::string, double, Setter>> list{
      {"x_alpha", section.x_alpha, [](structure::TypicalSection& s, double v) { s.x_alpha = v; }},
      {"r_alpha", section.r_alpha, [](structure::TypicalSection& s, double v) { s.r_alpha = v; }},
      {"a", section.a, [](structure::TypicalSection& s, double v) { s.a = v; }},
      {"omega_h_over_omega_alpha", section.omega_h / section.omega_alpha,
       [](structure::TypicalSection& s, double v) { s.omega_h = v * s.omega_alpha; }},
      {"mu", section.mu, [](structure::TypicalSection& s, double v) { s.mu = v; }}};
  std::vector<StructuralParameter> out;
  for (const auto& [name, value, set] : list) {
    StructuralParameter p;
    p.name = name;
    p.value = value;
    // The mass matrix is singular at r_alpha = |x_alpha| (0.065 apart for Case A): the modes' Taylor
    // series converge only within that distance, so the step is a small fraction of it.
    p.step = 1e-3 * std::min(std::max(1.0, std::abs(value)), section.r_alpha - std::abs(section.x_alpha));
    auto changed = [section, set = set](double v) {
      structure::TypicalSection s = section;
      set(s, v);
      return s;
    };
    p.rows = [changed, damping_ratio, mach](double qbar, double v) {
      return structuralRows(sectionStructure(changed(v), damping_ratio, qbar, mach));
    };
    p.modes = [changed, psi0_inverse, a0 = section.a](double v) {
      const structure::TypicalSection s = changed(v);
      Eigen::Matrix2d T;
      T << 1.0, a0 - s.a, 0.0, 1.0;
      return Eigen::MatrixXd(psi0_inverse * T * modeMatrix(s));
    };
    out.push_back(std::move(p));
  }
  return out;
}

Eigen::MatrixXd sectionPlungePitchBasis(const structure::TypicalSection& section, double pitch_axis) {
  // In (h/b positive down, alpha nose up about x_ea = (1 + a)/2): plunge 1 chord up is h/b = -2;
  // pitch 1 rad about x_p moves a point down by alpha (x - x_p) = h/2 + alpha (x - x_ea), so
  // h/b = 2 (x_ea - x_p).
  const double x_ea = 0.5 * (1.0 + section.a);
  Eigen::Matrix2d basis;
  basis << -2.0, 2.0 * (x_ea - pitch_axis), 0.0, 1.0;
  return modeMatrix(section).inverse() * basis;
}

namespace {

template <int Dim> FlutterStructure<Dim> flutterStructure(const io::Case& c, const FlowDiscretization<Dim>& disc) {
  const MeshSetup& m = disc.mesh;
  const double mach = disc.free_stream.mach;
  const SectionAeroelasticOptions o = sectionOptionsFromCase(c);
  FlutterStructure<Dim> f;
  f.monolithic = o.monolithic;
  if (isWingLayout(m.layout)) {
    // At a fixed Mach number and speed of sound the time unit c_r/a_inf is fixed, so A does not
    // move with the density; only load_scale ∝ rho = q_ratio rho_ref does (analysis/WingAeroelastic.hpp).
    WingAeroelasticOptions wo = wingOptionsFromCase(c, o);
    wo.initial_velocity.assign(wo.wing.modes, 0.0);
    const double area = forceReferenceArea(m);
    const WingStructure wing = wo.wing;
    f.axis.parameter = "q_ratio";
    f.axis.label = "Q/Q_ref";
    f.axis.speed_label = "speed index V* = U / (b_r omega_alpha sqrt(mu))";
    f.axis.speed_index = [wing, mach, area](double q) {
      WingStructure w = wing;
      w.q_ratio = q;
      const WingScales sc = wingScales(w, mach, area);
      return sc.mass_ratio > 0.0 ? sc.speed_index : NAN;
    };
    f.points = locusPoints(c, "flutter.q_ratio");
    f.damping_ratio = wing.damping_ratio;
    f.family = [wing, mach, area](double q) {
      WingStructure w = wing;
      w.q_ratio = q;
      const WingScales sc = wingScales(w, mach, area);
      const structure::StateSpace ss = wingStateSpace(w, sc);
      StructuralRows r;
      r.A = ss.A;
      r.L = ss.B * sc.load_scale;
      r.omega_alpha_flow = sc.omega_alpha_flow;
      return r;
    };
    f.problem = [&disc, wo](const std::vector<double>& steady) {
      return wingProblem<Dim>(disc.residual, disc.first_order, disc.mesh, steady, wo);
    };
    return f;
  }
  f.axis.parameter = "qbar";
  f.axis.label = "Qbar";
  f.axis.speed_label = "speed index V = U / (b omega_alpha sqrt(mu))";
  f.axis.speed_index = [](double q) { return std::sqrt(q); };
  f.points = locusPoints(c, "flutter.qbar");
  f.damping_ratio = o.damping_ratio;
  f.family = [section = o.section, damping = o.damping_ratio, mach](double q) {
    return structuralRows(sectionStructure(section, damping, q, mach));
  };
  SectionAeroelasticOptions po = o;
  po.excitation_amplitude.clear();
  f.problem = [&disc, po](const std::vector<double>& steady) {
    return sectionProblem<Dim>(disc.residual, disc.first_order, disc.mesh.block, disc.mesh.layout, steady, po);
  };
  if (c.flag("flutter.sensitivities")) f.parameters = sectionParameters(o.section, o.damping_ratio, mach);
  if (!c.reals("flutter.gaf_reduced_frequencies").empty() || !c.text("flutter.gaf_tables").empty())
    f.plunge_pitch = sectionPlungePitchBasis(o.section, c.real("flutter.gaf_pitch_axis"));
  return f;
}

}  // namespace

// flutter.krylov_preconditioner: the full stencil's exact Jacobian, or the first-order one. In 3-D
// the full (13-point) stencil's ILU(2) keeps 92 blocks per row against 21 for the first-order
// 7-point one, and costs more per solve despite half the iterations (docs/performance.md).
template <int Dim> bool preconditionerOnFullStencil(const io::Case& c) {
  const std::string key = c.text("flutter.krylov_preconditioner");
  return key == "ilu0-muscl" || (key == "auto" && Dim == 2);
}

template <int Dim>
ShiftedSolveOptions iterativeShiftedSolve(const flow::EulerResidual<Dim>& first_order,
                                          const flow::EulerResidual<Dim>& residual, const mesh::BlockMetrics& geometry,
                                          const std::vector<double>& U, bool muscl, double pseudo_cfl) {
  constexpr int Nv = Dim + 2;
  ShiftedSolveOptions so;
  if (pseudo_cfl > 0.0) {
    // 1/dtau = lambda_c / (V_c CFL): the local pseudo-time step in W = V U unknowns.
    std::vector<double> radius;
    residual.spectralRadius(geometry, U.data(), radius);
    so.preconditioner_shift.resize(geometry.cellCount());
    for (std::size_t c = 0; c < so.preconditioner_shift.size(); ++c)
      so.preconditioner_shift[c] = radius[c] / (geometry.volume[c] * pseudo_cfl);
  }
  so.iterative = true;
  so.cells = geometry.cellCount();
  so.block = Nv;
  so.cell_order = geometry.wallNormalFirstOrder();
  if (muscl) {
    so.preconditioner_blocks = flow::JacobianAssembler<Dim>(residual).blockRows();
    return so;
  }
  time::Context ctx;
  const flow::JacobianAssembler<Dim> assembler(first_order);
  const auto J1 = assembler.createMatrix(ctx);
  assembler.assemble(geometry, U.data(), nullptr, *J1);
  so.preconditioner_blocks = assembler.blockRows();
  const auto* rp = J1->rowPointers();
  const auto* ci = J1->columnIndices();
  const double* v = J1->values();
  const auto rows = static_cast<std::size_t>(J1->rows());
  so.preconditioner_values.resize(static_cast<std::size_t>(rp[rows]));
  for (std::size_t r = 0; r < rows; ++r)
    for (auto k = rp[r]; k < rp[r + 1]; ++k) {
      const auto cell = static_cast<std::size_t>(ci[k]) / Nv;
      so.preconditioner_values[static_cast<std::size_t>(k)] = -v[k] / geometry.volume[cell];
    }
  return so;
}

template <int Dim>
FlutterOutcome runFlutterAnalysis(const io::Case& c, const FlowDiscretization<Dim>& disc, const std::string& out_dir,
                                  bool verbose, const RunControl& control) {
  const auto t_start = Clock::now();
  io::ensureDirectory(out_dir);
  const MeshSetup& m = disc.mesh;
  const double mach = disc.free_stream.mach;
  const FlutterStructure<Dim> fs = flutterStructure<Dim>(c, disc);
  const LocusAxis& axis = fs.axis;
  const std::vector<double>& qbar = fs.points;
  const bool wing = axis.parameter != "qbar";
  // Checked before the steady solve: the branches start from oscillatory wind-off modes.
  for (std::size_t i = 0; i < fs.damping_ratio.size(); ++i)
    if (fs.damping_ratio[i] >= 1.0)
      throw std::invalid_argument(fmt::format("{}: {} = [{}]: mode {} is overdamped; the linear flutter analysis "
                                              "follows oscillatory branches (ratio < 1)", c.source(),
                                              wing ? "wing.damping_ratios" : "structure.damping_ratios",
                                              fmt::join(fs.damping_ratio, ", "), i + 1));
  // flutter.eigenvalue_checks: refused before any work unless each is one of the locus' points.
  std::vector<std::size_t> check_points;
  for (double v : c.reals("flutter.eigenvalue_checks")) {
    const auto it = std::find_if(qbar.begin(), qbar.end(),
                                 [&](double q) { return std::abs(q - v) <= 1e-9 * std::max(1.0, std::abs(q)); });
    if (it == qbar.end())
      throw std::invalid_argument(fmt::format("{}: flutter.eigenvalue_checks: {} is not one of the root-locus points "
                                              "({} to {} in steps of the case's {} step)", c.source(), v,
                                              qbar.front(), qbar.back(), axis.label));
    check_points.push_back(static_cast<std::size_t>(it - qbar.begin()));
  }
  const std::string P = axis.parameter, L = axis.label;
  nlohmann::json s{{"analysis", "flutter"},
                   {"method", fmt::format("linearized monolithic Jacobian: Schur complement onto the modal unknowns, "
                                          "Newton per branch and {0}, Newton on Re lambda({0}) = 0 per crossing", L)},
                   {"mach", mach},
                   {"parameter", P},
                   {P + "_flutter", nullptr},
                   {"speed_index_flutter", nullptr},
                   {"omega_flutter_over_omega_alpha", nullptr}};
  auto finish = [&](int code, const std::string& line) {
    s["wall_seconds"] = since(t_start);
    s["peak_memory_bytes"] = io::peakResidentBytes();
    s["mesh"] = m.toJson();
    s["case"] = c.toJson();
    io::writeJson(out_dir + "/flutter.json", s);
    return FlutterOutcome{{code, line}, s};
  };
  // flutter.gaf_tables: the flutter engineer's methods on GAFs computed elsewhere (harmonic or pulse
  // runs, another code), with no flow solve: only the structural rows come from the case.
  if (!c.text("flutter.gaf_tables").empty()) {
    if (!check_points.empty())
      throw std::invalid_argument(fmt::format("{}: flutter.eigenvalue_checks needs the linearized system, and "
                                              "flutter.gaf_tables replaces it by tables", c.source()));
    if (!control.restart_dir.empty())
      throw std::invalid_argument(fmt::format("{}: --restart continues a greedy reduced basis; with "
                                              "flutter.gaf_tables there is none", c.source()));
    const std::vector<std::string> files = c.resolvePathList("flutter.gaf_tables");
    const GafTableSource src = readGafTables(files, mach, fs.plunge_pitch ? &*fs.plunge_pitch : nullptr);
    const GafTable& table = src.table;
    const auto modes = static_cast<std::size_t>(fs.family(qbar.front()).A.rows() / 2);
    if (table.modeCount() != modes)
      throw std::invalid_argument(fmt::format("{}: flutter.gaf_tables: {} holds {} modes, the case has {}",
                                              c.source(), fmt::join(files, ", "), table.modeCount(), modes));
    // The branches start at the wind-off frequencies, highest at the first point (omega c/a_inf ∝
    // 1/sqrt(Qbar) for the section) and lowest at the last: refused before any work if the table does not
    // reach them.
    const auto [w_lo, w_hi] = windOffFrequencyRange(fs.family, qbar);
    if (w_hi > table.omega.back() || w_lo < table.omega.front())
      throw std::invalid_argument(fmt::format(
          "{}: flutter.gaf_tables: the table covers k {:.5g} to {:.5g} (omega {:.5g} to {:.5g} c/a_inf at M {}), the "
          "wind-off frequencies from {} {} to {} span k {:.5g} to {:.5g}: extend the table or narrow the root locus "
          "({}_first, {}_last)", c.source(), src.k.front(), src.k.back(), table.omega.front(), table.omega.back(),
          mach, L, qbar.front(), qbar.back(), w_lo / (2.0 * mach), w_hi / (2.0 * mach),
          wing ? "flutter.q_ratio" : "flutter.qbar", wing ? "flutter.q_ratio" : "flutter.qbar"));
    if (verbose)
      fmt::print("GAF tables: {} ({} frequencies, k {:.4g} to {:.4g}); p-k and g over {} {} points ...\n",
                 fmt::join(files, ", "), table.omega.size(), src.k.front(), src.k.back(), qbar.size(), L);
    writeGafTable(out_dir + "/gaf_table.csv", table, mach);
    LinearFlutterOptions co;
    co.qbar = qbar;
    co.reduced_model = false;
    co.eigen.max_iterations = 200;  // linear convergence: the methods' forces are not analytic in lambda
    co.stop_requested = [&] { return control.stop && control.stop->load() != 0; };
    std::vector<LinearFlutterResult> results;
    nlohmann::json jc{{"gaf_table", {{"files", files}, {"format", src.format}, {"points", table.omega.size()},
                                      {"k_min", src.k.front()}, {"k_max", src.k.back()},
                                      {"pitch_axis", src.format == "plunge-pitch" ? nlohmann::json(c.real("flutter.gaf_pitch_axis"))
                                                                                  : nlohmann::json()}}}};
    for (const TabulatedMethod method : {TabulatedMethod::PK, TabulatedMethod::G}) {
      TabulatedAeroTransfer tm(table, method);
      results.push_back(linearFlutter(tm, modes, fs.family, co, [&](const std::string& line) {
        if (verbose) {
          fmt::print("  {}: {}\n", methodName(method), line);
          std::fflush(stdout);
        }
      }));
      jc[methodName(method)] = tabulatedMethodJson(results.back(), axis, nullptr);
      if (results.back().stopped) break;
    }
    const LinearFlutterResult& pk = results.front();
    s["method"] = fmt::format("p-k (Hassig) on tabulated GAFs (flutter.gaf_tables), g (Chen) beside it; no flow solve; "
                              "Newton per branch and {0}, Newton on Re lambda({0}) = 0 per crossing", L);
    s["classical"] = jc;
    nlohmann::json jm = tabulatedMethodJson(pk, axis, nullptr);
    s["modes"] = jm["modes"];
    s["crossings"] = nlohmann::json::array();
    for (const auto& x : pk.crossings) s["crossings"].push_back(crossingJson(x, axis));
    if (pk.flutter) {
      s[P + "_flutter"] = pk.flutter->qbar;
      s["speed_index_flutter"] = finiteOrNull(axis.speed_index(pk.flutter->qbar));
      s["omega_flutter_over_omega_alpha"] = pk.flutter->omega;
      s["flutter_mode"] = pk.flutter->branch + 1;
    }
    const std::string title = std::filesystem::path(c.source()).stem().string() + fmt::format(" M {}, GAF tables", mach);
    writeLocus(out_dir, pk, title, axis);
    if (results.size() == 2) writeVg(out_dir, {{"p-k", &results[0]}, {"g", &results[1]}}, title, axis);
    if (std::any_of(results.begin(), results.end(), [](const LinearFlutterResult& x) { return x.stopped; })) {
      s["stopped"] = "signal";
      return finish(130, fmt::format("{}: M {}: stopped by a signal (the root locus so far is in {})", c.source(), mach,
                                     out_dir));
    }
    for (std::size_t i = 0; i < results.size(); ++i)
      if (!results[i].failure.empty()) {
        s["failure"] = fmt::format("{} method: {}", i == 0 ? "p-k" : "g", results[i].failure);
        return finish(2, fmt::format("{}: M {}: {} method on the GAF tables: {} (the root locus so far is in {})",
                                     c.source(), mach, i == 0 ? "p-k" : "g", results[i].failure, out_dir));
      }
    std::string line = fmt::format("{}: M {}: p-k on the GAF tables: ", c.source(), mach);
    if (pk.flutter)
      line += fmt::format("flutter at {} = {:.5f} (speed index {:.5f}), omega/omega_alpha = {:.5f}, mode {}; g method "
                          "{}", L, pk.flutter->qbar, axis.speed_index(pk.flutter->qbar), pk.flutter->omega,
                          pk.flutter->branch + 1,
                          results[1].flutter ? fmt::format("{:.5f}", results[1].flutter->qbar) : std::string("none"));
    else
      line += fmt::format("no flutter onset for {} {:.6g} to {:.6g}", L, qbar.front(), qbar.back());
    line += fmt::format(" ({:.1f} s); results in {}", since(t_start), out_dir);
    return finish(0, line);
  }
  const std::string solver_key = c.text("flutter.linear_solver");
  const bool iterative_solves = solver_key == "iterative" || (solver_key == "auto" && Dim == 3);
  const std::string basis_key = c.text("flutter.reduced_basis");
  const bool greedy_basis =
      c.flag("flutter.reduced_model") && (basis_key == "greedy" || (basis_key == "auto" && iterative_solves));
  // --restart: an earlier run's checkpoint of this case, refused before any work if it is of another
  // case or mesh. Its steady state replaces the steady solve, its basis the wind-off start.
  std::vector<double> steady_state;
  std::shared_ptr<GreedyResume> resume;
  const std::string checkpoint_path = out_dir + "/" + kFlutterCheckpoint;
  if (!control.restart_dir.empty()) {
    if (!greedy_basis)
      throw std::invalid_argument(fmt::format("{}: --restart continues a greedy reduced basis, and this case builds "
                                              "none (flutter.reduced_basis = \"{}\", flutter.reduced_model = {}, "
                                              "flutter.linear_solver = \"{}\")", c.source(), basis_key,
                                              c.flag("flutter.reduced_model"), solver_key));
    const io::CheckpointReader restart(control.restart_dir + "/" + kFlutterCheckpoint);
    requireSameRun(restart, c, m.block, flutterContinuation());
    steady_state = restart.reals("steady_state", m.metrics.cellCount() * static_cast<std::size_t>(Dim + 2));
    resume = readGreedyResume(restart, static_cast<std::size_t>(fs.family(qbar.front()).A.rows() / 2));
    s["restart"] = {{"checkpoint", restart.path()},
                    {"basis", resume->basis.cols()},
                    {"rounds", resume->progress.rounds.size()},
                    {"solves", resume->solves}};
    if (verbose)
      fmt::print("restart: {}: steady state and greedy basis {} ({} rounds, {} solves)\n", restart.path(),
                 resume->basis.cols(), resume->progress.rounds.size(), resume->solves);
  } else {
    if (verbose) fmt::print("mesh: {} ({} cells); steady state at M {} ...\n", m.origin, m.metrics.cellCount(), mach);
    SteadyOptions steady_options = steadyOptionsFromCase(c);
    steady_options.stop = control.stop;
    auto steady = solveSteady<Dim>(disc.residual, disc.first_order, m.metrics, disc.residual.freeStreamState(),
                                   steady_options);
    s["steady"] = {{"iterations", steady.history.empty() ? 0 : steady.history.back().iteration},
                   {"residual_drop_orders", steady.drop_orders},
                   {"wall_seconds", steady.wall_seconds},
                   {"restarts", steady.restarts}};
    if (!steady.converged) {
      writeFlowState(out_dir + "/state.bin", steady.state, m.metrics.cellCount(), Dim + 2);
      s["failure"] = "steady state: " + steady.failure;
      if (steady.stopped) s["stopped"] = "signal";
      return finish(steady.stopped ? 130 : 2, fmt::format("{}: M {}: steady state: {} (its last state is in "
                                                          "{}/state.bin)", c.source(), mach, steady.failure, out_dir));
    }
    for (const auto& r : steady.restarts) fmt::print(stderr, "aeromol: steady start: {}\n", r);
    if (verbose) fmt::print("steady: {:.2f} orders in {:.2f} s\n", steady.drop_orders, steady.wall_seconds);
    steady_state = std::move(steady.state);
  }

  // The exact Jacobian of the fully implicit monolithic system at the steady state (q = q' = 0).
  const auto t_jac = Clock::now();
  auto problem = fs.problem(steady_state);
  coupling::MonolithicOptions mo = fs.monolithic;
  mo.split = coupling::MonolithicSplit::FullyImplicit;
  mo.force_reference_area = problem.force_reference_area;
  coupling::MonolithicAeroelasticSystem<Dim> system(*problem.residual, *problem.first_order, problem.springs,
                                                    problem.node_shapes, problem.face_shapes, problem.structure,
                                                    problem.load_scale, mo);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * problem.modeCount()));
  const std::vector<double> y0 = system.initialState(steady_state, x0);
  // The pattern lives in the system's assembler, released below: no reference to it is kept.
  const std::size_t unknowns = system.jacobianPattern()->rows();
  const std::size_t jacobian_nonzeros = system.jacobianPattern()->nonzeros();
  std::vector<double> values(jacobian_nonzeros);
  system.jacobianMatrix(0.0, y0.data(), values.data());
  // The rows the Jacobian was assembled with (the case's own Qbar or Q/Q_ref), to separate A from L G.
  StructuralRows assembled;
  assembled.A = problem.structure.A;
  assembled.L = problem.structure.B * problem.load_scale;
  ShiftedSolveOptions so;
  if (iterative_solves) {
    so = iterativeShiftedSolve<Dim>(disc.first_order, disc.residual, m.metrics, steady_state,
                                    preconditionerOnFullStencil<Dim>(c),
                                    c.real("flutter.krylov_pseudo_cfl"));
    if (c.text("flutter.krylov_products") == "differences") {
      auto f0 = std::make_shared<std::vector<double>>(system.size());
      system.implicitPart(0.0, y0.data(), f0->data());
      auto lock = std::make_shared<std::mutex>();  // the system's difference products share its scratch
      so.flow_product = [&system, &y0, f0, lock, nf = system.structureOffset()](const double* v, double* Jv) {
        std::vector<double> full(system.size(), 0.0), out(system.size());
        std::copy(v, v + nf, full.begin());
        {
          const std::lock_guard<std::mutex> guard(*lock);
          system.jacobianTimes(0.0, y0.data(), f0->data(), full.data(), out.data());
        }
        std::copy(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(nf), Jv);
      };
    }
    so.gmres.interrupt = [&control] { return control.stop && control.stop->load() != 0; };
    so.gmres.tolerance = c.real("flutter.linear_tolerance");
    so.fill_level = static_cast<int>(c.integer("flutter.krylov_fill_level"));
    so.single_precision_preconditioner = c.text("flutter.krylov_preconditioner_precision") == "single";
    so.gmres.restart = static_cast<int>(c.integer("flutter.krylov_restart"));
    so.gmres.deflation = static_cast<int>(c.integer("flutter.krylov_deflation"));
    so.gmres.max_iterations = static_cast<int>(c.integer("flutter.krylov_max_iterations"));
  }
  LinearizedAeroelasticSystem linear(*system.jacobianPattern(), values, system.structureOffset(), assembled,
                                     flowLowRank(system.jacobianLowRankTerms(0.0, y0.data()),
                                                 system.structureOffset()),
                                     std::move(so));
  // J is held by `linear` now (its flow block); the assembled copy and the assembler's own
  // storage are released: on the paper's wing they are several GB.
  values = {};
  system.releaseExactJacobian();
  const double jacobian_seconds = since(t_jac);
  if (verbose)
    fmt::print("coupled Jacobian: {} unknowns, {} non-zeros in {:.2f} s; root locus over {} {} points ...\n",
               unknowns, jacobian_nonzeros, jacobian_seconds, qbar.size(), L);

  const StructuralFamily& family = fs.family;
  LinearFlutterOptions lo;
  lo.qbar = qbar;
  lo.reduced_model = c.flag("flutter.reduced_model");
  lo.shift_ratio = c.real("flutter.shift_ratio");
  lo.moments = static_cast<int>(c.integer("flutter.reduced_moments"));
  lo.basis = greedy_basis ? LinearFlutterOptions::Basis::greedy : LinearFlutterOptions::Basis::moments;
  lo.greedy_tolerance = c.real("flutter.greedy_tolerance");
  lo.greedy_max_solves = static_cast<int>(c.integer("flutter.greedy_max_solves"));
  lo.greedy_damping_ratio_limit = c.real("flutter.greedy_damping_ratio_limit");
  lo.greedy_stall_enrichments = static_cast<int>(c.integer("flutter.greedy_stall_enrichments"));
  lo.start_steps = static_cast<int>(c.integer("flutter.start_steps"));
  lo.greedy_window = static_cast<int>(c.integer("flutter.greedy_window"));
  lo.check_start = c.flag("flutter.start_check");
  lo.watch_spectrum = c.flag("flutter.spectrum_watch");
  lo.moments_residual_tolerance = c.real("flutter.moments_residual_tolerance");
  if (lo.moments_residual_tolerance < 0) lo.moments_residual_tolerance = INFINITY;
  lo.parameters = fs.parameters;
  lo.sensitivity_check = c.flag("flutter.sensitivity_check");
  lo.stop_requested = [&] { return control.stop && control.stop->load() != 0; };
  lo.greedy_resume = std::move(resume);
  // The greedy basis is the expensive part on a 3-D mesh (hours on the paper's wing): written every
  // flutter.checkpoint_interval seconds of wall time and when the analysis ends, however it ends.
  const double checkpoint_interval = c.real("flutter.checkpoint_interval");
  auto last_checkpoint = Clock::now();
  double checkpoint_seconds = 0.0;
  long checkpoints = 0;
  if (checkpoint_interval > 0)
    lo.greedy_checkpoint = [&](const ReducedAeroTransfer& rom, const GreedyProgress& p, bool final) {
      if (!final && since(last_checkpoint) < checkpoint_interval) return;
      const auto t = Clock::now();
      writeFlutterCheckpoint(checkpoint_path, c, m.block, steady_state, rom, p);
      checkpoint_seconds += since(t);
      ++checkpoints;
      last_checkpoint = Clock::now();
      if (verbose && !final) {
        fmt::print("  checkpoint: {} (basis {}, {:.1f} s)\n", checkpoint_path, rom.basisSize(), since(t));
        std::fflush(stdout);
      }
    };
  const auto t_locus = Clock::now();
  const LinearFlutterResult r = linearFlutter(linear, family, lo, [&](const std::string& line) {
    if (verbose) {
      fmt::print("  {}\n", line);
      std::fflush(stdout);  // a progress line per point, also when stdout is a file
    }
  });
  const double locus_seconds = since(t_locus);
  linear.releasePreconditioners();  // the locus' ILUs (GBs on the wing) are not needed after it
  const bool greedy_rounds = r.reduced && (lo.basis == LinearFlutterOptions::Basis::greedy ||
                                           std::isfinite(lo.moments_residual_tolerance));
  if (greedy_rounds && !r.greedy_converged && !r.stopped && r.failure.empty())
    fmt::print(stderr, "{}: M {}: warning: the {} reached flutter.greedy_max_solves = {} before every branch was "
                       "within flutter.greedy_tolerance (the crossings are still refined exactly)\n",
               c.source(), mach,
               lo.basis == LinearFlutterOptions::Basis::greedy ? "greedy reduced model" : "moments model's refinement",
               lo.greedy_max_solves);
  if (!r.window_truncated.empty()) fmt::print(stderr, "{}: M {}: warning: {}\n", c.source(), mach, r.window_truncated);
  // flutter.eigenvalue_checks: is each branch's eigenvalue one of the full coupled Jacobian's? The
  // Schur-complement eigenvalues of a reduced model are only as good as its basis, and a branch
  // continued in Qbar can step onto another eigenvalue where fluid eigenvalues lie close to it
  // (docs/linear-flutter.md, far field): shift-invert Arnoldi at the branch eigenvalue is the
  // independent answer. Distances per omega_alpha; a branch eigenvalue farther than 1e-4 from every
  // eigenvalue found (or whose nearest one is not converged) is reported.
  if (!check_points.empty() && !r.stopped) {
    nlohmann::json jc = nlohmann::json::array();
    const auto t_checks = Clock::now();
    for (std::size_t k : check_points)
      for (std::size_t b = 0; b < r.branches.size(); ++b) {
        if (k >= r.branches[b].size()) continue;  // the locus ended before this point
        const RootLocusPoint& p = r.branches[b][k];
        const StructuralRows rows = family(p.qbar);
        const double w = rows.omega_alpha_flow;
        const auto ritz = linear.nearestEigenvalues(rows, p.lambda, 6);
        const double distance = ritz.empty() ? NAN : std::abs(ritz.front().lambda - p.lambda) / w;
        const bool confirmed = std::isfinite(distance) && distance <= 1e-4 && ritz.front().residual <= 1e-6;
        jc.push_back({{P, p.qbar},
                      {"mode", b + 1},
                      {"sigma_over_omega_alpha", p.sigma},
                      {"omega_over_omega_alpha", p.omega},
                      {"distance_over_omega_alpha", finiteOrNull(distance)},
                      {"confirmed", confirmed},
                      {"nearest", ritzJson(ritz, w)}});
        std::string list;
        for (const auto& v : ritz)
          list += fmt::format(" {:+.5f}{:+.5f}i ({:.2f})", v.lambda.real() / w, v.lambda.imag() / w,
                              v.modal_fraction);
        if (verbose)
          fmt::print("eigenvalue check at {} {:.6g}: mode {} {:+.5f}{:+.5f}i; full Jacobian's nearest (modal "
                     "fraction):{}\n", L, p.qbar, b + 1, p.sigma, p.omega, list);
        if (!confirmed)
          fmt::print(stderr, "{}: M {}: warning: at {} {:.6g} mode {}'s eigenvalue {:+.5f}{:+.5f}i (per omega_alpha) "
                             "is not one of the full coupled Jacobian's (the nearest is {:.2e} away): this point of "
                             "the root locus is not to be trusted\n", c.source(), mach, L, p.qbar, b + 1, p.sigma,
                     p.omega, distance);
      }
    s["eigenvalue_checks"] = {{"points", jc}, {"seconds", since(t_checks)}};
  }
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& br : r.branches) {
    nlohmann::json jm{{P, nlohmann::json::array()},
                      {"sigma_over_omega_alpha", nlohmann::json::array()},
                      {"omega_over_omega_alpha", nlohmann::json::array()},
                      {"modal_content", nlohmann::json::array()},
                      {"model_residual", nlohmann::json::array()}};
    for (const auto& p : br) {
      jm[P].push_back(p.qbar);
      jm["sigma_over_omega_alpha"].push_back(p.sigma);
      jm["omega_over_omega_alpha"].push_back(p.omega);
      jm["modal_content"].push_back(p.modal_content);
      jm["model_residual"].push_back(finiteOrNull(p.model_residual));
    }
    modes.push_back(jm);
  }
  // The coupling homotopy's path to each mode's first point (flutter.start_steps): how the
  // structural branch was told from a fluid mode near it.
  for (std::size_t b = 0; b < r.start_path.size() && b < modes.size(); ++b) {
    nlohmann::json jp{{"coupling", nlohmann::json::array()},
                      {"sigma_over_omega_alpha", nlohmann::json::array()},
                      {"omega_over_omega_alpha", nlohmann::json::array()},
                      {"model_residual", nlohmann::json::array()}};
    for (const auto& p : r.start_path[b]) {
      jp["coupling"].push_back(p.coupling);
      jp["sigma_over_omega_alpha"].push_back(p.sigma);
      jp["omega_over_omega_alpha"].push_back(p.omega);
      jp["model_residual"].push_back(finiteOrNull(p.model_residual));
    }
    modes[b]["start_path"] = jp;
  }
  s["modes"] = modes;
  if (!r.start_check_full.empty()) {
    // LinearFlutterOptions::check_start: the first point on the full system against the model's.
    const double w = family(qbar.front()).omega_alpha_flow;
    nlohmann::json jc{{"corrected", r.start_corrected}, {"modes", nlohmann::json::array()}};
    for (std::size_t b = 0; b < r.start_check_full.size(); ++b)
      jc["modes"].push_back({{"full_sigma_over_omega_alpha", r.start_check_full[b].real() / w},
                             {"full_omega_over_omega_alpha", r.start_check_full[b].imag() / w},
                             {"model_sigma_over_omega_alpha", r.start_check_model[b].real() / w},
                             {"model_omega_over_omega_alpha", r.start_check_model[b].imag() / w}});
    s["start_check"] = jc;
  }
  s["crossings"] = nlohmann::json::array();
  for (const auto& x : r.crossings) s["crossings"].push_back(crossingJson(x, axis));
  // LinearFlutterOptions::watch_spectrum (null where the model has no spectrum or the watch is off).
  if (!r.spectrum_watch.empty()) {
    s["spectrum_watch"] = {
        {"note", r.spectrum_watch},
        {"unstable_at_first_point", std::isfinite(r.unstable_at_start.real())
                                        ? nlohmann::json{{"sigma_over_omega_alpha", r.unstable_at_start.real()},
                                                         {"omega_over_omega_alpha", r.unstable_at_start.imag()}}
                                        : nlohmann::json(nullptr)}};
  } else {
    s["spectrum_watch"] = nullptr;
  }
  if (r.flutter) {
    s[P + "_flutter"] = r.flutter->qbar;
    s["speed_index_flutter"] = finiteOrNull(axis.speed_index(r.flutter->qbar));
    s["omega_flutter_over_omega_alpha"] = r.flutter->omega;
    s["flutter_mode"] = r.flutter->branch + 1;
  }
  if (!r.sensitivities.empty()) {
    nlohmann::json js = nlohmann::json::object();
    for (const auto& x : r.sensitivities)
      js[x.name] = {{"value", x.value},
                    {"dqbar_flutter", x.dqbar},
                    {"dspeed_index_flutter", x.dspeed_index},
                    {"domega_flutter_over_omega_alpha", x.domega},
                    {"check_dqbar_flutter", std::isfinite(x.dqbar_check) ? nlohmann::json(x.dqbar_check) : nullptr},
                    {"check_domega_flutter_over_omega_alpha",
                     std::isfinite(x.domega_check) ? nlohmann::json(x.domega_check) : nullptr}};
    s["sensitivities"] = js;
  }
  s["statistics"] = {{"unknowns", unknowns},
                     {"reduced_basis_kind", !r.reduced ? "none" : lo.basis == LinearFlutterOptions::Basis::greedy ? "greedy" : "moments"},
                     {"jacobian_nonzeros", jacobian_nonzeros},
                     {"jacobian_seconds", jacobian_seconds},
                     {"root_locus_seconds", locus_seconds},
                     {"factorizations", r.factorizations},
                     {"reduced_basis", r.reduced_basis},
                     {"reduced_shifts", [&] {
                        std::vector<double> w;
                        for (const auto& z : r.shifts) w.push_back(z.imag());
                        return w;
                      }()},
                     {"reduced_shifts_real", [&] {
                        std::vector<double> w;
                        for (const auto& z : r.shifts) w.push_back(z.real());
                        return w;
                      }()},
                     {"reduced_solves", r.reduced_solves},
                     {"lu_nonzeros", linear.luNonzeros()},
                     {"linear_solver", linear.iterative() ? "iterative" : "direct"}};
  if (r.reduced && lo.basis == LinearFlutterOptions::Basis::greedy) {
    s["statistics"]["greedy"] = {
        {"tolerance", lo.greedy_tolerance},
        {"damping_ratio_limit", lo.greedy_damping_ratio_limit},
        {"converged", r.greedy_converged},
        {"stall_enrichments", lo.greedy_stall_enrichments},
        {"stalled", stallsJson(r.greedy_stalls)},
        {"window", lo.greedy_window},
        {"windows_converged", r.windows},
        {"window_truncated", r.window_truncated.empty() ? nlohmann::json() : nlohmann::json(r.window_truncated)},
        {"rounds", roundsJson(r.greedy_rounds)},
        {"resumed_rounds", r.resumed_rounds},
        {"resumed_solves", r.resumed_solves},
        {"checkpoint", checkpoints ? nlohmann::json(checkpoint_path) : nlohmann::json()},
        {"checkpoints_written", checkpoints},
        {"checkpoint_seconds", checkpoint_seconds}};
  } else if (greedy_rounds) {
    s["statistics"]["moments_refinement"] = {{"residual_tolerance", lo.moments_residual_tolerance},
                                             {"tolerance", lo.greedy_tolerance},
                                             {"damping_ratio_limit", lo.greedy_damping_ratio_limit},
                                             {"converged", r.greedy_converged},
                                             {"stall_enrichments", lo.greedy_stall_enrichments},
                                             {"stalled", stallsJson(r.greedy_stalls)},
                                             {"rounds", roundsJson(r.greedy_rounds)}};
  }
  if (linear.iterative())
    s["statistics"]["krylov"] = {{"solves", linear.krylovSolves()},
                                 {"iterations", linear.krylovIterations()},
                                 {"iterations_per_solve", linear.krylovSolves() ? double(linear.krylovIterations()) /
                                                                                      double(linear.krylovSolves())
                                                                                : 0.0},
                                 {"worst_relative_residual", linear.worstKrylovResidual()},
                                 {"preconditioner", preconditionerOnFullStencil<Dim>(c) ? "ilu0-muscl" : "ilu0"},
                                 {"preconditioner_fill_level", c.integer("flutter.krylov_fill_level")},
                                 {"preconditioner_pseudo_cfl", c.real("flutter.krylov_pseudo_cfl")},
                                 {"preconditioner_nonzeros", linear.luNonzeros()},
                                 {"preconditioner_precision", c.text("flutter.krylov_preconditioner_precision")}};
  writeLocus(out_dir, r, std::filesystem::path(c.source()).stem().string() + fmt::format(" M {}", mach), axis);
  if (r.stopped) {
    s["stopped"] = "signal";
    return finish(130, fmt::format("{}: M {}: stopped by a signal (the root locus so far is in {}{})", c.source(), mach,
                                   out_dir, checkpoints ? fmt::format("; continue with --restart {}", out_dir)
                                                        : std::string()));
  }
  if (!r.failure.empty()) {
    s["failure"] = r.failure;
    return finish(2, fmt::format("{}: M {}: {} (the root locus so far is in {}{})", c.source(), mach, r.failure,
                                 out_dir, checkpoints ? fmt::format(", the greedy basis in {}", checkpoint_path)
                                                      : std::string()));
  }
  // The linear frequency-domain GAFs of plunge and pitch (paper Fig. 4), from the full model.
  const std::vector<double> gaf_k = c.reals("flutter.gaf_reduced_frequencies");
  if (!gaf_k.empty() && fs.plunge_pitch && linear.modeCount() == 2) {
    const auto t_gaf = Clock::now();
    const Eigen::MatrixXd& C = *fs.plunge_pitch;
    std::vector<Eigen::MatrixXcd> A(gaf_k.size());
    std::vector<std::string> error(gaf_k.size());
    const int nk = static_cast<int>(gaf_k.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(nk, time::threadCount())))
    for (int k = 0; k < nk; ++k) {
      try {
        const double w = 2.0 * gaf_k[static_cast<std::size_t>(k)] * mach;  // omega c / a_inf
        const Eigen::MatrixXcd g = linear.evaluate(Complex(0.0, w), false).gamma;
        // C_Q per unit q of q e^{i w t}, q' = i w q, in the plunge/pitch basis: C^T (G_q + i w G_q') C.
        A[static_cast<std::size_t>(k)] =
            C.transpose().cast<Complex>() * (g.leftCols(2) + Complex(0.0, w) * g.rightCols(2)) * C.cast<Complex>();
      } catch (const std::exception& e) {
        error[static_cast<std::size_t>(k)] = e.what();
      }
    }
    for (const auto& e : error)
      if (!e.empty()) throw std::runtime_error(e);
    io::CsvWriter w(out_dir + "/gaf_plunge_pitch.csv", {"k", "mode", "A1j_re", "A1j_im", "A2j_re", "A2j_im",
                                                         "cycles", "converged"});
    nlohmann::json jg = nlohmann::json::array();
    for (int mode = 1; mode <= 2; ++mode)
      for (std::size_t k = 0; k < gaf_k.size(); ++k) {
        const Complex a1 = A[k](0, mode - 1), a2 = A[k](1, mode - 1);
        w.row({gaf_k[k], static_cast<double>(mode), a1.real(), a1.imag(), a2.real(), a2.imag(), 0.0, 1.0});
        jg.push_back({{"k", gaf_k[k]}, {"mode", mode}, {"A1j", {a1.real(), a1.imag()}}, {"A2j", {a2.real(), a2.imag()}}});
      }
    w.close();
    s["gaf_plunge_pitch"] = {{"pitch_axis", c.real("flutter.gaf_pitch_axis")}, {"values", jg}, {"seconds", since(t_gaf)}};
  }
  // The classical methods on the linear frequency-domain GAFs tabulated from the same model.
  if (c.flag("flutter.classical")) {
    const auto t_classical = Clock::now();
    const double w_max = windOffFrequencyRange(family, qbar).second;
    const auto points = static_cast<std::size_t>(c.integer("flutter.gaf_points"));
    std::vector<double> omega;
    for (std::size_t k = 0; k < points; ++k)
      omega.push_back(1.5 * w_max * static_cast<double>(k) / static_cast<double>(points - 1));
    LinearFlutterOptions co = lo;
    co.parameters.clear();
    co.eigen.max_iterations = 200;  // linear convergence: the methods' forces are not analytic in lambda
    std::vector<LinearFlutterResult> classical;
    nlohmann::json jc{{"gaf_table", {{"points", points}, {"omega_max_flow_units", omega.back()},
                                      {"k_max", omega.back() / (2.0 * mach)}, {"source", r.reduced ? "reduced model" : "full model"}}}};
    if (r.reduced) {
      // The reduced model is exact only where its basis was built (the greedy basis: along the
      // root-locus eigenvectors alone), so its relative residual in the full flow system for every
      // unit modal direction, at 32 of the table's non-zero frequencies, says how far the table
      // holds. On 41x13 the moments model reaches 2e-7 there, the greedy one 5e-2 to 2: its table
      // was 15-30 % of max|Gamma| off the moments model's (docs/linear-flutter.md).
      const auto m2 = static_cast<Eigen::Index>(2 * linear.modeCount());
      const Eigen::MatrixXcd directions = Eigen::MatrixXcd::Identity(m2, m2);
      const std::size_t samples = std::min<std::size_t>(32, points - 1);
      std::vector<double> w_s, res_s;
      std::size_t worst = 0;
      auto sample = [&] {
        w_s.clear();
        res_s.clear();
        for (std::size_t i = 1; i <= samples; ++i) {
          const double w = omega[i * (points - 1) / samples];
          w_s.push_back(w);
          res_s.push_back(r.reduced->residuals(Complex(0.0, w), directions).maxCoeff());
        }
        worst = static_cast<std::size_t>(std::max_element(res_s.begin(), res_s.end()) - res_s.begin());
      };
      sample();
      // Cover the table's axis: a block shift (every modal direction, Gamma exact there) where the
      // model is worst, until it holds at every sample.
      const long key_shifts = c.integer("flutter.gaf_table_block_shifts");
      const long max_shifts = key_shifts >= 0 ? key_shifts : (Dim == 2 ? 16 : 0);
      long added = 0;
      const auto t_refine = Clock::now();
      while (added < max_shifts && res_s[worst] > kGafTableResidualLimit && !(control.stop && control.stop->load())) {
        try {
          r.reduced->addShifts({Complex(0.0, w_s[worst])}, 1);
        } catch (const std::runtime_error& e) {  // the table is then reported as not covered, below
          fmt::print(stderr, "{}: M {}: warning: gaf table: block shift at omega {:.4g}: {}\n", c.source(), mach,
                     w_s[worst], e.what());
          break;
        }
        ++added;
        sample();
        if (verbose)
          fmt::print("  gaf table: block shift {} at omega {:.4f} (flow units); the model's residual is now {:.1e} "
                     "at most\n", added, r.reduced->shifts().back().imag(), res_s[worst]);
      }
      jc["gaf_table"]["model_residual"] = {{"omega_flow_units", w_s}, {"max_over_directions", res_s},
                                           {"max", res_s[worst]}, {"block_shifts_added", added},
                                           {"block_shift_seconds", since(t_refine)}};
      if (res_s[worst] > kGafTableResidualLimit)
        fmt::print(stderr, "{}: M {}: warning: gaf_table.csv comes from the reduced model ({} basis), whose relative "
                   "residual in the full flow system reaches {:.1e} at omega {:.4g} (flow units): the table, and "
                   "p-k and g on it, hold only near the root-locus eigenvalues (more flutter.gaf_table_block_shifts, "
                   "or flutter.reduced_basis = \"moments\" with flutter.linear_solver = \"direct\", cover the axis)\n",
                   c.source(), mach, lo.basis == LinearFlutterOptions::Basis::greedy ? "greedy" : "moments",
                   res_s[worst], w_s[worst]);
    }
    AeroTransfer& source = r.reduced ? static_cast<AeroTransfer&>(*r.reduced) : linear;
    const GafTable table = tabulateForces(source, omega);
    writeGafTable(out_dir + "/gaf_table.csv", table, mach);
    for (const TabulatedMethod method : {TabulatedMethod::PK, TabulatedMethod::G}) {
      TabulatedAeroTransfer tm(table, method);
      classical.push_back(linearFlutter(tm, linear.modeCount(), family, co));
      const auto& rc = classical.back();
      jc[methodName(method)] = tabulatedMethodJson(rc, axis, &r);
      if (verbose && rc.flutter)
        fmt::print("{} method on the tabulated GAFs ({} frequencies): flutter at {} {:.6f}, w/w_a {:.6f} "
                   "({:+.1e}, {:+.1e} from the eigenvalues)\n", methodName(method), points, L, rc.flutter->qbar,
                   rc.flutter->omega, r.flutter ? rc.flutter->qbar - r.flutter->qbar : NAN,
                   r.flutter ? rc.flutter->omega - r.flutter->omega : NAN);
    }
    jc["seconds"] = since(t_classical);
    s["classical"] = jc;
    writeVg(out_dir, {{"eigenvalues", &r}, {"p-k", &classical[0]}, {"g", &classical[1]}},
            std::filesystem::path(c.source()).stem().string() + fmt::format(" M {}", mach), axis);
  }
  // Independent check: the eigenvalues of the full coupled Jacobian nearest the flutter eigenvalue.
  if (r.flutter && c.flag("flutter.arnoldi_check")) {
    const auto t_arnoldi = Clock::now();
    const StructuralRows rf = family(r.flutter->qbar);
    const auto ritz = linear.nearestEigenvalues(rf, r.flutter->lambda, 6);
    const double distance = ritz.empty() ? NAN : std::abs(ritz.front().lambda - r.flutter->lambda) / rf.omega_alpha_flow;
    s["arnoldi_check"] = {{"nearest", ritzJson(ritz, rf.omega_alpha_flow)}, {"distance_over_omega_alpha", distance}, {"seconds", since(t_arnoldi)}};
    if (verbose)
      fmt::print("Arnoldi on the full Jacobian at {} {:.5f}: nearest eigenvalue {:+.3e}{:+.6f}i (per omega_alpha), "
                 "{:.2e} from the Schur-complement one\n",
                 L, r.flutter->qbar, ritz.front().lambda.real() / rf.omega_alpha_flow,
                 ritz.front().lambda.imag() / rf.omega_alpha_flow, distance);
  }
  std::string line = fmt::format("{}: M {}: ", c.source(), mach);
  if (r.flutter)
    line += fmt::format("flutter at {} = {:.5f} (speed index {:.5f}), omega/omega_alpha = {:.5f}, mode {}", L,
                        r.flutter->qbar, axis.speed_index(r.flutter->qbar), r.flutter->omega, r.flutter->branch + 1);
  if (r.flutter && !r.flutter->followed) line += " (an eigenvalue no branch follows: spectrum watch)";
  if (!r.flutter) line += fmt::format("no flutter onset for {} {:.6g} to {:.6g}", L, qbar.front(), qbar.back());
  line += fmt::format(" ({:.1f} s, {} factorizations); results in {}", since(t_start), r.factorizations, out_dir);
  return finish(0, line);
}

template ShiftedSolveOptions iterativeShiftedSolve<2>(const flow::EulerResidual<2>&, const flow::EulerResidual<2>&,
                                                       const mesh::BlockMetrics&, const std::vector<double>&, bool, double);
template ShiftedSolveOptions iterativeShiftedSolve<3>(const flow::EulerResidual<3>&, const flow::EulerResidual<3>&,
                                                       const mesh::BlockMetrics&, const std::vector<double>&, bool, double);
template FlutterOutcome runFlutterAnalysis<2>(const io::Case&, const FlowDiscretization<2>&, const std::string&, bool,
                                              const RunControl&);
template FlutterOutcome runFlutterAnalysis<3>(const io::Case&, const FlowDiscretization<3>&, const std::string&, bool,
                                              const RunControl&);

}  // namespace aeromol::analysis
