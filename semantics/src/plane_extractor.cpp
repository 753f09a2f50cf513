#include "strata/semantics/plane_extractor.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace strata {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Least-squares plane through the inliers (PCA), oriented towards the sensor, with its measurement information.
PlaneObservation fit(const Cloud& cloud, const std::vector<int>& inliers, const PlaneExtractorOptions& o) {
  PlaneObservation obs;
  obs.inliers = static_cast<int>(inliers.size());
  Vector3 mean = Vector3::Zero();
  obs.extent_min = Vector3::Constant(1e300);
  obs.extent_max = -obs.extent_min;
  for (int i : inliers) {
    const Vector3 p = cloud[i].getVector3fMap().cast<double>();
    mean += p;
    obs.extent_min = obs.extent_min.cwiseMin(p);
    obs.extent_max = obs.extent_max.cwiseMax(p);
  }
  mean /= inliers.size();
  Matrix3 scatter = Matrix3::Zero();
  for (int i : inliers) {
    const Vector3 d = cloud[i].getVector3fMap().cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const double n = static_cast<double>(inliers.size());
  Eigen::SelfAdjointEigenSolver<Matrix3> eig(scatter / n);
  Vector3 normal = eig.eigenvectors().col(0);
  if (normal.dot(-mean) < 0) normal = -normal;  // towards the sensor at the origin
  obs.plane = Plane3(normal, -normal.dot(mean));
  obs.centroid = mean;
  const double sigma = std::max(o.min_sigma, std::sqrt(std::max(eig.eigenvalues()(0), 0.0)));
  const double effective = std::min<double>(n, o.max_effective_points);
  // Tilt of the normal: sigma / (spread along the narrower in-plane axis), d: sigma, both over sqrt(effective).
  const double spread = std::sqrt(std::max(eig.eigenvalues()(1), 1e-6));
  const double tilt_info = effective * spread * spread / (sigma * sigma), d_info = effective / (sigma * sigma);
  obs.information = Vector3(tilt_info, tilt_info, d_info).asDiagonal();
  const std::size_t stride = std::max<std::size_t>(1, inliers.size() / std::max(1, o.max_sample));
  for (std::size_t i = 0; i < inliers.size(); i += stride)
    obs.sample.push_back(cloud[inliers[i]].getVector3fMap().cast<double>());
  return obs;
}

// The largest connected part of a candidate's inliers, if it is a surface: a RANSAC plane can also collect strips
// of other surfaces it cuts (the floor's lidar rings along a wall line, a ceiling strip above it). Connectivity is
// taken on a grid in the plane's coordinates with cells of cluster_tolerance (8-neighbourhoods), which is linear
// in the points, where a radius search with a large radius is not.
std::vector<int> largestPatch(const Cloud& cloud, const std::vector<int>& inliers, const Vector3& normal,
                              const PlaneExtractorOptions& o) {
  const Eigen::Matrix<double, 3, 2> B = Plane3(normal, 0.0).tangentBasis();
  const double cell = o.cluster_tolerance;
  std::unordered_map<std::int64_t, std::vector<int>> cells;
  auto key = [](std::int64_t i, std::int64_t j) { return (i << 32) ^ (j & 0xffffffff); };
  for (int index : inliers) {
    const Eigen::Vector2d uv = B.transpose() * cloud[index].getVector3fMap().cast<double>();
    cells[key(static_cast<std::int64_t>(std::floor(uv.x() / cell)),
              static_cast<std::int64_t>(std::floor(uv.y() / cell)))]
        .push_back(index);
  }
  // Breadth-first over occupied cells; the component with the most points wins.
  std::unordered_map<std::int64_t, int> component;
  std::vector<int> best;
  for (const auto& [start, unused] : cells) {
    if (component.count(start)) continue;
    const int id = static_cast<int>(component.size());
    std::vector<int> points;
    std::vector<std::int64_t> queue{start};
    component[start] = id;
    while (!queue.empty()) {
      const std::int64_t c = queue.back();
      queue.pop_back();
      const auto& members = cells[c];
      points.insert(points.end(), members.begin(), members.end());
      const std::int64_t ci = c >> 32, cj = static_cast<std::int32_t>(c & 0xffffffff);
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const std::int64_t n = key(ci + di, cj + dj);
          if (cells.count(n) && !component.count(n)) {
            component[n] = id;
            queue.push_back(n);
          }
        }
      }
    }
    if (points.size() > best.size()) best = std::move(points);
  }
  if (best.empty()) return {};
  // A surface spreads in two directions; a strip (a line of points within the band) does not.
  Vector3 mean = Vector3::Zero();
  for (int i : best) mean += cloud[i].getVector3fMap().cast<double>();
  mean /= best.size();
  Matrix3 scatter = Matrix3::Zero();
  for (int i : best) {
    const Vector3 d = cloud[i].getVector3fMap().cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(scatter / best.size());
  if (std::sqrt(std::max(eig.eigenvalues()(1), 0.0)) < o.min_patch_width / std::sqrt(12.0)) return {};
  std::sort(best.begin(), best.end());  // a deterministic order, whatever the hash map's
  return best;
}

}  // namespace

std::vector<PlaneObservation> extractPlanes(const std::vector<Eigen::Vector3f>& points, const PlaneExtractorOptions& o,
                                            PlaneExtractionReport* report) {
  // PCL reports degenerate RANSAC samples on the console; they are expected and handled here.
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  PlaneExtractionReport r;
  r.input_points = points.size();
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) {
      ++r.invalid_points;
      continue;
    }
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  if (o.voxel_size > 0 && !cloud->empty()) {
    Cloud::Ptr filtered(new Cloud);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const float v = static_cast<float>(o.voxel_size);
    grid.setLeafSize(v, v, v);
    grid.filter(*filtered);
    cloud = filtered;
  }
  r.used_points = cloud->size();
  std::vector<PlaneObservation> out;
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(false);  // refined below by our own least squares
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(o.distance_threshold);
  seg.setMaxIterations(o.ransac_iterations);
  pcl::ExtractIndices<pcl::PointXYZ> extract;
  // Every candidate's inliers leave the cloud, accepted or not, so the search always ends.
  for (int attempt = 0; attempt < 2 * o.max_planes && static_cast<int>(out.size()) < o.max_planes &&
                        static_cast<int>(cloud->size()) >= o.min_inliers;
       ++attempt) {
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coefficients;
    seg.setInputCloud(cloud);
    seg.segment(*inliers, coefficients);
    if (static_cast<int>(inliers->indices.size()) < o.min_inliers) break;
    if (coefficients.values.size() < 4) break;
    const Vector3 normal(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    const std::vector<int> patch =
        normal.norm() > 0 ? largestPatch(*cloud, inliers->indices, normal, o) : std::vector<int>{};
    if (static_cast<int>(patch.size()) >= o.min_inliers) {
      PlaneObservation obs = fit(*cloud, patch, o);
      if (obs.inliers > 0) out.push_back(obs);
    }
    Cloud::Ptr rest(new Cloud);
    extract.setInputCloud(cloud);
    extract.setIndices(inliers);
    extract.setNegative(true);
    extract.filter(*rest);
    cloud = rest;
  }
  if (report) *report = r;
  return out;
}

}  // namespace strata
