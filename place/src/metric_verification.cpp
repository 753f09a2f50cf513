#include "strata/place/metric_verification.h"

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <limits>

#include "strata/place/batched_search.h"
#include "strata/place/triangulation.h"

namespace strata {
namespace {

SE3 fromOpenCv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Matrix3 m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = R.at<double>(r, c);
  }
  return SE3(SO3::fromMatrix(m), Vector3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
}

// Gauss-Newton information of the query pose (right perturbation, [translation, rotation] in the query frame)
// from the inliers' pixel errors, and their RMS.
Matrix6 poseInformation(const SE3& T_qc, const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image,
                        const std::vector<int>& inliers, const PinholeCamera& camera, double pixel_sigma, double* rms) {
  Matrix6 H = Matrix6::Zero();
  double sum = 0;
  for (int k : inliers) {
    const Vector3 y = T_qc * Vector3(object[k].x, object[k].y, object[k].z);
    Eigen::Matrix<double, 3, 6> dp;  // d (point in the query frame) / d perturbation
    dp.leftCols<3>() = -Matrix3::Identity();
    dp.rightCols<3>() = SO3::hat(y);
    const Eigen::Matrix<double, 2, 6> J = camera.projectionJacobian(y) * dp;
    H += J.transpose() * J;
    sum += (camera.project(y) - Vector2(image[k].x, image[k].y)).squaredNorm();
  }
  *rms = inliers.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(inliers.size()));
  const double sigma = std::max(pixel_sigma, *rms);
  return H / (sigma * sigma);
}

// RANSAC's hypotheses needed to draw, with 99.9% probability, one all-inlier minimal set of the least inlier share a
// pose may have and still pass (the larger of min_inliers / matches and min_inlier_ratio): more cannot find a pose
// that passes where these found none. With few matches that share is high and the bound far below the cap; with
// many, the cap rules (and RANSAC's own stop, once a good pose raises the share, comes sooner still).
int ransacHypotheses(std::size_t matches, const MetricVerificationOptions& o) {
  constexpr int kMinimalSet = 5;  // EPnP's, as solvePnPRansac draws it
  constexpr double kConfidence = 0.999;
  const double n = static_cast<double>(matches);
  const double share = std::min(1.0, std::max(static_cast<double>(o.min_inliers) / n, o.min_inlier_ratio));
  const double all_inliers = std::pow(share, kMinimalSet);
  if (all_inliers >= 1) return 1;
  const double needed = std::ceil(std::log(1 - kConfidence) / std::log(1 - all_inliers));
  return static_cast<int>(std::min<double>(o.ransac_iterations, std::max(1.0, needed)));
}

}  // namespace

std::optional<MetricVerification> locateQuery(const std::vector<Vector3>& points, const Descriptors& point_descriptors,
                                              const ImageFeatures& query, const PinholeCamera& camera,
                                              const MetricVerificationOptions& o) {
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  if (points.empty() || query.keypoints.empty()) return std::nullopt;
  const std::vector<std::pair<int, int>> matches =
      mutualMatches(query.descriptors, point_descriptors, o.ratio, query.kind);
  for (const auto& [q, c] : matches) {
    const Vector3& p = points[c];
    object.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    image.emplace_back(static_cast<float>(query.keypoints[q].x()), static_cast<float>(query.keypoints[q].y()));
  }
  if (static_cast<int>(object.size()) < std::max(o.min_points, 4)) return std::nullopt;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, ransacHypotheses(object.size(), o),
                          static_cast<float>(o.max_reprojection), 0.999, inliers, cv::SOLVEPNP_EPNP)) {
    return std::nullopt;
  }
  if (static_cast<int>(inliers.size()) < o.min_inliers ||
      static_cast<double>(inliers.size()) < o.min_inlier_ratio * static_cast<double>(object.size())) {
    return std::nullopt;
  }
  std::vector<cv::Point3f> in_object;
  std::vector<cv::Point2f> in_image;
  for (int k : inliers) {
    in_object.push_back(object[k]);
    in_image.push_back(image[k]);
  }
  // Refined on the inliers; kept only when it fits them better (the iterative solver can run off from a poor start).
  double rms = 0, refined_rms = 0;
  const SE3 T_ransac = fromOpenCv(rvec, tvec);
  poseInformation(T_ransac, object, image, inliers, camera, o.pixel_sigma, &rms);
  cv::solvePnP(in_object, in_image, K, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  const SE3 T_refined = fromOpenCv(rvec, tvec);
  poseInformation(T_refined, object, image, inliers, camera, o.pixel_sigma, &refined_rms);
  const SE3 T_qc = refined_rms <= rms ? T_refined : T_ransac;
  if (std::min(rms, refined_rms) > o.max_reprojection) return std::nullopt;
  MetricVerification v;
  v.T_candidate_query = T_qc.inverse();
  v.points = static_cast<int>(object.size());
  v.inliers = static_cast<int>(inliers.size());
  v.information = poseInformation(T_qc, object, image, inliers, camera, o.pixel_sigma, &v.rms_reprojection);
  for (int k : inliers) v.inlier_matches.push_back(matches[k]);
  return v;
}

