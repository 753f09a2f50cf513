// What the mapper found wrong with a keyframe's sensor data and did about it (it maps on, with a warning).
#pragma once

#include <cstddef>
#include <string>

namespace strata {

enum class InputProblem {
  NonFinitePoints,     // lidar points with NaN or Inf coordinates: dropped
  NoLidarPoints,       // a dropped or empty scan: the keyframe has odometry (and camera) only
  RepeatedScan,        // the same scan as the keyframe before, point for point: a stuck lidar; ignored
  MissingCameraFrame,  // no camera features after keyframes with them: an empty frame stands in
  RepeatedTimestamp,   // the same time as the keyframe before
  TimestampBackwards,  // earlier than the keyframe before (kept in the order given: odometry chains by order)
  SilentDetector,      // no detections for kSilentDetectorSeconds after there were some
  OdometryJump,        // the odometry step lands where the scan's walls do not fit the map (Mapper says more)
};

const char* toString(InputProblem problem);

// How long a detector that had been reporting must say nothing before it is warned about [s].
constexpr double kSilentDetectorSeconds = 60;

struct InputWarning {
  std::size_t keyframe = 0;
  InputProblem problem = InputProblem::NonFinitePoints;
  std::string message;  // what was seen and done, for a person
};

}  // namespace strata
