#include "time/BlockMultigrid.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace aeromol::time {

template <int B, class Scalar, class Storage>
BlockMultigrid<B, Scalar, Storage>::BlockMultigrid(const std::int64_t* row_start, const std::int64_t* columns,
                                                   std::size_t rows, std::vector<std::vector<std::size_t>> aggregates,
                                                   MultigridCycle cycle, int fill_level)
    : fine_row_start_(row_start), fine_column_(columns), cycle_(cycle) {
  static_assert(sizeof(sunindextype) == sizeof(std::int64_t), "64-bit SUNDIALS indices");
  if (rows % B != 0) throw std::invalid_argument("BlockMultigrid: the matrix rows are not whole blocks");
  if (cycle.pre_smoothings < 0 || cycle.post_smoothings < 1 || cycle.coarse_sweeps < 1)
    throw std::invalid_argument("BlockMultigrid: needs pre-smoothings >= 0, post-smoothings >= 1, coarse sweeps >= 1");
  levels_.resize(aggregates.size() + 1);
  levels_[0].cells = rows / B;
  levels_[0].ilu =
      std::make_unique<BlockIlu<B, Scalar, Storage>>(row_start, columns, rows, levels_[0].cells, fill_level);
  levels_[0].values.assign(static_cast<std::size_t>(row_start[rows]), Storage(0));
  for (std::size_t l = 0; l < aggregates.size(); ++l) {
    Level& finer = levels_[l];
    Level& coarse = levels_[l + 1];
    std::vector<std::size_t>& agg = aggregates[l];
    if (agg.size() != finer.cells)
      throw std::invalid_argument("BlockMultigrid: the aggregates of level " + std::to_string(l) + " map " +
                                  std::to_string(agg.size()) + " cells, the level has " + std::to_string(finer.cells));
    const std::size_t nc = agg.empty() ? 0 : *std::max_element(agg.begin(), agg.end()) + 1;
    std::vector<char> used(nc, 0);
    for (std::size_t a : agg) used[a] = 1;
    if (std::find(used.begin(), used.end(), 0) != used.end())
      throw std::invalid_argument("BlockMultigrid: the aggregates of level " + std::to_string(l) + " leave gaps");
    coarse.cells = nc;
    // Block pattern of R A P: an aggregate couples to every aggregate its cells couple to.
    const std::int64_t* rs = rowStart(l);
    const std::int64_t* ci = column(l);
    std::vector<std::vector<std::size_t>> pattern(nc);
    for (std::size_t i = 0; i < finer.cells; ++i)
      for (std::int64_t k = rs[i * B]; k < rs[i * B + 1]; k += B)
        pattern[agg[i]].push_back(agg[static_cast<std::size_t>(ci[k]) / B]);
    for (auto& row : pattern) {
      std::sort(row.begin(), row.end());
      row.erase(std::unique(row.begin(), row.end()), row.end());
    }
    for (std::size_t i = 0; i < finer.cells; ++i)
      for (std::int64_t k = rs[i * B]; k < rs[i * B + 1]; k += B) {
        const auto& row = pattern[agg[i]];
        const std::size_t j = agg[static_cast<std::size_t>(ci[k]) / B];
        coarse.slot_of_finer_block.push_back(
            static_cast<std::uint32_t>(std::lower_bound(row.begin(), row.end(), j) - row.begin()));
      }
    coarse.row_start.assign(1, 0);
    for (std::size_t I = 0; I < nc; ++I)
      for (int a = 0; a < B; ++a) {
        for (std::size_t J : pattern[I])
          for (int b = 0; b < B; ++b) coarse.column.push_back(static_cast<std::int64_t>(J * B + b));
        coarse.row_start.push_back(static_cast<std::int64_t>(coarse.column.size()));
      }
    coarse.values.assign(coarse.column.size(), Storage(0));
    coarse.ilu = std::make_unique<BlockIlu<B, Scalar, Storage>>(coarse.row_start.data(), coarse.column.data(), nc * B,
                                                                nc, fill_level);
    finer.aggregate = std::move(agg);
  }
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const std::size_t n = levels_[l].cells * B;
    levels_[l].t.assign(n, Scalar(0));
    if (l > 0) {
      levels_[l].r.assign(n, Scalar(0));
      levels_[l].z.assign(n, Scalar(0));
    }
  }
}

template <int B, class Scalar, class Storage> BlockMultigrid<B, Scalar, Storage>::~BlockMultigrid() = default;

template <int B, class Scalar, class Storage>
const std::int64_t* BlockMultigrid<B, Scalar, Storage>::rowStart(std::size_t l) const {
  return l == 0 ? fine_row_start_ : levels_[l].row_start.data();
}
template <int B, class Scalar, class Storage>
const std::int64_t* BlockMultigrid<B, Scalar, Storage>::column(std::size_t l) const {
  return l == 0 ? fine_column_ : levels_[l].column.data();
}

template <int B, class Scalar, class Storage> std::size_t BlockMultigrid<B, Scalar, Storage>::blockNonzeros() const {
  std::size_t n = 0;
  for (std::size_t l = 0; l < levels_.size(); ++l)
    n += levels_[l].ilu->blockNonzeros() + levels_[l].values.size() / (B * B);
  return n;
}

