#define BOOST_TEST_MODULE flux
#include <boost/test/unit_test.hpp>

// Properties of the inviscid face fluxes (flow/Flux.hpp) that hold for any valid state, any face
// orientation and any grid speed: consistency, the van Leer splitting identity, rotational
// invariance, conservation (antisymmetry), Roe's supersonic upwinding and complex-step derivatives.

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <random>

#include "flow/Flux.hpp"
#include "flow/Gas.hpp"

using namespace aeromol::flow;

namespace {

constexpr double kGamma = 1.4;

template <int Dim> using State = std::array<double, Dim + 2>;

// A random valid primitive state: density and pressure bounded away from zero, |u| up to ~2.
template <int Dim> State<Dim> randomState(std::mt19937& rng) {
  std::uniform_real_distribution<double> rho(0.3, 3.0), u(-1.5, 1.5), p(0.2, 2.5);
  State<Dim> w{};
  w[0] = rho(rng);
  for (int d = 0; d < Dim; ++d) w[1 + d] = u(rng);
  w[Dim + 1] = p(rng) / kGamma;
  return w;
}

// A random face area vector (not normalized, |S| in [0.1, 3]).
template <int Dim> std::array<double, Dim> randomAreaVector(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> len(0.1, 3.0);
  std::array<double, Dim> s{};
  double n2 = 0.0;
  do {
    n2 = 0.0;
    for (int d = 0; d < Dim; ++d) {
      s[d] = g(rng);
      n2 += s[d] * s[d];
    }
  } while (n2 < 1e-6);
  const double scale = len(rng) / std::sqrt(n2);
  for (int d = 0; d < Dim; ++d) s[d] *= scale;
  return s;
}

double randomGridFlux(std::mt19937& rng, double area) {
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  double g = 0.0;
  while (std::fabs(g) < 0.05 * area) g = v(rng) * area;  // nonzero grid speed
  return g;
}

template <int Dim> double soundSpeed(const State<Dim>& w) { return std::sqrt(kGamma * w[Dim + 1] / w[0]); }

template <int Dim> double normalVelocity(const State<Dim>& w, const FaceGeometry<Dim>& f) {
  double un = 0.0;
  for (int d = 0; d < Dim; ++d) un += w[1 + d] * f.n[d];
  return un;
}

template <int Dim> double maxAbs(const State<Dim>& a) {
  double m = 0.0;
  for (double v : a) m = std::max(m, std::fabs(v));
  return m;
}

template <int Dim> double maxDiff(const State<Dim>& a, const State<Dim>& b) {
  double m = 0.0;
  for (int v = 0; v < Dim + 2; ++v) m = std::max(m, std::fabs(a[v] - b[v]));
  return m;
}

template <int Dim>
State<Dim> flux(FluxScheme s, const State<Dim>& wl, const State<Dim>& wr, const FaceGeometry<Dim>& f,
                double eps = 0.05) {
  State<Dim> F{};
  if (s == FluxScheme::VanLeer)
    vanLeerFlux<Dim>(wl.data(), wr.data(), f, kGamma, F.data());
  else
    roeFlux<Dim>(wl.data(), wr.data(), f, kGamma, eps, F.data());
  return F;
}

template <int Dim> State<Dim> physical(const State<Dim>& w, const FaceGeometry<Dim>& f) {
  State<Dim> F{};
  physicalFlux<Dim>(w.data(), f, kGamma, F.data());
  return F;
}

template <int Dim> State<Dim> split(const State<Dim>& w, const FaceGeometry<Dim>& f, double sign) {
  State<Dim> F{};
  vanLeerSplit<Dim>(w.data(), f, kGamma, sign, F.data());
  return F;
}

// A natural magnitude of the flux of state w through a face: |S| (rho (|u|+a)^2 + p) (|u| + a + |vn|)
// bounds every term of every flux formula used here.
template <int Dim> double fluxScale(const State<Dim>& w, const FaceGeometry<Dim>& f) {
  double q2 = 0.0;
  for (int d = 0; d < Dim; ++d) q2 += w[1 + d] * w[1 + d];
  const double c = std::sqrt(q2) + soundSpeed<Dim>(w) + std::fabs(f.vn);
  return f.area * (w[0] * c * c + w[Dim + 1]) * (1.0 + c);
}

// Random rotation matrix (det +1).
template <int Dim> std::array<std::array<double, Dim>, Dim> randomRotation(std::mt19937& rng) {
  std::array<std::array<double, Dim>, Dim> Q{};
  if constexpr (Dim == 2) {
    std::uniform_real_distribution<double> ang(-M_PI, M_PI);
    const double t = ang(rng);
    Q[0] = {std::cos(t), -std::sin(t)};
    Q[1] = {std::sin(t), std::cos(t)};
  } else {
    // Unit quaternion -> rotation matrix.
    std::normal_distribution<double> g(0.0, 1.0);
    double q[4], n = 0.0;
    for (double& c : q) {
      c = g(rng);
      n += c * c;
    }
    n = std::sqrt(n);
    for (double& c : q) c /= n;
    const double a = q[0], b = q[1], c = q[2], d = q[3];
    Q[0] = {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)};
    Q[1] = {2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)};
    Q[2] = {2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d};
  }
  return Q;
}

