#include "strata/graph/chordal_between_factor.h"

#include <cmath>
#include <string>

#include "strata/core/errors.h"

namespace strata {
namespace {

void checkWeights(double kappa, double tau) {
  if (!(kappa > 0) || !(tau > 0) || !std::isfinite(kappa) || !std::isfinite(tau)) {
    throw InvalidArgument("SE-Sync weights must be positive and finite (kappa=" + std::to_string(kappa) +
                          ", tau=" + std::to_string(tau) + ")");
  }
}

}  // namespace

ChordalBetweenFactorSE2::ChordalBetweenFactorSE2(Key from, Key to, const Pose2& measured, double kappa, double tau)
    : Factor({from, to}, {VariableType::Pose2, VariableType::Pose2}),
      measured_(measured),
      kappa_(kappa),
      tau_(tau),
      local_offset_(measured.rotationMatrix().transpose() * measured.translation()) {
  checkWeights(kappa, tau);
  sqrt_8kappa_ = std::sqrt(8.0 * kappa);
  sqrt_tau_ = std::sqrt(tau);
}

bool ChordalBetweenFactorSE2::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const double* xi = values[0];
  const double* xj = values[1];
  // Rotation from the world into the measurement's frame: (R_i R~)^T, angle -(th_i + th~).
  const double psi = xi[2] + measured_.theta();
  const double c = std::cos(psi), s = std::sin(psi);
  const double dx = xj[0] - xi[0], dy = xj[1] - xi[1];
  // e = (R_i R~)^T (t_j - t_i) - R~^T t~; R~^T t~ is constant.
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const double half = 0.5 * wrapAngle(xj[2] - psi);
  residuals[0] = sqrt_tau_ * (lx - local_offset_.x());
  residuals[1] = sqrt_tau_ * (ly - local_offset_.y());
  residuals[2] = sqrt_8kappa_ * std::sin(half);
  if (!jacobians) return true;
  const double dr = 0.5 * sqrt_8kappa_ * std::cos(half);
  // d/dpsi of (lx, ly) is (ly, -lx).
  if (double* J = jacobians[0]) {  // 3 x 3, row-major
    J[0] = -sqrt_tau_ * c;
    J[1] = -sqrt_tau_ * s;
    J[2] = sqrt_tau_ * ly;
    J[3] = sqrt_tau_ * s;
    J[4] = -sqrt_tau_ * c;
    J[5] = -sqrt_tau_ * lx;
    J[6] = 0;
    J[7] = 0;
    J[8] = -dr;
  }
  if (double* J = jacobians[1]) {
    J[0] = sqrt_tau_ * c;
    J[1] = sqrt_tau_ * s;
    J[2] = 0;
    J[3] = -sqrt_tau_ * s;
    J[4] = sqrt_tau_ * c;
    J[5] = 0;
    J[6] = 0;
    J[7] = 0;
    J[8] = dr;
  }
  return true;
}

ChordalBetweenFactorSE3::ChordalBetweenFactorSE3(Key from, Key to, const SE3& measured, double kappa, double tau)
    : Factor({from, to}, {VariableType::Pose3, VariableType::Pose3}),
      between_(from, to, measured, seSyncInformation(kappa, tau)),
      kappa_(kappa),
      tau_(tau) {}

Matrix6 ChordalBetweenFactorSE3::seSyncInformation(double kappa, double tau) {
  checkWeights(kappa, tau);
  Matrix6 information = Matrix6::Zero();
  information.diagonal() << tau, tau, tau, 8 * kappa, 8 * kappa, 8 * kappa;
  return information;
}

bool ChordalBetweenFactorSE3::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  return between_.evaluate(values, residuals, jacobians);
}

}  // namespace strata
