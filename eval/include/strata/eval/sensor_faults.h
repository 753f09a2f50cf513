// Sensor faults injected into a dataset's keyframes as the adapter hands them to the mapper: a test switch, off by
// default, for how the mapper survives what a real robot's sensors do (docs/mapper.md, "Sensor faults").
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "strata/core/se3.h"

namespace strata::eval {

enum class SensorFault {
  DroppedScans,          // no lidar points (a dropped or empty scan)
  DroppedCameraFrames,   // no camera frame
  OdometrySpike,         // at the first keyframe only: the odometry step jumps 1 m sideways and 10 degrees in yaw
  StuckLidar,            // the scan of the keyframe before the run, repeated
  NonFinitePoints,       // every 10th point NaN, every 10th after the 5th Inf
  DuplicatedTimestamps,  // the timestamp of the keyframe before the run, over the whole run
  BackwardTimestamps,    // 0.1 s, 0.2 s ... before the timestamp of the keyframe before the run
  SilentDetector,        // no detections
};

const char* toString(SensorFault fault);
std::optional<SensorFault> sensorFaultNamed(const std::string& name);
std::string sensorFaultNames();  // "dropped_scans, ... or silent_detector"

// A fault over the keyframes [first, first + count).
struct FaultInjection {
  SensorFault fault = SensorFault::DroppedScans;
  std::size_t first = 0, count = 1;
};

// "KIND@FIRST[+COUNT]", for example "dropped_scans@300+20": the command line's --sensor-fault. Throws
// InvalidArgument naming the problem.
FaultInjection parseFaultInjection(const std::string& text);

// The jump an OdometrySpike adds to the step it hits (in the body frame of the step's end).
SE3 odometrySpike();

}  // namespace strata::eval
