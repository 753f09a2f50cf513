// Dataset: what the sensors recorded along a trajectory, plus (for synthetic scenes) the ground truth.
// The on-disk format is documented in docs/dataset_format.md; writeDataset/readDataset round-trip it exactly, and
// recordings made elsewhere can be brought in the same format (without the groundtruth/ folder).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "strata/core/se3.h"
#include "strata/sim/person_schedule.h"

namespace strata::sim {

struct PinholeIntrinsics {
  int width = 640, height = 480;
  double fx = 500, fy = 500, cx = 319.5, cy = 239.5;
};

struct DatasetInfo {
  int format_version = 1;
  std::string name;
  std::uint64_t seed = 0;
  std::vector<std::string> class_names;
  PinholeIntrinsics camera;
  SE3 T_body_camera;  // camera optical frame (z forward, x right, y down) in the body frame
  SE3 T_body_lidar;
  // Odometry noise model: per-axis sigma = max(min, per_metre * distance) (documented in docs/sim.md).
  double odometry_translation_noise = 0, odometry_rotation_noise = 0;          // per metre [m], [rad]
  double odometry_min_translation_noise = 0, odometry_min_rotation_noise = 0;  // [m], [rad]
  double lidar_noise = 0, pixel_noise = 0;
  // Object detector: sigma per axis of a box centre, per metre of range (camera frame); relative sigma of its size.
  // 0 when the recording does not say.
  double detection_position_noise = 0, detection_size_noise = 0;
};

enum class PointLabel : std::uint8_t {
  Unknown = 0,
  Wall = 1,
  Floor = 2,
  Ceiling = 3,
  Object = 4,
  Person = 5,
  Stairs = 6
};

// One lidar sweep, points in the lidar frame. `instance` is the gt plane id (walls, floors, ceilings), object id
// or person id; -1 where there is none or no ground truth.
struct Scan {
  std::vector<Eigen::Vector3f> points;
  std::vector<PointLabel> labels;
  std::vector<std::int32_t> instances;
};

constexpr int kDescriptorSize = 128;
using Descriptor = std::array<float, kDescriptorSize>;

struct FeatureObservation {
  std::uint32_t keyframe = 0;
  std::int64_t landmark = -1;        // gt point id, -1 when unknown
  float u = 0, v = 0;                // pixel, with noise
  std::int32_t semantic_class = -1;  // class of the detection box it falls in (-1: none)
  float semantic_probability = 0;    // that box's confidence, falling off from the box centre
  Descriptor descriptor{};
};

struct Detection {
  std::uint32_t keyframe = 0;
  std::vector<double> probabilities;   // over DatasetInfo::class_names
  Vector3 position = Vector3::Zero();  // box centre in the camera frame
  Vector3 size = Vector3::Zero();
  std::int32_t object = -1;  // gt object id (-1: none)
  std::int32_t person = -1;  // gt person id (-1: none); both -1: a false positive
};

// Ground truth, in the world frame.
struct GroundTruth {
  struct Floor {
    int index = 0;
    double elevation = 0, height = 0, ceiling = 0;
  };
  struct Room {
    int id = 0, floor = 0;
    std::string name, type;          // type: room, corridor, stairs
    std::string use;                 // office, meeting, lounge, bedroom, storage, corridor, stairwell; "" if unknown
    std::vector<Vector2> footprint;  // wall centre lines, counter-clockwise, world x-y (any simple polygon)
    Vector3 center = Vector3::Zero();
    std::vector<int> walls;  // plane ids
  };
  struct Plane {
    int id = 0, floor = 0;
    std::string kind;                   // wall, floor, ceiling
    Vector3 normal = Vector3::UnitZ();  // into the free space it bounds
    double d = 0;                       // n . x + d = 0
    std::vector<int> rooms;
  };
  struct Object {
    int id = 0, label = 0, room = 0, floor = 0;
    Vector3 center = Vector3::Zero(), size = Vector3::Zero();  // size along the object's own axes
    double yaw = 0;
  };
  struct Door {
    int floor = 0, room_a = 0, room_b = 0;
    Vector3 center = Vector3::Zero();
    double width = 0;
  };
  struct Person {
    int id = 0, floor = 0;
    PersonKind kind = PersonKind::Walker;
    std::vector<Vector2> path;  // a walker's: world x-y, walked back and forth
    double speed = 0, phase = 0;
    std::vector<PersonLeg> legs;  // the others': their schedule (world x-y) from t = 0, back to back
    Vector3 size = Vector3::Zero();
    // Whether the person walks at time t [s] (a walker always does).
    bool movingAt(double t) const;
  };
  struct Landmark {
    std::int64_t id = 0;
    Vector3 position = Vector3::Zero();  // world; for a point on a person, relative to the person's box centre
    std::int32_t person = -1;
  };

  std::vector<SE3> poses;  // T_world_body per keyframe
  std::vector<int> keyframe_floor, keyframe_room;
  std::vector<Floor> floors;
  std::vector<Room> rooms;
  std::vector<Plane> planes;
  std::vector<Object> objects;
  std::vector<Door> doors;
  std::vector<Person> people;
  std::vector<Landmark> landmarks;
  std::vector<std::pair<int, int>> revisits;  // keyframe pairs (i < j), rule in docs/sim.md
  double building_yaw = 0;
};

struct Dataset {
  DatasetInfo info;
  std::vector<double> timestamps;
  std::vector<SE3> odometry;  // dead-reckoned T_world_body from the odometry measurements (first = truth)
  std::vector<Scan> scans;    // one per keyframe
  std::vector<FeatureObservation> features;
  std::vector<Detection> detections;
  std::optional<GroundTruth> truth;
};

// A TUM trajectory file ("timestamp tx ty tz qx qy qz qw", 17 significant digits), written atomically.
void writeTum(const std::string& path, const std::vector<double>& timestamps, const std::vector<SE3>& poses);

// Writes DIR (created if missing) atomically file by file; throws IoError.
void writeDataset(const std::string& directory, const Dataset& dataset);
// Throws IoError or ParseError (naming the file and line or record) on anything it cannot accept.
Dataset readDataset(const std::string& directory);

// A dataset's ground-truth folder on its own (poses.tum, world.json, landmarks.jsonl, revisits.txt): `strata run
// -o` writes it beside the map, where the viewer finds it. Throw as writeDataset and readDataset do.
void writeGroundTruth(const std::string& directory, const std::vector<double>& timestamps, const GroundTruth& truth);
GroundTruth readGroundTruth(const std::string& directory);

}  // namespace strata::sim
