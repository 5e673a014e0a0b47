#include "flow/Gas.hpp"

#include <cmath>

namespace aeromol::flow {

std::array<double, 3> FreeStream::velocity() const {
  const double a = alpha_deg * M_PI / 180.0;
  return {mach * std::cos(a), mach * std::sin(a), 0.0};
}

}  // namespace aeromol::flow
