// What the mapper is given for each keyframe (odometry, the lidar scan, optionally the camera's features and the
// object detections) and what it reports back.
#pragma once

#include <optional>
#include <vector>

#include "strata/core/pinhole_camera.h"
#include "strata/core/se3.h"
#include "strata/mapping/input_warning.h"
#include "strata/place/image_features.h"

namespace strata {

// What the keyframe's camera saw: features with descriptors, its intrinsics and where it sits on the body.
struct CameraInput {
  ImageFeatures features;
  PinholeCamera camera;
  SE3 T_body_camera;
  // Per feature, the probability that it lies on something dynamic (a person's box); empty: none is.
  std::vector<double> dynamic_probability;
};

// An object detection in the body frame: the box centre with its covariance, the box size, class probabilities.
struct ObjectMeasurement {
  Vector3 position = Vector3::Zero();
  Matrix3 covariance = Matrix3::Identity();
  Vector3 size = Vector3::Zero();
  std::vector<double> probabilities;
};

struct KeyframeInput {
  SE3 odometry;                                        // T_{k-1}^-1 T_k as measured (ignored for the first keyframe)
  Matrix6 odometry_information = Matrix6::Identity();  // order [translation, rotation], for g2o's error
  std::vector<Eigen::Vector3f> scan;                   // lidar frame
  SE3 T_body_lidar;
  std::optional<CameraInput> camera;       // for loop closure and landmarks
  std::vector<ObjectMeasurement> objects;  // detections, for the object layer
  std::optional<double> timestamp;         // [s]; checked for order (the mapper chains keyframes as given)
};

struct KeyframeReport {
  double milliseconds = 0;
  double loop_milliseconds = 0;  // of which loop detection, verification (or the wait for it) and landmarks
  int planes_observed = 0, planes_new = 0, planes_associated = 0;
  bool loop_closed = false;  // a verified loop entered the map: this keyframe's, or with a delay an earlier one's
  // Keyframes whose loop verification was still running on the worker when this one returned.
  std::size_t loop_backlog = 0;
  std::vector<InputWarning> warnings;  // what was wrong with the input and what the mapper did about it
};

}  // namespace strata
