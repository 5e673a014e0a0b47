#include "time/ComplexKluSolver.hpp"

#include <fmt/format.h>
#include <klu.h>

#include <stdexcept>

namespace aeromol::time {

struct ComplexKluSolver::Klu {
  klu_l_common common{};
  klu_l_symbolic* symbolic = nullptr;
  klu_l_numeric* numeric = nullptr;
  ~Klu() {
    if (numeric) klu_zl_free_numeric(&numeric, &common);
    if (symbolic) klu_l_free_symbolic(&symbolic, &common);
  }
};

ComplexKluSolver::ComplexKluSolver(CsrPattern pattern, std::string what)
    : pattern_(std::move(pattern)), what_(std::move(what)), klu_(std::make_unique<Klu>()) {
  static_assert(sizeof(SuiteSparse_long) == sizeof(std::int64_t), "KLU's long indices must be 64-bit");
  klu_l_defaults(&klu_->common);
  const auto n = static_cast<SuiteSparse_long>(pattern_.rows());
  klu_->symbolic = klu_l_analyze(n, reinterpret_cast<SuiteSparse_long*>(pattern_.row_start.data()),
                                 reinterpret_cast<SuiteSparse_long*>(pattern_.column.data()), &klu_->common);
  if (!klu_->symbolic)
    throw std::runtime_error(fmt::format("{}: KLU symbolic analysis failed (status {})", what_, klu_->common.status));
}

ComplexKluSolver::~ComplexKluSolver() = default;

void ComplexKluSolver::factor(const std::vector<std::complex<double>>& values) {
  if (values.size() != pattern_.nonzeros())
    throw std::invalid_argument(fmt::format("{}: {} values for {} pattern entries", what_, values.size(),
                                            pattern_.nonzeros()));
  if (klu_->numeric) klu_zl_free_numeric(&klu_->numeric, &klu_->common);
  // std::complex<double> is laid out as double[2] (real, imaginary): KLU's packed complex format.
  klu_->numeric = klu_zl_factor(reinterpret_cast<SuiteSparse_long*>(pattern_.row_start.data()),
                                reinterpret_cast<SuiteSparse_long*>(pattern_.column.data()),
                                const_cast<double*>(reinterpret_cast<const double*>(values.data())), klu_->symbolic,
                                &klu_->common);
  if (!klu_->numeric || klu_->common.status != KLU_OK)
    throw std::runtime_error(fmt::format("{}: KLU factorization failed ({})", what_,
                                         klu_->common.status == KLU_SINGULAR ? "the matrix is singular"
                                                                             : fmt::format("status {}", klu_->common.status)));
}

void ComplexKluSolver::solve(std::complex<double>* b, std::size_t columns) const {
  if (!klu_->numeric) throw std::logic_error(what_ + ": solve before factor");
  const auto n = static_cast<SuiteSparse_long>(pattern_.rows());
  if (!klu_zl_tsolve(klu_->symbolic, klu_->numeric, n, static_cast<SuiteSparse_long>(columns),
                     reinterpret_cast<double*>(b), 0, &klu_->common))
    throw std::runtime_error(fmt::format("{}: KLU solve failed (status {})", what_, klu_->common.status));
}

long ComplexKluSolver::luNonzeros() const {
  if (!klu_->numeric) return 0;
  return static_cast<long>(klu_->numeric->lnz + klu_->numeric->unz + klu_->numeric->nzoff);
}

double ComplexKluSolver::reciprocalConditionEstimate() const {
  if (!klu_->numeric) return 0.0;
  klu_zl_rcond(klu_->symbolic, klu_->numeric, &klu_->common);
  return klu_->common.rcond;
}

}  // namespace aeromol::time
