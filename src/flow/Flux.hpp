#pragma once
// Inviscid numerical fluxes through one face of a (possibly moving) cell, in generalized
// coordinates: the face enters through its area vector S (the integrated metrics of eq. (1)) and
// its grid flux  g = ∫ x_t·n dS, so the relative normal velocity is  u·n - g/|S|.
// All functions return the flux integrated over the face (i.e. multiplied by |S|).
#include "base/NameTable.hpp"
#include "flow/Gas.hpp"

#include <cmath>

namespace aeromol::flow {

enum class FluxScheme { VanLeer, Roe };
inline const NameTable<FluxScheme>& fluxSchemeNames() {
  static const NameTable<FluxScheme> t{{FluxScheme::VanLeer, "van-leer"}, {FluxScheme::Roe, "roe"}};
  return t;
}

template <int Dim> struct FaceGeometry {
  double n[Dim];  // unit normal
  double area;    // |S|
  double vn;      // normal grid speed g/|S|
  static FaceGeometry make(const double* S, double grid_flux) {
    FaceGeometry f;
    double s2 = 0.0;
    for (int d = 0; d < Dim; ++d) s2 += S[d] * S[d];
    f.area = std::sqrt(s2);
    for (int d = 0; d < Dim; ++d) f.n[d] = S[d] / f.area;
    f.vn = grid_flux / f.area;
    return f;
  }
};

// Physical flux F·n: mass rho*Ur, momentum rho u Ur + p n, energy E Ur + p (u·n), Ur = u·n - vn.
template <int Dim, class T> inline void physicalFlux(const T* W, const FaceGeometry<Dim>& f, double gamma, T* F) {
  const T rho = W[0], p = W[Dim + 1];
  T un = T(0.0), q2 = T(0.0);
  for (int d = 0; d < Dim; ++d) {
    un += W[1 + d] * f.n[d];
    q2 += W[1 + d] * W[1 + d];
  }
  const T ur = un - f.vn;
  const T E = p / (gamma - 1.0) + 0.5 * rho * q2;
  F[0] = rho * ur;
  for (int d = 0; d < Dim; ++d) F[1 + d] = rho * W[1 + d] * ur + p * f.n[d];
  F[Dim + 1] = E * ur + p * un;
}

// Van Leer split flux F^+ (sign = +1) or F^- (sign = -1) for moving grids (Anderson, Thomas &
// Rumsey, ref. 13 of the paper): the Mach number is the relative one, and the energy flux carries
// the extra grid-speed term  vn (-Ur ± 2a)/gamma  so that F^+ + F^- = F exactly.
template <int Dim, class T>
inline void vanLeerSplit(const T* W, const FaceGeometry<Dim>& f, double gamma, double sign, T* F) {
  const T rho = W[0], p = W[Dim + 1];
  const T a = csqrt(gamma * p / rho);
  T un = T(0.0), q2 = T(0.0);
  for (int d = 0; d < Dim; ++d) {
    un += W[1 + d] * f.n[d];
    q2 += W[1 + d] * W[1 + d];
  }
  const T ur = un - f.vn;
  const T mach = ur / a;
  if (re(mach) >= 1.0) {
    if (sign > 0)
      physicalFlux<Dim>(W, f, gamma, F);
    else
      for (int v = 0; v < Dim + 2; ++v) F[v] = T(0.0);
    return;
  }
  if (re(mach) <= -1.0) {
    if (sign < 0)
      physicalFlux<Dim>(W, f, gamma, F);
    else
      for (int v = 0; v < Dim + 2; ++v) F[v] = T(0.0);
    return;
  }
  const T fm = sign * 0.25 * rho * a * (mach + sign) * (mach + sign);
  const T pn = (-ur + sign * 2.0 * a) / gamma;  // pressure-like normal term
  F[0] = fm;
  for (int d = 0; d < Dim; ++d) F[1 + d] = fm * (W[1 + d] + f.n[d] * pn);
  const T t = (gamma - 1.0) * ur + sign * 2.0 * a;
  F[Dim + 1] = fm * (t * t / (2.0 * (gamma * gamma - 1.0)) + 0.5 * (q2 - ur * ur) + f.vn * pn);
}

template <int Dim, class T>
inline void vanLeerFlux(const T* WL, const T* WR, const FaceGeometry<Dim>& f, double gamma, T* F) {
  T Fp[Dim + 2], Fm[Dim + 2];
  vanLeerSplit<Dim>(WL, f, gamma, +1.0, Fp);
  vanLeerSplit<Dim>(WR, f, gamma, -1.0, Fm);
  for (int v = 0; v < Dim + 2; ++v) F[v] = (Fp[v] + Fm[v]) * f.area;
}

// Roe flux-difference splitting with Harten's entropy fix of width  eps (|Ur| + a).
template <int Dim, class T>
inline void roeFlux(const T* WL, const T* WR, const FaceGeometry<Dim>& f, double gamma, double eps, T* F) {
  T FL[Dim + 2], FR[Dim + 2];
  physicalFlux<Dim>(WL, f, gamma, FL);
  physicalFlux<Dim>(WR, f, gamma, FR);
  const T rl = WL[0], rr = WR[0], pl = WL[Dim + 1], pr = WR[Dim + 1];
  const T sl = csqrt(rl), sr = csqrt(rr);
  T q2l = T(0.0), q2r = T(0.0);
  for (int d = 0; d < Dim; ++d) {
    q2l += WL[1 + d] * WL[1 + d];
    q2r += WR[1 + d] * WR[1 + d];
  }
  const T Hl = gamma / (gamma - 1.0) * pl / rl + 0.5 * q2l;
  const T Hr = gamma / (gamma - 1.0) * pr / rr + 0.5 * q2r;
  const T wsum = sl + sr;
  T u[Dim];
  T q2 = T(0.0), un = T(0.0), dun = T(0.0);
  for (int d = 0; d < Dim; ++d) {
    u[d] = (sl * WL[1 + d] + sr * WR[1 + d]) / wsum;
    q2 += u[d] * u[d];
    un += u[d] * f.n[d];
    dun += (WR[1 + d] - WL[1 + d]) * f.n[d];
  }
  const T H = (sl * Hl + sr * Hr) / wsum;
  const T rho = sl * sr;
  const T a2 = (gamma - 1.0) * (H - 0.5 * q2);
  const T a = csqrt(a2);
  const T ur = un - f.vn;
  const T dp = pr - pl, drho = rr - rl;
  const T delta = eps * (cabs(ur) + a);
  auto fixed = [&](const T& lam) {
    const T l = cabs(lam);
    if (re(l) < re(delta) && re(delta) > 0.0) return (lam * lam + delta * delta) / (2.0 * delta);
    return l;
  };
  const T l1 = fixed(ur - a), l2 = fixed(ur), l3 = fixed(ur + a);
  const T a1 = l1 * (dp - rho * a * dun) / (2.0 * a2);
  const T a3 = l3 * (dp + rho * a * dun) / (2.0 * a2);
  const T a2e = l2 * (drho - dp / a2);
  T D[Dim + 2];
  D[0] = a1 + a2e + a3;
  T udu = T(0.0);
  for (int d = 0; d < Dim; ++d) {
    const T du = WR[1 + d] - WL[1 + d];
    udu += u[d] * du;
    D[1 + d] = a1 * (u[d] - a * f.n[d]) + a2e * u[d] + a3 * (u[d] + a * f.n[d]) + l2 * rho * (du - dun * f.n[d]);
  }
  D[Dim + 1] = a1 * (H - a * un) + a2e * 0.5 * q2 + a3 * (H + a * un) + l2 * rho * (udu - un * dun);
  for (int v = 0; v < Dim + 2; ++v) F[v] = (0.5 * (FL[v] + FR[v]) - 0.5 * D[v]) * f.area;
}

}  // namespace aeromol::flow
