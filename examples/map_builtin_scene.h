// Shared by the examples: simulate one of the built-in scenes and map it keyframe by keyframe with the Mapper.
// (A real robot feeds its own odometry, lidar scans and object detections the same way.)
#pragma once

#include <iostream>
#include <memory>
#include <string>

#include "strata/mapping/mapper.h"
#include "strata/sim/simulator.h"

namespace strata::examples {

inline std::unique_ptr<Mapper> mapBuiltinScene(const std::string& scene_name) {
  const sim::Dataset data = sim::simulate(sim::parseScene(sim::builtinSceneYaml(scene_name), scene_name)).dataset;
  MapperOptions options;
  options.class_names = data.info.class_names;  // to label the objects
  auto mapper = std::make_unique<Mapper>(options, data.odometry.front());
  std::size_t next_detection = 0;  // the dataset's detections come in keyframe order
  for (std::size_t k = 0; k < data.odometry.size(); ++k) {
    KeyframeInput keyframe;
    keyframe.time = data.timestamps[k];
    if (k > 0) {
      keyframe.odometry = data.odometry[k - 1].between(data.odometry[k]);
      keyframe.odometry_information = Matrix6::Identity() * 1e3;
    }
    keyframe.scan = data.scans[k].points;
    keyframe.T_body_lidar = data.info.T_body_lidar;
    // Each box centre from the camera frame into the body's, its error growing with range.
    for (; next_detection < data.detections.size() && data.detections[next_detection].keyframe == k; ++next_detection) {
      const sim::Detection& box = data.detections[next_detection];
      const double sigma = data.info.detection_position_noise * box.position.norm() + 0.02;
      keyframe.objects.push_back({data.info.T_body_camera * box.position, sigma * sigma * Matrix3::Identity(),
                                  data.info.T_body_camera.rotation().matrix().cwiseAbs() * box.size, box.probabilities});
    }
    mapper->addKeyframe(keyframe);
  }
  mapper->optimizeGlobal();
  std::cout << scene_name << ": mapped " << mapper->keyframes() << " keyframes\n";
  return mapper;
}

}  // namespace strata::examples
