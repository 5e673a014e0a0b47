#include "time/BlockIlu.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace aeromol::time {

template <int B, class Scalar>
BlockIlu0<B, Scalar>::BlockIlu0(const std::int64_t* rp, const std::int64_t* ci, std::size_t rows, std::size_t nblocks)
    : nb_(nblocks) {
  static_assert(sizeof(sunindextype) == sizeof(std::int64_t), "64-bit SUNDIALS indices");
  if (rows < nb_ * B)
    throw std::invalid_argument("BlockIlu0: matrix has fewer rows than blocks x block size");
  row_ptr_.assign(nb_ + 1, 0);
  diag_.assign(nb_, 0);
  for (std::size_t i = 0; i < nb_; ++i) {
    // Block columns of block row i from its first scalar row; the other B-1 rows must match.
    std::vector<std::size_t> blocks;
    for (std::int64_t k = rp[i * B]; k < rp[i * B + 1]; ++k) blocks.push_back(static_cast<std::size_t>(ci[k]) / B);
    std::sort(blocks.begin(), blocks.end());
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
    for (int a = 0; a < B; ++a) {
      const std::size_t r = i * B + a;
      if (static_cast<std::size_t>(rp[r + 1] - rp[r]) != blocks.size() * B)
        throw std::invalid_argument("BlockIlu0: row " + std::to_string(r) + " is not made of whole " +
                                    std::to_string(B) + "x" + std::to_string(B) + " blocks");
    }
    bool has_diag = false;
    for (std::size_t j : blocks) {
      if (j >= nb_)
        throw std::invalid_argument("BlockIlu0: column outside the blocked part in block row " + std::to_string(i));
      if (j == i) {
        diag_[i] = cols_.size();
        has_diag = true;
      }
      cols_.push_back(j);
    }
    if (!has_diag) throw std::invalid_argument("BlockIlu0: block row " + std::to_string(i) + " has no diagonal block");
    row_ptr_[i + 1] = cols_.size();
  }
  // Where each CSR entry goes among the blocks.
  scatter_.resize(static_cast<std::size_t>(rp[nb_ * B]));
  for (std::size_t i = 0; i < nb_; ++i)
    for (int a = 0; a < B; ++a)
      for (std::int64_t k = rp[i * B + a]; k < rp[i * B + a + 1]; ++k) {
        const std::size_t col = static_cast<std::size_t>(ci[k]);
        const auto first = cols_.begin() + static_cast<std::ptrdiff_t>(row_ptr_[i]);
        const auto last = cols_.begin() + static_cast<std::ptrdiff_t>(row_ptr_[i + 1]);
        const std::size_t pos = static_cast<std::size_t>(std::lower_bound(first, last, col / B) - cols_.begin());
        scatter_[static_cast<std::size_t>(k)] = pos * BB + static_cast<std::size_t>(a) * B + col % B;
      }
  values_.assign(cols_.size() * BB, Scalar(0));
}

template <int B, class Scalar> void BlockIlu0<B, Scalar>::factorize(const Scalar* av) {
  using Block = Eigen::Matrix<Scalar, B, B, Eigen::RowMajor>;
  std::fill(values_.begin(), values_.end(), Scalar(0));
  for (std::size_t k = 0; k < scatter_.size(); ++k) values_[scatter_[k]] = av[k];
  auto block = [&](std::size_t pos) { return Eigen::Map<Block>(values_.data() + pos * BB); };
  std::vector<std::ptrdiff_t> where(nb_, -1);  // block column -> position in the current row
  for (std::size_t i = 0; i < nb_; ++i) {
    for (std::size_t p = row_ptr_[i]; p < row_ptr_[i + 1]; ++p) where[cols_[p]] = static_cast<std::ptrdiff_t>(p);
    for (std::size_t p = row_ptr_[i]; p < diag_[i]; ++p) {
      const std::size_t k = cols_[p];
      // L_ik = A_ik U_kk^{-1} (the diagonal block of row k already holds its inverse)
      block(p) = (block(p) * block(diag_[k])).eval();
      for (std::size_t q = diag_[k] + 1; q < row_ptr_[k + 1]; ++q) {
        const std::ptrdiff_t t = where[cols_[q]];
        if (t >= 0) block(static_cast<std::size_t>(t)).noalias() -= block(p) * block(q);
      }
    }
    const Eigen::FullPivLU<Block> lu(block(diag_[i]));
    if (!lu.isInvertible())
      throw std::runtime_error("BlockIlu0: singular pivot block in block row " + std::to_string(i));
    block(diag_[i]) = lu.inverse();
    for (std::size_t p = row_ptr_[i]; p < row_ptr_[i + 1]; ++p) where[cols_[p]] = -1;
  }
}

template <int B, class Scalar> void BlockIlu0<B, Scalar>::solve(const Scalar* r, Scalar* z) const {
  using Block = Eigen::Matrix<Scalar, B, B, Eigen::RowMajor>;
  using Vec = Eigen::Matrix<Scalar, B, 1>;
  auto block = [&](std::size_t pos) { return Eigen::Map<const Block>(values_.data() + pos * BB); };
  Vec s;
  // Forward: (unit block lower L) y = r
  for (std::size_t i = 0; i < nb_; ++i) {
    s = Eigen::Map<const Vec>(r + i * B);
    for (std::size_t p = row_ptr_[i]; p < diag_[i]; ++p)
      s.noalias() -= block(p) * Eigen::Map<const Vec>(z + cols_[p] * B);
    Eigen::Map<Vec>(z + i * B) = s;
  }
  // Backward: U z = y
  for (std::size_t i = nb_; i-- > 0;) {
    s = Eigen::Map<const Vec>(z + i * B);
    for (std::size_t p = diag_[i] + 1; p < row_ptr_[i + 1]; ++p)
      s.noalias() -= block(p) * Eigen::Map<const Vec>(z + cols_[p] * B);
    Eigen::Map<Vec>(z + i * B) = block(diag_[i]) * s;
  }
}

template class BlockIlu0<4>;
template class BlockIlu0<5>;
template class BlockIlu0<4, std::complex<double>>;
template class BlockIlu0<5, std::complex<double>>;

}  // namespace aeromol::time
