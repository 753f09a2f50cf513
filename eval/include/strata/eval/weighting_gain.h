// What semantic weights gain, against what they could: one scene mapped with the weights off, on, and from the
// ground truth (the oracle: a perfect segmentation, the most any weighting can take off the error), and against
// what chance gives: a placebo taking as much out of the map at random (DynamicEvidence::Placebo).
#pragma once

#include <cstddef>
#include <vector>

namespace strata::eval {

// One scene, seed and map mode, mapped three ways: the trajectory error (ATE) of each, and of each placebo draw
// (none: not run).
struct WeightingAtes {
  double off = 0, on = 0, truth = 0;
  std::vector<double> placebos;
};

struct WeightingGain {
  std::size_t runs = 0;
  double on_ratio = 1;     // mean over the runs of on / off
  double truth_ratio = 1;  // mean of truth / off: the oracle's ratio
  // The share of the oracle's gain the weights reach, (1 - on_ratio) / (1 - truth_ratio): of the mean ratios, so
  // that a seed where the oracle gains nothing does not divide by zero. NaN when the oracle gains nothing.
  double share = 0;
  double worst_on_ratio = 0;  // the largest on / off of a run: whether the weights ever hurt
  // Of the placebo's draws: the mean placebo / off, and the largest |placebo / off - 1| (how far chance alone
  // moves a run). NaN without placebo draws.
  double placebo_ratio = 0, placebo_spread = 0;
  // How often a ratio is above `bound` (weights that never hurt by more than it): the share of the runs with the
  // weights on, of the runs with the oracle's, and of the placebo's draws (NaN without them). The placebo's is
  // chance's rate: a weighting that knows nothing of the people, taking as much out, breaks the bound that often.
  double on_above = 0, truth_above = 0, placebo_above = 0;
};

// Throws InvalidArgument for no runs or an ATE that is not positive.
WeightingGain weightingGain(const std::vector<WeightingAtes>& runs, double bound = 1.03);

}  // namespace strata::eval