std::vector<std::pair<int, int>> matchByProjection(const std::vector<Vector3>& points,
                                                   const Descriptors& point_descriptors, const ImageFeatures& query,
                                                   const PinholeCamera& camera, const SE3& T_candidate_query,
                                                   const std::vector<std::pair<int, int>>& matched, double radius,
                                                   float max_squared_distance) {
  const std::size_t features = query.keypoints.size();
  std::vector<bool> feature_taken(features, false), point_taken(points.size(), false);
  for (const auto& [f, p] : matched) {
    feature_taken[static_cast<std::size_t>(f)] = true;
    point_taken[static_cast<std::size_t>(p)] = true;
  }
  constexpr float kNone = std::numeric_limits<float>::infinity();
  std::vector<int> best_feature(points.size(), -1), best_point(features, -1);
  std::vector<float> point_best(points.size(), kNone), feature_best(features, kNone);
  const SE3 T_query_candidate = T_candidate_query.inverse();
  const int dim = static_cast<int>(point_descriptors.cols());
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (point_taken[p]) continue;
    const Vector3 in_query = T_query_candidate * points[p];
    if (in_query.z() <= 0) continue;
    const Vector2 pixel = camera.project(in_query);
    for (std::size_t f = 0; f < features; ++f) {
      if (feature_taken[f] || (query.keypoints[f] - pixel).norm() > radius) continue;
      const float d = squaredDistance(query.descriptors.row(static_cast<Eigen::Index>(f)).data(),
                                      point_descriptors.row(static_cast<Eigen::Index>(p)).data(), dim);
      if (d < point_best[p]) {
        point_best[p] = d;
        best_feature[p] = static_cast<int>(f);
      }
      if (d < feature_best[f]) {
        feature_best[f] = d;
        best_point[f] = static_cast<int>(p);
      }
    }
  }
  std::vector<std::pair<int, int>> out;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const int f = best_feature[p];
    if (f >= 0 && best_point[static_cast<std::size_t>(f)] == static_cast<int>(p) &&
        point_best[p] <= max_squared_distance) {
      out.emplace_back(f, static_cast<int>(p));
    }
  }
  return out;
}

std::optional<MetricVerification> verifyMetric(const ImageFeatures& candidate, const ImageFeatures& next,
                                               const SE3& T_cn, const ImageFeatures& query, const PinholeCamera& camera,
                                               const MetricVerificationOptions& o) {
  TriangulationOptions t;
  t.max_reprojection = o.max_reprojection;
  t.max_depth = o.max_depth;
  t.min_parallax_deg = 0;
  const std::vector<SE3> poses{SE3(), T_cn};
  std::vector<Vector3> points;
  std::vector<int> rows;
  for (const auto& [i, j] : mutualMatches(candidate.descriptors, next.descriptors, o.ratio, candidate.kind)) {
    const auto p = triangulatePoint(poses, {candidate.keypoints[i], next.keypoints[j]}, camera, t);
    if (!p || p->inliers.size() < 2) continue;
    points.push_back(p->position);
    rows.push_back(i);
  }
  Descriptors descriptors(static_cast<Eigen::Index>(rows.size()), candidate.descriptors.cols());
  for (std::size_t r = 0; r < rows.size(); ++r)
    descriptors.row(static_cast<Eigen::Index>(r)) = candidate.descriptors.row(rows[r]);
  return locateQuery(points, descriptors, query, camera, o);
}

}  // namespace strata
