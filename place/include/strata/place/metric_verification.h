// Metric verification of a loop candidate when 3-D points near the candidate are known: the query frame's features
// are matched to the points' descriptors and the query camera is placed against them by PnP with RANSAC (OpenCV),
// then refined on the inliers. The result is the query camera's pose in the candidate camera's frame, with metric
// scale and an information matrix for a loop-closure factor.
//
// The points come from a mapper's landmarks (triangulated over several keyframes), or, with verifyMetric, from the
// candidate frame and its successor at a known relative pose.
#pragma once

#include <optional>
#include <vector>

#include "strata/core/pinhole_camera.h"
#include "strata/core/se3.h"
#include "strata/place/image_features.h"

namespace strata {

struct MetricVerificationOptions {
  float ratio = 0.8f;
  double max_reprojection = 2.0;  // [px] triangulation and PnP inlier threshold
  double max_depth = 30;          // [m] triangulated points farther are dropped (too little parallax)
  int min_points = 30;            // points matched to the query, before RANSAC
  int min_inliers = 30;           // PnP inliers to accept
  double min_inlier_ratio = 0;    // inliers / matched points to accept
  double pixel_sigma = 1.0;       // [px] floor of the pixel noise the information assumes
};

struct MetricVerification {
  SE3 T_candidate_query;  // the query camera in the candidate camera's frame
  // Of a right perturbation T_candidate_query Exp(d), d = [translation, rotation] in the query camera's frame: the
  // PnP Hessian on the inliers over the pixel variance (the larger of pixel_sigma and the inliers' RMS error).
  Matrix6 information = Matrix6::Identity();
  int points = 0, inliers = 0;
  double rms_reprojection = 0;  // [px] over the inliers
  std::vector<std::pair<int, int>> inlier_matches;  // (query feature, point)
};

// Points in the candidate camera's frame with one descriptor row each.
std::optional<MetricVerification> locateQuery(const std::vector<Vector3>& points, const Descriptors& point_descriptors,
                                              const ImageFeatures& query, const PinholeCamera& camera,
                                              const MetricVerificationOptions& options = {});

// `T_candidate_next`: the successor camera's pose in the candidate camera's frame. Returns nothing when too few
// points or inliers support a pose.
std::optional<MetricVerification> verifyMetric(const ImageFeatures& candidate, const ImageFeatures& next,
                                               const SE3& T_candidate_next, const ImageFeatures& query,
                                               const PinholeCamera& camera, const MetricVerificationOptions& options = {});

}  // namespace strata
