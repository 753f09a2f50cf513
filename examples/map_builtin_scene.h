// Shared by the examples: simulate one of the built-in scenes and map it keyframe by keyframe with the Mapper.
// (A real robot feeds its own odometry and lidar scans the same way.)
#pragma once

#include <iostream>
#include <memory>
#include <string>

#include "strata/mapping/mapper.h"
#include "strata/sim/simulator.h"

namespace strata::examples {

inline std::unique_ptr<Mapper> mapBuiltinScene(const std::string& scene_name) {
  const sim::Dataset data = sim::simulate(sim::parseScene(sim::builtinSceneYaml(scene_name), scene_name)).dataset;
  auto mapper = std::make_unique<Mapper>(MapperOptions{}, data.odometry.front());
  for (std::size_t k = 0; k < data.odometry.size(); ++k) {
    KeyframeInput keyframe;
    keyframe.time = data.timestamps[k];
    if (k > 0) {
      keyframe.odometry = data.odometry[k - 1].between(data.odometry[k]);
      keyframe.odometry_information = Matrix6::Identity() * 1e3;
    }
    keyframe.scan = data.scans[k].points;
    keyframe.T_body_lidar = data.info.T_body_lidar;
    mapper->addKeyframe(keyframe);
  }
  mapper->optimizeGlobal();
  std::cout << scene_name << ": mapped " << mapper->keyframes() << " keyframes\n";
  return mapper;
}

}  // namespace strata::examples
