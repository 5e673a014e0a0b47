#pragma once
// Signal processing for generalized aerodynamic forces (paper: "Pulse Transfer-Function
// Analysis" and harmonic oscillation):
//  - the first Fourier harmonic of a sampled periodic response over one period (harmonic GAFs);
//  - the transfer function H(ω) = Y(ω)/X(ω) of a sampled input/response pair by FFT (FFTW),
//    valid where the input spectrum is not negligible (pulse GAFs, one flow run per mode);
//  - the smooth pulse used as motion input.
#include <complex>
#include <vector>

namespace aeromol::analysis {

// (2/T) ∫ f(t) e^{-iωt} dt over [t0, t0 + T], T = 2π/ω, by the trapezoidal rule on uniform samples
// f[n] = f(t0 + n dt), n = 0..N, with N dt = T (the rule is spectrally accurate for periodic f).
// For f = a cos(ωt) + b sin(ωt) + c it returns a - i b.
std::complex<double> firstHarmonic(const std::vector<double>& f, double t0, double dt, double omega);

struct TransferFunction {
  std::vector<double> omega;                // angular frequencies k 2π/(n dt), k = 0..n/2
  std::vector<std::complex<double>> value;  // Y/X
  std::vector<double> input_magnitude;      // |X| (to judge where H is meaningful)
};

// x, y sampled at the same uniform dt from t = 0; both zero-padded to n_fft (>= size, 0: the
// next power of two at least twice the length). Uses the continuous-time convention
// X(ω) = Σ x[n] e^{-iω n dt} dt, so H is independent of dt and padding.
TransferFunction transferFunction(const std::vector<double>& x, const std::vector<double>& y, double dt,
                                  std::size_t n_fft = 0);

// Smooth exponentially shaped pulse a(t) = A exp(-((t - t0)/w)^2) and its rate.
struct GaussianPulse {
  double amplitude = 1.0, center = 0.0, width = 1.0;
  double value(double t) const;
  double rate(double t) const;
};

}  // namespace aeromol::analysis