template <int Dim, class V> V rotate(const std::array<std::array<double, Dim>, Dim>& Q, const V& x, int offset) {
  V y = x;
  for (int r = 0; r < Dim; ++r) {
    double s = 0.0;
    for (int c = 0; c < Dim; ++c) s += Q[r][c] * x[offset + c];
    y[offset + r] = s;
  }
  return y;
}

const FluxScheme kSchemes[] = {FluxScheme::VanLeer, FluxScheme::Roe};
const char* name(FluxScheme s) { return s == FluxScheme::VanLeer ? "van Leer" : "Roe"; }

// ---------------------------------------------------------------------------------------------

template <int Dim> void checkConsistency(unsigned seed) {
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto w = randomState<Dim>(rng);
    const auto S = randomAreaVector<Dim>(rng);
    double area = 0.0;
    for (double s : S) area += s * s;
    area = std::sqrt(area);
    const auto f = FaceGeometry<Dim>::make(S.data(), randomGridFlux(rng, area));
    State<Dim> exact = physical<Dim>(w, f);
    for (double& v : exact) v *= f.area;
    for (FluxScheme s : kSchemes) {
      const auto F = flux<Dim>(s, w, w, f);
      // Relative to the largest component of the exact flux.
      const double err = maxDiff<Dim>(F, exact) / std::max(maxAbs<Dim>(exact), 1e-300);
      worst = std::max(worst, err);
      BOOST_TEST_CONTEXT(name(s) << " Dim " << Dim << " trial " << trial) { BOOST_TEST(err <= 1e-13); }
    }
  }
  BOOST_TEST_MESSAGE("consistency Dim " << Dim << ": worst relative error " << worst);
}

BOOST_AUTO_TEST_CASE(consistency_2d) { checkConsistency<2>(11); }
BOOST_AUTO_TEST_CASE(consistency_3d) { checkConsistency<3>(12); }

// F(W, W) must also reproduce the physical flux component by component (relative to each
// component when it is not tiny), checked on states with well-separated magnitudes.
BOOST_AUTO_TEST_CASE(consistency_componentwise_roe_exact) {
  // For W_L == W_R the Roe dissipation vanishes identically: the result is 0.5 (F + F) |S|.
  std::mt19937 rng(13);
  for (int trial = 0; trial < 500; ++trial) {
    const auto w = randomState<2>(rng);
    const auto S = randomAreaVector<2>(rng);
    const auto f = FaceGeometry<2>::make(S.data(), randomGridFlux(rng, std::hypot(S[0], S[1])));
    const auto F = flux<2>(FluxScheme::Roe, w, w, f);
    const auto P = physical<2>(w, f);
    for (int v = 0; v < 4; ++v)
      BOOST_TEST(std::fabs(F[v] - P[v] * f.area) <= 4e-16 * std::fabs(P[v] * f.area) + 1e-300);
  }
}

// ---------------------------------------------------------------------------------------------

