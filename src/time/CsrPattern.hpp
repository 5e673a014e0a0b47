#pragma once
// Compressed-sparse-row pattern of a square Jacobian (row_start has rows + 1 entries; columns
// sorted within each row). 64-bit indices, as SUNDIALS' sunindextype in this build. Kept free of
// SUNDIALS so that the OdeSystem contract does not depend on it.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace aeromol::time {

struct CsrPattern {
  std::vector<std::int64_t> row_start, column;
  std::size_t rows() const { return row_start.empty() ? 0 : row_start.size() - 1; }
  std::size_t nonzeros() const { return column.size(); }
  // Position of each row's diagonal entry in `column` (every row must have one).
  std::vector<std::size_t> diagonalPositions() const {
    std::vector<std::size_t> d(rows());
    for (std::size_t i = 0; i < rows(); ++i) {
      const auto b = column.begin() + row_start[i], e = column.begin() + row_start[i + 1];
      d[i] = static_cast<std::size_t>(std::lower_bound(b, e, static_cast<std::int64_t>(i)) - column.begin());
    }
    return d;
  }
};

}  // namespace aeromol::time