template <int B, class Scalar, class Storage> void BlockMultigrid<B, Scalar, Storage>::factorize(const Scalar* values) {
  auto& v = levels_[0].values;
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<Storage>(values[k]);
  factorizeLevels();
}

template <int B, class Scalar, class Storage>
void BlockMultigrid<B, Scalar, Storage>::factorize(const std::function<Scalar(std::size_t)>& entry) {
  auto& v = levels_[0].values;
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<Storage>(entry(k));
  factorizeLevels();
}

template <int B, class Scalar, class Storage> void BlockMultigrid<B, Scalar, Storage>::factorizeLevels() {
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    if (l > 0) {
      Level& coarse = levels_[l];
      const Level& finer = levels_[l - 1];
      const std::int64_t* rs = rowStart(l - 1);
      const Storage* v = finer.values.data();
      std::vector<Scalar> sum(coarse.values.size(), Scalar(0));
      std::size_t block = 0;  // the finer level's blocks, row by row
      for (std::size_t i = 0; i < finer.cells; ++i) {
        const std::size_t I = finer.aggregate[i];
        const std::size_t nq = static_cast<std::size_t>(rs[i * B + 1] - rs[i * B]) / B;
        for (std::size_t q = 0; q < nq; ++q) {
          const std::size_t slot = coarse.slot_of_finer_block[block + q];
          for (int a = 0; a < B; ++a) {
            const Storage* src = v + rs[i * B + a] + static_cast<std::int64_t>(q * B);
            Scalar* dst = sum.data() + coarse.row_start[I * B + a] + static_cast<std::int64_t>(slot * B);
            for (int b = 0; b < B; ++b) dst[b] += static_cast<Scalar>(src[b]);
          }
        }
        block += nq;
      }
      for (std::size_t k = 0; k < sum.size(); ++k) coarse.values[k] = static_cast<Storage>(sum[k]);
    }
    const Storage* lv = levels_[l].values.data();
    if constexpr (std::is_same_v<Scalar, Storage>)
      levels_[l].ilu->factorize(lv);  // no per-entry call where no conversion is needed
    else
      levels_[l].ilu->factorize([lv](std::size_t k) { return static_cast<Scalar>(lv[k]); });
  }
}

template <int B, class Scalar, class Storage>
void BlockMultigrid<B, Scalar, Storage>::residual(std::size_t l, const Scalar* r, const Scalar* z, Scalar* out) const {
  const std::int64_t* rs = rowStart(l);
  const std::int64_t* ci = column(l);
  const Storage* v = levels_[l].values.data();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(levels_[l].cells * B);
  // Rows are independent and each sums in CSR order: the same bits on any number of threads.
#pragma omp parallel for schedule(static) if (n >= 16384)
  for (std::ptrdiff_t row = 0; row < n; ++row) {
    Scalar s = r[row];
    for (std::int64_t k = rs[row]; k < rs[row + 1]; ++k) s -= static_cast<Scalar>(v[k]) * z[ci[k]];
    out[row] = s;
  }
}

template <int B, class Scalar, class Storage>
void BlockMultigrid<B, Scalar, Storage>::cycle(std::size_t l, const Scalar* r, Scalar* z) const {
  const Level& L = levels_[l];
  const std::size_t n = L.cells * B;
  Scalar* t = L.t.data();
  // One ILU iteration: z += S (r - A z).
  auto smooth = [&]() {
    residual(l, r, z, t);
    L.ilu->solve(t, t);
    for (std::size_t i = 0; i < n; ++i) z[i] += t[i];
  };
  const bool coarsest = l + 1 == levels_.size();
  const int pre = coarsest ? cycle_.coarse_sweeps : cycle_.pre_smoothings;
  if (pre > 0) {
    L.ilu->solve(r, z);
    for (int s = 1; s < pre; ++s) smooth();
  } else {
    std::fill(z, z + n, Scalar(0));
  }
  if (coarsest) return;
  // Coarse-grid correction: the aggregates' summed residual, and back by injection.
  const Level& C = levels_[l + 1];
  if (pre > 0)
    residual(l, r, z, t);
  else
    std::copy(r, r + n, t);
  std::fill(C.r.begin(), C.r.end(), Scalar(0));
  for (std::size_t i = 0; i < L.cells; ++i)
    for (int a = 0; a < B; ++a) C.r[L.aggregate[i] * B + a] += t[i * B + a];
  cycle(l + 1, C.r.data(), C.z.data());
  for (std::size_t i = 0; i < L.cells; ++i)
    for (int a = 0; a < B; ++a) z[i * B + a] += C.z[L.aggregate[i] * B + a];
  for (int s = 0; s < cycle_.post_smoothings; ++s) smooth();
}

template <int B, class Scalar, class Storage>
void BlockMultigrid<B, Scalar, Storage>::solve(const Scalar* r, Scalar* z) const {
  cycle(0, r, z);
}

template class BlockMultigrid<4>;
template class BlockMultigrid<5>;

}  // namespace aeromol::time
