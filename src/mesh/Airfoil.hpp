#pragma once
// Airfoil sections for the built-in mesh generator: half-thickness and camber as smooth functions
// of x/c in [0, 1]. NACA 4-digit sections use the closed-form thickness law with the closed
// trailing edge (coefficient -0.1036) so that the C-mesh wake cut starts at a single point;
// tabulated sections (NACA 64A010, 65A004) are interpolated by a cubic spline in sqrt(x), which
// resolves the finite nose radius, and closed by subtracting the linear ramp x * y_te.
#include <string>
#include <vector>

namespace aeromol::mesh {

class Airfoil {
public:
  // name: "naca" + 4 digits, "naca64a010", "naca65a004" (TN 3047) or "naca65a004-agard765". data_dir
  // holds the ordinate tables.
  static Airfoil byName(const std::string& name, const std::string& data_dir);
  static Airfoil fromTable(const std::string& name, const std::vector<double>& x, const std::vector<double>& y);

  const std::string& name() const { return name_; }
  double upper(double x) const { return camber(x) + thickness(x); }
  double lower(double x) const { return camber(x) - thickness(x); }
  double thickness(double x) const;  // half thickness, closed at x = 1
  double camber(double x) const;

private:
  std::string name_;
  // NACA 4-digit parameters (used when table is empty)
  double m_ = 0.0, p_ = 0.0, t_ = 0.12;
  // Natural cubic spline of y(s), s = sqrt(x)
  std::vector<double> s_, y_, y2_;
  double y_te_ = 0.0;
};

}  // namespace aeromol::mesh
