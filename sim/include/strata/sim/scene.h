// SceneDescription: everything a synthetic dataset is made from, as read from a scene YAML file (plus its seed).
// docs/scene_format.md documents every key; defaults here are the documented defaults.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace strata::sim {

enum class RoomType { Room, Corridor, Stairs };
const char* toString(RoomType type);

// An axis-aligned rectangle in the building frame [m].
struct Rect {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  double width() const { return max_x - min_x; }
  double depth() const { return max_y - min_y; }
};

// A room's footprint is one rectangle or a union of them (an L, U or T shape; see room_shape.h).
struct RoomSpec {
  std::string name;
  RoomType type = RoomType::Room;
  std::vector<Rect> parts;
};

struct DoorSpec {
  std::string room_a, room_b;
  double at = -1;  // centre's distance from the start of the shared wall; < 0: the middle
  double width = 0.9;
};

// How a generated floor is laid out (docs/scene_format.md draws each). Every style fills the same rectangle,
// length x (depth[0] + corridor_width + depth[1]), so that floors of different styles stack, and leaves the
// stairwell's place (above the corridor band, at the east end) to it.
enum class LayoutStyle {
  Corridor,  // rooms below and above a corridor along x, each with a door to it
  Suites,    // the same corridor, but rooms come in suites of 2-3 and only the first opens onto the corridor
  Enfilade,  // no corridor: two rows of rooms, each opening into the next, the rows joined at both ends
  Hall,     // an open hall (furniture islands in it) over the corridor band and the upper row, rooms below open onto it
  Turning,  // an L- or T-shaped corridor: along x, then turning along y through the upper row (and the lower one)
  Mixed,    // one of the above per floor, drawn with the seed
};
const char* toString(LayoutStyle style);

// A generated floor: rooms below and above a corridor running along x (in the Corridor style; see LayoutStyle).
struct LayoutSpec {
  LayoutStyle style = LayoutStyle::Corridor;
  double length = 30;
  double corridor_width = 2.2;
  std::array<double, 2> depth{5.0, 5.0};  // rooms below / above the corridor
  std::array<int, 2> rooms{4, 4};         // rooms below / above (the stairwell comes in addition)
  std::array<double, 2> room_width{3.0, 8.0};
  double inner_door_probability = 0.3;  // neighbouring rooms also share a door
  double closet_probability = 0;        // a room gives a corner (L) or the middle of its back wall (U) to a closet
};

struct FloorSpec {
  double height = 3.0;  // floor to floor
  std::optional<LayoutSpec> generate;
  std::vector<RoomSpec> rooms;  // explicit layout (when generate is empty)
  std::vector<DoorSpec> doors;
};

// A wing turned against the building (`building.wing`, generated floors only): on every floor, a corridor with
// one row of rooms beside it, in a frame yawed by angle_deg, joined through a narrow passage to the room at the
// middle of the building's west wall. The wing swings away from the building on its rooms' side.
struct WingSpec {
  double angle_deg = 45;  // [deg] its turn against the building's axes; 20 to 70 in magnitude
  double length = 15;     // [m] along its corridor
  double corridor_width = 2.0;
  double depth = 5.0;  // [m] of its rooms
  int rooms = 3;
  double passage_width = 0.8;  // [m] of the passage into the building
  double inner_door_probability = 0.3;
};

struct BuildingSpec {
  double yaw_deg = 0;
  std::array<double, 3> origin{0, 0, 0};
  double wall_thickness = 0.15;
  double slab_thickness = 0.25;
  double door_height = 2.1;
  double default_door_width = 0.9;
  std::optional<Rect> stairs;  // explicit stairwell footprint (generated layouts place their own)
  std::optional<WingSpec> wing;
};

struct ObjectSpec {
  double density = 1.0;  // scales the number of objects per room
};

