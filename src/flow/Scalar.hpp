#pragma once
// Scalar helpers that let the residual be evaluated in double or in std::complex<double>.
// The complex instantiation gives exact Jacobian columns by the complex-step method
// (dR/dU · e = Im R(U + i h e) / h with h = 1e-30: no subtractive cancellation), so every branch
// decides on the real part and every non-analytic function (abs, min, max, sign) is written here.
#include <cmath>
#include <complex>

namespace aeromol::flow {

using Complex = std::complex<double>;

inline double re(double x) { return x; }
inline double re(const Complex& x) { return x.real(); }

// |x| continued analytically: sign(Re x) * x.
inline double cabs(double x) { return std::fabs(x); }
inline Complex cabs(const Complex& x) { return x.real() < 0.0 ? -x : x; }

template <class T> inline T cmin(const T& a, const T& b) { return re(a) <= re(b) ? a : b; }
template <class T> inline T cmax(const T& a, const T& b) { return re(a) >= re(b) ? a : b; }
template <class T> inline T csqrt(const T& x) {
  using std::sqrt;
  return sqrt(x);
}

}  // namespace aeromol::flow
