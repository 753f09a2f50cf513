#include "strata/graph/local_optimizer.h"

#include <algorithm>
#include <iostream>
#include <unordered_set>
#include <vector>

#include "ceres_adapter.h"

namespace strata {

OptimizationSummary LocalOptimizer::optimize() {
  // The factors of the free variables, in id order (the order Optimizer adds them in), each once.
  std::vector<FactorId> ids;
  for (Key key : graph_.freeKeys()) {
    const std::vector<FactorId>& of = graph_.factorsOf(key);
    ids.insert(ids.end(), of.begin(), of.end());
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  OptimizationSummary out;
  if (ids.empty()) {
    out.termination = "CONVERGENCE";
    out.message = "no factor touches a free variable";
    out.converged = true;
    return out;
  }
  ceres::Problem problem(detail::problemOptions());
  std::unordered_set<Key> added;
  std::vector<double*> blocks;
  for (FactorId id : ids) {
    const std::shared_ptr<const Factor>& factor = graph_.factors().at(id);
    blocks.clear();
    for (std::size_t i = 0; i < factor->keys().size(); ++i) {
      const Key key = factor->keys()[i];
      double* x = graph_.mutableParameters(key);
      if (added.insert(key).second) {
        const VariableType type = factor->variableTypes()[i];
        problem.AddParameterBlock(x, ambientSize(type), detail::manifoldFor(type));
        if (graph_.isConstant(key)) problem.SetParameterBlockConstant(x);
      }
      blocks.push_back(x);
    }
    problem.AddResidualBlock(new detail::FactorCostFunction(factor), detail::makeLoss(factor->loss()), blocks);
  }
  ceres::Solver::Options solver_options = detail::solverOptions(options_);
  detail::ProgressCallback progress(options_.progress);
  if (options_.progress) solver_options.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (options_.verbose) std::cout << summary.FullReport() << '\n';
  return detail::summaryOf(summary);
}

}  // namespace strata
