// Information matrices of measurements: checks, repair and the weights SE-Sync derives from them.
#pragma once

#include <Eigen/Core>

#include "strata/core/types.h"

namespace strata {

// True when the symmetric part of M is positive definite (Cholesky succeeds).
bool isPositiveDefinite(const MatrixX& M);

// The repair rule for information matrices that are not positive definite: symmetrize, then clip the
// eigenvalues from below at max(kRelativeFloor * largest |eigenvalue|, kAbsoluteFloor). This is the
// nearest positive-definite matrix in the Frobenius norm among those whose eigenvalues respect the floor.
constexpr double kRelativeEigenvalueFloor = 1e-9;
constexpr double kAbsoluteEigenvalueFloor = 1e-12;
MatrixX nearestPositiveDefinite(const MatrixX& M);

// Upper-triangular U with U^T U = M, for whitening residuals; M must be positive definite.
MatrixX sqrtInformation(const MatrixX& M);

// BetweenFactorSE3's information from the information of a right perturbation T Exp([rho; phi]) of the measured
// relative pose (what a least-squares estimate of it gives): the factor's rotation error is vec(q) ~ phi / 2, so the
// rotation rows and columns scale by 2 (4 on the rotation block).
Matrix6 betweenInformationFromTangent(const Matrix6& tangent_information);
// The other way: the covariance of the right perturbation [rho; phi] that a BetweenFactorSE3 (or a PoseGraph3D
// edge) of this information describes.
Matrix6 tangentCovarianceFromBetween(const Matrix6& between_information);

// SE-Sync's scalar weights, exactly as its g2o reader derives them (see docs/factors.md):
//   2-D (order x, y, theta): tau = 2 / tr(Omega_tt^-1), kappa = Omega_33;
//   3-D (order t, R):        tau = 3 / tr(Omega_tt^-1), kappa = 3 / (2 tr(Omega_RR^-1)).
// The cross blocks are ignored. The values can be non-positive when the blocks are not positive definite.
struct SeSyncWeights {
  double kappa = 0;
  double tau = 0;
};
SeSyncWeights seSyncWeights(const Matrix3& information_2d);
SeSyncWeights seSyncWeights(const Matrix6& information_3d);

}  // namespace strata
