#pragma once
// The numerics of the time-step convergence and coupling studies: the error of a run's modal
// history against a reference run on a finer step (sampled where the time levels coincide), the
// observed order between two steps, and Richardson extrapolation of a quantity to dt -> 0.
#include <vector>

namespace aeromol::analysis {

// max_k |q_i(t_k) - q_ref,i(t_k)| / max |q_ref,i| per mode i, over the levels t_k of the run that
// are also levels of the reference (whose step is dt_ref); `matched` gets how many levels were
// compared. q[i] and q_ref[i] are the histories of mode i. NaN for a mode whose reference is zero.
std::vector<double> relativeHistoryErrors(const std::vector<double>& t, const std::vector<std::vector<double>>& q,
                                          const std::vector<double>& t_ref,
                                          const std::vector<std::vector<double>>& q_ref, std::size_t& matched);

// log(e_coarse / e_fine) / log(h_coarse / h_fine); NaN unless both errors are positive.
double observedOrder(double e_coarse, double e_fine, double h_coarse, double h_fine);

// f_fine + (f_fine - f_coarse) / ((h_coarse / h_fine)^p - 1): the dt -> 0 limit of a quantity
// whose error is C h^p.
double richardson(double f_coarse, double f_fine, double h_coarse, double h_fine, double p);

}  // namespace aeromol::analysis
