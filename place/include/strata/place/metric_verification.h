// Metric verification of a loop candidate when poses near the candidate are known (a mapper's keyframes): the
// candidate frame's features matched to its successor's are triangulated with the known relative pose, and the
// query frame is placed against those points by PnP with RANSAC (OpenCV). The result is the query camera's pose in
// the candidate camera's frame, with metric scale.
#pragma once

#include <optional>

#include "strata/core/se3.h"
#include "strata/place/image_features.h"

namespace strata {

struct PinholeCamera {
  double fx = 500, fy = 500, cx = 319.5, cy = 239.5;
};

struct MetricVerificationOptions {
  float ratio = 0.8f;
  double max_reprojection = 2.0;  // [px] triangulation and PnP inlier threshold
  double max_depth = 30;          // [m] triangulated points farther are dropped (too little parallax)
  int min_points = 30;            // triangulated points matched to the query, before RANSAC
  int min_inliers = 30;           // PnP inliers to accept
};

struct MetricVerification {
  SE3 T_candidate_query;  // the query camera in the candidate camera's frame
  int points = 0, inliers = 0;
};

// `T_candidate_next`: the successor camera's pose in the candidate camera's frame. Returns nothing when too few
// points or inliers support a pose.
std::optional<MetricVerification> verifyMetric(const ImageFeatures& candidate, const ImageFeatures& next,
                                               const SE3& T_candidate_next, const ImageFeatures& query,
                                               const PinholeCamera& camera, const MetricVerificationOptions& options = {});

}  // namespace strata
