// What semantic weights gain, against what they could: one scene mapped with the weights off, on, and from the
// ground truth (the oracle: a perfect segmentation, the most any weighting can take off the error), and against
// what chance gives: a placebo taking as much out of the map at random (DynamicEvidence::Placebo).
#pragma once

#include <cstddef>
#include <vector>

namespace strata::eval {

// One scene, seed and map mode, mapped three ways: the trajectory error (ATE) of each.
struct WeightingAtes {
  double off = 0, on = 0, truth = 0;
  double placebo = 0;  // 0: not run
};

struct WeightingGain {
  std::size_t runs = 0;
  double on_ratio = 1;     // mean over the runs of on / off
  double truth_ratio = 1;  // mean of truth / off: the oracle's ratio
  // The share of the oracle's gain the weights reach, (1 - on_ratio) / (1 - truth_ratio): of the mean ratios, so
  // that a seed where the oracle gains nothing does not divide by zero. NaN when the oracle gains nothing.
  double share = 0;
  double worst_on_ratio = 0;  // the largest on / off of a run: whether the weights ever hurt
  // Of the runs with a placebo: the mean placebo / off, and the largest |placebo / off - 1| (how far chance alone
  // moves a run). NaN without placebo runs.
  double placebo_ratio = 0, placebo_spread = 0;
};

// Throws InvalidArgument for no runs or an ATE that is not positive (the placebo's may be 0: not run).
WeightingGain weightingGain(const std::vector<WeightingAtes>& runs);

}  // namespace strata::eval
