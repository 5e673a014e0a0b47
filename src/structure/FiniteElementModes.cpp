#include "structure/FiniteElementModes.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aeromol::structure {

FiniteElementModes readModeTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the mode-shape table", path));
  FiniteElementModes fe;
  std::string line;
  int lineno = 0;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1) continue;  // header
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    std::vector<double> v;
    std::string token;
    while (ls >> token) {
      char* end = nullptr;
      const double x = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0' || !std::isfinite(x))
        throw std::runtime_error(fmt::format("{}:{}: \"{}\" is not a finite number", path, lineno, token));
      v.push_back(x);
    }
    if (columns == 0) {
      if (v.size() < 7 || (v.size() - 4) % 3 != 0)
        throw std::runtime_error(fmt::format("{}:{}: expected an index, x, y, z and 3 displacements per mode "
                                             "(7, 10, 13, ... columns), got {}", path, lineno, v.size()));
      columns = v.size();
      fe.shapes.resize((columns - 4) / 3);
    } else if (v.size() != columns) {
      throw std::runtime_error(
          fmt::format("{}:{}: {} columns where the first data line has {}", path, lineno, v.size(), columns));
    }
    fe.points.push_back({v[1], v[2], v[3]});
    for (std::size_t m = 0; m < fe.shapes.size(); ++m) fe.shapes[m].push_back({v[4 + 3 * m], v[5 + 3 * m], v[6 + 3 * m]});
  }
  if (fe.points.size() < 3) throw std::runtime_error(fmt::format("{}: fewer than 3 points", path));
  return fe;
}

ModeTransfer::ModeTransfer(const FiniteElementModes& fe, std::size_t modes, double unit)
    : modes_(modes), unit_(unit) {
  if (modes == 0 || modes > fe.modeCount())
    throw std::invalid_argument(fmt::format("mode shapes: {} modes asked, the table has {}", modes, fe.modeCount()));
  // Sites in the planform (file x, file y): points closer than 1e-4 of the extent (77 µm for
  // AGARD 445.6) are one site. Those are the upper and lower surface's points above each other,
  // which the table places up to 0.1 mm apart in plan; kept apart they would make the system
  // nearly singular (interpolation error 1e-5 of the peak instead of 1e-10).
  double extent = 0.0;
  for (const auto& p : fe.points) extent = std::max({extent, std::fabs(p[0]), std::fabs(p[1])});
  const double tol = 1e-4 * extent;
  std::vector<PlanePoint> sites;
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < fe.points.size(); ++i) {
    std::size_t s = 0;
    while (s < sites.size() && std::hypot(sites[s][0] - fe.points[i][0], sites[s][1] - fe.points[i][1]) > tol) ++s;
    if (s == sites.size()) {
      sites.push_back({fe.points[i][0], fe.points[i][1]});
      members.emplace_back();
    }
    members[s].push_back(i);
  }
  Eigen::MatrixXd values(static_cast<Eigen::Index>(sites.size()), static_cast<Eigen::Index>(3 * modes));
  for (std::size_t s = 0; s < sites.size(); ++s)
    for (std::size_t m = 0; m < modes; ++m)
      for (int a = 0; a < 3; ++a) {
        double sum = 0.0;
        for (std::size_t i : members[s]) sum += fe.shapes[m][i][a];
        values(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(3 * m + a)) = sum / members[s].size();
      }
  spline_ = std::make_unique<SurfaceSpline>(sites, values);
}

ModeShapes ModeTransfer::at(const std::vector<Vec3>& targets) const {
  std::vector<PointField> shapes(modes_, PointField(targets.size()));
  for (std::size_t t = 0; t < targets.size(); ++t) {
    // aeromol (x, y, z) in root chords -> file planform (x, y) in its unit.
    const Eigen::VectorXd f = (*spline_)({targets[t][0] * unit_, targets[t][2] * unit_});
    for (std::size_t m = 0; m < modes_; ++m) {
      const Eigen::Index c = static_cast<Eigen::Index>(3 * m);
      shapes[m][t] = {f(c) / unit_, f(c + 2) / unit_, f(c + 1) / unit_};  // file (dX, dY, dZ) -> (dx, dz, dy)
    }
  }
  return ModeShapes(std::move(shapes));
}

ModeShapes interpolateModes(const FiniteElementModes& fe, std::size_t modes, double unit,
                            const std::vector<Vec3>& targets) {
  return ModeTransfer(fe, modes, unit).at(targets);
}

}  // namespace aeromol::structure
