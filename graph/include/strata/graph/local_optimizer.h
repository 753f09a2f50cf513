// LocalOptimizer: Levenberg-Marquardt over the free variables of a FactorGraph (those not constant) and the factors
// that touch them, in a Ceres problem built for each call; the constant variables those factors reach enter it held.
//
// Optimizer keeps one problem of the whole graph, and Ceres walks all of it at every solve (to drop the blocks
// held constant and to sum their cost), so a solve of a small window costs in proportion to the map. Here a solve
// costs in proportion to the free part and its factors: a mapper's local window, whatever the map's size. The
// result is the same optimization: a factor on constant variables only changes neither the step nor the
// convergence tests.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"

namespace strata {

// Factors of the graph that a local solve replaces by others that sum them (ScalarMeasurementsFactor: a floor's
// measurements by the keyframes held constant), so that its cost stays that of the window, not of all that the
// window's variables were ever measured from. `by` need not be in the graph.
struct FactorSubstitution {
  std::vector<FactorId> replaced;  // in ascending order
  std::vector<std::shared_ptr<const Factor>> by;
};

class LocalOptimizer {
 public:
  explicit LocalOptimizer(FactorGraph& graph, OptimizerOptions options = {}) : graph_(graph), options_(options) {}

  // Optimizes the free variables in place. The summary's costs are over the factors that touch a free variable
  // (not the whole graph's objective); with no such factor, nothing changes. The substitution's factors replace
  // those it names. Throws InvalidArgument when those are not in ascending order.
  OptimizationSummary optimize(const FactorSubstitution& substitution = {});

  const OptimizerOptions& options() const { return options_; }
  void setOptions(const OptimizerOptions& options) { options_ = options; }

  // With n > 0, every free variable that is the only free one of at least n factors (a wall's views from the
  // keyframes that left a mapper's window) enters with those factors replaced by their LinearPriorFactor at the
  // solve's start: the solve then costs what the window costs, not what the variable was ever measured from. The
  // step differs from the full problem's only by how the held factors' Jacobians and robust weights would change
  // over the solve's own (small) steps. The summary's costs then count the priors in place of those factors (the
  // same changes, another constant). 0 (the default): every factor enters as it is. With `eligible` given, only the
  // variables it accepts are summarized so.
  void setHeldPriors(int n, std::function<bool(Key)> eligible = {}) {
    held_prior_min_factors_ = n;
    held_prior_eligible_ = std::move(eligible);
  }

 private:
  std::vector<std::shared_ptr<const Factor>> collapseHeld(std::vector<FactorId>* ids) const;

  FactorGraph& graph_;
  OptimizerOptions options_;
  int held_prior_min_factors_ = 0;
  std::function<bool(Key)> held_prior_eligible_;
};

}  // namespace strata
