#include "strata/graph/relative_poses_factor.h"

#include "strata/core/errors.h"

namespace strata {
namespace {

std::vector<VariableType> poseTypes(std::size_t n) { return std::vector<VariableType>(n, VariableType::Pose3); }

}  // namespace

RelativePosesFactor::RelativePosesFactor(std::vector<Key> poses, const std::vector<SE3>& relative, MatrixX W,
                                         VectorX r0)
    : Factor(poses, poseTypes(poses.size())), W_(std::move(W)), r0_(std::move(r0)) {
  if (poses.size() < 2 || relative.size() + 1 != poses.size())
    throw InvalidArgument("RelativePosesFactor: an anchor and at least one pose, each but the anchor with its relative pose");
  if (W_.rows() == 0 || W_.cols() != 6 * static_cast<Eigen::Index>(relative.size()) || r0_.size() != W_.rows())
    throw InvalidArgument("RelativePosesFactor: W must have 6 columns per relative pose and rows as r0 has entries");
  for (std::size_t i = 0; i < relative.size(); ++i)
    errors_.emplace_back(poses[0], poses[i + 1], relative[i], Matrix6::Identity());
}

bool RelativePosesFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  using Block = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
  const std::size_t m = errors_.size();
  VectorX e(6 * static_cast<Eigen::Index>(m));
  Jacobian anchor;
  if (jacobians && jacobians[0]) anchor = Jacobian::Zero(W_.rows(), 6);
  for (std::size_t i = 0; i < m; ++i) {
    const double* pair[2] = {values[0], values[i + 1]};
    Block of_anchor, of_pose;
    double* pair_jacobians[2] = {of_anchor.data(), of_pose.data()};
    const auto col = static_cast<Eigen::Index>(6 * i);
    if (!errors_[i].evaluate(pair, e.data() + col, jacobians ? pair_jacobians : nullptr)) return false;
    if (!jacobians) continue;
    if (jacobians[0]) anchor.noalias() += W_.middleCols<6>(col) * of_anchor;
    if (jacobians[i + 1]) Eigen::Map<Jacobian>(jacobians[i + 1], W_.rows(), 6).noalias() = W_.middleCols<6>(col) * of_pose;
  }
  Eigen::Map<VectorX>(residuals, W_.rows()).noalias() = W_ * e + r0_;
  if (jacobians && jacobians[0]) Eigen::Map<Jacobian>(jacobians[0], W_.rows(), 6) = anchor;
  return true;
}

}  // namespace strata
