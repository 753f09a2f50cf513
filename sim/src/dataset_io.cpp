// The dataset on disk (docs/dataset_format.md): JSON for descriptions, TUM text for trajectories, binary PLY for
// scans, a small binary format for camera features, JSON lines for detections.
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"
#include "strata/sim/dataset.h"

namespace strata::sim {
namespace {

using nlohmann::json;

constexpr char kFeatureMagic[8] = {'S', 'T', 'R', 'A', 'T', 'A', 'F', '1'};
constexpr std::uint32_t kFeatureVersion = 1;

void makeDirectory(const std::string& path) { makeDirectories(path); }

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

json parseJson(const std::string& path) {
  try {
    return json::parse(slurp(path));
  } catch (const json::exception& e) {  // a syntax error, or a number too large for a double
    throw ParseError(path, 0, std::string("not valid JSON: ") + e.what());
  }
}

// ---------------------------------------------------------------- small value codecs
json pose(const SE3& T) {
  const Vector3& t = T.translation();
  const Quaternion& q = T.rotation().quaternion();
  return json::array({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()});
}

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Whether a JSON value converts to T without a cast out of range (a float or an integer too large for an integral
// T is undefined behaviour in nlohmann-json's conversion); lists element by element. Other mismatches are left to
// the conversion's type_error.
template <class T>
struct JsonFits {
  static bool check(const json& v) {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      if (v.is_number_unsigned())
        return v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max());
      if (v.is_number_integer()) {
        const std::int64_t x = v.get<std::int64_t>();
        return std::is_signed_v<T> ? x >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
                                         x <= static_cast<std::int64_t>(std::numeric_limits<T>::max())
                                   : x >= 0;
      }
      return !v.is_number_float();
    } else {
      return true;
    }
  }
};
template <class U>
struct JsonFits<std::vector<U>> {
  static bool check(const json& v) {
    return !v.is_array() || std::all_of(v.begin(), v.end(), [](const json& e) { return JsonFits<U>::check(e); });
  }
};
template <class T>
bool fits(const json& v) {
  return JsonFits<T>::check(v);
}

// Reading JSON values with the file and the field named in errors.
class JsonReader {
 public:
  explicit JsonReader(std::string path, std::size_t line = 0) : path_(std::move(path)), line_(line) {}

  [[noreturn]] void fail(const std::string& what) const { throw ParseError(path_, line_, what); }

  const json& at(const json& j, const char* key) const {
    if (!j.is_object() || !j.contains(key)) fail(std::string("missing field '") + key + "'");
    return j.at(key);
  }
  template <class T>
  T get(const json& j, const char* key) const {
    const json& value = at(j, key);
    if (!fits<T>(value)) fail(std::string("field '") + key + "' has the wrong type or a number out of range");
    try {
      return value.get<T>();
    } catch (const json::type_error&) {
      fail(std::string("field '") + key + "' has the wrong type");
    }
  }
  Vector3 vector3(const json& j, const char* key) const {
    const auto v = get<std::vector<double>>(j, key);
    if (v.size() != 3) fail(std::string("field '") + key + "' needs 3 numbers");
    return Vector3(v[0], v[1], v[2]);
  }
  Vector2 vector2(const json& j) const {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) fail("a point needs 2 numbers");
    return Vector2(j[0].get<double>(), j[1].get<double>());
  }
  SE3 pose(const json& j, const char* key) const {
    const auto v = get<std::vector<double>>(j, key);
    if (v.size() != 7) fail(std::string("field '") + key + "' needs 7 numbers (tx ty tz qx qy qz qw)");
    return SE3(SO3::fromQuaternion(Quaternion(v[6], v[3], v[4], v[5])), Vector3(v[0], v[1], v[2]));
  }

 private:
  std::string path_;
  std::size_t line_;
};

// Calls f(reader, object) for each non-empty line of a JSON-lines file.
template <class F>
void forEachJsonLine(const std::string& path, F f) {
  std::istringstream in(slurp(path));
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    JsonReader r(path, number);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      r.fail(std::string("not valid JSON: ") + e.what());
    }
    f(r, j);
  }
}

// ---------------------------------------------------------------- TUM trajectories
std::string tum(const std::vector<double>& stamps, const std::vector<SE3>& poses) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char line[512];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Vector3& t = poses[i].translation();
    const Quaternion& q = poses[i].rotation().quaternion();
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", stamps[i], t.x(), t.y(),
                  t.z(), q.x(), q.y(), q.z(), q.w());
    out += line;
  }
  return out;
}