template <int Dim> void checkSplitSum(unsigned seed) {
  std::mt19937 rng(seed);
  // Relative Mach numbers (set through the grid speed): subsonic, supersonic both ways, |M| = 1
  // exactly and just either side of it.
  const double machs[] = {0.0,         0.3,          -0.7,         0.999, -0.999, 1.0, -1.0, 1.0 - 1e-12,
                          1.0 + 1e-12, -1.0 + 1e-12, -1.0 - 1e-12, 1.001, -1.001, 1.7, -2.5, 4.0};
  for (int trial = 0; trial < 200; ++trial) {
    const auto w = randomState<Dim>(rng);
    const auto S = randomAreaVector<Dim>(rng);
    auto f = FaceGeometry<Dim>::make(S.data(), 0.0);
    const double a = soundSpeed<Dim>(w), un = normalVelocity<Dim>(w, f);
    for (double M : machs) {
      f.vn = un - M * a;  // relative normal velocity Ur = M a
      const auto Fp = split<Dim>(w, f, +1.0), Fm = split<Dim>(w, f, -1.0), F = physical<Dim>(w, f);
      const double scale = std::max({maxAbs<Dim>(Fp), maxAbs<Dim>(Fm), maxAbs<Dim>(F)});
      double err = 0.0;
      for (int v = 0; v < Dim + 2; ++v) err = std::max(err, std::fabs(Fp[v] + Fm[v] - F[v]));
      BOOST_TEST_CONTEXT("Dim " << Dim << " trial " << trial << " M " << M) {
        BOOST_TEST(err <= 1e-13 * scale);
        // Upwinding: supersonic relative flow carries everything in one of the split fluxes (M = +-1
        // exactly is left out: Ur / a may then round to either side of 1).
        if (M > 1.0) BOOST_TEST(maxAbs<Dim>(Fm) == 0.0);
        if (M < -1.0) BOOST_TEST(maxAbs<Dim>(Fp) == 0.0);
        // The subsonic mass fluxes have the upwind signs.
        if (std::fabs(M) < 1.0) {
          BOOST_TEST(Fp[0] >= 0.0);
          BOOST_TEST(Fm[0] <= 0.0);
        }
      }
    }
    // Continuity across |M| = 1: the vanishing split flux goes to zero quadratically.
    for (double side : {+1.0, -1.0}) {
      f.vn = un - side * (1.0 - 1e-6) * a;
      const auto Fvanish = split<Dim>(w, f, -side);
      const double scale = fluxScale<Dim>(w, f) / f.area;
      BOOST_TEST(maxAbs<Dim>(Fvanish) <= 1e-10 * scale);
    }
  }
}

BOOST_AUTO_TEST_CASE(van_leer_split_sum_2d) { checkSplitSum<2>(21); }
BOOST_AUTO_TEST_CASE(van_leer_split_sum_3d) { checkSplitSum<3>(22); }

// ---------------------------------------------------------------------------------------------

