#include "mesh/StructuredBlock.hpp"

#include <stdexcept>

namespace aeromol::mesh {

StructuredBlock::StructuredBlock(int ni, int nj, int nk) : dims_{ni, nj, nk} {
  if (ni < 2 || nj < 2 || nk < 1)
    throw std::invalid_argument("StructuredBlock: dimensions must be ni >= 2, nj >= 2, nk >= 1");
  xyz_.assign(static_cast<std::size_t>(ni) * nj * nk, Vec3{0.0, 0.0, 0.0});
}

}  // namespace aeromol::mesh
