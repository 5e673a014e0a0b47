#pragma once
// Prescribed mesh motion as a pure function of time: node coordinates X(t) and velocities X'(t).
// The ALE flow system asks for them at every stage time, so they must not depend on history:
// rigid motions and modal shapes (X0 + a(t) S with S a rigid or static spring-mesh response) do
// that exactly; the paper's predictor/Jacobi scheme, which does depend on history, is used by the
// partitioned time marching instead.
#include "mesh/StructuredBlock.hpp"

#include <functional>
#include <utility>
#include <vector>

namespace aeromol::motion {

using mesh::Vec3;

class MeshMotion {
public:
  virtual ~MeshMotion() = default;
  virtual void evaluate(double t, std::vector<Vec3>& x, std::vector<Vec3>& xdot) const = 0;
  virtual const mesh::StructuredBlock& reference() const = 0;
};

// Amplitude a(t) and its rate a'(t).
using TimeFunction = std::function<std::pair<double, double>(double)>;

// X = X0 + a(t) S, X' = a'(t) S.
class ShapeMotion final : public MeshMotion {
public:
  ShapeMotion(mesh::StructuredBlock reference, std::vector<Vec3> shape, TimeFunction amplitude);
  void evaluate(double t, std::vector<Vec3>& x, std::vector<Vec3>& xdot) const override;
  const mesh::StructuredBlock& reference() const override { return reference_; }

private:
  mesh::StructuredBlock reference_;
  std::vector<Vec3> shape_;
  TimeFunction amplitude_;
};

// Every node oscillates on its own: X = X0 + A_n sin(omega t + phi_n) (GCL tests).
class NodalHarmonicMotion final : public MeshMotion {
public:
  NodalHarmonicMotion(mesh::StructuredBlock reference, std::vector<Vec3> amplitude, std::vector<double> phase,
                      double omega);
  void evaluate(double t, std::vector<Vec3>& x, std::vector<Vec3>& xdot) const override;
  const mesh::StructuredBlock& reference() const override { return reference_; }

private:
  mesh::StructuredBlock reference_;
  std::vector<Vec3> amplitude_;
  std::vector<double> phase_;
  double omega_;
};

}  // namespace aeromol::motion
