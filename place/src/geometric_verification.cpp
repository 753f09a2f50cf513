#include "strata/place/geometric_verification.h"

#include <opencv2/calib3d.hpp>

#include "strata/place/batched_search.h"

namespace strata {

Verification verifyPair(const ImageFeatures& a, const ImageFeatures& b, const VerificationOptions& o) {
  Verification v;
  std::vector<cv::Point2f> pa, pb;
  for (const auto& [i, j] : mutualMatches(a.descriptors, b.descriptors, o.ratio, a.kind)) {
    pa.emplace_back(static_cast<float>(a.keypoints[i].x()), static_cast<float>(a.keypoints[i].y()));
    pb.emplace_back(static_cast<float>(b.keypoints[j].x()), static_cast<float>(b.keypoints[j].y()));
  }
  v.matches = static_cast<int>(pa.size());
  if (v.matches < o.min_matches) return v;
  const double f = o.focal > 0 ? o.focal : std::max(a.width, a.height);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << f, 0, a.width / 2.0, 0, f, a.height / 2.0, 0, 0, 1);
  cv::Mat mask;
  const cv::Mat E = cv::findEssentialMat(pa, pb, K, cv::RANSAC, 0.999, o.pixel_threshold, mask);
  if (E.rows != 3 || E.cols != 3) return v;  // degenerate: several or no solutions
  cv::Mat R, t;
  v.inliers = cv::recoverPose(E, pa, pb, K, R, t, mask);
  v.accepted = v.inliers >= o.min_inliers;
  // OpenCV's (R, t) map a's camera coordinates to b's; b's pose in a's frame is the inverse.
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) v.R_ab(r, c) = R.at<double>(c, r);
  }
  const Vector3 t_ba(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  v.t_ab = -(v.R_ab * t_ba);
  return v;
}

}  // namespace strata
