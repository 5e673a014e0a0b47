#include "analysis/StudyNumerics.hpp"

#include <algorithm>
#include <cmath>

namespace aeromol::analysis {

std::vector<double> relativeHistoryErrors(const std::vector<double>& t, const std::vector<std::vector<double>>& q,
                                          const std::vector<double>& t_ref,
                                          const std::vector<std::vector<double>>& q_ref, std::size_t& matched) {
  matched = 0;
  std::vector<double> err(q.size(), 0.0);
  if (t.empty() || t_ref.empty()) return err;
  const double dt_ref = t_ref.size() > 1 ? t_ref[1] - t_ref[0] : 1.0;
  for (std::size_t i = 0; i < q.size() && i < q_ref.size(); ++i) {
    double peak = 0.0, worst = 0.0;
    for (double v : q_ref[i]) peak = std::max(peak, std::fabs(v));
    for (std::size_t k = 0; k < t.size(); ++k) {
      const auto kr = static_cast<std::size_t>(std::llround(t[k] / dt_ref));
      if (kr >= t_ref.size() || std::fabs(t_ref[kr] - t[k]) > 1e-9 * (1.0 + t[k])) continue;
      worst = std::max(worst, std::fabs(q[i][k] - q_ref[i][kr]));
      if (i == 0) ++matched;
    }
    err[i] = peak > 0 ? worst / peak : NAN;
  }
  return err;
}

double observedOrder(double e_coarse, double e_fine, double h_coarse, double h_fine) {
  if (!(e_coarse > 0) || !(e_fine > 0)) return NAN;
  return std::log(e_coarse / e_fine) / std::log(h_coarse / h_fine);
}

double richardson(double f_coarse, double f_fine, double h_coarse, double h_fine, double p) {
  const double factor = std::pow(h_coarse / h_fine, p) - 1.0;
  return f_fine + (f_fine - f_coarse) / factor;
}

}  // namespace aeromol::analysis