void readTum(const std::string& path, std::vector<double>* stamps, std::vector<SE3>* poses) {
  std::istringstream in(slurp(path));
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (double& x : v) {
      if (!(fields >> x)) throw ParseError(path, number, "a TUM line needs 8 numbers: timestamp tx ty tz qx qy qz qw");
    }
    if (!std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); })) {
      throw ParseError(path, number, "NaN or infinite value");
    }
    const Quaternion q(v[7], v[4], v[5], v[6]);
    if (q.norm() < 1e-12) throw ParseError(path, number, "zero quaternion");
    stamps->push_back(v[0]);
    poses->push_back(SE3(SO3::fromQuaternion(q), Vector3(v[1], v[2], v[3])));
  }
}

// Whether `bytes` are exactly `count` records of `record` bytes, decided by division: count * record, which a header
// may make wrap around to the file's size, is never formed.
bool holdsRecords(std::size_t bytes, std::uint64_t count, std::size_t record) {
  return bytes % record == 0 && bytes / record == count;
}

// ---------------------------------------------------------------- PLY scans
void writeScan(std::ostream& out, const Scan& s) {
  out << "ply\nformat binary_little_endian 1.0\ncomment strata scan: points in the lidar frame\n"
      << "element vertex " << s.points.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar label\nproperty int instance\nend_header\n";
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    out.write(reinterpret_cast<const char*>(s.points[i].data()), 3 * sizeof(float));
    const auto label = static_cast<std::uint8_t>(s.labels[i]);
    out.write(reinterpret_cast<const char*>(&label), 1);
    out.write(reinterpret_cast<const char*>(&s.instances[i]), sizeof(std::int32_t));
  }
}

Scan readScan(const std::string& path) {
  const std::string data = slurp(path);
  const std::string expected_start = "ply\nformat binary_little_endian 1.0\n";
  const std::size_t end = data.find("end_header\n");
  if (data.compare(0, expected_start.size(), expected_start) != 0 || end == std::string::npos) {
    throw ParseError(path, 1, "not a binary little-endian PLY file");
  }
  const std::string header = data.substr(0, end);
  const std::size_t at = header.find("element vertex ");
  if (at == std::string::npos) throw ParseError(path, 0, "PLY header has no 'element vertex'");
  std::size_t count = 0;
  const char *digits = header.data() + at + 15, *last = header.data() + header.size();
  const auto [rest, problem] = std::from_chars(digits, last, count);
  if (problem != std::errc() || rest == digits || rest == last || (*rest != '\n' && *rest != ' ')) {
    throw ParseError(
        path, 0,
        "PLY vertex count '" + header.substr(at + 15, header.find('\n', at) - at - 15) + "' is not a count of points");
  }
  const char* layout =
      "property float x\nproperty float y\nproperty float z\nproperty uchar label\nproperty int instance\n";
  if (header.find(layout) == std::string::npos) {
    throw ParseError(path, 0, "PLY properties must be float x, y, z, uchar label, int instance");
  }
  const std::size_t body = end + 11, record = 3 * sizeof(float) + 1 + sizeof(std::int32_t);
  if (!holdsRecords(data.size() - body, count, record)) {
    throw ParseError(path, 0,
                     "PLY body has " + std::to_string(data.size() - body) + " bytes, expected " +
                         std::to_string(count * record) + " for " + std::to_string(count) + " points");
  }
  Scan s;
  s.points.resize(count);
  s.labels.resize(count);
  s.instances.resize(count);
  const char* p = data.data() + body;
  for (std::size_t i = 0; i < count; ++i, p += record) {
    std::memcpy(s.points[i].data(), p, 3 * sizeof(float));
    const auto label = static_cast<std::uint8_t>(p[12]);
    if (label > static_cast<std::uint8_t>(PointLabel::Stairs)) {
      throw ParseError(path, 0, "point " + std::to_string(i) + " has unknown label " + std::to_string(label));
    }
    s.labels[i] = static_cast<PointLabel>(label);
    std::memcpy(&s.instances[i], p + 13, sizeof(std::int32_t));
  }
  return s;
}

// ---------------------------------------------------------------- features (binary)
template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}

