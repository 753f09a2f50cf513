#include "sparse_cholesky.h"

#include <string>

#include <Eigen/CholmodSupport>

#include "strata/core/errors.h"

namespace strata::detail {

struct SparseCholesky::Impl {
  // LL' also when simplicial (not LDL'): the factorization must fail on a matrix that is not positive definite,
  // which the certificate and the callers of tryFactor rely on.
  // print = 0: a matrix that is not positive definite is an answer here (the certificate's test, tryFactor), not
  // something CHOLMOD should warn about on stderr.
  Impl() {
    llt.cholmod().final_ll = 1;
    llt.cholmod().print = 0;
  }
  // CHOLMOD chooses simplicial or supernodal by the factor's density: supernodal when random loops fill it
  // in, simplicial for the sparse factors of most pose graphs, where BLAS calls on tiny supernodes cost more.
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
};

SparseCholesky::SparseCholesky(const Eigen::SparseMatrix<double>& H, const char* what) : impl_(new Impl) {
  impl_->llt.compute(H);
  if (impl_->llt.info() != Eigen::Success) throw InvalidArgument(std::string(what) + ": singular system");
}

SparseCholesky::SparseCholesky() : impl_(new Impl) {}

std::unique_ptr<SparseCholesky> SparseCholesky::tryFactor(const Eigen::SparseMatrix<double>& H) {
  std::unique_ptr<SparseCholesky> f(new SparseCholesky());
  f->impl_->llt.compute(H);
  if (f->impl_->llt.info() != Eigen::Success) return nullptr;
  return f;
}

std::unique_ptr<SparseCholesky> SparseCholesky::forPattern(const Eigen::SparseMatrix<double>& pattern) {
  std::unique_ptr<SparseCholesky> f(new SparseCholesky());
  f->impl_->llt.analyzePattern(pattern);
  return f;
}

bool SparseCholesky::refactor(const Eigen::SparseMatrix<double>& H) {
  impl_->llt.factorize(H);
  return impl_->llt.info() == Eigen::Success;
}

SparseCholesky::~SparseCholesky() = default;

MatrixX SparseCholesky::solve(const MatrixX& b) const { return impl_->llt.solve(b); }

}  // namespace strata::detail
