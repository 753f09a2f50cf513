// Bundle adjustment of a verified loop (internal to the loop closer): the candidate's neighbourhood keyframes,
// their landmarks and the query camera, refined together on the reprojection errors, the candidate held fixed and
// the neighbourhood's relative poses kept near the mapper's (they fix the scale); when both keyframes saw planes in
// their lidar scans, the planes they share (associated at PnP's pose) constrain the relative pose too, from the
// first solve on: a camera's narrow view of few points leaves a translation-rotation ambiguity that walls and floor
// remove. Then the marginal covariance of the query pose.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "strata/core/pinhole_camera.h"
#include "strata/core/se3.h"
#include "strata/mapping/plane_measurement.h"

namespace strata::detail {

struct LocalLandmark {
  Vector3 position = Vector3::Zero();          // world
  std::vector<std::pair<int, Vector2>> views;  // (index into the neighbourhood's poses, pixel)
  double weight = 1;  // of each of its views, the query's too: less when the point may be on a moving thing
};

struct LoopProblem {
  std::vector<SE3> neighbourhood;  // body poses, world frame; neighbourhood[anchor] is the candidate
  int anchor = 0;
  std::vector<LocalLandmark> landmarks;
  std::vector<std::pair<int, Vector2>> query_views;  // (landmark, pixel) of the PnP inliers
  SE3 query;                                         // body pose from PnP, in the candidate side's world frame
  PinholeCamera camera;
  SE3 T_body_camera;
  double pixel_sigma = 1.0;
  double max_reprojection = 2.0;              // [px] views farther off after the first solve are dropped
  int min_query_views = 15;                   // the query's own views that must remain
  double neighbour_translation_sigma = 0.02;  // [m] how far the mapper's relative poses may be off
  double neighbour_rotation_sigma = 0.01;     // [rad]
  std::vector<PlaneMeasurement> anchor_planes, query_planes;
  // A query plane and an anchor plane are one when, under the visual solution, their normals agree within
  // plane_angle_gate and their offsets within plane_distance_gate, and no other plane of either side is as close.
  double plane_angle_gate = 0.1;      // [rad]
  double plane_distance_gate = 0.2;   // [m]
  double plane_outlier_chi2 = 11.34;  // a shared plane the joint solution leaves this far off (3 dof, 99%) is dropped
};

struct RefinedLoop {
  SE3 T_anchor_query;           // bodies
  Matrix6 covariance;           // of a right perturbation of the query body pose, [translation, rotation]
  double rms_reprojection = 0;  // [px] of the query side's views
  int shared_planes = 0;        // planes both keyframes saw, in the final solution
};

std::optional<RefinedLoop> refineLoop(const LoopProblem& problem);

}  // namespace strata::detail
