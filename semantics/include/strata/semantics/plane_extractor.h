// Planes in one lidar scan: repeated RANSAC plane fits (PCL), each refined by least squares over its inliers.
#pragma once

#include <cstdint>
#include <vector>

#include "strata/core/plane3.h"

namespace strata {

struct PlaneExtractorOptions {
  double voxel_size = 0.1;           // [m] downsampling before fitting (0: none)
  double distance_threshold = 0.05;  // [m] RANSAC inlier band
  int min_inliers = 60;              // after downsampling
  int max_planes = 10;
  int ransac_iterations = 100;
  // Planes are measured no better than this, whatever the fit says: scan points on a wall are not independent
  // (surface roughness, calibration), so the information saturates.
  double min_sigma = 0.02;  // [m]
  int max_effective_points = 100;
  int max_sample = 120;
  double min_patch_width = 0.5;    // [m] narrower (along its second axis) connected patches are not planes
  double cluster_tolerance = 0.8;  // [m] gaps that still connect a patch (lidar rings on a floor are ~0.7 m apart)
  // A RANSAC band can collect pieces of other surfaces it crosses (lidar rings on several walls at one height make a
  // level "plane"). Each point's own surface is fitted over its neighbours within surface_radius in the whole scan
  // (wider than the ring spacing at a few metres: 2 degrees is 0.17 m at 5 m); a patch whose points mostly lie on
  // surfaces facing more than surface_angle_deg away from it is not a plane.
  double surface_radius = 0.3;  // [m] (0: no check)
  double surface_angle_deg = 45;
};

struct PlaneObservation {
  Plane3 plane{Vector3::UnitZ(), 0};  // sensor frame; normal towards the sensor (d > 0)
  int inliers = 0;
  Vector3 centroid = Vector3::Zero();
  Vector3 extent_min = Vector3::Zero(), extent_max = Vector3::Zero();  // inliers' bounding box, sensor frame
  std::vector<Vector3> sample;  // up to max_sample inliers spread over the patch (for its extent in other frames)
  Matrix3 information = Matrix3::Identity();  // of the PosePlaneFactor residual [normal tilt (2), d]
};

struct PlaneExtractionReport {
  std::size_t input_points = 0;
  std::size_t invalid_points = 0;  // NaN or infinite, dropped
  std::size_t used_points = 0;     // after downsampling
};

// Never throws on bad points: NaN and infinite ones are dropped and counted in the report.
std::vector<PlaneObservation> extractPlanes(const std::vector<Eigen::Vector3f>& points,
                                            const PlaneExtractorOptions& options = {},
                                            PlaneExtractionReport* report = nullptr);

}  // namespace strata
