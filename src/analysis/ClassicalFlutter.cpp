#include "analysis/ClassicalFlutter.hpp"

#include "io/Output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aeromol::analysis {

namespace {

std::string entry(const char* what, Eigen::Index i, Eigen::Index j) { return fmt::format("{}_{}_{}", what, i + 1, j + 1); }

}  // namespace

void GafTable::validate() const {
  if (omega.size() < 2) throw std::invalid_argument("GAF table: fewer than two frequencies");
  if (gamma.size() != omega.size() || (!dgamma.empty() && dgamma.size() != omega.size()))
    throw std::invalid_argument("GAF table: one Gamma (and dGamma) per frequency");
  const auto m = gamma.front().rows();
  for (std::size_t k = 0; k < omega.size(); ++k) {
    if (gamma[k].rows() != m || gamma[k].cols() != 2 * m || (!dgamma.empty() && dgamma[k].rows() != m) ||
        (!dgamma.empty() && dgamma[k].cols() != 2 * m))
      throw std::invalid_argument(fmt::format("GAF table: frequency {}: Gamma is not {} x {}", omega[k], m, 2 * m));
    if (!(omega[k] >= 0.0) || (k > 0 && !(omega[k] > omega[k - 1])))
      throw std::invalid_argument(fmt::format("GAF table: frequencies must be >= 0 and ascending (at {})", omega[k]));
  }
}

std::pair<Eigen::MatrixXcd, Eigen::MatrixXcd> GafTable::at(double w) const {
  const std::size_t n = omega.size();
  if (!(w >= omega.front() && w <= omega.back()))
    throw std::runtime_error(fmt::format("GAF table: frequency {:.6g} (flow units) outside the table [{:.6g}, {:.6g}]",
                                         w, omega.front(), omega.back()));
  const std::size_t k = std::min<std::size_t>(
      n - 2, static_cast<std::size_t>(std::upper_bound(omega.begin(), omega.end(), w) - omega.begin()) - 1);
  // Derivatives at the table points: given, or by second-order finite differences of the table.
  auto slope = [&](std::size_t i) -> Eigen::MatrixXcd {
    if (!dgamma.empty()) return dgamma[i];
    if (i == 0) return (gamma[1] - gamma[0]) / (omega[1] - omega[0]);
    if (i == n - 1) return (gamma[n - 1] - gamma[n - 2]) / (omega[n - 1] - omega[n - 2]);
    const double h0 = omega[i] - omega[i - 1], h1 = omega[i + 1] - omega[i];
    return (h0 * h0 * (gamma[i + 1] - gamma[i]) + h1 * h1 * (gamma[i] - gamma[i - 1])) / (h0 * h1 * (h0 + h1));
  };
  const double h = omega[k + 1] - omega[k], t = (w - omega[k]) / h;
  const double t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  const double d00 = (6 * t2 - 6 * t) / h, d10 = 3 * t2 - 4 * t + 1, d01 = (-6 * t2 + 6 * t) / h, d11 = 3 * t2 - 2 * t;
  const Eigen::MatrixXcd s0 = slope(k), s1 = slope(k + 1);
  Eigen::MatrixXcd g = h00 * gamma[k] + h10 * h * s0 + h01 * gamma[k + 1] + h11 * h * s1;
  Eigen::MatrixXcd dg = d00 * gamma[k] + d10 * s0 + d01 * gamma[k + 1] + d11 * s1;
  return {g, dg};
}

GafTable tabulateForces(AeroTransfer& model, const std::vector<double>& omega) {
  GafTable t;
  t.omega = omega;
  for (double w : omega) {
    const Transfer x = model.evaluate(Complex(0.0, w), true);
    t.gamma.push_back(x.gamma);
    t.dgamma.push_back(Complex(0.0, 1.0) * x.dgamma);  // dGamma/dw = i dGamma/dlambda on the axis
  }
  t.validate();
  return t;
}

void writeGafTable(const std::string& path, const GafTable& table, double mach) {
  table.validate();
  const auto m = static_cast<Eigen::Index>(table.modeCount());
  std::vector<std::string> cols{"omega", "k"};
  for (const char* what : {"gamma", "dgamma_domega"}) {
    if (std::string(what) == "dgamma_domega" && table.dgamma.empty()) continue;
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < 2 * m; ++j) {
        cols.push_back("re_" + entry(what, i, j));
        cols.push_back("im_" + entry(what, i, j));
      }
  }
  io::CsvWriter w(path, cols);
  for (std::size_t k = 0; k < table.omega.size(); ++k) {
    std::vector<double> row{table.omega[k], table.omega[k] / (2.0 * mach)};
    for (const auto* g : {&table.gamma, &table.dgamma}) {
      if (g->empty()) continue;
      for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = 0; j < 2 * m; ++j) {
          row.push_back((*g)[k](i, j).real());
          row.push_back((*g)[k](i, j).imag());
        }
    }
    w.row(row);
  }
  w.close();
}

