#pragma once
// The method-of-lines contract between physics and time integrators (compare MFEM's
// TimeDependentOperator): dy/dt = f(t, y), with f a pure function of (t, y) so that any method,
// step size or retry is valid; the Jacobian enters only through products J v and through a
// preconditioner for I - gamma J that the system builds itself (e.g. a KLU-factored approximate
// Jacobian). Integrators never see what the state means.
#include "time/CsrPattern.hpp"

#include <algorithm>
#include <cstddef>
#include <string>

namespace aeromol::time {

class OdeSystem {
public:
  virtual ~OdeSystem() = default;
  virtual std::size_t size() const = 0;
  virtual void rhs(double t, const double* y, double* ydot) = 0;
  // Jv = (df/dy)(t, y) v. fy = f(t, y) when the integrator has it (else nullptr), for systems that
  // form the product by a one-sided difference.
  virtual void jacobianTimes(double t, const double* y, const double* fy, const double* v, double* Jv) = 0;
  // Prepares a preconditioner for I - gamma df/dy at (t, y). jacobian_ok: the integrator allows
  // reusing Jacobian data from an earlier call. Returns true if Jacobian data were recomputed.
  virtual bool preconditionerSetup(double t, const double* y, double gamma, bool jacobian_ok) = 0;
  // z ~= (I - gamma df/dy)^{-1} r
  virtual void preconditionerSolve(const double* r, double* z) = 0;

  // Additive split f = f_E + f_I for IMEX methods (explicitPart + implicitPart = rhs). A system
  // that is integrated by an IMEX method gives jacobianTimes and the preconditioner for its
  // implicit part f_I. Default: everything implicit.
  virtual void explicitPart(double, const double*, double* ydot) { std::fill(ydot, ydot + size(), 0.0); }
  virtual void implicitPart(double t, const double* y, double* ydot) { rhs(t, y, ydot); }

  // The assembled Jacobian df_I/dy of the implicit part as a sparse matrix, for Newton's method
  // with a direct sparse solver (KLU). Systems that can assemble it return a pattern with every
  // diagonal entry present (SUNDIALS forms I - gamma J in place); jacobianMatrix writes the values
  // in the pattern's order.
  virtual const CsrPattern* jacobianPattern() { return nullptr; }
  virtual void jacobianMatrix(double /*t*/, const double* /*y*/, double* /*values*/) {}

  // The natural size s_i of each unknown, for per-unknown absolute tolerances (atol_i = atol s_i,
  // IntegratorOptions::atol_per_unknown): a state whose unknowns span decades (W = V U over cell
  // volumes that span 5e8 on the wing) is badly served by one atol, which is loose for the
  // smallest cells and needlessly tight for the largest. The sizes must not depend on the state
  // (they come from the undeformed mesh), so that a run continued from a checkpoint uses the same
  // tolerances as the uninterrupted one. Returns false if the system has no such sizes (then one
  // scalar atol is used).
  virtual bool unknownScales(double* /*scale*/) const { return false; }

  // What unknown i is, for messages ("cell (i=3, j=0), energy"); empty if the system cannot say.
  virtual std::string describeUnknown(std::size_t /*i*/) const { return ""; }
};

}  // namespace aeromol::time
