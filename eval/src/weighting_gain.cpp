#include "strata/eval/weighting_gain.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/core/errors.h"

namespace strata::eval {

WeightingGain weightingGain(const std::vector<WeightingAtes>& runs) {
  if (runs.empty()) throw InvalidArgument("weightingGain: no runs");
  WeightingGain g;
  g.runs = runs.size();
  double on = 0, truth = 0, placebo = 0;
  std::size_t placebos = 0;
  for (const WeightingAtes& r : runs) {
    if (!(r.off > 0 && r.on > 0 && r.truth > 0 && r.placebo >= 0))
      throw InvalidArgument("weightingGain: an ATE is not positive");
    on += r.on / r.off;
    truth += r.truth / r.off;
    g.worst_on_ratio = std::max(g.worst_on_ratio, r.on / r.off);
    if (r.placebo > 0) {
      ++placebos;
      placebo += r.placebo / r.off;
      g.placebo_spread = std::max(g.placebo_spread, std::abs(r.placebo / r.off - 1));
    }
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  g.placebo_ratio = placebos > 0 ? placebo / static_cast<double>(placebos) : kNaN;
  if (placebos == 0) g.placebo_spread = kNaN;
  g.on_ratio = on / static_cast<double>(runs.size());
  g.truth_ratio = truth / static_cast<double>(runs.size());
  g.share = g.truth_ratio < 1 ? (1 - g.on_ratio) / (1 - g.truth_ratio) : kNaN;
  return g;
}

}  // namespace strata::eval
