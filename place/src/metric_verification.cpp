#include "strata/place/metric_verification.h"

#include <opencv2/calib3d.hpp>

#include "strata/place/batched_search.h"

namespace strata {
namespace {

Vector2 project(const PinholeCamera& c, const Vector3& p) { return {c.fx * p.x() / p.z() + c.cx, c.fy * p.y() / p.z() + c.cy}; }

Vector3 ray(const PinholeCamera& c, const Vector2& u) { return Vector3((u.x() - c.cx) / c.fx, (u.y() - c.cy) / c.fy, 1.0); }

// Midpoint triangulation of two rays (camera a at the origin, b at T_ab), in a's frame; nothing when nearly
// parallel.
std::optional<Vector3> triangulate(const Vector3& ra, const Vector3& rb_in_a, const Vector3& b_origin) {
  const Vector3 w = -b_origin;
  const double aa = ra.dot(ra), bb = rb_in_a.dot(rb_in_a), ab = ra.dot(rb_in_a);
  const double den = aa * bb - ab * ab;
  if (den < 1e-12 * aa * bb) return std::nullopt;
  const double s = (ab * rb_in_a.dot(w) - bb * ra.dot(w)) / den;
  const double t = (aa * rb_in_a.dot(w) - ab * ra.dot(w)) / den;
  return 0.5 * (s * ra + (b_origin + t * rb_in_a));
}

}  // namespace

std::optional<MetricVerification> verifyMetric(const ImageFeatures& candidate, const ImageFeatures& next,
                                               const SE3& T_cn, const ImageFeatures& query, const PinholeCamera& camera,
                                               const MetricVerificationOptions& o) {
  // Points of the candidate frame, triangulated with its successor.
  std::vector<std::optional<Vector3>> points(candidate.keypoints.size());
  const SE3 T_nc = T_cn.inverse();
  for (const auto& [i, j] : mutualMatches(candidate.descriptors, next.descriptors, o.ratio)) {
    const auto p = triangulate(ray(camera, candidate.keypoints[i]), T_cn.rotation() * ray(camera, next.keypoints[j]),
                               T_cn.translation());
    if (!p || p->z() <= 0.1 || p->z() > o.max_depth) continue;
    const Vector3 in_next = T_nc * *p;
    if (in_next.z() <= 0.1) continue;
    if ((project(camera, *p) - candidate.keypoints[i]).norm() > o.max_reprojection ||
        (project(camera, in_next) - next.keypoints[j]).norm() > o.max_reprojection) {
      continue;
    }
    points[i] = p;
  }
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (const auto& [q, c] : mutualMatches(query.descriptors, candidate.descriptors, o.ratio)) {
    if (!points[c]) continue;
    object.emplace_back(static_cast<float>(points[c]->x()), static_cast<float>(points[c]->y()), static_cast<float>(points[c]->z()));
    image.emplace_back(static_cast<float>(query.keypoints[q].x()), static_cast<float>(query.keypoints[q].y()));
  }
  if (static_cast<int>(object.size()) < o.min_points) return std::nullopt;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, 300, static_cast<float>(o.max_reprojection),
                          0.999, inliers, cv::SOLVEPNP_EPNP)) {
    return std::nullopt;
  }
  if (static_cast<int>(inliers.size()) < o.min_inliers) return std::nullopt;
  // Refine on the inliers.
  std::vector<cv::Point3f> in_object;
  std::vector<cv::Point2f> in_image;
  for (int k : inliers) {
    in_object.push_back(object[k]);
    in_image.push_back(image[k]);
  }
  cv::solvePnP(in_object, in_image, K, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Matrix3 R_qc;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R_qc(r, c) = R.at<double>(r, c);
  }
  const SE3 T_qc(SO3::fromMatrix(R_qc), Vector3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
  MetricVerification v;
  v.T_candidate_query = T_qc.inverse();
  v.points = static_cast<int>(object.size());
  v.inliers = static_cast<int>(inliers.size());
  return v;
}

}  // namespace strata
