// Sparse symmetric positive-definite solves through CHOLMOD's supernodal Cholesky factorization (BLAS-blocked:
// on graphs whose random long edges fill the factor in, such as pose graphs with many wrong loop closures, it is
// far faster than a simplicial factorization). Internal to strata_graph.
#pragma once

#include <memory>

#include <Eigen/SparseCore>

#include "strata/core/types.h"

namespace strata::detail {

class SparseCholesky {
 public:
  // Factors H (lower triangle read); throws InvalidArgument naming `what` when H is not positive definite.
  SparseCholesky(const Eigen::SparseMatrix<double>& H, const char* what);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // The factorization of H, or null when H is not (numerically) positive definite.
  static std::unique_ptr<SparseCholesky> tryFactor(const Eigen::SparseMatrix<double>& H);

  // For a sequence of matrices with one sparsity pattern (Gauss-Newton's normal equations): the ordering and
  // symbolic factorization of `pattern` once, then refactor() per matrix; false when it is not positive definite.
  static std::unique_ptr<SparseCholesky> forPattern(const Eigen::SparseMatrix<double>& pattern);
  bool refactor(const Eigen::SparseMatrix<double>& H);

  MatrixX solve(const MatrixX& b) const;

 private:
  struct Impl;
  SparseCholesky();
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata::detail