void writeFeatures(std::ostream& out, const std::vector<FeatureObservation>& features) {
  out.write(kFeatureMagic, sizeof kFeatureMagic);
  put(out, kFeatureVersion);
  put(out, static_cast<std::uint32_t>(kDescriptorSize));
  put(out, static_cast<std::uint64_t>(features.size()));
  for (const FeatureObservation& f : features) {
    put(out, f.keyframe);
    put(out, f.landmark);
    put(out, f.u);
    put(out, f.v);
    put(out, f.semantic_class);
    put(out, f.semantic_probability);
    out.write(reinterpret_cast<const char*>(f.descriptor.data()), kDescriptorSize * sizeof(float));
  }
}

std::vector<FeatureObservation> readFeatures(const std::string& path, std::size_t keyframes) {
  const std::string data = slurp(path);
  constexpr std::size_t header = 8 + 4 + 4 + 8;
  constexpr std::size_t record = 4 + 8 + 4 + 4 + 4 + 4 + kDescriptorSize * 4;
  if (data.size() < header || std::memcmp(data.data(), kFeatureMagic, 8) != 0) {
    throw ParseError(path, 0, "not a Strata feature file (bad magic)");
  }
  std::uint32_t version, size;
  std::uint64_t count;
  std::memcpy(&version, data.data() + 8, 4);
  std::memcpy(&size, data.data() + 12, 4);
  std::memcpy(&count, data.data() + 16, 8);
  if (version != kFeatureVersion)
    throw ParseError(path, 0, "unsupported feature file version " + std::to_string(version));
  if (size != kDescriptorSize) throw ParseError(path, 0, "descriptor size " + std::to_string(size) + ", expected 128");
  if (!holdsRecords(data.size() - header, count, record)) {
    throw ParseError(path, 0,
                     "file holds " + std::to_string(data.size() - header) + " bytes of records, expected " +
                         std::to_string(count * record) + " for " + std::to_string(count) + " features");
  }
  std::vector<FeatureObservation> out(count);
  const char* p = data.data() + header;
  for (std::size_t i = 0; i < count; ++i, p += record) {
    FeatureObservation& f = out[i];
    std::memcpy(&f.keyframe, p, 4);
    std::memcpy(&f.landmark, p + 4, 8);
    std::memcpy(&f.u, p + 12, 4);
    std::memcpy(&f.v, p + 16, 4);
    std::memcpy(&f.semantic_class, p + 20, 4);
    std::memcpy(&f.semantic_probability, p + 24, 4);
    std::memcpy(f.descriptor.data(), p + 28, kDescriptorSize * 4);
    if (f.keyframe >= keyframes) {
      throw ParseError(path, 0,
                       "feature " + std::to_string(i) + " refers to keyframe " + std::to_string(f.keyframe) + " of " +
                           std::to_string(keyframes));
    }
  }
  return out;
}

// ---------------------------------------------------------------- detections (JSON lines)
std::string detectionsText(const std::vector<Detection>& detections) {
  std::string out;
  for (const Detection& d : detections) {
    json j;
    j["keyframe"] = d.keyframe;
    j["probabilities"] = d.probabilities;
    j["position"] = vec(d.position);
    j["size"] = vec(d.size);
    j["object"] = d.object;
    j["person"] = d.person;
    out += j.dump() + "\n";
  }
  return out;
}

std::vector<Detection> readDetections(const std::string& path, std::size_t keyframes, std::size_t classes) {
  std::vector<Detection> out;
  forEachJsonLine(path, [&](const JsonReader& r, const json& j) {
    Detection d;
    d.keyframe = r.get<std::uint32_t>(j, "keyframe");
    if (d.keyframe >= keyframes) r.fail("keyframe " + std::to_string(d.keyframe) + " does not exist");
    d.probabilities = r.get<std::vector<double>>(j, "probabilities");
    if (d.probabilities.size() != classes) r.fail("probabilities must have one entry per class");
    d.position = r.vector3(j, "position");
    d.size = r.vector3(j, "size");
    d.object = r.get<std::int32_t>(j, "object");
    d.person = r.get<std::int32_t>(j, "person");
    out.push_back(d);
  });
  return out;
}