// People (docs/scene_format.md). Walkers go back and forth along a corridor; the others stand still for long
// stretches, long enough to be mapped, and then move on.
struct PeopleSpec {
  int count = 0;              // walkers
  double speed = 1.0;         // [m/s] everyone's walking speed (each person 0.8-1.2 times it)
  int stop_and_go = 0;        // walkers along a corridor who stop on the way: walk 2-8 m, stand, walk on
  double stand_seconds = 20;  // [s] mean of a stop-and-go person's and a group's standing (exponential)
  int groups = 0;             // groups standing together in rooms (the largest first), then dispersing and back
  int group_size = 3;         // people per group
  int sitters = 0;            // people at a desk in a room, seated, then walking a few metres away and back
  double sit_seconds = 120;   // [s] mean of a sitter's stay at the desk (exponential)
  long total() const {        // wide enough for any counts the scene file gives
    return static_cast<long>(count) + stop_and_go + static_cast<long>(groups) * group_size + sitters;
  }
};
// Crowds up to this many people per floor; a scene asking for more is refused.
constexpr int kMaxPeoplePerFloor = 30;
// No length of a building (a room, a floor's height, a wing) is larger, nor any coordinate farther from the origin:
// the simulator's work grows with the area it walks and casts rays in (a room 10^11 m deep ran 413 s into 18.7 GB).
constexpr double kMaxBuildingSize = 1000;  // [m]

struct TrajectorySpec {
  double keyframe_distance = 0.9;  // [m] between keyframes while driving
  double keyframe_angle_deg = 30;  // [deg] between keyframes while turning
  double speed = 0.8;              // [m/s]
  double angular_speed_deg = 45;   // [deg/s]
  double sensor_height = 1.2;      // [m] above the floor
  int revisits = 3;                // extra room visits per floor after the first tour
};

struct OdometrySpec {
  double translation_noise = 0.02;       // sigma per axis, per metre travelled (plus the floor below)
  double rotation_noise_deg = 0.3;       // sigma per axis, per metre travelled
  double min_translation_noise = 0.002;  // sigma per keyframe even when standing still
  double min_rotation_noise_deg = 0.1;
};

struct LidarSpec {
  int beams = 16;
  double vertical_fov_deg = 30;
  double horizontal_step_deg = 2;
  double max_range = 20;
  double noise = 0.01;  // sigma along the ray [m]
};

struct CameraSpec {
  int width = 640, height = 480;
  double fx = 500, fy = 500, cx = 319.5, cy = 239.5;
  double max_range = 10;
  double pixel_noise = 0.5;         // sigma [px]
  double point_density = 5.0;       // textured points per m^2 of wall (twice that on objects)
  int max_features = 150;           // per keyframe, nearest first
  int words = 2000;                 // appearance clusters the descriptors are drawn around
  double descriptor_spread = 0.25;  // within-cluster spread of a point's descriptor (relative)
  double descriptor_noise = 0.05;   // view-to-view change of a descriptor (relative)
};

struct DetectorSpec {
  double detection_probability = 0.9;
  double confusion_probability = 0.1;
  double false_positives_per_frame = 0.05;
  double position_noise = 0.03;  // sigma per axis, per metre of range
  double size_noise = 0.05;      // relative sigma
  double max_range = 8;
};

struct SensorSpec {
  OdometrySpec odometry;
  LidarSpec lidar;
  CameraSpec camera;
  DetectorSpec detector;
};

struct SceneDescription {
  std::string name = "scene";
  std::uint64_t seed = 1;
  BuildingSpec building;
  std::vector<FloorSpec> floors;
  ObjectSpec objects;
  PeopleSpec people;
  TrajectorySpec trajectory;
  SensorSpec sensors;
};

// Parses a scene; `source` names the text in errors ("office.yaml:12: floors[0].rooms[2].size: must be positive").
// Throws ParseError for unknown keys, wrong types, negative or zero sizes, and InvalidArgument-style layout problems
// found later by buildWorld (overlapping rooms, doors wider than their wall).
SceneDescription parseScene(const std::string& yaml_text, const std::string& source);
SceneDescription loadScene(const std::string& path);

// Built-in scenes: small (1 floor, 4 rooms), office (2 floors, 16 rooms), tower (5 floors, 60 rooms),
// dynamic (office with people walking).
std::vector<std::string> builtinSceneNames();
bool isBuiltinScene(const std::string& name);
std::string builtinSceneYaml(const std::string& name);  // throws InvalidArgument for an unknown name
// A built-in scene when `name_or_path` names one, otherwise the scene file at that path.
SceneDescription sceneByNameOrPath(const std::string& name_or_path);

}  // namespace strata::sim
