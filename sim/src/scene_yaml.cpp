// Strict reading of scene YAML: every key must be known, every number of the right sign, and each error names
// the file, line and key path.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "strata/core/enum_names.h"
#include "strata/core/errors.h"
#include "strata/sim/room_shape.h"
#include "strata/sim/scene.h"

namespace strata::sim {
namespace {

constexpr NameTable<LayoutStyle, 6> kLayoutStyles{{{LayoutStyle::Corridor, "corridor"},
                                                   {LayoutStyle::Suites, "suites"},
                                                   {LayoutStyle::Enfilade, "enfilade"},
                                                   {LayoutStyle::Hall, "hall"},
                                                   {LayoutStyle::Turning, "turning"},
                                                   {LayoutStyle::Mixed, "mixed"}}};
constexpr std::size_t kMaxPolygonCorners = 64;  // a room's outline; more is not a room
// What a scene may ask of the simulator's sensors and walk: beyond these its work has no useful bound (a lidar of
// 10^8 beams, a keyframe every micrometre, 10^9 appearance words never finished or ran out of memory).
constexpr double kMaxLidarPointsPerScan = 1e6;  // a 128-beam lidar at 0.1 degrees gives 460,800
constexpr double kMinKeyframeDistance = 0.01;   // [m]
constexpr double kMinKeyframeAngleDeg = 0.1;
constexpr int kMaxAppearanceWords = 1000000;
constexpr int kMaxRevisits = 1000;

class Reader {
 public:
  Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& message) const {
    const std::size_t line = node.Mark().line >= 0 ? static_cast<std::size_t>(node.Mark().line) + 1 : 0;
    throw ParseError(source_, line, (path.empty() ? "" : path + ": ") + message);
  }

  // Rejects keys of a map that are not in `known`.
  void requireKeys(const YAML::Node& node, const std::string& path, const std::set<std::string>& known) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping");
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) fail(entry.first, path, "a key must be a single word, not a list or a mapping");
      const std::string key = entry.first.as<std::string>();
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(entry.first, join(path, key), "unknown key (known keys: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  template <class T>
  T scalar(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a single value");
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(node, path, "'" + node.Scalar() + "' is not a valid " + typeName<T>());
    }
  }

  template <class T>
  static const char* typeName() {
    if constexpr (std::is_same_v<T, int>) return "integer";
    if constexpr (std::is_same_v<T, std::uint64_t>) return "non-negative integer";
    if constexpr (std::is_same_v<T, bool>) return "boolean";
    if constexpr (std::is_same_v<T, std::string>) return "string";
    return "number";
  }

  // Reads map[key] into *out when present. `rule` checks the value: "positive", "nonnegative", "probability",
  // "size" (a length of the building: positive, at most kMaxBuildingSize), "coordinate" (within it of the origin).
  template <class T>
  void read(const YAML::Node& map, const std::string& path, const char* key, T* out, const char* rule = "") const {
    const YAML::Node node = map[key];
    if (!node) return;
    const std::string p = join(path, key);
    *out = scalar<T>(node, p);
    if constexpr (std::is_arithmetic_v<T>) check(node, p, static_cast<double>(*out), rule);
  }

  template <class T, std::size_t N>
  void readArray(const YAML::Node& map, const std::string& path, const char* key, std::array<T, N>* out,
                 const char* rule = "") const {
    const YAML::Node node = map[key];
    if (!node) return;
    const std::string p = join(path, key);
    if (!node.IsSequence() || node.size() != N) fail(node, p, "expected a list of " + std::to_string(N) + " values");
    for (std::size_t i = 0; i < N; ++i) {
      (*out)[i] = scalar<T>(node[i], p + "[" + std::to_string(i) + "]");
      if constexpr (std::is_arithmetic_v<T>) check(node[i], p, static_cast<double>((*out)[i]), rule);
    }
  }

