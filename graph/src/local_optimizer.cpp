#include "strata/graph/local_optimizer.h"

#include <algorithm>
#include <iterator>
#include <unordered_set>
#include <vector>

#include "ceres_adapter.h"
#include "strata/core/errors.h"

namespace strata {

OptimizationSummary LocalOptimizer::optimize(const FactorSubstitution& substitution) {
  // The factors of the free variables, in id order (the order Optimizer adds them in), each once, without those
  // the substitution replaces.
  std::vector<FactorId> ids;
  for (Key key : graph_.freeKeys()) {
    const std::vector<FactorId>& of = graph_.factorsOf(key);
    ids.insert(ids.end(), of.begin(), of.end());
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const std::vector<FactorId>& replaced = substitution.replaced;
  if (!std::is_sorted(replaced.begin(), replaced.end()))
    throw InvalidArgument("LocalOptimizer: the substitution's replaced factors must be in ascending order");
  if (!replaced.empty()) {
    std::vector<FactorId> kept;
    std::set_difference(ids.begin(), ids.end(), replaced.begin(), replaced.end(), std::back_inserter(kept));
    ids = std::move(kept);
  }
  OptimizationSummary out;
  if (ids.empty() && substitution.by.empty()) {
    out.termination = "CONVERGENCE";
    out.message = "no factor touches a free variable";
    out.converged = true;
    return out;
  }
  ceres::Problem problem(detail::problemOptions());
  std::unordered_set<Key> added;
  for (FactorId id : ids) detail::addFactor(problem, graph_, graph_.factors().at(id), added);
  for (const auto& factor : substitution.by) detail::addFactor(problem, graph_, factor, added);
  for (Key key : added) {
    if (graph_.isConstant(key)) problem.SetParameterBlockConstant(graph_.mutableParameters(key));
  }
  return detail::solve(problem, options_);
}

}  // namespace strata
