#include "analysis/Spectral.hpp"

#include <fftw3.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace aeromol::analysis {

std::complex<double> firstHarmonic(const std::vector<double>& f, double t0, double dt, double omega) {
  if (f.size() < 3) throw std::invalid_argument("firstHarmonic: need at least 3 samples");
  const std::size_t n = f.size() - 1;
  const double T = n * dt;
  std::complex<double> s(0.0, 0.0);
  for (std::size_t k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 0.5 : 1.0;
    const double t = t0 + k * dt;
    s += w * f[k] * std::complex<double>(std::cos(omega * t), -std::sin(omega * t));
  }
  return s * (2.0 * dt / T);
}

TransferFunction transferFunction(const std::vector<double>& x, const std::vector<double>& y, double dt,
                                  std::size_t n_fft) {
  if (x.size() != y.size() || x.empty()) throw std::invalid_argument("transferFunction: sizes");
  if (n_fft == 0) {
    n_fft = 1;
    while (n_fft < 2 * x.size()) n_fft <<= 1;
  }
  if (n_fft < x.size()) throw std::invalid_argument("transferFunction: n_fft shorter than the signal");
  const std::size_t nc = n_fft / 2 + 1;
  // RAII for FFTW buffers and plan.
  struct Free {
    void operator()(void* p) const { fftw_free(p); }
  };
  std::unique_ptr<double, Free> in(static_cast<double*>(fftw_malloc(sizeof(double) * n_fft)));
  std::unique_ptr<fftw_complex, Free> out(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * nc)));
  const fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(n_fft), in.get(), out.get(), FFTW_ESTIMATE);
  auto transform = [&](const std::vector<double>& s) {
    for (std::size_t i = 0; i < n_fft; ++i) in.get()[i] = i < s.size() ? s[i] : 0.0;
    fftw_execute(plan);
    std::vector<std::complex<double>> r(nc);
    for (std::size_t k = 0; k < nc; ++k) r[k] = std::complex<double>(out.get()[k][0], out.get()[k][1]) * dt;
    return r;
  };
  const auto X = transform(x), Y = transform(y);
  fftw_destroy_plan(plan);
  TransferFunction tf;
  tf.omega.resize(nc);
  tf.value.resize(nc);
  tf.input_magnitude.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    tf.omega[k] = 2.0 * M_PI * k / (n_fft * dt);
    tf.value[k] = Y[k] / X[k];
    tf.input_magnitude[k] = std::abs(X[k]);
  }
  return tf;
}

double GaussianPulse::value(double t) const {
  const double s = (t - center) / width;
  return amplitude * std::exp(-s * s);
}

double GaussianPulse::rate(double t) const {
  const double s = (t - center) / width;
  return -2.0 * s / width * amplitude * std::exp(-s * s);
}

}  // namespace aeromol::analysis