template <int Dim> void checkRotation(unsigned seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 1000; ++trial) {
    const auto wl = randomState<Dim>(rng), wr = randomState<Dim>(rng);
    const auto S = randomAreaVector<Dim>(rng);
    double area = 0.0;
    for (double s : S) area += s * s;
    area = std::sqrt(area);
    const double g = randomGridFlux(rng, area);
    const auto Q = randomRotation<Dim>(rng);
    const auto f = FaceGeometry<Dim>::make(S.data(), g);
    const auto Sq = rotate<Dim>(Q, S, 0);
    const auto fq = FaceGeometry<Dim>::make(Sq.data(), g);
    const auto wlq = rotate<Dim>(Q, wl, 1), wrq = rotate<Dim>(Q, wr, 1);
    for (FluxScheme s : kSchemes) {
      const auto F = flux<Dim>(s, wl, wr, f);
      const auto Fq = flux<Dim>(s, wlq, wrq, fq);
      const auto expected = rotate<Dim>(Q, F, 1);  // momentum rotates, mass and energy unchanged
      const double scale = std::max(fluxScale<Dim>(wl, f), fluxScale<Dim>(wr, f));
      BOOST_TEST_CONTEXT(name(s) << " Dim " << Dim << " trial " << trial) {
        BOOST_TEST(std::fabs(Fq[0] - F[0]) <= 1e-13 * scale);
        BOOST_TEST(std::fabs(Fq[Dim + 1] - F[Dim + 1]) <= 1e-13 * scale);
        BOOST_TEST(maxDiff<Dim>(Fq, expected) <= 1e-13 * scale);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(rotational_invariance_2d) { checkRotation<2>(31); }
BOOST_AUTO_TEST_CASE(rotational_invariance_3d) { checkRotation<3>(32); }

// ---------------------------------------------------------------------------------------------

template <int Dim> void checkAntisymmetry(unsigned seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 1000; ++trial) {
    const auto wl = randomState<Dim>(rng), wr = randomState<Dim>(rng);
    auto S = randomAreaVector<Dim>(rng);
    double area = 0.0;
    for (double s : S) area += s * s;
    area = std::sqrt(area);
    const double g = randomGridFlux(rng, area);
    const auto f = FaceGeometry<Dim>::make(S.data(), g);
    for (double& s : S) s = -s;
    const auto fr = FaceGeometry<Dim>::make(S.data(), -g);
    for (FluxScheme s : kSchemes) {
      const auto F = flux<Dim>(s, wl, wr, f);
      const auto Fr = flux<Dim>(s, wr, wl, fr);
      const double scale = std::max(fluxScale<Dim>(wl, f), fluxScale<Dim>(wr, f));
      double err = 0.0;
      for (int v = 0; v < Dim + 2; ++v) err = std::max(err, std::fabs(F[v] + Fr[v]));
      BOOST_TEST_CONTEXT(name(s) << " Dim " << Dim << " trial " << trial) { BOOST_TEST(err <= 1e-13 * scale); }
    }
  }
}

BOOST_AUTO_TEST_CASE(antisymmetry_2d) { checkAntisymmetry<2>(41); }
BOOST_AUTO_TEST_CASE(antisymmetry_3d) { checkAntisymmetry<3>(42); }

// ---------------------------------------------------------------------------------------------

// Roe's matrix satisfies F(W_R) - F(W_L) = A_roe (U_R - U_L); when every eigenvalue of the Roe
// average is positive (and outside the entropy fix) the flux is the left physical flux, and the
// right one when every eigenvalue is negative.
template <int Dim> void checkRoeSupersonic(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> mach(0.0, 1.0);
  const double eps = 0.05;
  for (int trial = 0; trial < 1000; ++trial) {
    const auto wl = randomState<Dim>(rng), wr = randomState<Dim>(rng);
    const auto S = randomAreaVector<Dim>(rng);
    auto f = FaceGeometry<Dim>::make(S.data(), 0.0);
    // Roe average (as in the flux) to place the relative Mach number of the average state.
    const double sl = std::sqrt(wl[0]), sr = std::sqrt(wr[0]);
    double q2l = 0, q2r = 0, q2 = 0, un = 0;
    for (int d = 0; d < Dim; ++d) {
      q2l += wl[1 + d] * wl[1 + d];
      q2r += wr[1 + d] * wr[1 + d];
      const double u = (sl * wl[1 + d] + sr * wr[1 + d]) / (sl + sr);
      q2 += u * u;
      un += u * f.n[d];
    }
    const double Hl = kGamma / (kGamma - 1) * wl[Dim + 1] / wl[0] + 0.5 * q2l;
    const double Hr = kGamma / (kGamma - 1) * wr[Dim + 1] / wr[0] + 0.5 * q2r;
    const double H = (sl * Hl + sr * Hr) / (sl + sr);
    const double a = std::sqrt((kGamma - 1) * (H - 0.5 * q2));
    // |Ur| - a > eps (|Ur| + a)  <=>  |M| > (1 + eps) / (1 - eps); keep a margin.
    const double threshold = (1.0 + eps) / (1.0 - eps);
    const double M = threshold * 1.01 + 2.0 * mach(rng);
    const double scale = std::max(fluxScale<Dim>(wl, f), fluxScale<Dim>(wr, f));
    for (double side : {+1.0, -1.0}) {
      f.vn = un - side * M * a;
      const auto F = flux<Dim>(FluxScheme::Roe, wl, wr, f, eps);
      auto up = physical<Dim>(side > 0 ? wl : wr, f);
      for (double& v : up) v *= f.area;
      BOOST_TEST_CONTEXT("Dim " << Dim << " trial " << trial << " M " << side * M) {
        BOOST_TEST(maxDiff<Dim>(F, up) <= 1e-13 * scale);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(roe_supersonic_upwinding_2d) { checkRoeSupersonic<2>(51); }
BOOST_AUTO_TEST_CASE(roe_supersonic_upwinding_3d) { checkRoeSupersonic<3>(52); }

// ---------------------------------------------------------------------------------------------

// Complex step (h = 1e-30) of vanLeerFlux with respect to each component of W_L and W_R, against
// central finite differences, at subsonic relative Mach numbers (smooth branch) and supersonic ones.
template <int Dim> void checkComplexStep(unsigned seed) {
  std::mt19937 rng(seed);
  constexpr int Nv = Dim + 2;
  std::uniform_real_distribution<double> mach(-0.9, 0.9);
  int checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const auto wl = randomState<Dim>(rng), wr = randomState<Dim>(rng);
    const auto S = randomAreaVector<Dim>(rng);
    auto f = FaceGeometry<Dim>::make(S.data(), 0.0);
    // Place both relative Mach numbers well inside one branch: |M| <= 0.9 for both states or, for
    // every fifth trial, |M| >= 1.2.
    const double al = soundSpeed<Dim>(wl), ar = soundSpeed<Dim>(wr);
    const double unl = normalVelocity<Dim>(wl, f), unr = normalVelocity<Dim>(wr, f);
    f.vn = 0.5 * (unl + unr) - mach(rng) * std::min(al, ar);
    if (trial % 5 == 4) f.vn = std::min(unl - 1.2 * al, unr - 1.2 * ar);
    const double Ml = (unl - f.vn) / al, Mr = (unr - f.vn) / ar;
    const bool smooth =
        (std::fabs(Ml) < 0.95 || std::fabs(Ml) > 1.05) && (std::fabs(Mr) < 0.95 || std::fabs(Mr) > 1.05);
    if (!smooth) continue;
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < Nv; ++k) {
        std::complex<double> WLc[Nv], WRc[Nv], Fc[Nv];
        for (int v = 0; v < Nv; ++v) {
          WLc[v] = wl[v];
          WRc[v] = wr[v];
        }
        const double hc = 1e-30;
        (side == 0 ? WLc : WRc)[k] += std::complex<double>(0.0, hc);
        vanLeerFlux<Dim>(WLc, WRc, f, kGamma, Fc);
        const double h = 1e-6 * std::max(1.0, std::fabs((side == 0 ? wl : wr)[k]));
        auto wlp = wl, wlm = wl, wrp = wr, wrm = wr;
        (side == 0 ? wlp : wrp)[k] += h;
        (side == 0 ? wlm : wrm)[k] -= h;
        const auto Fp = flux<Dim>(FluxScheme::VanLeer, wlp, wrp, f);
        const auto Fm = flux<Dim>(FluxScheme::VanLeer, wlm, wrm, f);
        const auto F0 = flux<Dim>(FluxScheme::VanLeer, wl, wr, f);
        double dmax = 0.0, err = 0.0, real_err = 0.0;
        for (int v = 0; v < Nv; ++v) {
          const double cs = Fc[v].imag() / hc, fd = (Fp[v] - Fm[v]) / (2 * h);
          dmax = std::max(dmax, std::fabs(cs));
          err = std::max(err, std::fabs(cs - fd));
          real_err = std::max(real_err, std::fabs(Fc[v].real() - F0[v]));
        }
        ++checked;
        BOOST_TEST_CONTEXT("Dim " << Dim << " trial " << trial << " side " << side << " k " << k) {
          BOOST_TEST(err <= 1e-6 * std::max(dmax, 1e-12));
          // The real part of the complex evaluation is the flux itself.
          BOOST_TEST(real_err <= 1e-14 * fluxScale<Dim>(wl, f));
        }
      }
  }
  BOOST_TEST(checked >= 30 * 2 * Nv);
  BOOST_TEST_MESSAGE("complex step Dim " << Dim << ": " << checked << " derivative columns checked");
}

BOOST_AUTO_TEST_CASE(complex_step_van_leer_2d) { checkComplexStep<2>(61); }
BOOST_AUTO_TEST_CASE(complex_step_van_leer_3d) { checkComplexStep<3>(62); }

}  // namespace
