#include "strata/eval/weighting_gain.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/core/errors.h"

namespace strata::eval {

WeightingGain weightingGain(const std::vector<WeightingAtes>& runs, double bound) {
  if (runs.empty()) throw InvalidArgument("weightingGain: no runs");
  WeightingGain g;
  g.runs = runs.size();
  double on = 0, truth = 0, placebo = 0, placebo_above = 0;
  std::size_t placebos = 0;
  for (const WeightingAtes& r : runs) {
    const bool placebos_positive = std::all_of(r.placebos.begin(), r.placebos.end(), [](double p) { return p > 0; });
    if (!(r.off > 0 && r.on > 0 && r.truth > 0 && placebos_positive))
      throw InvalidArgument("weightingGain: an ATE is not positive");
    on += r.on / r.off;
    truth += r.truth / r.off;
    g.on_above += r.on / r.off > bound;
    g.truth_above += r.truth / r.off > bound;
    g.worst_on_ratio = std::max(g.worst_on_ratio, r.on / r.off);
    for (const double p : r.placebos) {
      ++placebos;
      placebo += p / r.off;
      placebo_above += p / r.off > bound;
      g.placebo_spread = std::max(g.placebo_spread, std::abs(p / r.off - 1));
    }
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const auto n = static_cast<double>(runs.size());
  g.placebo_ratio = placebos > 0 ? placebo / static_cast<double>(placebos) : kNaN;
  g.placebo_above = placebos > 0 ? placebo_above / static_cast<double>(placebos) : kNaN;
  if (placebos == 0) g.placebo_spread = kNaN;
  g.on_ratio = on / n;
  g.truth_ratio = truth / n;
  g.on_above /= n;
  g.truth_above /= n;
  g.share = g.truth_ratio < 1 ? (1 - g.on_ratio) / (1 - g.truth_ratio) : kNaN;
  return g;
}

}  // namespace strata::eval
