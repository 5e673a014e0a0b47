#pragma once
// The flutter engineer's methods on tabulated generalized aerodynamic forces: p-k and g
// (docs/linear-flutter.md, "p-k and g methods").
//
// A table holds Gamma(i w) (analysis/LinearFlutter.hpp: C_Q per unit (q, q') of the harmonic motion
// e^{i w t}, flow units) at frequencies w_0 < ... < w_n, and optionally dGamma/dw; between them it
// is interpolated by cubic Hermite polynomials (derivatives from the table, or by finite
// differences of it). The structural rows are those of the linear analysis.
//  - p-k (Hassig): lambda with D_pk(lambda) s = 0, D_pk = lambda I - A - L Gamma(i Im lambda): the
//    forces of undamped harmonic motion at the eigenvalue's frequency, whatever its damping.
//  - g (Chen 2000, "damping perturbation"): Gamma(sigma + i w) ~ Gamma(i w) + sigma Gamma'(i w),
//    the first-order expansion off the axis (Gamma' = dGamma/dlambda = -i dGamma/dw).
// Both are exact where sigma = 0, so their flutter points are the eigenvalue method's up to the
// table's interpolation error; off the axis their damping is an approximation (the g method's
// to first order in sigma). Each is an AeroTransfer, so the root locus and the crossings are the
// linear analysis's (linearFlutter on a model).
#include "analysis/LinearFlutter.hpp"

#include <string>
#include <utility>
#include <vector>

namespace aeromol::analysis {

struct GafTable {
  std::vector<double> omega;             // flow units, ascending, >= 0
  std::vector<Eigen::MatrixXcd> gamma;   // Gamma(i omega), m x 2m each
  std::vector<Eigen::MatrixXcd> dgamma;  // dGamma/domega at the same points; empty: finite differences
  std::size_t modeCount() const { return gamma.empty() ? 0 : static_cast<std::size_t>(gamma.front().rows()); }
  void validate() const;  // throws std::invalid_argument naming what is wrong
  // Gamma(i w) and dGamma/dw by cubic Hermite interpolation; w outside the table throws
  // std::runtime_error naming it.
  std::pair<Eigen::MatrixXcd, Eigen::MatrixXcd> at(double w) const;
};

// Gamma and dGamma/dw of `model` at the frequencies (the linear frequency-domain GAFs).
GafTable tabulateForces(AeroTransfer& model, const std::vector<double>& omega);

// The table as CSV: omega, reduced frequency k = omega / (2 M) (k = omega_dim b / U), then the real
// and imaginary parts of every Gamma_ij and dGamma_ij/domega. And back (a table from elsewhere, e.g.
// harmonic runs; the dGamma columns may be omitted).
void writeGafTable(const std::string& path, const GafTable& table, double mach);
GafTable readGafTable(const std::string& path);

// One table from GAF files computed elsewhere (flutter.gaf_tables; docs/linear-flutter.md):
//  - a flutter run's gaf_table.csv, Gamma in the case's own modes (the only file then);
//  - or tables of the section's plunge and pitch forces A_ij(k) (docs/gaf.md: plunge up per chord,
//    pitch nose up per radian about the axis of `plunge_pitch`; lift and moment coefficients): the
//    forced and pulse analyses' gaf.csv (a `mode` column, 1 plunge, 2 pitch), a pulse run's
//    transfer_plunge*.csv and transfer_pitch*.csv (the mode from the file name), the flutter
//    analysis' gaf_plunge_pitch.csv. Rows from all files are merged; the table keeps the reduced
//    frequencies at which both modes are given (at least four), at omega = 2 M k.
// With q = C xi (C = plunge_pitch, sectionPlungePitchBasis) the plunge/pitch forces A = C^T H C
// give the modal ones H = C^-T A C^-1, the forces of harmonic motion q e^{i w t}; they are
// stored as Gamma = [H, 0] (the q' columns zero: Gamma s = H q for s = [q; i w q]), and dGamma/dw
// by finite differences of the table. plunge_pitch null (the wing): only gaf_table.csv files.
// Throws std::invalid_argument naming the file and what is wrong.
struct GafTableSource {
  GafTable table;
  std::string format;  // "modal" or "plunge-pitch"
  std::vector<double> k;  // the reduced frequencies kept
};
GafTableSource readGafTables(const std::vector<std::string>& paths, double mach, const Eigen::MatrixXd* plunge_pitch);

enum class TabulatedMethod { PK, G };
const char* methodName(TabulatedMethod m);  // "p-k", "g"

class TabulatedAeroTransfer final : public AeroTransfer {
public:
  TabulatedAeroTransfer(const GafTable& table, TabulatedMethod method) : table_(table), method_(method) {}
  // gamma as above; dgamma = Gamma'(i Im lambda), the derivative along the axis (the methods'
  // forces are not analytic in lambda, so Newton converges linearly off the axis).
  Transfer evaluate(Complex lambda, bool derivative) override;

private:
  const GafTable& table_;
  TabulatedMethod method_;
};

}  // namespace aeromol::analysis
