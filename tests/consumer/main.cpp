// The README's example, built by the install test against an installed Strata.
#include <strata/graph/between_factor.h>
#include <strata/graph/optimizer.h>
#include <iostream>

int main() {
  using namespace strata;
  FactorGraph graph;  // variables live here; Ceres points into them
  graph.addPose3(X(0), SE3());
  graph.addPose3(X(1), SE3(SO3::exp({0, 0, 0.1}), {0.9, 0.1, 0}));
  graph.setConstant(X(0));
  graph.emplace<BetweenFactorSE3>(X(0), X(1), SE3(SO3(), {1, 0, 0}), Matrix6::Identity());
  Optimizer optimizer(graph);  // keeps one ceres::Problem as the graph grows
  std::cout << optimizer.optimize().toString() << "\n" << graph.pose3(X(1)) << "\n";
}
