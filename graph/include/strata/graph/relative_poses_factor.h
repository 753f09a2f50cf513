// RelativePosesFactor: a Gaussian on where poses X_1..X_m lie relative to an anchor X_0, the form in which a
// marginal (Schur complement) over a few keyframes is kept.
//
// r = W e(X) + r0 with e = [e_1; ...; e_m] and e_i BetweenFactorSE3's error of X_0^-1 X_i against the relative pose
// Z_i it had when the summary was made (e = 0 there). W (rows x 6m) and r0 are the square root of the marginal's
// information and its gradient there (marginal_summary.h). The residual depends only on the relative poses: when the
// whole group moves rigidly, as a loop's correction of a building's large scale moves a few keyframes, it is unchanged.
#pragma once

#include <vector>

#include "strata/core/se3.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/factor.h"

namespace strata {

class RelativePosesFactor final : public Factor {
 public:
  // poses[0] is the anchor, relative[i] = Z_{i+1}; W has 6 (poses.size() - 1) columns and r0 its rows. Throws
  // InvalidArgument when the sizes disagree, fewer than two poses are given or W has no rows.
  RelativePosesFactor(std::vector<Key> poses, const std::vector<SE3>& relative, MatrixX W, VectorX r0);
  int residualDimension() const override { return static_cast<int>(W_.rows()); }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;

 private:
  std::vector<BetweenFactorSE3> errors_;  // e_i, unit information
  MatrixX W_;
  VectorX r0_;
};

}  // namespace strata
