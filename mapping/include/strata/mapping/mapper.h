// Mapper: builds the scene graph keyframe by keyframe, as a pipeline over layers that each own their part of the
// map: the keyframe poses and odometry; the floors the robot drives on; planes extracted from the lidar scan and
// associated to the map; rooms and corridors from facing walls (re-detected every revision_interval keyframes,
// kept, revised or dropped as the walls settle); objects from the detections; loops from the camera features, and
// landmarks from their feature tracks. A local optimization follows each keyframe, and a global one on demand,
// which also places every keyframe and object in its room and finds the doors.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "strata/graph/factor_graph.h"
#include "strata/graph/local_optimizer.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/scene_graph.h"
#include "strata/mapping/keyframe_input.h"
#include "strata/mapping/map_types.h"
#include "strata/mapping/mapper_options.h"

namespace strata {

class FloorLayer;
class PlaneLayer;
class RoomLayer;
class ObjectLayer;
class LoopLayer;
class LandmarkLayer;
class InputScreen;

class Mapper {
 public:
  // Throws InvalidArgument when the options are out of range (validate()).
  explicit Mapper(MapperOptions options = {}, SE3 first_pose = SE3());
  ~Mapper();
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  // Sensor faults are screened first (input_warning.h): non-finite lidar points dropped, a stuck lidar's repeated
  // scan ignored, a missing camera frame replaced by an empty one, timestamps out of order and a silent detector
  // noted; each is a warning in the report (and in warnings()), and the keyframe is mapped.
  // Throws InvalidArgument, leaving the map as it was, for a keyframe the mapper cannot take: with loop closure,
  // camera features arriving late (after keyframes without); an object detection without class probabilities,
  // with another number of classes than the first, or with a position that is not finite.
  KeyframeReport addKeyframe(const KeyframeInput& input);
  // Revises the rooms and objects over the whole map, optimizes every variable together (when the map holds more
  // than the odometry chain: planes, loops or landmarks), and places keyframes and objects in their rooms. May be
  // called at any time, and again later.
  OptimizationSummary optimizeGlobal();

  std::size_t keyframes() const { return keyframes_; }
  SE3 pose(std::size_t keyframe) const { return graph().pose3(X(keyframe)); }
  std::vector<SE3> poses() const;
  // The map planes (merged duplicates gone) at their current estimates, with their kinds as last classified
  // (every revision_interval keyframes and at the global optimization; PlaneLayerOptions says how).
  std::vector<MapPlane> planes() const;
  std::vector<MapFloor> floors() const;
  const FactorGraph& graph() const { return scene_.graph(); }
  // The map: building, floors, rooms, planes, objects and keyframes with their hierarchy (keyframes and objects
  // are placed in rooms, and doors found, by optimizeGlobal()).
  const SceneGraph& scene() const { return scene_; }
  const MapperOptions& options() const { return options_; }
  // The verified loops, in the order they were closed, with those the loop validation switched off
  // (MapLoop::rejected: not in the map) and any the test switch injected (MapLoop::injected).
  const std::vector<MapLoop>& loops() const;
  // The objects with at least min_detections detections, by key.
  std::vector<MapObject> objects() const;
  // The landmarks (with loop closure and LandmarkLayerOptions::enabled), by key, at their current estimates.
  std::vector<MapLandmark> landmarks() const;
  // Per detection given (in the order given, dynamic ones included), the index of its object's key O(i), whether
  // or not the object has enough detections to be in the map; -1 for a dynamic detection.
  std::vector<int> detectionObjects() const;
  // Every warning about the input so far, in keyframe order.
  const std::vector<InputWarning>& warnings() const { return warnings_; }

 private:
  std::size_t addPose(const KeyframeInput& input);
  std::vector<PlaneObservation> planesInScan(const KeyframeInput& input) const;
  // Whether the odometry step was distrusted (and replaced: see mapper.cpp).
  bool distrustOdometry(const std::vector<PlaneObservation>& observed, KeyframeInput* input,
                        std::vector<InputWarning>* warnings) const;
  bool revisionDue(std::size_t keyframe) const;
  void revise();  // plane kinds; with Full layers merges, rooms and ties too
  bool solvesMap() const;
  void optimizeLocal(std::size_t keyframe);
  OptimizationSummary solveGlobal();

  MapperOptions options_;
  SE3 first_pose_;
  SceneGraph scene_;
  std::unique_ptr<LocalOptimizer> global_optimizer_;  // the whole map (optimizeGlobal), in a problem of its own
  std::unique_ptr<LocalOptimizer> local_optimizer_;   // the local window, in a problem of its own
  std::size_t keyframes_ = 0;
  std::unique_ptr<FloorLayer> floors_;
  std::unique_ptr<PlaneLayer> planes_;
  std::unique_ptr<RoomLayer> rooms_;
  std::unique_ptr<ObjectLayer> objects_;
  std::unique_ptr<LoopLayer> loops_;
  std::unique_ptr<LandmarkLayer> landmarks_;
  std::unique_ptr<InputScreen> screen_;
  std::vector<InputWarning> warnings_;
  double largest_step_ = 0, largest_turn_ = 0;  // of the odometry steps trusted so far [m], [rad]
};

}  // namespace strata