GafTable readGafTable(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot open the GAF table");
  std::string header;
  std::getline(f, header);
  std::size_t gamma_columns = 0;
  bool derivative = false;
  std::stringstream ss(header);
  for (std::string c; std::getline(ss, c, ',');) {
    if (c.rfind("re_gamma_", 0) == 0) ++gamma_columns;
    if (c.rfind("re_dgamma_domega_", 0) == 0) derivative = true;
  }
  // m x 2m entries: 2 m^2 of them.
  const auto m = static_cast<Eigen::Index>(std::lround(std::sqrt(gamma_columns / 2.0)));
  if (m < 1 || static_cast<std::size_t>(2 * m * m) != gamma_columns)
    throw std::invalid_argument(fmt::format("{}: expected columns re_gamma_i_j, im_gamma_i_j for i = 1..m, "
                                            "j = 1..2m (found {} re_gamma columns)", path, gamma_columns));
  std::vector<std::string> names{"omega"};
  for (const char* what : {"gamma", "dgamma_domega"}) {
    if (std::string(what) == "dgamma_domega" && !derivative) continue;
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < 2 * m; ++j) {
        names.push_back("re_" + entry(what, i, j));
        names.push_back("im_" + entry(what, i, j));
      }
  }
  const auto cols = io::readCsvColumns(path, names);
  GafTable t;
  t.omega = cols[0];
  for (std::size_t k = 0; k < t.omega.size(); ++k) {
    std::size_t c = 1;
    for (auto* g : {&t.gamma, &t.dgamma}) {
      if (g == &t.dgamma && !derivative) continue;
      Eigen::MatrixXcd x(m, 2 * m);
      for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = 0; j < 2 * m; ++j, c += 2) x(i, j) = Complex(cols[c][k], cols[c + 1][k]);
      g->push_back(x);
    }
  }
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  return t;
}

namespace {

std::vector<std::string> csvHeader(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot open the GAF table");
  std::string line;
  if (!std::getline(f, line)) throw std::invalid_argument(path + ": empty GAF table");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> names;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) names.push_back(c);
  return names;
}

struct PlungePitchRow {
  double k;
  Complex a1, a2;  // lift and moment coefficients per unit motion of the row's mode
  std::string path;
};

}  // namespace