  void check(const YAML::Node& node, const std::string& path, double v, const std::string& rule) const {
    if (!std::isfinite(v)) fail(node, path, "must be finite");
    if (rule == "positive" && !(v > 0)) fail(node, path, "must be positive");
    if (rule == "size" && !(v > 0 && v <= kMaxBuildingSize)) {
      fail(node, path, "must be positive and at most " + std::to_string(static_cast<int>(kMaxBuildingSize)) + " m");
    }
    if (rule == "coordinate" && std::abs(v) > kMaxBuildingSize) {
      fail(node, path, "must be within " + std::to_string(static_cast<int>(kMaxBuildingSize)) + " m of the origin");
    }
    if (rule == "nonnegative" && v < 0) fail(node, path, "must not be negative");
    if (rule == "probability" && (v < 0 || v > 1)) fail(node, path, "must be between 0 and 1");
  }

  // map[key], when present, must lie in [lo, hi]; `what` says why (a limit of the simulator's work).
  void limit(const YAML::Node& map, const std::string& path, const char* key, double v, double lo, double hi) const {
    if (map[key] && !(v >= lo && v <= hi)) {
      std::ostringstream range;
      range << std::setprecision(10) << "must be between " << lo << " and " << hi
            << " (a limit of what the simulator is asked)";
      fail(map[key], join(path, key), range.str());
    }
  }

  Rect rect(const YAML::Node& node, const std::string& path, std::set<std::string> keys = {}) const {
    keys.insert({"min", "size"});
    requireKeys(node, path, keys);
    std::array<double, 2> min{0, 0}, size{0, 0};
    if (!node["min"]) fail(node, path, "needs 'min'");
    if (!node["size"]) fail(node, path, "needs 'size'");
    readArray(node, path, "min", &min, "coordinate");
    readArray(node, path, "size", &size, "size");
    return {min[0], min[1], min[0] + size[0], min[1] + size[1]};
  }