// ---------------------------------------------------------------- info and ground truth
json infoJson(const Dataset& d) {
  const DatasetInfo& i = d.info;
  json j;
  j["format_version"] = i.format_version;
  j["name"] = i.name;
  j["seed"] = i.seed;
  j["class_names"] = i.class_names;
  j["camera"] = {{"width", i.camera.width}, {"height", i.camera.height}, {"fx", i.camera.fx},
                 {"fy", i.camera.fy},       {"cx", i.camera.cx},         {"cy", i.camera.cy}};
  j["T_body_camera"] = pose(i.T_body_camera);
  j["T_body_lidar"] = pose(i.T_body_lidar);
  j["odometry_noise"] = {{"translation_per_metre", i.odometry_translation_noise},
                         {"rotation_per_metre", i.odometry_rotation_noise},
                         {"min_translation", i.odometry_min_translation_noise},
                         {"min_rotation", i.odometry_min_rotation_noise}};
  j["lidar_noise"] = i.lidar_noise;
  j["pixel_noise"] = i.pixel_noise;
  j["detection_noise"] = {{"position_per_metre", i.detection_position_noise},
                          {"size_relative", i.detection_size_noise}};
  j["keyframes"] = d.timestamps.size();
  return j;
}

DatasetInfo readInfo(const std::string& path, std::size_t* keyframes) {
  const json j = parseJson(path);
  JsonReader r(path);
  DatasetInfo i;
  i.format_version = r.get<int>(j, "format_version");
  if (i.format_version != 1) r.fail("unsupported format_version " + std::to_string(i.format_version));
  i.name = r.get<std::string>(j, "name");
  i.seed = r.get<std::uint64_t>(j, "seed");
  i.class_names = r.get<std::vector<std::string>>(j, "class_names");
  const json& c = r.at(j, "camera");
  i.camera = {r.get<int>(c, "width"), r.get<int>(c, "height"), r.get<double>(c, "fx"),
              r.get<double>(c, "fy"), r.get<double>(c, "cx"),  r.get<double>(c, "cy")};
  i.T_body_camera = r.pose(j, "T_body_camera");
  i.T_body_lidar = r.pose(j, "T_body_lidar");
  const json& o = r.at(j, "odometry_noise");
  i.odometry_translation_noise = r.get<double>(o, "translation_per_metre");
  i.odometry_rotation_noise = r.get<double>(o, "rotation_per_metre");
  i.odometry_min_translation_noise = r.get<double>(o, "min_translation");
  i.odometry_min_rotation_noise = r.get<double>(o, "min_rotation");
  i.lidar_noise = r.get<double>(j, "lidar_noise");
  i.pixel_noise = r.get<double>(j, "pixel_noise");
  if (j.contains("detection_noise")) {  // optional: recordings made before it, or elsewhere, may lack it
    const json& n = r.at(j, "detection_noise");
    i.detection_position_noise = r.get<double>(n, "position_per_metre");
    i.detection_size_noise = r.get<double>(n, "size_relative");
  }
  *keyframes = r.get<std::size_t>(j, "keyframes");
  return i;
}

json truthJson(const GroundTruth& g) {
  json j;
  j["building_yaw"] = g.building_yaw;
  j["keyframe_floor"] = g.keyframe_floor;
  j["keyframe_room"] = g.keyframe_room;
  for (const auto& f : g.floors)
    j["floors"].push_back(
        {{"index", f.index}, {"elevation", f.elevation}, {"height", f.height}, {"ceiling", f.ceiling}});
  for (const auto& r : g.rooms) {
    json fp = json::array();
    for (const Vector2& p : r.footprint) fp.push_back({p.x(), p.y()});
    j["rooms"].push_back({{"id", r.id},
                          {"floor", r.floor},
                          {"name", r.name},
                          {"type", r.type},
                          {"use", r.use},
                          {"footprint", fp},
                          {"center", vec(r.center)},
                          {"walls", r.walls}});
  }
  for (const auto& p : g.planes) {
    j["planes"].push_back({{"id", p.id},
                           {"floor", p.floor},
                           {"kind", p.kind},
                           {"normal", vec(p.normal)},
                           {"d", p.d},
                           {"rooms", p.rooms}});
  }
  for (const auto& o : g.objects) {
    j["objects"].push_back({{"id", o.id},
                            {"label", o.label},
                            {"room", o.room},
                            {"floor", o.floor},
                            {"center", vec(o.center)},
                            {"size", vec(o.size)},
                            {"yaw", o.yaw}});
  }
  for (const auto& d : g.doors) {
    j["doors"].push_back(
        {{"floor", d.floor}, {"rooms", {d.room_a, d.room_b}}, {"center", vec(d.center)}, {"width", d.width}});
  }
  j["people"] = json::array();
  for (const auto& p : g.people) {
    json path = json::array();
    for (const Vector2& q : p.path) path.push_back({q.x(), q.y()});
    json legs = json::array();
    for (const auto& l : p.legs) legs.push_back({l.t0, l.t1, l.from.x(), l.from.y(), l.to.x(), l.to.y()});
    j["people"].push_back({{"id", p.id},
                           {"floor", p.floor},
                           {"kind", personKindName(p.kind)},
                           {"path", path},
                           {"speed", p.speed},
                           {"phase", p.phase},
                           {"legs", legs},
                           {"size", vec(p.size)}});
  }
  for (const char* key : {"floors", "rooms", "planes", "objects", "doors"}) {
    if (!j.contains(key)) j[key] = json::array();
  }
  return j;
}