GafTableSource readGafTables(const std::vector<std::string>& paths, double mach, const Eigen::MatrixXd* plunge_pitch) {
  if (paths.empty()) throw std::invalid_argument("flutter.gaf_tables: no file");
  if (!(mach > 0)) throw std::invalid_argument("GAF tables: the Mach number must be positive");
  auto has = [](const std::vector<std::string>& h, const std::string& c) {
    return std::find(h.begin(), h.end(), c) != h.end();
  };
  GafTableSource out;
  std::vector<std::vector<PlungePitchRow>> rows(2);  // per mode: plunge, pitch
  for (const std::string& path : paths) {
    const auto header = csvHeader(path);
    if (has(header, "re_gamma_1_1")) {
      if (paths.size() != 1)
        throw std::invalid_argument(fmt::format("{}: a table of Gamma in the case's modes (gaf_table.csv) is read "
                                                "alone, not with other files", path));
      out.table = readGafTable(path);
      out.format = "modal";
      for (double w : out.table.omega) out.k.push_back(w / (2.0 * mach));
      return out;
    }
    for (const char* c : {"k", "A1j_re", "A1j_im", "A2j_re", "A2j_im"})
      if (!has(header, c))
        throw std::invalid_argument(fmt::format("{}: no column '{}': expected a GAF table of plunge and pitch (k, "
                                                "[mode,] A1j_re, A1j_im, A2j_re, A2j_im) or a flutter run's "
                                                "gaf_table.csv", path, c));
    if (!plunge_pitch)
      throw std::invalid_argument(fmt::format("{}: a table of plunge and pitch GAFs is for the typical section; "
                                              "this case's tables are gaf_table.csv files of its own modes", path));
    const bool mode_column = has(header, "mode");
    int file_mode = 0;
    if (!mode_column) {
      const std::string stem = std::filesystem::path(path).stem().string();
      if (stem.find("plunge") != std::string::npos)
        file_mode = 1;
      else if (stem.find("pitch") != std::string::npos)
        file_mode = 2;
      else
        throw std::invalid_argument(fmt::format("{}: no 'mode' column, and the file name names neither plunge nor "
                                                "pitch (as a pulse run's transfer_plunge.csv, transfer_pitch.csv)",
                                                path));
    }
    std::vector<std::string> names{"k", "A1j_re", "A1j_im", "A2j_re", "A2j_im"};
    if (mode_column) names.push_back("mode");
    std::vector<std::vector<double>> cols;
    try {
      cols = io::readCsvColumns(path, names);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());
    }
    for (std::size_t r = 0; r < cols[0].size(); ++r) {
      const int mode = mode_column ? static_cast<int>(std::lround(cols[5][r])) : file_mode;
      if (mode != 1 && mode != 2)
        throw std::invalid_argument(fmt::format("{}: row {}: mode {} (1: plunge, 2: pitch)", path, r + 2, cols[5][r]));
      const double k = cols[0][r];
      const Complex a1(cols[1][r], cols[2][r]), a2(cols[3][r], cols[4][r]);
      if (!std::isfinite(k) || k < 0)
        throw std::invalid_argument(fmt::format("{}: row {}: reduced frequency {} (expected >= 0)", path, r + 2, k));
      if (!std::isfinite(std::abs(a1)) || !std::isfinite(std::abs(a2))) continue;  // a mode that was not run
      auto& list = rows[static_cast<std::size_t>(mode - 1)];
      for (const auto& other : list)
        if (std::abs(other.k - k) <= 1e-9 * std::max(1.0, k))
          throw std::invalid_argument(fmt::format("{}: row {}: {} at k = {} is also in {}", path, r + 2,
                                                  mode == 1 ? "plunge" : "pitch", k, other.path));
      list.push_back({k, a1, a2, path});
    }
  }
  for (auto& list : rows)
    std::sort(list.begin(), list.end(), [](const PlungePitchRow& a, const PlungePitchRow& b) { return a.k < b.k; });
  const Eigen::MatrixXcd C = plunge_pitch->cast<Complex>();
  const Eigen::MatrixXcd C_inverse = C.inverse();
  out.format = "plunge-pitch";
  std::size_t j = 0;
  for (const auto& p : rows[0]) {
    while (j < rows[1].size() && rows[1][j].k < p.k - 1e-9 * std::max(1.0, p.k)) ++j;
    if (j == rows[1].size()) break;
    if (std::abs(rows[1][j].k - p.k) > 1e-9 * std::max(1.0, p.k)) continue;
    const PlungePitchRow& q = rows[1][j];
    Eigen::Matrix2cd A;
    A << p.a1, q.a1, p.a2, q.a2;  // column j: the forces of mode j
    Eigen::MatrixXcd gamma = Eigen::MatrixXcd::Zero(2, 4);
    gamma.leftCols(2) = C_inverse.transpose() * A * C_inverse;
    out.k.push_back(p.k);
    out.table.omega.push_back(2.0 * mach * p.k);
    out.table.gamma.push_back(gamma);
  }
  std::string files;
  for (const auto& p : paths) files += (files.empty() ? "" : ", ") + p;
  if (out.k.size() < 4)
    throw std::invalid_argument(fmt::format("{}: {} reduced frequencies with both plunge and pitch ({} plunge, {} "
                                            "pitch rows); the p-k and g methods need at least 4", files,
                                            out.k.size(), rows[0].size(), rows[1].size()));
  try {
    out.table.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(files + ": " + e.what());
  }
  return out;
}

const char* methodName(TabulatedMethod m) { return m == TabulatedMethod::PK ? "p-k" : "g"; }

Transfer TabulatedAeroTransfer::evaluate(Complex lambda, bool derivative) {
  const auto [g, dg_domega] = table_.at(lambda.imag());
  const Eigen::MatrixXcd dg_dlambda = Complex(0.0, -1.0) * dg_domega;
  Transfer t;
  t.gamma = g;
  if (method_ == TabulatedMethod::G) t.gamma += lambda.real() * dg_dlambda;
  if (derivative) t.dgamma = dg_dlambda;
  return t;
}

}  // namespace aeromol::analysis
