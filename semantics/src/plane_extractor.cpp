#include "strata/semantics/plane_extractor.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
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
  return obs;
}

}  // namespace

std::vector<PlaneObservation> extractPlanes(const std::vector<Eigen::Vector3f>& points, const PlaneExtractorOptions& o,
                                            PlaneExtractionReport* report) {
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
  while (static_cast<int>(out.size()) < o.max_planes && static_cast<int>(cloud->size()) >= o.min_inliers) {
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coefficients;
    seg.setInputCloud(cloud);
    seg.segment(*inliers, coefficients);
    if (static_cast<int>(inliers->indices.size()) < o.min_inliers) break;
    out.push_back(fit(*cloud, inliers->indices, o));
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
