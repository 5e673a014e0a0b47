#pragma once
// Perfect-gas state conversions. Nondimensionalization as CFL3D: rho_inf = 1, a_inf = 1, so
// p_inf = 1/gamma, |u_inf| = M_inf, time in c/a_inf, lengths in chords.
// Primitive W = (rho, u, v[, w], p); conserved U = (rho, rho u, rho v[, rho w], E); Nv = Dim + 2.
#include "flow/Scalar.hpp"

#include <array>

namespace aeromol::flow {

template <int Dim> constexpr int numVars() { return Dim + 2; }

template <int Dim, class T> inline void consToPrim(const T* U, double gamma, T* W) {
  const T rho = U[0];
  T ke = T(0.0);
  W[0] = rho;
  for (int d = 0; d < Dim; ++d) {
    W[1 + d] = U[1 + d] / rho;
    ke += U[1 + d] * W[1 + d];
  }
  W[Dim + 1] = (gamma - 1.0) * (U[Dim + 1] - 0.5 * ke);
}

template <int Dim, class T> inline void primToCons(const T* W, double gamma, T* U) {
  T q2 = T(0.0);
  U[0] = W[0];
  for (int d = 0; d < Dim; ++d) {
    U[1 + d] = W[0] * W[1 + d];
    q2 += W[1 + d] * W[1 + d];
  }
  U[Dim + 1] = W[Dim + 1] / (gamma - 1.0) + 0.5 * W[0] * q2;
}

// Free stream: rho = 1, a = 1, velocity M (cos a cos b, sin a cos b, sin b) in the x-y(-z) axes.
struct FreeStream {
  double mach = 0.8;
  double alpha_deg = 0.0;
  double gamma = 1.4;

  double pressure() const { return 1.0 / gamma; }
  double dynamicPressure() const { return 0.5 * mach * mach; }
  std::array<double, 3> velocity() const;
  template <int Dim> std::array<double, Dim + 2> primitive() const {
    std::array<double, Dim + 2> w{};
    const auto v = velocity();
    w[0] = 1.0;
    for (int d = 0; d < Dim; ++d) w[1 + d] = v[d];
    w[Dim + 1] = pressure();
    return w;
  }
};

}  // namespace aeromol::flow