GroundTruth readTruth(const std::string& dir) {
  GroundTruth g;
  const std::string world_path = dir + "/world.json";
  const json j = parseJson(world_path);
  JsonReader r(world_path);
  g.building_yaw = r.get<double>(j, "building_yaw");
  g.keyframe_floor = r.get<std::vector<int>>(j, "keyframe_floor");
  g.keyframe_room = r.get<std::vector<int>>(j, "keyframe_room");
  for (const json& f : r.at(j, "floors")) {
    g.floors.push_back({r.get<int>(f, "index"), r.get<double>(f, "elevation"), r.get<double>(f, "height"),
                        r.get<double>(f, "ceiling")});
  }
  for (const json& x : r.at(j, "rooms")) {
    GroundTruth::Room room;
    room.id = r.get<int>(x, "id");
    room.floor = r.get<int>(x, "floor");
    room.name = r.get<std::string>(x, "name");
    room.type = r.get<std::string>(x, "type");
    if (x.contains("use")) room.use = r.get<std::string>(x, "use");  // optional: datasets written before it lack it
    for (const json& p : r.at(x, "footprint")) room.footprint.push_back(r.vector2(p));
    room.center = r.vector3(x, "center");
    room.walls = r.get<std::vector<int>>(x, "walls");
    g.rooms.push_back(room);
  }
  for (const json& x : r.at(j, "planes")) {
    g.planes.push_back({r.get<int>(x, "id"), r.get<int>(x, "floor"), r.get<std::string>(x, "kind"),
                        r.vector3(x, "normal"), r.get<double>(x, "d"), r.get<std::vector<int>>(x, "rooms")});
  }
  for (const json& x : r.at(j, "objects")) {
    g.objects.push_back({r.get<int>(x, "id"), r.get<int>(x, "label"), r.get<int>(x, "room"), r.get<int>(x, "floor"),
                         r.vector3(x, "center"), r.vector3(x, "size"), r.get<double>(x, "yaw")});
  }
  for (const json& x : r.at(j, "doors")) {
    const auto rooms = r.get<std::vector<int>>(x, "rooms");
    if (rooms.size() != 2) r.fail("a door joins 2 rooms");
    g.doors.push_back({r.get<int>(x, "floor"), rooms[0], rooms[1], r.vector3(x, "center"), r.get<double>(x, "width")});
  }
  for (const json& x : r.at(j, "people")) {
    GroundTruth::Person p;
    p.id = r.get<int>(x, "id");
    p.floor = r.get<int>(x, "floor");
    for (const json& q : r.at(x, "path")) p.path.push_back(r.vector2(q));
    p.speed = r.get<double>(x, "speed");
    p.phase = r.get<double>(x, "phase");
    p.size = r.vector3(x, "size");
    // Optional: datasets written before people had schedules have walkers only.
    if (x.contains("kind")) {
      const std::string kind = r.get<std::string>(x, "kind");
      const std::optional<PersonKind> known = personKindNamed(kind);
      if (!known) r.fail("a person's kind is walker, stop_and_go, group or sitter, not '" + kind + "'");
      p.kind = *known;
    }
    if (x.contains("legs")) {
      double end = 0;
      for (const json& l : r.at(x, "legs")) {
        const bool numbers = l.is_array() && l.size() == 6 &&
                             std::all_of(l.begin(), l.end(), [](const json& v) { return v.is_number(); });
        if (!numbers) r.fail("a person's leg is [t0, t1, from x, from y, to x, to y]");
        std::vector<double> v;
        for (const json& e : l) v.push_back(e.get<double>());
        if (!std::all_of(v.begin(), v.end(), [](double e) { return std::isfinite(e); }))
          r.fail("a person's leg has a number that is not finite");
        if (!(v[0] >= end - 1e-9 && v[1] >= v[0])) r.fail("a person's legs must follow each other in time");
        end = v[1];
        p.legs.push_back({v[0], v[1], Vector2(v[2], v[3]), Vector2(v[4], v[5])});
      }
    }
    if (p.kind == PersonKind::Walker ? p.path.empty() : p.legs.empty())
      r.fail("a walker needs a path and any other person legs");
    g.people.push_back(p);
  }
  // Landmarks: one JSON object per line.
  forEachJsonLine(dir + "/landmarks.jsonl", [&](const JsonReader& lr, const json& x) {
    g.landmarks.push_back(
        {lr.get<std::int64_t>(x, "id"), lr.vector3(x, "position"), lr.get<std::int32_t>(x, "person")});
  });
  std::vector<double> stamps;
  std::string line;
  std::size_t number = 0;
  readTum(dir + "/poses.tum", &stamps, &g.poses);
  std::istringstream rv(slurp(dir + "/revisits.txt"));
  while (std::getline(rv, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    int a, b;
    if (!(f >> a >> b)) throw ParseError(dir + "/revisits.txt", number, "a line needs two keyframe indices");
    g.revisits.emplace_back(a, b);
  }
  return g;
}

void writeText(const std::string& path, const std::string& text) {
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace

bool GroundTruth::Person::movingAt(double t) const {
  return legs.empty() ? speed > 0 && path.size() > 1 : sim::movingAt(legs, t);
}

void writeTum(const std::string& path, const std::vector<double>& timestamps, const std::vector<SE3>& poses) {
  if (timestamps.size() != poses.size()) throw InvalidArgument(path + ": one timestamp per pose");
  writeText(path, tum(timestamps, poses));
}

void writeDataset(const std::string& directory, const Dataset& d) {
  makeDirectory(directory);
  makeDirectory(directory + "/scans");
  writeText(directory + "/dataset.json", infoJson(d).dump(2) + "\n");
  writeTum(directory + "/odometry.tum", d.timestamps, d.odometry);
  char name[64];
  for (std::size_t k = 0; k < d.scans.size(); ++k) {
    std::snprintf(name, sizeof name, "/scans/%06zu.ply", k);
    writeFileAtomically(directory + name, [&](std::ostream& out) { writeScan(out, d.scans[k]); });
  }
  writeFileAtomically(directory + "/features.bin", [&](std::ostream& out) { writeFeatures(out, d.features); });
  writeText(directory + "/detections.jsonl", detectionsText(d.detections));
  if (d.truth) writeGroundTruth(directory + "/groundtruth", d.timestamps, *d.truth);
}

void writeGroundTruth(const std::string& gt, const std::vector<double>& timestamps, const GroundTruth& g) {
  makeDirectory(gt);
  writeTum(gt + "/poses.tum", timestamps, g.poses);
  writeText(gt + "/world.json", truthJson(g).dump(1) + "\n");
  std::string landmarks;
  for (const auto& l : g.landmarks) {
    landmarks += json{{"id", l.id}, {"position", vec(l.position)}, {"person", l.person}}.dump() + "\n";
  }
  writeText(gt + "/landmarks.jsonl", landmarks);
  std::string revisits = "# keyframe_i keyframe_j (true revisits, i < j)\n";
  for (const auto& [a, b] : g.revisits) revisits += std::to_string(a) + " " + std::to_string(b) + "\n";
  writeText(gt + "/revisits.txt", revisits);
}

GroundTruth readGroundTruth(const std::string& directory) { return readTruth(directory); }

Dataset readDataset(const std::string& directory) {
  Dataset d;
  std::size_t keyframes = 0;
  d.info = readInfo(directory + "/dataset.json", &keyframes);
  readTum(directory + "/odometry.tum", &d.timestamps, &d.odometry);
  if (d.odometry.size() != keyframes) {
    throw ParseError(directory + "/odometry.tum", 0,
                     "has " + std::to_string(d.odometry.size()) + " poses, dataset.json says " +
                         std::to_string(keyframes) + " keyframes");
  }
  char name[64];
  for (std::size_t k = 0; k < keyframes; ++k) {
    std::snprintf(name, sizeof name, "/scans/%06zu.ply", k);
    const std::string path = directory + name;
    d.scans.push_back(exists(path) ? readScan(path) : Scan{});
  }
  if (exists(directory + "/features.bin")) d.features = readFeatures(directory + "/features.bin", keyframes);
  if (exists(directory + "/detections.jsonl")) {
    d.detections = readDetections(directory + "/detections.jsonl", keyframes, d.info.class_names.size());
  }
  if (exists(directory + "/groundtruth")) d.truth = readTruth(directory + "/groundtruth");
  return d;
}

}  // namespace strata::sim
