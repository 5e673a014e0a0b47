#include "analysis/ClassicalFlutter.hpp"

#include "io/Output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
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
