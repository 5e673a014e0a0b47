#include "mesh/Airfoil.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace aeromol::mesh {

Airfoil Airfoil::byName(const std::string& name, const std::string& data_dir) {
  static const std::regex four_digit("naca([0-9])([0-9])([0-9]{2})");
  std::smatch m;
  if (std::regex_match(name, m, four_digit)) {
    Airfoil a;
    a.name_ = name;
    a.m_ = std::stoi(m[1]) / 100.0;
    a.p_ = std::stoi(m[2]) / 10.0;
    a.t_ = std::stoi(m[3]) / 100.0;
    if (a.t_ <= 0.0) throw std::runtime_error(fmt::format("airfoil {}: thickness must be positive", name));
    return a;
  }
  std::string file;
  if (name == "naca64a010")
    file = "naca64a010.csv";
  else if (name == "naca65a004")
    file = "naca65a004_tn3047.csv";
  else if (name == "naca65a004-agard765")
    file = "naca65a004_agard765.csv";
  else
    throw std::runtime_error(fmt::format(
        "mesh.airfoil = \"{}\": expected naca + 4 digits (e.g. naca0012), naca64a010, naca65a004 or naca65a004-agard765",
        name));
  const std::string path = data_dir + "/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open airfoil ordinate table", path));
  std::vector<double> x, y;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    double xv, yv;
    if (!(ls >> xv >> yv)) throw std::runtime_error(fmt::format("{}:{}: expected two numbers x/c, y/c", path, lineno));
    x.push_back(xv);
    y.push_back(yv);
  }
  return fromTable(name, x, y);
}

Airfoil Airfoil::fromTable(const std::string& name, const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 4 || x.size() != y.size() || x.front() != 0.0 || std::fabs(x.back() - 1.0) > 1e-12)
    throw std::runtime_error(fmt::format("airfoil {}: table must run from x/c = 0 to 1 with at least 4 points", name));
  Airfoil a;
  a.name_ = name;
  a.y_te_ = y.back();
  const std::size_t n = x.size();
  a.s_.resize(n);
  a.y_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && !(x[i] > x[i - 1])) throw std::runtime_error(fmt::format("airfoil {}: x/c must increase", name));
    a.s_[i] = std::sqrt(x[i]);
    a.y_[i] = y[i] - x[i] * a.y_te_;
  }
  // Natural cubic spline second derivatives (tridiagonal solve).
  a.y2_.assign(n, 0.0);
  std::vector<double> u(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double sig = (a.s_[i] - a.s_[i - 1]) / (a.s_[i + 1] - a.s_[i - 1]);
    const double p = sig * a.y2_[i - 1] + 2.0;
    a.y2_[i] = (sig - 1.0) / p;
    const double d =
        (a.y_[i + 1] - a.y_[i]) / (a.s_[i + 1] - a.s_[i]) - (a.y_[i] - a.y_[i - 1]) / (a.s_[i] - a.s_[i - 1]);
    u[i] = (6.0 * d / (a.s_[i + 1] - a.s_[i - 1]) - sig * u[i - 1]) / p;
  }
  for (std::size_t k = n - 1; k-- > 0;) a.y2_[k] = a.y2_[k] * a.y2_[k + 1] + u[k];
  return a;
}

double Airfoil::thickness(double x) const {
  x = std::clamp(x, 0.0, 1.0);
  if (s_.empty())
    return 5.0 * t_ *
           (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
  const double s = std::sqrt(x);
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  std::size_t hi = std::clamp<std::size_t>(static_cast<std::size_t>(it - s_.begin()), 1, s_.size() - 1);
  const std::size_t lo = hi - 1;
  const double h = s_[hi] - s_[lo];
  const double A = (s_[hi] - s) / h, B = (s - s_[lo]) / h;
  return A * y_[lo] + B * y_[hi] + ((A * A * A - A) * y2_[lo] + (B * B * B - B) * y2_[hi]) * h * h / 6.0;
}

double Airfoil::camber(double x) const {
  if (!s_.empty() || m_ == 0.0 || p_ == 0.0) return 0.0;
  x = std::clamp(x, 0.0, 1.0);
  if (x < p_) return m_ / (p_ * p_) * (2.0 * p_ * x - x * x);
  return m_ / ((1.0 - p_) * (1.0 - p_)) * ((1.0 - 2.0 * p_) + 2.0 * p_ * x - x * x);
}

}  // namespace aeromol::mesh
