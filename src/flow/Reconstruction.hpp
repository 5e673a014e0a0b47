#pragma once
// MUSCL reconstruction of primitive variables along one index direction (van Leer's kappa scheme
// as used in CFL3D): the face value on the "plus" side of cell 0, from cells -1, 0, +1.
//   q_face = q0 + 1/4 [ (1 - kappa) d- + (1 + kappa) d+ ],  d- = q0 - q-1,  d+ = q+1 - q0,
// kappa = 1/3 is the paper's third-order upwind-biased scheme.
#include "base/NameTable.hpp"
#include "flow/Scalar.hpp"

namespace aeromol::flow {

enum class Limiter { None, MinMod, VanAlbada };
inline const NameTable<Limiter>& limiterNames() {
  static const NameTable<Limiter> t{
      {Limiter::None, "none"}, {Limiter::MinMod, "minmod"}, {Limiter::VanAlbada, "van-albada"}};
  return t;
}

struct Reconstruction {
  int order = 2;  // 1: piecewise constant, 2: MUSCL
  double kappa = 1.0 / 3.0;
  Limiter limiter = Limiter::VanAlbada;
  double epsilon = 1.0e-6;  // smooth-limiter constant: keeps the limiter differentiable at extrema

  int stencilRadius() const { return order == 1 ? 1 : 2; }

  template <class T> T face(const T& qm, const T& q0, const T& qp) const {
    if (order == 1) return q0;
    const T dm = q0 - qm, dp = qp - q0;
    switch (limiter) {
      case Limiter::None:
        return q0 + 0.25 * ((1.0 - kappa) * dm + (1.0 + kappa) * dp);
      case Limiter::MinMod: {
        const double b = (3.0 - kappa) / (1.0 - kappa);
        return q0 + 0.25 * ((1.0 - kappa) * minmod(dm, b * dp) + (1.0 + kappa) * minmod(dp, b * dm));
      }
      case Limiter::VanAlbada: {
        // Smooth limiter of Anderson, Thomas & van Leer: s -> 1 where the two slopes agree, s -> 0
        // where one slope vanishes, s < 0 where they have opposite signs (as published; not TVD).
        const T s = (2.0 * dm * dp + epsilon) / (dm * dm + dp * dp + epsilon);
        return q0 + 0.25 * s * ((1.0 - kappa * s) * dm + (1.0 + kappa * s) * dp);
      }
    }
    return q0;
  }

private:
  template <class T> static T minmod(const T& a, const T& b) {
    if (re(a) * re(b) <= 0.0) return T(0.0);
    return re(cabs(a)) < re(cabs(b)) ? a : b;
  }
};

}  // namespace aeromol::flow
