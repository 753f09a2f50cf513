// Build a factor graph by hand, the way a mapper does: one keyframe at a time, with odometry, optimizing after
// each keyframe with the same Optimizer (its Ceres problem grows with the graph), then closing a loop.
#include <cmath>
#include <iostream>

#include "strata/graph/between_factor.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/prior_factor.h"

int main() {
  using namespace strata;
  FactorGraph graph;
  Optimizer optimizer(graph);
  const Matrix6 odometry_information = Matrix6::Identity() * 100.0;
  // A square path of 4 sides, 5 keyframes a side, with a slightly wrong odometry turn.
  const SE3 step(SO3::identity(), Vector3(1, 0, 0));
  const SE3 turn(SO3::exp(Vector3(0, 0, M_PI / 2 + 0.02)), Vector3(1, 0, 0));
  graph.addPose3(X(0), SE3::identity());
  graph.emplace<PriorFactorSE3>(X(0), SE3::identity(), Matrix6::Identity() * 1e6);
  for (int k = 1; k <= 20; ++k) {
    const SE3& odometry = k % 5 == 0 ? turn : step;
    graph.addPose3(X(k), graph.pose3(X(k - 1)) * odometry);
    graph.emplace<BetweenFactorSE3>(X(k - 1), X(k), odometry, odometry_information);
    optimizer.optimize();
  }
  std::cout << "before the loop closure, x20 is at " << graph.pose3(X(20)).translation().transpose() << '\n';
  // The robot recognizes its start: x20 is where x0 was.
  graph.emplace<BetweenFactorSE3>(X(0), X(20), SE3::identity(), odometry_information);
  const OptimizationSummary summary = optimizer.optimize();
  std::cout << "after:  x20 is at " << graph.pose3(X(20)).translation().transpose() << '\n'
            << summary.toString() << '\n';
  return summary.converged && graph.pose3(X(20)).translation().norm() < 0.1 ? 0 : 1;
}
