// Read a g2o pose graph (or generate a noisy sphere when no file is given), optimize it with SE-Sync's objective
// from the chordal initialization, report both costs, and write the result.
//
//   example_optimize_pose_graph [IN.g2o [OUT.g2o]]
#include <iostream>

#include "strata/core/errors.h"
#include "strata/graph/pose_graph_optimizer.h"
#include "strata/graph/synthetic_pose_graph.h"
#include "strata/io/g2o.h"

int main(int argc, char** argv) {
  using namespace strata;
  try {
    PoseGraphFile file;
    if (argc > 1) {
      file = readPoseGraph(argv[1]);
    } else {
      SphereOptions sphere;
      sphere.rings = 10;
      sphere.poses_per_ring = 20;
      file.graph = makeSpherePoseGraph(sphere).graph;
    }
    PoseGraphOptions options;
    options.objective = Objective::SeSync;
    options.initialization = Initialization::Chordal;
    std::visit(
        [&](const auto& graph) {
          const auto result = optimizePoseGraph(graph, options);
          std::cout << graph.poseIds().size() << " poses, " << graph.edges.size() << " edges\n"
                    << "SE-Sync objective " << result.sesync_cost << ", chi2 " << result.chi2 << "\n"
                    << result.summary.toString() << "\n";
          if (argc > 2) {
            auto optimized = graph;
            optimized.poses = result.poses;
            writeG2o(argv[2], optimized);
          }
        },
        file.graph);
  } catch (const Error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
