// Feeding a simulated dataset's keyframes to a Mapper, as the mapping tests do (odometry with a fixed information,
// the lidar scans).
#pragma once

#include <algorithm>
#include <limits>

#include "strata/mapping/mapper.h"
#include "strata/sim/dataset.h"

namespace strata::testing {

inline void feedKeyframes(Mapper& mapper, const sim::Dataset& d,
                          std::size_t count = std::numeric_limits<std::size_t>::max()) {
  for (std::size_t k = 0; k < std::min(count, d.odometry.size()); ++k) {
    KeyframeInput in;
    if (k > 0) {
      in.odometry = d.odometry[k - 1].between(d.odometry[k]);
      in.odometry_information = Matrix6::Identity() * 1e3;
    }
    in.scan = d.scans[k].points;
    in.T_body_lidar = d.info.T_body_lidar;
    mapper.addKeyframe(in);
  }
}

}  // namespace strata::testing
