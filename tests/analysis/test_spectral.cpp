#define BOOST_TEST_MODULE spectral
#include <boost/test/unit_test.hpp>

#include "analysis/Spectral.hpp"

#include <cmath>
#include <complex>

using namespace aeromol::analysis;

BOOST_AUTO_TEST_CASE(first_harmonic_of_a_shifted_sinusoid) {
  const double omega = 1.7, a = 0.3, b = -1.2, c = 5.0;
  const int n = 64;
  const double T = 2.0 * M_PI / omega, dt = T / n, t0 = 3.0 * T + 0.1;
  std::vector<double> f(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k * dt;
    f[k] = a * std::cos(omega * t) + b * std::sin(omega * t) + c + 0.2 * std::cos(2.0 * omega * t);
  }
  const auto h = firstHarmonic(f, t0, dt, omega);
  BOOST_TEST(std::fabs(h.real() - a) < 1e-13);
  BOOST_TEST(std::fabs(h.imag() + b) < 1e-13);
}

// Damped oscillator y'' + 2 z w0 y' + w0^2 y = w0^2 x driven by a Gaussian pulse: the transfer
// function from the FFT of the sampled input and response matches H = w0^2/(w0^2 - w^2 + 2i z w0 w)
// wherever the pulse has energy.
BOOST_AUTO_TEST_CASE(transfer_function_of_a_damped_oscillator) {
  const double w0 = 2.0, z = 0.1, dt = 0.01;
  const GaussianPulse pulse{0.01, 2.0, 0.3};
  const int n = 12000;  // response decays to e^{-z w0 t} ~ 4e-11 by t = 120
  std::vector<double> x(n), y(n);
  double q = 0.0, v = 0.0;
  auto rhs = [&](double t, double q_, double v_, double& dq, double& dv) {
    dq = v_;
    dv = w0 * w0 * (pulse.value(t) - q_) - 2.0 * z * w0 * v_;
  };
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    x[k] = pulse.value(t);
    y[k] = q;
    double k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v;  // classical RK4
    rhs(t, q, v, k1q, k1v);
    rhs(t + dt / 2, q + dt / 2 * k1q, v + dt / 2 * k1v, k2q, k2v);
    rhs(t + dt / 2, q + dt / 2 * k2q, v + dt / 2 * k2v, k3q, k3v);
    rhs(t + dt, q + dt * k3q, v + dt * k3v, k4q, k4v);
    q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  const auto tf = transferFunction(x, y, dt);
  double worst = 0.0;
  int checked = 0;
  for (std::size_t k = 0; k < tf.omega.size(); ++k) {
    const double w = tf.omega[k];
    if (w > 6.0) break;  // pulse spectrum exp(-(w*0.3/2)^2) ~ 1e-2 there
    const std::complex<double> exact = w0 * w0 / std::complex<double>(w0 * w0 - w * w, 2.0 * z * w0 * w);
    worst = std::max(worst, std::abs(tf.value[k] - exact) / std::abs(exact));
    ++checked;
  }
  BOOST_TEST(checked > 50);
  BOOST_TEST(worst < 1e-4);
}

BOOST_AUTO_TEST_CASE(gaussian_pulse_rate_is_the_derivative) {
  const GaussianPulse p{0.5, 1.0, 0.4};
  for (double t : {0.2, 0.9, 1.3, 2.0}) {
    const double h = 1e-6;
    BOOST_TEST(std::fabs(p.rate(t) - (p.value(t + h) - p.value(t - h)) / (2 * h)) < 1e-8);
  }
}
