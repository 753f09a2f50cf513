// A plane one keyframe measured in its lidar scan, in the keyframe's body frame, with the information of
// PosePlaneFactor's residual [normal tilt (2), offset]: what the loop closer uses, beside the camera, to pin down
// the relative pose of a loop.
#pragma once

#include "strata/core/plane3.h"

namespace strata {

struct PlaneMeasurement {
  Plane3 plane{Vector3::UnitZ(), 0};  // normal towards the sensor
  Matrix3 information = Matrix3::Identity();
};

}  // namespace strata
