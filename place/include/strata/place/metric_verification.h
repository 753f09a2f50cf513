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
  // RANSAC's hypotheses at most (it stops sooner once 99.9% sure). On tower's loop closure 2,000 instead of 300
  // moved recall from 0.899 to 0.900 for 2.8 times the run time; AP3P's minimal sets instead of EPnP's: 0.876.
  int ransac_iterations = 300;
};

struct MetricVerification {
  SE3 T_candidate_query;  // the query camera in the candidate camera's frame
  // Of a right perturbation T_candidate_query Exp(d), d = [translation, rotation] in the query camera's frame: the
  // PnP Hessian on the inliers over the pixel variance (the larger of pixel_sigma and the inliers' RMS error).
  Matrix6 information = Matrix6::Identity();
  int points = 0, inliers = 0;
  double rms_reprojection = 0;                      // [px] over the inliers
  std::vector<std::pair<int, int>> inlier_matches;  // (query feature, point)
};

// Points in the candidate camera's frame with one descriptor row each.
std::optional<MetricVerification> locateQuery(const std::vector<Vector3>& points, const Descriptors& point_descriptors,
                                              const ImageFeatures& query, const PinholeCamera& camera,
                                              const MetricVerificationOptions& options = {});

// Matches by projection (ORB-SLAM's search by projection), for after a first pose: each point not in `matched`
// is projected into the query camera at T_candidate_query; a feature not in `matched` within `radius` px is its
// match when each is the other's nearest by descriptor among those within the radius and their squared
// descriptor distance is at most `max_squared_distance`. The position settles what the ratio test could not
// (repeated texture makes many true matches ambiguous by descriptor alone). Returns (query feature, point) pairs.
std::vector<std::pair<int, int>> matchByProjection(const std::vector<Vector3>& points,
                                                   const Descriptors& point_descriptors, const ImageFeatures& query,
                                                   const PinholeCamera& camera, const SE3& T_candidate_query,
                                                   const std::vector<std::pair<int, int>>& matched, double radius,
                                                   float max_squared_distance);

// `T_candidate_next`: the successor camera's pose in the candidate camera's frame. Returns nothing when too few
// points or inliers support a pose.
std::optional<MetricVerification> verifyMetric(const ImageFeatures& candidate, const ImageFeatures& next,
                                               const SE3& T_candidate_next, const ImageFeatures& query,
                                               const PinholeCamera& camera,
                                               const MetricVerificationOptions& options = {});

}  // namespace strata
