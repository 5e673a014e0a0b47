#pragma once
// Interface accelerations of the strongly coupled (subiterated) partitioned scheme: the fixed point
// q = H(q) on the interface displacement, H = structure corrector after a flow step on the mesh of q,
// is solved by q_{k+1} = next(q_k, H(q_k)). One abstract strategy and one small class per method, in
// the style of preCICE's src/acceleration/:
//   - ConstantRelaxation: q + omega r (omega = 1: plain fixed-point iteration), r = H(q) - q;
//   - AitkenRelaxation: Aitken's dynamic relaxation (Irons & Tuck 1969; Kuettler & Wall 2008);
//   - IqnIls: interface quasi-Newton with an inverse-Jacobian least-squares model (Degroote,
//     Bathe & Vierendeels 2009).
// The arithmetic reproduces the former inline code of AeroelasticMarch::step() operation by
// operation, so that results are bit-for-bit identical (tests/test_acceleration.cpp checks it).
#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace aeromol::coupling {

class InterfaceAcceleration {
public:
  virtual ~InterfaceAcceleration() = default;
  // Forgets the previous time step: history and relaxation factor back to their initial state.
  virtual void startStep() = 0;
  // Next iterate from the current iterate q and h = H(q); the first call after startStep() is the
  // step's first subiteration.
  virtual Eigen::VectorXd next(const Eigen::VectorXd& q, const Eigen::VectorXd& h) = 0;
  virtual const char* name() const = 0;
};

class ConstantRelaxation final : public InterfaceAcceleration {
public:
  explicit ConstantRelaxation(double omega) : omega_(omega) {}
  void startStep() override {}
  Eigen::VectorXd next(const Eigen::VectorXd& q, const Eigen::VectorXd& h) override;
  const char* name() const override { return "constant-relaxation"; }
  double omega() const { return omega_; }

private:
  double omega_;
};

// omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2 (kept when r_k = r_{k-1}).
class AitkenRelaxation final : public InterfaceAcceleration {
public:
  explicit AitkenRelaxation(double initial_omega = 1.0) : initial_omega_(initial_omega), omega_(initial_omega) {}
  void startStep() override;
  Eigen::VectorXd next(const Eigen::VectorXd& q, const Eigen::VectorXd& h) override;
  const char* name() const override { return "aitken"; }
  double omega() const { return omega_; }  // the factor of the latest subiteration

private:
  double initial_omega_, omega_;
  Eigen::VectorXd r_prev_;
  bool has_previous_ = false;
};

// q_{k+1} = h_k + W alpha with alpha = argmin |V alpha + r_k|: V, W the differences of successive
// residuals and of successive H values of this time step, newest first, at most max_columns of
// them (0: the interface dimension, which keeps the least-squares problem well posed). The first
// subiteration is q + 1.0 r.
class IqnIls final : public InterfaceAcceleration {
public:
  explicit IqnIls(std::size_t max_columns = 0) : max_columns_(max_columns) {}
  void startStep() override;
  Eigen::VectorXd next(const Eigen::VectorXd& q, const Eigen::VectorXd& h) override;
  const char* name() const override { return "iqn-ils"; }
  std::size_t columns() const { return dr_.size(); }  // history kept (only the columns still usable)

private:
  std::size_t max_columns_;
  std::vector<Eigen::VectorXd> dr_, dh_;  // newest first
  Eigen::VectorXd r_prev_, h_prev_;
  bool has_previous_ = false;
};

enum class InterfaceAccelerationKind { None, Aitken, IqnIls };

// The one name table ("none", "aitken", "iqn-ils"), e.g. for a schema's list of allowed values.
const std::vector<std::pair<InterfaceAccelerationKind, const char*>>& interfaceAccelerationNames();
const char* toString(InterfaceAccelerationKind kind);
InterfaceAccelerationKind interfaceAccelerationFromString(const std::string& s);  // std::invalid_argument if unknown

// None -> ConstantRelaxation(1.0), Aitken -> AitkenRelaxation(1.0), IqnIls -> IqnIls(0).
std::unique_ptr<InterfaceAcceleration> makeInterfaceAcceleration(InterfaceAccelerationKind kind);

}  // namespace aeromol::coupling
