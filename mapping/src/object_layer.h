// The mapper's object layer: detections to the associator (Dirichlet process or nearest neighbour), each object a
// Point3 with a PoseObjectFactor per detection, the associator's revisions followed in the graph, and the
// confirmed objects placed in the scene graph under their rooms.
#pragma once

#include <memory>
#include <set>
#include <vector>

#include "floor_layer.h"
#include "strata/graph/scene_graph.h"
#include "strata/mapping/keyframe_input.h"
#include "strata/mapping/map_types.h"
#include "strata/mapping/mapper_options.h"
#include "strata/semantics/object_association.h"

namespace strata {

class ObjectLayer {
 public:
  ObjectLayer(const ObjectLayerOptions& options, SceneGraph& scene, const FloorLayer& floors);
  ~ObjectLayer();

  // Throws InvalidArgument for a detection without class probabilities, with another number of classes than the
  // first detections had, with a position that is not finite or a covariance that is not positive definite.
  void check(const std::vector<ObjectMeasurement>& detections) const;
  // Keyframe k's detections (body frame, checked) to the associator and the graph; every refine_interval
  // keyframes the associator revises the recent ones.
  void addKeyframe(std::size_t k, const std::vector<ObjectMeasurement>& detections);
  // The objects that keyframes first .. last detect move; the others are held.
  void setActive(std::size_t first, std::size_t last);
  void releaseAll();
  // The associator revises every detection at the current poses (before a global optimization).
  void revise() { refine(true); }
  // The confirmed objects into the scene graph, each under the room that holds it (else its floor).
  void place();

  std::vector<MapObject> objects() const;
  std::vector<int> detectionObjects() const;

 private:
  struct MapDetection {
    std::size_t keyframe = 0;
    ObjectMeasurement measurement;
    int object = -1;    // the associator's id; -1 for a dynamic detection
    FactorId factor{};  // its PoseObjectFactor
  };

  ObjectDetection worldDetection(std::size_t detection) const;
  void attach(std::size_t detection);
  void refine(bool every_keyframe);

  ObjectLayerOptions options_;
  SceneGraph& scene_;
  FactorGraph& graph_;
  const FloorLayer& floors_;
  std::unique_ptr<ObjectAssociator> associator_;  // made at the first detection
  std::size_t classes_ = 0;                       // the first detection's number of classes
  std::vector<MapDetection> detections_;
  std::vector<std::size_t> associated_;                  // detections_ indices in the associator's order
  std::vector<std::vector<std::size_t>> detections_in_;  // per keyframe
  std::set<int> variables_;                              // associator ids with a variable in the graph
};

}  // namespace strata
