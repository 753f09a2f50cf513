// Synthetic pose graphs with known ground truth: a robot driving rings around a sphere (like g2o's
// create_sphere), with noisy odometry and loop closures between neighbouring rings.
#pragma once

#include <cstdint>

#include "strata/graph/pose_graph.h"
#include "strata/graph/pose_graph_initialization.h"

namespace strata {

struct SphereOptions {
  int rings = 50;
  int poses_per_ring = 50;
  double radius = 50.0;
  double translation_sigma = 0.05;  // per-axis noise of each measurement [m]
  double rotation_sigma = 0.01;     // per-axis noise of each measurement [rad]
  std::uint64_t seed = 1;
};

struct SyntheticPoseGraph {
  // Measurements with noise; vertex estimates are the odometry chain, as a robot would have them.
  PoseGraph3D graph;
  PoseEstimates<SE3> ground_truth;
};

// Throws InvalidArgument for fewer than 2 rings, 3 poses per ring, or non-positive radius or sigmas.
SyntheticPoseGraph makeSpherePoseGraph(const SphereOptions& options);

}  // namespace strata
