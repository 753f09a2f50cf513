#include <iostream>

#include <strata/graph/between_factor.h>
#include <strata/graph/optimizer.h>

int main() {
  using namespace strata;
  FactorGraph graph;
  graph.addPose2(X(0), Pose2());
  graph.addPose2(X(1), Pose2(0.5, 0.3, 0.2));
  graph.setConstant(X(0));
  graph.emplace<BetweenFactorSE2>(X(0), X(1), Pose2(1, 0, 0), Matrix3::Identity());
  Optimizer optimizer(graph);
  const OptimizationSummary summary = optimizer.optimize();
  std::cout << (summary.converged ? "converged " : "failed ") << graph.pose2(X(1)) << '\n';
  return summary.converged ? 0 : 1;
}
