#include "coupling/InterfaceAcceleration.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <stdexcept>

namespace aeromol::coupling {
namespace {

void requireSameSize(const Eigen::VectorXd& q, const Eigen::VectorXd& h) {
  if (q.size() != h.size()) throw std::invalid_argument("interface acceleration: q and H(q) differ in size");
}

}  // namespace

Eigen::VectorXd ConstantRelaxation::next(const Eigen::VectorXd& q, const Eigen::VectorXd& h) {
  requireSameSize(q, h);
  const Eigen::VectorXd r = h - q;
  return q + omega_ * r;
}

void AitkenRelaxation::startStep() {
  omega_ = initial_omega_;
  r_prev_.resize(0);
  has_previous_ = false;
}

Eigen::VectorXd AitkenRelaxation::next(const Eigen::VectorXd& q, const Eigen::VectorXd& h) {
  requireSameSize(q, h);
  const Eigen::VectorXd r = h - q;
  if (has_previous_) {
    if (r.size() != r_prev_.size())
      throw std::invalid_argument("Aitken relaxation: interface size changed within a step");
    const Eigen::VectorXd d = r - r_prev_;
    if (d.squaredNorm() > 0) omega_ = -omega_ * r_prev_.dot(d) / d.squaredNorm();
  }
  Eigen::VectorXd q_next = q + omega_ * r;
  r_prev_ = r;
  has_previous_ = true;
  return q_next;
}

void IqnIls::startStep() {
  dr_.clear();
  dh_.clear();
  r_prev_.resize(0);
  h_prev_.resize(0);
  has_previous_ = false;
}

Eigen::VectorXd IqnIls::next(const Eigen::VectorXd& q, const Eigen::VectorXd& h) {
  requireSameSize(q, h);
  const Eigen::VectorXd r = h - q;
  Eigen::VectorXd q_next;
  if (has_previous_) {
    if (r.size() != r_prev_.size()) throw std::invalid_argument("IQN-ILS: interface size changed within a step");
    dr_.insert(dr_.begin(), r - r_prev_);
    dh_.insert(dh_.begin(), h - h_prev_);
    const std::size_t limit = max_columns_ == 0 ? static_cast<std::size_t>(q.size()) : max_columns_;
    const std::size_t used = std::min(dr_.size(), limit);
    dr_.resize(used);  // older columns would never be used again
    dh_.resize(used);
    const auto n = q.size(), cols = static_cast<Eigen::Index>(used);
    Eigen::MatrixXd V(n, cols), W(n, cols);
    for (Eigen::Index c = 0; c < cols; ++c) {
      V.col(c) = dr_[static_cast<std::size_t>(c)];
      W.col(c) = dh_[static_cast<std::size_t>(c)];
    }
    const Eigen::VectorXd alpha = V.colPivHouseholderQr().solve(-r);
    q_next = h + W * alpha;
  } else {
    q_next = q + 1.0 * r;
  }
  r_prev_ = r;
  h_prev_ = h;
  has_previous_ = true;
  return q_next;
}

const std::vector<std::pair<InterfaceAccelerationKind, const char*>>& interfaceAccelerationNames() {
  static const std::vector<std::pair<InterfaceAccelerationKind, const char*>> names{
      {InterfaceAccelerationKind::None, "none"},
      {InterfaceAccelerationKind::Aitken, "aitken"},
      {InterfaceAccelerationKind::IqnIls, "iqn-ils"},
  };
  return names;
}

const char* toString(InterfaceAccelerationKind kind) {
  for (const auto& [k, name] : interfaceAccelerationNames())
    if (k == kind) return name;
  throw std::invalid_argument("unknown interface acceleration kind");
}

InterfaceAccelerationKind interfaceAccelerationFromString(const std::string& s) {
  for (const auto& [kind, name] : interfaceAccelerationNames())
    if (s == name) return kind;
  const auto& names = interfaceAccelerationNames();
  std::string expected;  // "none, aitken or iqn-ils"
  for (std::size_t i = 0; i < names.size(); ++i)
    expected += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string(names[i].second);
  throw std::invalid_argument("unknown interface acceleration '" + s + "' (expected " + expected + ")");
}

std::unique_ptr<InterfaceAcceleration> makeInterfaceAcceleration(InterfaceAccelerationKind kind) {
  switch (kind) {
    case InterfaceAccelerationKind::None:
      return std::make_unique<ConstantRelaxation>(1.0);
    case InterfaceAccelerationKind::Aitken:
      return std::make_unique<AitkenRelaxation>(1.0);
    case InterfaceAccelerationKind::IqnIls:
      return std::make_unique<IqnIls>(0);
  }
  throw std::invalid_argument("unknown interface acceleration kind");
}

}  // namespace aeromol::coupling
