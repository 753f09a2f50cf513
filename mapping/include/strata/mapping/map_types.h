// What the mapper's map holds, as plain values read off the factor graph and the scene graph: planes, floors and
// objects in the world frame.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "strata/core/key.h"
#include "strata/core/plane3.h"
#include "strata/graph/scene_node.h"

namespace strata {

// A plane of the map, in the world frame.
struct MapPlane {
  Key key = P(0);
  Plane3 plane{Vector3::UnitZ(), 0};
  Vector3 extent_min = Vector3::Zero(), extent_max = Vector3::Zero();  // of its observed patches, world frame
  int observations = 0;
  int floor = -1;                     // the floor it was seen from (Full layers), -1 when floors are not tracked
  double sensor_height = 0;           // the sensor's height when the plane was first seen (world z)
  PlaneKind kind = PlaneKind::Other;  // as last classified (PlaneLayerOptions)
};

// A floor the robot drove on: the height its sensor travels at there.
struct MapFloor {
  Key key = F(0);
  double travel_height = 0;
  // The floor's surface: the lowest upward-facing horizontal plane seen (twice at least) from this floor between
  // 0.2 m and max_sensor_height below the sensor, its height taken at the patch; NaN when none was seen.
  double elevation = 0;
  int keyframes = 0;
};

// An object of the map, in the world frame.
struct MapObject {
  Key key = O(0);
  int label = 0;  // class index (ObjectLayerOptions::class_names)
  Vector3 position = Vector3::Zero();
  Vector3 size = Vector3::Zero();  // mean of its detections' box sizes, world axes
  std::vector<double> class_probabilities;
  int detections = 0;
  std::size_t first_keyframe = 0;  // that of its earliest detection
};

// A landmark of the map (a triangulated feature track), in the world frame.
struct MapLandmark {
  Key key = L(0);
  Vector3 position = Vector3::Zero();
  // The weight each of its views has in the map (semanticWeight of its track's dynamic probability; 1 with
  // MapperOptions::semantic_weights off).
  double weight = 1;
  // Its views in the map: keyframe and the feature's index in that keyframe's CameraInput.
  std::vector<std::pair<std::size_t, int>> views;
};

}  // namespace strata
