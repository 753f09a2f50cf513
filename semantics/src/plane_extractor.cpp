#include "strata/semantics/plane_extractor.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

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
  for (std::size_t i = 0; i < inliers.size(); i += stride) obs.sample.push_back(cloud[inliers[i]].getVector3fMap().cast<double>());
  return obs;
}

// The largest connected part of a candidate's inliers, if it is a surface: a RANSAC plane can also collect strips
// of other surfaces it cuts (the floor's lidar rings along a wall line, a ceiling strip above it).
std::vector<int> largestPatch(const Cloud::Ptr& cloud, const std::vector<int>& inliers, const PlaneExtractorOptions& o) {
  pcl::IndicesPtr indices(new std::vector<int>(inliers));
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud, indices);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> clusters;
  clusters.setClusterTolerance(o.cluster_tolerance);
  clusters.setMinClusterSize(1);
  clusters.setSearchMethod(tree);
  clusters.setInputCloud(cloud);
  clusters.setIndices(indices);
  std::vector<pcl::PointIndices> found;
  clusters.extract(found);
  if (found.empty()) return {};
  const auto largest = std::max_element(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.indices.size() < b.indices.size();
  });
  // A surface spreads in two directions; a strip (a line of points within the band) does not.
  Vector3 mean = Vector3::Zero();
  for (int i : largest->indices) mean += (*cloud)[i].getVector3fMap().cast<double>();
  mean /= largest->indices.size();
  Matrix3 scatter = Matrix3::Zero();
  for (int i : largest->indices) {
    const Vector3 d = (*cloud)[i].getVector3fMap().cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(scatter / largest->indices.size());
  if (std::sqrt(std::max(eig.eigenvalues()(1), 0.0)) < o.min_patch_width / std::sqrt(12.0)) return {};
  return largest->indices;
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
    const std::vector<int> patch = largestPatch(cloud, inliers->indices, o);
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
