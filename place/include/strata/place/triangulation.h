// A 3-D point from its pixels in two or more calibrated views with known poses: the linear (DLT) solution on
// normalized coordinates, refined by Gauss-Newton on the reprojection error. Views that disagree are dropped.
#pragma once

#include <optional>
#include <vector>

#include "strata/core/pinhole_camera.h"
#include "strata/core/se3.h"

namespace strata {

struct TriangulationOptions {
  double max_reprojection = 2.0;  // [px] a view farther off is an outlier
  double min_parallax_deg = 1.0;  // widest angle between two inlier rays; below it depth is unobservable
  double min_depth = 0.1;         // [m] in every inlier view
  double max_depth = 30;          // [m]
};

struct TriangulatedPoint {
  Vector3 position = Vector3::Zero();  // world frame
  std::vector<int> inliers;            // indices of the views that agree with it
  double parallax_deg = 0;
};

// `T_world_camera[i]` sees the point at `pixels[i]`. Nothing when fewer than two views agree or the parallax is too
// small.
std::optional<TriangulatedPoint> triangulatePoint(const std::vector<SE3>& T_world_camera,
                                                  const std::vector<Vector2>& pixels, const PinholeCamera& camera,
                                                  const TriangulationOptions& options = {});

}  // namespace strata
