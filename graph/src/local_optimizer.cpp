#include "strata/graph/local_optimizer.h"

#include <algorithm>
#include <iterator>
#include <map>
#include <unordered_set>
#include <vector>

#include "ceres_adapter.h"
#include "strata/core/errors.h"
#include "strata/graph/linear_prior_factor.h"

namespace strata {

// Groups of at least held_prior_min_factors_ factors whose only free variable is the same one leave *ids for one
// LinearPriorFactor each (those that cannot be evaluated stay); in key order, so the same graph gives the same problem.
std::vector<std::shared_ptr<const Factor>> LocalOptimizer::collapseHeld(std::vector<FactorId>* ids) const {
  std::map<Key, std::vector<FactorId>> held_on;  // free variable -> the factors it alone of theirs is free in
  for (FactorId id : *ids) {
    const std::vector<Key>& keys = graph_.factor(id).keys();
    std::size_t free = 0;
    Key only = keys.front();
    for (Key k : keys) {
      if (!graph_.isConstant(k)) ++free, only = k;
    }
    if (free == 1 && keys.size() >= 2) held_on[only].push_back(id);
  }
  std::vector<std::shared_ptr<const Factor>> priors;
  std::vector<FactorId> collapsed;
  for (auto& [key, factors] : held_on) {
    if (factors.size() < static_cast<std::size_t>(held_prior_min_factors_)) continue;
    if (held_prior_eligible_ && !held_prior_eligible_(key)) continue;
    std::vector<FactorId> left_out;
    auto prior = linearPrior(graph_, key, factors, &left_out);
    if (!prior) continue;
    priors.push_back(std::move(prior));
    std::set_difference(factors.begin(), factors.end(), left_out.begin(), left_out.end(),
                        std::back_inserter(collapsed));
  }
  std::sort(collapsed.begin(), collapsed.end());
  std::vector<FactorId> kept;
  std::set_difference(ids->begin(), ids->end(), collapsed.begin(), collapsed.end(), std::back_inserter(kept));
  *ids = std::move(kept);
  return priors;
}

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
  std::vector<std::shared_ptr<const Factor>> priors;
  if (held_prior_min_factors_ > 0) priors = collapseHeld(&ids);
  ceres::Problem problem(detail::problemOptions());
  std::unordered_set<Key> added;
  for (FactorId id : ids) detail::addFactor(problem, graph_, graph_.factors().at(id), added);
  for (const auto& factor : substitution.by) detail::addFactor(problem, graph_, factor, added);
  for (const auto& factor : priors) detail::addFactor(problem, graph_, factor, added);
  for (Key key : added) {
    if (graph_.isConstant(key)) problem.SetParameterBlockConstant(graph_.mutableParameters(key));
  }
  return detail::solve(problem, options_);
}

}  // namespace strata
