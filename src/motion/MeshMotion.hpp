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

// The mesh of one step of a partitioned scheme: X moves linearly from X0 at t0 to X1 at t1 with
// the constant velocity (X1 - X0)/(t1 - t0). set() starts the next segment; between calls the
// motion is a pure function of t, which is all the ALE system needs within a step.
class PiecewiseLinearMotion final : public MeshMotion {
public:
  explicit PiecewiseLinearMotion(mesh::StructuredBlock reference);
  void set(double t0, std::vector<Vec3> x0, double t1, std::vector<Vec3> x1);
  // Cubic Hermite segment instead: positions and node velocities at both ends, so that the grid
  // speed at t1 is v1 (the structure's) rather than the step's mean (X1 - X0)/(t1 - t0).
  void setHermite(double t0, std::vector<Vec3> x0, std::vector<Vec3> v0, double t1, std::vector<Vec3> x1,
                  std::vector<Vec3> v1);
  void evaluate(double t, std::vector<Vec3>& x, std::vector<Vec3>& xdot) const override;
  const mesh::StructuredBlock& reference() const override { return reference_; }

private:
  mesh::StructuredBlock reference_;
  double t0_ = 0.0, t1_ = 1.0;
  std::vector<Vec3> x0_, x1_, v0_, v1_;  // v: empty for a linear segment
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

// The GCL test motion of a 2-D block: every interior node (boundary nodes fixed) on its own
// sinusoid of period 2 pi / omega, with a random phase and random x and y amplitudes of up to
// `fraction` of its shortest edge (drawn from std::mt19937(seed), so the motion is reproducible).
NodalHarmonicMotion randomInteriorMotion(const mesh::StructuredBlock& block, double fraction, unsigned seed,
                                         double omega);

}  // namespace aeromol::motion
