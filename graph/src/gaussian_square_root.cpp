#include "gaussian_square_root.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace strata::detail {

bool gaussianSquareRoot(const MatrixX& H, const VectorX& g, MatrixX* W, VectorX* r0) {
  const Eigen::LLT<MatrixX> llt(H);
  if (llt.info() == Eigen::Success) {
    const VectorX diagonal = MatrixX(llt.matrixL()).diagonal();
    if (diagonal.minCoeff() * diagonal.minCoeff() > kRankTolerance * H.diagonal().maxCoeff()) {
      *W = llt.matrixU();            // H = U^T U
      *r0 = llt.matrixL().solve(g);  // U^T r0 = g
      return true;
    }
  }
  const Eigen::SelfAdjointEigenSolver<MatrixX> eig(H);
  const VectorX inverse = constrainedInverse(eig.eigenvalues());
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < inverse.size(); ++i)
    if (inverse[i] > 0) kept.push_back(i);
  if (kept.empty()) return false;
  W->resize(static_cast<Eigen::Index>(kept.size()), H.cols());
  r0->resize(W->rows());
  for (Eigen::Index row = 0; row < W->rows(); ++row) {
    const Eigen::Index i = kept[static_cast<std::size_t>(row)];
    const double s = std::sqrt(eig.eigenvalues()[i]);
    W->row(row) = s * eig.eigenvectors().col(i).transpose();
    (*r0)[row] = eig.eigenvectors().col(i).dot(g) / s;
  }
  return true;
}

}  // namespace strata::detail
