// Shared by the examples: simulate one of the built-in scenes and map it keyframe by keyframe with the Mapper. The
// dataset adapter gives each keyframe as a robot would (odometry with its information, the lidar scan, the object
// detections); a real robot fills KeyframeInput from its own sensors the same way.
#pragma once

#include <iostream>
#include <memory>
#include <string>

#include "strata/eval/dataset_adapter.h"
#include "strata/mapping/mapper.h"
#include "strata/sim/simulator.h"

namespace strata::examples {

inline std::unique_ptr<Mapper> mapBuiltinScene(const std::string& scene_name) {
  const sim::Dataset data = sim::simulate(sim::parseScene(sim::builtinSceneYaml(scene_name), scene_name)).dataset;
  const eval::DatasetAdapter adapter(data, MapperOptions{});  // the options with the dataset's classes and noise in
  auto mapper = std::make_unique<Mapper>(adapter.mapperOptions(), adapter.firstPose());
  for (std::size_t k = 0; k < adapter.keyframes(); ++k) mapper->addKeyframe(adapter.keyframe(k));
  mapper->optimizeGlobal();
  std::cout << scene_name << ": mapped " << mapper->keyframes() << " keyframes\n";
  return mapper;
}

}  // namespace strata::examples