  // A rectilinear polygon [[x, y], ...], cut into rectangles.
  std::vector<Rect> polygon(const YAML::Node& node, const std::string& path) const {
    const YAML::Node corners = node["polygon"];
    const std::string p = join(path, "polygon");
    if (!corners.IsSequence() || corners.size() < 4 || corners.size() > kMaxPolygonCorners) {
      fail(corners, p, "expected a list of 4 to " + std::to_string(kMaxPolygonCorners) + " corners [x, y]");
    }
    std::vector<Vector2> polygon;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const std::string c = p + "[" + std::to_string(i) + "]";
      if (!corners[i].IsSequence() || corners[i].size() != 2) fail(corners[i], c, "expected a corner [x, y]");
      polygon.emplace_back(scalar<double>(corners[i][0], c + "[0]"), scalar<double>(corners[i][1], c + "[1]"));
      check(corners[i], c, polygon.back().x(), "coordinate");
      check(corners[i], c, polygon.back().y(), "coordinate");
    }
    try {
      return rectanglesOf(polygon, p);
    } catch (const InvalidArgument& e) {
      fail(corners, p, std::string(e.what()).substr(p.size() + 2));
    }
  }

  RoomSpec room(const YAML::Node& node, const std::string& path) const {
    RoomSpec r;
    if (node["polygon"]) {
      requireKeys(node, path, {"name", "type", "polygon"});
      r.parts = polygon(node, path);
    } else {
      r.parts = {rect(node, path, {"name", "type"})};
    }
    if (!node["name"]) fail(node, path, "needs 'name'");
    read(node, path, "name", &r.name);
    std::string type = "room";
    read(node, path, "type", &type);
    if (type == "room") r.type = RoomType::Room;
    else if (type == "corridor") r.type = RoomType::Corridor;
    else fail(node["type"], join(path, "type"), "'" + type + "' is not a room type (room or corridor)");
    return r;
  }

  DoorSpec door(const YAML::Node& node, const std::string& path, double default_width) const {
    requireKeys(node, path, {"rooms", "at", "width"});
    DoorSpec d;
    d.width = default_width;
    std::array<std::string, 2> rooms;
    if (!node["rooms"]) fail(node, path, "needs 'rooms' (the two rooms it joins)");
    readArray(node, path, "rooms", &rooms);
    d.room_a = rooms[0];
    d.room_b = rooms[1];
    read(node, path, "at", &d.at, "nonnegative");
    read(node, path, "width", &d.width, "size");
    return d;
  }

  LayoutSpec layout(const YAML::Node& node, const std::string& path) const {
    requireKeys(node, path,
                {"style", "length", "corridor_width", "depth", "rooms", "room_width", "inner_doors", "closets"});
    LayoutSpec l;
    if (node["style"]) {
      const std::string name = scalar<std::string>(node["style"], join(path, "style"));
      const std::optional<LayoutStyle> style = valueNamed(kLayoutStyles, name);
      if (!style)
        fail(node["style"], join(path, "style"), "'" + name + "' is not a style (" + namesOf(kLayoutStyles) + ")");
      l.style = *style;
    }
    read(node, path, "length", &l.length, "size");
    read(node, path, "corridor_width", &l.corridor_width, "size");
    readArray(node, path, "depth", &l.depth, "size");
    readArray(node, path, "rooms", &l.rooms, "nonnegative");
    readArray(node, path, "room_width", &l.room_width, "size");
    read(node, path, "inner_doors", &l.inner_door_probability, "probability");
    read(node, path, "closets", &l.closet_probability, "probability");
    if (l.room_width[0] > l.room_width[1]) fail(node["room_width"], join(path, "room_width"), "min exceeds max");
    // The corridor style lays each row's rooms along the whole length as given (the others fit the count to it), so
    // a row of more rooms at least room_width[0] wide than the length holds can only fail later, without a line.
    if (l.style == LayoutStyle::Corridor || l.style == LayoutStyle::Mixed) {
      for (int side = 0; side < 2; ++side) {
        if (l.rooms[side] * l.room_width[0] > l.length + 1e-6) {
          std::ostringstream why;
          why << std::setprecision(6) << l.rooms[side] << " rooms at least " << l.room_width[0]
              << " m wide do not fit in the length, " << l.length << " m (the " << toString(l.style)
              << " style lays them all along it)";
          fail(node["rooms"] ? node["rooms"] : node, join(path, "rooms"), why.str());
        }
      }
    }
    return l;
  }

  FloorSpec floor(const YAML::Node& node, const std::string& path, double default_door_width) const {
    requireKeys(node, path, {"height", "generate", "rooms", "doors"});
    FloorSpec f;
    read(node, path, "height", &f.height, "size");
    if (node["generate"]) f.generate = layout(node["generate"], join(path, "generate"));
    if (node["rooms"]) {
      if (f.generate) fail(node["rooms"], join(path, "rooms"), "a floor is either generated or has rooms, not both");
      const YAML::Node rooms = node["rooms"];
      if (!rooms.IsSequence()) fail(rooms, join(path, "rooms"), "expected a list");
      for (std::size_t i = 0; i < rooms.size(); ++i) {
        f.rooms.push_back(room(rooms[i], join(path, "rooms") + "[" + std::to_string(i) + "]"));
      }
    }
    if (node["doors"]) {
      const YAML::Node doors = node["doors"];
      if (!doors.IsSequence()) fail(doors, join(path, "doors"), "expected a list");
      for (std::size_t i = 0; i < doors.size(); ++i) {
        f.doors.push_back(door(doors[i], join(path, "doors") + "[" + std::to_string(i) + "]", default_door_width));
      }
    }
    if (!f.generate && f.rooms.empty()) fail(node, path, "needs 'generate' or 'rooms'");
    return f;
  }

  void building(const YAML::Node& node, BuildingSpec* b) const {
    const std::string path = "building";
    requireKeys(
        node, path,
        {"yaw_deg", "origin", "wall_thickness", "slab_thickness", "door_height", "door_width", "stairs", "wing"});
    read(node, path, "yaw_deg", &b->yaw_deg);
    readArray(node, path, "origin", &b->origin, "coordinate");
    read(node, path, "wall_thickness", &b->wall_thickness, "size");
    read(node, path, "slab_thickness", &b->slab_thickness, "size");
    read(node, path, "door_height", &b->door_height, "size");
    read(node, path, "door_width", &b->default_door_width, "size");
    if (node["stairs"]) b->stairs = rect(node["stairs"], "building.stairs");
    if (node["wing"]) b->wing = wing(node["wing"], "building.wing");
  }

  WingSpec wing(const YAML::Node& node, const std::string& path) const {
    requireKeys(node, path,
                {"angle_deg", "length", "corridor_width", "depth", "rooms", "passage_width", "inner_doors"});
    WingSpec w;
    read(node, path, "angle_deg", &w.angle_deg);
    if (std::abs(w.angle_deg) < 20 || std::abs(w.angle_deg) > 70) {
      fail(node["angle_deg"], join(path, "angle_deg"), "must be between 20 and 70 degrees in magnitude");
    }
    read(node, path, "length", &w.length, "size");
    read(node, path, "corridor_width", &w.corridor_width, "size");
    read(node, path, "depth", &w.depth, "size");
    read(node, path, "rooms", &w.rooms, "positive");
    read(node, path, "passage_width", &w.passage_width, "size");
    read(node, path, "inner_doors", &w.inner_door_probability, "probability");
    return w;
  }

  void sensors(const YAML::Node& node, SensorSpec* s) const {
    requireKeys(node, "sensors", {"odometry", "lidar", "camera", "detector"});
    if (const YAML::Node n = node["odometry"]) {
      const std::string p = "sensors.odometry";
      requireKeys(n, p, {"translation_noise", "rotation_noise_deg", "min_translation_noise", "min_rotation_noise_deg"});
      read(n, p, "translation_noise", &s->odometry.translation_noise, "nonnegative");
      read(n, p, "rotation_noise_deg", &s->odometry.rotation_noise_deg, "nonnegative");
      read(n, p, "min_translation_noise", &s->odometry.min_translation_noise, "nonnegative");
      read(n, p, "min_rotation_noise_deg", &s->odometry.min_rotation_noise_deg, "nonnegative");
    }
    if (const YAML::Node n = node["lidar"]) {
      const std::string p = "sensors.lidar";
      requireKeys(n, p, {"beams", "vertical_fov_deg", "horizontal_step_deg", "max_range", "noise"});
      read(n, p, "beams", &s->lidar.beams, "positive");
      read(n, p, "vertical_fov_deg", &s->lidar.vertical_fov_deg, "nonnegative");
      read(n, p, "horizontal_step_deg", &s->lidar.horizontal_step_deg, "positive");
      read(n, p, "max_range", &s->lidar.max_range, "positive");
      read(n, p, "noise", &s->lidar.noise, "nonnegative");
      const double points = s->lidar.beams * (360 / s->lidar.horizontal_step_deg);
      if (!(points <= kMaxLidarPointsPerScan)) {
        fail(n, p,
             "beams and horizontal_step_deg ask for " + std::to_string(static_cast<long long>(points)) +
                 " points per scan (at most " + std::to_string(static_cast<long>(kMaxLidarPointsPerScan)) + ")");
      }
    }
    if (const YAML::Node n = node["camera"]) {
      const std::string p = "sensors.camera";
      requireKeys(n, p,
                  {"width", "height", "fx", "fy", "cx", "cy", "max_range", "pixel_noise", "point_density",
                   "max_features", "words", "descriptor_spread", "descriptor_noise"});
      CameraSpec& c = s->camera;
      read(n, p, "width", &c.width, "positive");
      read(n, p, "height", &c.height, "positive");
      read(n, p, "fx", &c.fx, "positive");
      read(n, p, "fy", &c.fy, "positive");
      read(n, p, "cx", &c.cx);
      read(n, p, "cy", &c.cy);
      read(n, p, "max_range", &c.max_range, "positive");
      read(n, p, "pixel_noise", &c.pixel_noise, "nonnegative");
      read(n, p, "point_density", &c.point_density, "positive");
      read(n, p, "max_features", &c.max_features, "positive");
      read(n, p, "words", &c.words, "positive");
      limit(n, p, "words", c.words, 1, kMaxAppearanceWords);
      read(n, p, "descriptor_spread", &c.descriptor_spread, "nonnegative");
      read(n, p, "descriptor_noise", &c.descriptor_noise, "nonnegative");
    }
    if (const YAML::Node n = node["detector"]) {
      const std::string p = "sensors.detector";
      requireKeys(n, p,
                  {"detection_probability", "confusion_probability", "false_positives_per_frame", "position_noise",
                   "size_noise", "max_range"});
      DetectorSpec& d = s->detector;
      read(n, p, "detection_probability", &d.detection_probability, "probability");
      read(n, p, "confusion_probability", &d.confusion_probability, "probability");
      read(n, p, "false_positives_per_frame", &d.false_positives_per_frame, "nonnegative");
      read(n, p, "position_noise", &d.position_noise, "nonnegative");
      read(n, p, "size_noise", &d.size_noise, "nonnegative");
      read(n, p, "max_range", &d.max_range, "positive");
    }
  }

  SceneDescription scene(const YAML::Node& root) const {
    requireKeys(root, "", {"name", "seed", "building", "floors", "objects", "people", "trajectory", "sensors"});
    SceneDescription s;
    read(root, "", "name", &s.name);
    read(root, "", "seed", &s.seed);
    if (root["building"]) building(root["building"], &s.building);
    const YAML::Node floors = root["floors"];
    if (!floors || !floors.IsSequence() || floors.size() == 0)
      fail(root, "floors", "needs a list of at least one floor");
    for (std::size_t i = 0; i < floors.size(); ++i) {
      s.floors.push_back(floor(floors[i], "floors[" + std::to_string(i) + "]", s.building.default_door_width));
    }
    if (const YAML::Node n = root["objects"]) {
      requireKeys(n, "objects", {"density"});
      read(n, "objects", "density", &s.objects.density, "nonnegative");
    }
    if (const YAML::Node n = root["people"]) {
      PeopleSpec& q = s.people;
      requireKeys(n, "people",
                  {"count", "speed", "stop_and_go", "stand_seconds", "groups", "group_size", "sitters", "sit_seconds"});
      read(n, "people", "count", &q.count, "nonnegative");
      read(n, "people", "speed", &q.speed, "positive");
      read(n, "people", "stop_and_go", &q.stop_and_go, "nonnegative");
      read(n, "people", "stand_seconds", &q.stand_seconds, "positive");
      read(n, "people", "groups", &q.groups, "nonnegative");
      read(n, "people", "group_size", &q.group_size, "positive");
      read(n, "people", "sitters", &q.sitters, "nonnegative");
      read(n, "people", "sit_seconds", &q.sit_seconds, "positive");
      const long floors_count = static_cast<long>(s.floors.size());
      if (q.total() > kMaxPeoplePerFloor * floors_count) {
        fail(n, "people",
             "more than " + std::to_string(kMaxPeoplePerFloor) + " people per floor (" + std::to_string(floors_count) +
                 " floors)");
      }
    }
    if (const YAML::Node n = root["trajectory"]) {
      const std::string p = "trajectory";
      requireKeys(
          n, p, {"keyframe_distance", "keyframe_angle_deg", "speed", "angular_speed_deg", "sensor_height", "revisits"});
      TrajectorySpec& t = s.trajectory;
      read(n, p, "keyframe_distance", &t.keyframe_distance, "positive");
      read(n, p, "keyframe_angle_deg", &t.keyframe_angle_deg, "positive");
      read(n, p, "speed", &t.speed, "positive");
      read(n, p, "angular_speed_deg", &t.angular_speed_deg, "positive");
      read(n, p, "sensor_height", &t.sensor_height, "positive");
      read(n, p, "revisits", &t.revisits, "nonnegative");
      limit(n, p, "keyframe_distance", t.keyframe_distance, kMinKeyframeDistance, kMaxBuildingSize);
      limit(n, p, "keyframe_angle_deg", t.keyframe_angle_deg, kMinKeyframeAngleDeg, 360);
      limit(n, p, "revisits", t.revisits, 0, kMaxRevisits);
    }
    if (root["sensors"]) sensors(root["sensors"], &s.sensors);
    return s;
  }

 private:
  std::string source_;
};

}  // namespace

const char* toString(LayoutStyle style) { return nameOf(kLayoutStyles, style); }

const char* toString(RoomType type) {
  switch (type) {
    case RoomType::Corridor: return "corridor";
    case RoomType::Stairs: return "stairs";
    case RoomType::Room: break;
  }
  return "room";
}

SceneDescription parseScene(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ParseError(source, static_cast<std::size_t>(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  try {
    return Reader(source).scene(root);
  } catch (const YAML::Exception& e) {  // a conversion the reader did not check first: still the file's fault
    throw ParseError(source, e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line + 1) : 0, e.msg);
  }
}

SceneDescription loadScene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  return parseScene(text.str(), path);
}

}  // namespace strata::sim
