#include "strata/io/scene_graph_json.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "strata/core/atomic_file.h"
#include "strata/core/enum_names.h"
#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/chordal_between_factor.h"
#include "strata/graph/coplanar_factor.h"
#include "strata/graph/floor_room_factor.h"
#include "strata/graph/keyframe_floor_factor.h"
#include "strata/graph/pose_object_factor.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/graph/prior_factor.h"
#include "strata/graph/reprojection_factor.h"
#include "strata/graph/room_planes_factor.h"
#include "strata/graph/room_walls_factor.h"

namespace strata {
namespace {

using Json = nlohmann::json;
constexpr const char* kFormat = "strata-scene-graph";
constexpr std::size_t kMaxOutlineCorners = 4096;  // a room outline with more is not a room
// Version 1's plane labels: "plane" for a plane not classified yet.
constexpr NameTable<PlaneKind, 4> kVersion1PlaneLabels{{{PlaneKind::Wall, "wall"},
                                                        {PlaneKind::Horizontal, "horizontal"},
                                                        {PlaneKind::Other, "other"},
                                                        {PlaneKind::Other, "plane"}}};

// ---------- values ----------

template <class Matrix>
Json matrixJson(const Matrix& m) {
  Json out = Json::array();
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
  }
  return out;
}

Json parametersJson(const double* x, int n) { return Json(std::vector<double>(x, x + n)); }

template <class T>
Json valueJson(const T& value, int n) {
  double x[kMaxAmbientSize];
  toParameters(value, x);
  return parametersJson(x, n);
}

Json keysJson(const std::vector<Key>& keys) {
  Json out = Json::array();
  for (Key k : keys) out.push_back(k.toString());
  return out;
}

// ---------- factor codecs: one name, one writer, one reader per factor type ----------

// Where an entry came from, for messages.
struct Where {
  const std::string& source;
  std::size_t line;
  [[noreturn]] void fail(const std::string& message) const { throw ParseError(source, line, message); }
};

std::vector<double> numbers(const Json& j, const char* field, std::size_t n, const Where& where) {
  if (!j.contains(field)) where.fail(std::string("missing field '") + field + "'");
  const Json& v = j.at(field);
  if (!v.is_array() || v.size() != n)
    where.fail(std::string("field '") + field + "' needs " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const Json& e : v) {
    if (!e.is_number()) where.fail(std::string("field '") + field + "' holds a non-number");
    out.push_back(e.get<double>());
  }
  return out;
}

double number(const Json& j, const char* field, const Where& where) {
  if (!j.contains(field) || !j.at(field).is_number()) where.fail(std::string("missing number '") + field + "'");
  return j.at(field).get<double>();
}

template <int N>
Eigen::Matrix<double, N, N> squareMatrix(const Json& j, const char* field, const Where& where) {
  const std::vector<double> v = numbers(j, field, N * N, where);
  Eigen::Matrix<double, N, N> m;
  for (int r = 0; r < N; ++r) {
    for (int c = 0; c < N; ++c) m(r, c) = v[r * N + c];
  }
  return m;
}

SE3 se3(const Json& j, const char* field, const Where& where) {
  return pose3FromParameters(numbers(j, field, 7, where).data());
}
Pose2 pose2(const Json& j, const char* field, const Where& where) {
  return pose2FromParameters(numbers(j, field, 3, where).data());
}

struct FactorCodec {
  const char* name;
  std::function<bool(const Factor&, Json&)> write;  // false when the factor is of another type
  std::function<std::shared_ptr<Factor>(const std::vector<Key>&, const Json&, const Where&)> read;
};

void needKeys(const std::vector<Key>& keys, std::size_t n, const Where& where) {
  if (keys.size() != n) where.fail("factor needs " + std::to_string(n) + " keys, got " + std::to_string(keys.size()));
}

template <class F, class Write, class Read>
FactorCodec codec(const char* name, Write write, Read read) {
  return {name,
          [write](const Factor& f, Json& j) {
            const auto* typed = dynamic_cast<const F*>(&f);
            if (typed) write(*typed, j);
            return typed != nullptr;
          },
          read};
}

const std::vector<FactorCodec>& codecs() {
  static const std::vector<FactorCodec> all = {
      codec<BetweenFactorSE2>(
          "BetweenFactorSE2",
          [](const BetweenFactorSE2& f, Json& j) {
            j["measured"] = valueJson(f.measured(), 3);
            j["information"] = matrixJson(f.information());
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            return std::make_shared<BetweenFactorSE2>(k[0], k[1], pose2(j, "measured", w),
                                                      squareMatrix<3>(j, "information", w));
          }),
      codec<BetweenFactorSE3>(
          "BetweenFactorSE3",
          [](const BetweenFactorSE3& f, Json& j) {
            j["measured"] = valueJson(f.measured(), 7);
            j["information"] = matrixJson(f.information());
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            return std::make_shared<BetweenFactorSE3>(k[0], k[1], se3(j, "measured", w),
                                                      squareMatrix<6>(j, "information", w));
          }),
      codec<ChordalBetweenFactorSE2>(
          "ChordalBetweenFactorSE2",
          [](const ChordalBetweenFactorSE2& f, Json& j) {
            j["measured"] = valueJson(f.measured(), 3);
            j["kappa"] = f.kappa();
            j["tau"] = f.tau();
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            return std::make_shared<ChordalBetweenFactorSE2>(k[0], k[1], pose2(j, "measured", w), number(j, "kappa", w),
                                                             number(j, "tau", w));
          }),
      codec<ChordalBetweenFactorSE3>(
          "ChordalBetweenFactorSE3",
          [](const ChordalBetweenFactorSE3& f, Json& j) {
            j["measured"] = valueJson(f.measured(), 7);
            j["kappa"] = f.kappa();
            j["tau"] = f.tau();
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            return std::make_shared<ChordalBetweenFactorSE3>(k[0], k[1], se3(j, "measured", w), number(j, "kappa", w),
                                                             number(j, "tau", w));
          }),
      codec<PriorFactorSE2>(
          "PriorFactorSE2",
          [](const PriorFactorSE2& f, Json& j) {
            j["prior"] = valueJson(f.prior(), 3);
            j["information"] = matrixJson(f.information());
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 1, w);
            return std::make_shared<PriorFactorSE2>(k[0], pose2(j, "prior", w), squareMatrix<3>(j, "information", w));
          }),
      codec<PriorFactorSE3>(
          "PriorFactorSE3",
          [](const PriorFactorSE3& f, Json& j) {
            j["prior"] = valueJson(f.prior(), 7);
            j["information"] = matrixJson(f.information());
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 1, w);
            return std::make_shared<PriorFactorSE3>(k[0], se3(j, "prior", w), squareMatrix<6>(j, "information", w));
          }),
      codec<PosePlaneFactor>(
          "PosePlaneFactor",
          [](const PosePlaneFactor& f, Json& j) {
            j["measured"] = valueJson(f.measured(), 4);
            j["information"] = matrixJson(f.information());
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            const Plane3 measured = plane3FromParameters(numbers(j, "measured", 4, w).data());
            return std::make_shared<PosePlaneFactor>(k[0], k[1], measured, squareMatrix<3>(j, "information", w));
          }),
      codec<PoseObjectFactor>(
          "PoseObjectFactor",
          [](const PoseObjectFactor& f, Json& j) {
            j["measured"] = parametersJson(f.measured().data(), 3);
            j["information"] = matrixJson(f.information());
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            const std::vector<double> z = numbers(j, "measured", 3, w);
            return std::make_shared<PoseObjectFactor>(k[0], k[1], Vector3(z[0], z[1], z[2]),
                                                      squareMatrix<3>(j, "information", w));
          }),
      codec<ReprojectionFactor>(
          "ReprojectionFactor",
          [](const ReprojectionFactor& f, Json& j) {
            j["measured"] = parametersJson(f.measured().data(), 2);
            const PinholeCamera& c = f.camera();
            j["camera"] = {c.fx, c.fy, c.cx, c.cy};
            j["T_body_camera"] = valueJson(f.bodyToCamera(), 7);
            j["sigma"] = f.sigma();
            j["weight"] = f.weight();
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            const std::vector<double> z = numbers(j, "measured", 2, w), c = numbers(j, "camera", 4, w);
            return std::make_shared<ReprojectionFactor>(
                k[0], k[1], Vector2(z[0], z[1]), PinholeCamera{c[0], c[1], c[2], c[3]}, se3(j, "T_body_camera", w),
                number(j, "sigma", w), number(j, "weight", w));
          }),
      codec<KeyframeFloorFactor>(
          "KeyframeFloorFactor", [](const KeyframeFloorFactor& f, Json& j) { j["sigma"] = f.sigma(); },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            return std::make_shared<KeyframeFloorFactor>(k[0], k[1], number(j, "sigma", w));
          }),
      codec<RoomPlanesFactor>(
          "RoomPlanesFactor",
          [](const RoomPlanesFactor& f, Json& j) {
            j["centre_sigma"] = f.centreSigma();
            j["parallel_sigma"] = f.parallelSigma();
            if (f.alongSigma() > 0) {
              j["along"] = f.along();
              j["along_sigma"] = f.alongSigma();
            }
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            if (k.size() != 3 && k.size() != 5) w.fail("a room factor needs 3 or 5 keys");
            std::vector<std::pair<Key, Key>> pairs;
            for (std::size_t i = 1; i + 1 < k.size(); i += 2) pairs.emplace_back(k[i], k[i + 1]);
            const double centre = number(j, "centre_sigma", w), parallel = number(j, "parallel_sigma", w);
            if (j.contains("along_sigma")) {
              if (pairs.size() != 1) w.fail("only a corridor (one wall pair) is held along its walls");
              return std::make_shared<RoomPlanesFactor>(k[0], pairs[0], centre, parallel, number(j, "along", w),
                                                        number(j, "along_sigma", w));
            }
            return std::make_shared<RoomPlanesFactor>(k[0], pairs, centre, parallel);
          }),
      codec<RoomWallsFactor>(
          "RoomWallsFactor",
          [](const RoomWallsFactor& f, Json& j) {
            j["offsets"] = f.offsets();
            j["sigma"] = f.sigma();
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            if (k.size() < 2) w.fail("a room-walls factor needs a room and at least one wall");
            return std::make_shared<RoomWallsFactor>(k[0], std::vector<Key>(k.begin() + 1, k.end()),
                                                     numbers(j, "offsets", k.size() - 1, w), number(j, "sigma", w));
          }),
      codec<CoplanarFactor>(
          "CoplanarFactor",
          [](const CoplanarFactor& f, Json& j) {
            j["normal_sigma"] = f.normalSigma();
            j["distance_sigma"] = f.distanceSigma();
          },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            return std::make_shared<CoplanarFactor>(k[0], k[1], number(j, "normal_sigma", w),
                                                    number(j, "distance_sigma", w));
          }),
      codec<FloorRoomFactor>(
          "FloorRoomFactor", [](const FloorRoomFactor& f, Json& j) { j["sigma"] = f.sigma(); },
          [](const std::vector<Key>& k, const Json& j, const Where& w) -> std::shared_ptr<Factor> {
            needKeys(k, 2, w);
            return std::make_shared<FloorRoomFactor>(k[0], k[1], number(j, "sigma", w));
          }),
  };
  return all;
}

// Robust losses in the file ("none" is never written: the loss is left out).
constexpr NameTable<RobustLoss::Kind, 3> kLossNames{
    {{RobustLoss::Kind::None, "none"}, {RobustLoss::Kind::Huber, "huber"}, {RobustLoss::Kind::Cauchy, "cauchy"}}};

Json factorJson(const Factor& f) {
  Json j;
  for (const FactorCodec& c : codecs()) {
    Json fields = Json::object();
    if (!c.write(f, fields)) continue;
    j["type"] = c.name;
    j["keys"] = keysJson(f.keys());
    j.update(fields);
    if (f.loss().kind != RobustLoss::Kind::None)
      j["loss"] = {{"kind", nameOf(kLossNames, f.loss().kind)}, {"scale", f.loss().scale}};
    return j;
  }
  throw InvalidArgument("cannot save a factor on " + f.keys().front().toString() + ": its type has no JSON form");
}

Json boxJson(const AlignedBox3& b) {
  return {b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()};
}

// Version 2: a node's attributes by its layer (version 1 had a free-text label, a box and walls for any node).
Json nodeJson(const SceneNode& n) {
  Json j = {{"key", n.key.toString()}};
  j["parent"] = n.parent ? Json(n.parent->toString()) : Json();
  j["children"] = keysJson(n.children);
  if (const PlaneNode* plane = n.find<PlaneNode>()) {
    j["kind"] = toString(plane->kind);
    if (!plane->extent.isEmpty()) j["extent"] = boxJson(plane->extent);
  } else if (const RoomNode* room = n.find<RoomNode>()) {
    j["kind"] = toString(room->kind);
    if (!room->walls.pairs.empty()) {
      Json pairs = Json::array();
      for (const auto& [a, b] : room->walls.pairs) pairs.push_back({a.toString(), b.toString()});
      j["walls"] = {{"pairs", pairs}, {"along", {room->walls.along_min, room->walls.along_max}}};
    }
    if (std::any_of(room->use.begin(), room->use.end(), [](double p) { return p > 0; })) {
      Json use = Json::object();
      for (std::size_t u = 0; u < kRoomUses; ++u) use[toString(static_cast<RoomUse>(u))] = room->use[u];
      j["use"] = use;
    }
    if (!room->outline.empty()) {
      Json outline = Json::array();
      for (const Vector2& c : room->outline) outline.push_back({c.x(), c.y()});
      j["outline"] = outline;
      if (!room->outline_walls.empty()) j["outline_walls"] = keysJson(room->outline_walls);
    }
  } else if (const ObjectNode* object = n.find<ObjectNode>()) {
    j["class"] = object->class_name;
    if (!object->box.isEmpty()) j["box"] = boxJson(object->box);
  }
  return j;
}

// One entry per line inside each section, so that a reader's message can point at the line.
void writeSection(std::ostream& out, const char* name, const std::vector<Json>& entries, bool last) {
  out << "  \"" << name << "\": [";
  for (std::size_t i = 0; i < entries.size(); ++i) out << (i ? ",\n    " : "\n    ") << entries[i].dump();
  out << (entries.empty() ? "]" : "\n  ]") << (last ? "\n" : ",\n");
}

// ---------- reading ----------

// The line on which each entry of each top-level array starts (any layout; strings are skipped properly).
std::map<std::string, std::vector<std::size_t>> entryLines(const std::string& text) {
  std::map<std::string, std::vector<std::size_t>> out;
  std::size_t line = 1;
  int depth = 0;
  std::string last_string, section;
  bool expecting_value = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == ':') continue;
    if (depth == 2 && expecting_value && c != ']') {
      out[section].push_back(line);
      expecting_value = false;
    }
    if (c == '"') {
      std::string s;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\') ++i;
        else s += text[i];
        if (i < text.size() && text[i] == '\n') ++line;
      }
      if (depth == 1) last_string = s;
    } else if (c == '[' || c == '{') {
      if (depth == 1 && c == '[') {
        section = last_string;
        expecting_value = true;
      }
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 2) {
      expecting_value = true;
    }
  }
  return out;
}

class Reader {
 public:
  Reader(const std::string& text, const std::string& source) : source_(source), lines_(entryLines(text)) {
    try {
      doc_ = Json::parse(text);
    } catch (const Json::parse_error& e) {
      throw ParseError(source, lineAt(text, e.byte), std::string("not valid JSON: ") + e.what());
    } catch (const Json::exception& e) {  // a number too large for a double, which the parser names
      throw ParseError(source, 0, std::string("not valid JSON: ") + e.what());
    }
    const Where top{source_, 1};
    if (!doc_.is_object() || doc_.value("format", "") != kFormat) top.fail(std::string("not a ") + kFormat + " file");
    if (!doc_.contains("version") || !doc_["version"].is_number_integer()) top.fail("missing integer 'version'");
    version_ = doc_["version"].get<int>();
    if (version_ < 1 || version_ > kSceneGraphJsonVersion) {
      top.fail("version " + std::to_string(version_) + " is not supported (this build reads up to " +
               std::to_string(kSceneGraphJsonVersion) + ")");
    }
  }

  SceneGraph read() {
    SceneGraph scene;
    forEach("variables", [&](const Json& j, const Where& w) { readVariable(scene.graph(), j, w); });
    forEach("factors", [&](const Json& j, const Where& w) { readFactor(scene.graph(), j, w); });
    forEach("nodes", [&](const Json& j, const Where& w) {
      const Key k = key(j, "key", w);
      scene.addNode(k, version_ == 1 ? attributesV1(k, j, w) : attributes(k, j, w));
    });
    forEach("nodes", [&](const Json& j, const Where& w) { readHierarchy(scene, j, w); });
    forEach("nodes", [&](const Json& j, const Where& w) { checkParent(scene, j, w); });
    forEach("doors", [&](const Json& j, const Where& w) {
      const std::vector<double> p = numbers(j, "position", 3, w);
      scene.addDoor({key(j, "a", w), key(j, "b", w), Vector3(p[0], p[1], p[2])});
    });
    return scene;
  }

 private:
  static std::size_t lineAt(const std::string& text, std::size_t byte) {
    return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + std::min(byte, text.size()), '\n'));
  }

  // Calls f on each entry of a section; InvalidArgument from the graph becomes a ParseError at the entry's line.
  void forEach(const char* section, const std::function<void(const Json&, const Where&)>& f) {
    if (!doc_.contains(section) || !doc_[section].is_array())
      Where{source_, 1}.fail(std::string("missing array '") + section + "'");
    const auto& lines = lines_[section];
    for (std::size_t i = 0; i < doc_[section].size(); ++i) {
      const Where where{source_, i < lines.size() ? lines[i] : 0};
      const Json& entry = doc_[section][i];
      if (!entry.is_object()) where.fail(std::string(section) + " entry is not an object");
      try {
        f(entry, where);
      } catch (const InvalidArgument& e) {
        where.fail(e.what());
      } catch (const Json::exception& e) {
        where.fail(e.what());
      }
    }
  }

  static std::string string(const Json& j, const char* field, const Where& w) {
    if (!j.contains(field) || !j[field].is_string()) w.fail(std::string("missing string '") + field + "'");
    return j[field].get<std::string>();
  }

  static Key key(const Json& j, const char* field, const Where& w) { return Key::parse(string(j, field, w)); }

  static std::vector<Key> keys(const Json& j, const char* field, const Where& w) {
    if (!j.contains(field) || !j[field].is_array()) w.fail(std::string("missing array '") + field + "'");
    std::vector<Key> out;
    for (const Json& k : j[field]) {
      if (!k.is_string()) w.fail(std::string("'") + field + "' holds a non-key");
      out.push_back(Key::parse(k.get<std::string>()));
    }
    return out;
  }

  static void readVariable(FactorGraph& g, const Json& j, const Where& w) {
    const Key k = key(j, "key", w);
    const std::string type = string(j, "type", w);
    for (VariableType t :
         {VariableType::Pose2, VariableType::Pose3, VariableType::Plane3, VariableType::Scalar, VariableType::Point3}) {
      if (type != toString(t)) continue;
      const std::vector<double> x = numbers(j, "value", static_cast<std::size_t>(ambientSize(t)), w);
      switch (t) {
        case VariableType::Pose2: g.addPose2(k, pose2FromParameters(x.data())); break;
        case VariableType::Pose3: g.addPose3(k, pose3FromParameters(x.data())); break;
        case VariableType::Plane3: g.addPlane3(k, plane3FromParameters(x.data())); break;
        case VariableType::Scalar: g.addScalar(k, x[0]); break;
        case VariableType::Point3: g.addPoint3(k, Vector3(x[0], x[1], x[2])); break;
      }
      if (j.value("constant", false)) g.setConstant(k);
      return;
    }
    w.fail("unknown variable type '" + type + "'");
  }

  static void readFactor(FactorGraph& g, const Json& j, const Where& w) {
    const std::string type = string(j, "type", w);
    for (const FactorCodec& c : codecs()) {
      if (type != c.name) continue;
      std::shared_ptr<Factor> f = c.read(keys(j, "keys", w), j, w);
      if (j.contains("loss")) {
        const std::string kind = string(j["loss"], "kind", w);
        const double scale = number(j["loss"], "scale", w);
        const std::optional<RobustLoss::Kind> loss = valueNamed(kLossNames, kind);
        if (!loss || *loss == RobustLoss::Kind::None) w.fail("unknown robust loss '" + kind + "'");
        f->setLoss({*loss, scale});
      }
      g.add(f);
      return;
    }
    w.fail("unknown factor type '" + type + "'");
  }

  static void readHierarchy(SceneGraph& scene, const Json& j, const Where& w) {
    const Key k = key(j, "key", w);
    // Children are attached in their saved order, so each node's list comes back as it was.
    for (Key c : keys(j, "children", w)) {
      if (!scene.hasNode(c)) w.fail("child " + c.toString() + " of " + k.toString() + " is not a node");
      if (scene.node(c).parent) w.fail("node " + c.toString() + " has two parents");
      scene.setParent(c, k);
    }
  }

  static AlignedBox3 box(const Json& j, const char* field, const Where& w) {
    if (!j.contains(field)) return {};
    const std::vector<double> b = numbers(j, field, 6, w);
    return AlignedBox3(Vector3(b[0], b[1], b[2]), Vector3(b[3], b[4], b[5]));
  }

  static RoomWalls walls(const Json& j, const Where& w) {
    RoomWalls out;
    if (!j.contains("walls")) return out;
    if (!j["walls"].contains("pairs") || !j["walls"]["pairs"].is_array()) w.fail("room walls need 'pairs'");
    for (const Json& p : j["walls"]["pairs"]) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string()) w.fail("a wall pair is two keys");
      out.pairs.emplace_back(Key::parse(p[0].get<std::string>()), Key::parse(p[1].get<std::string>()));
    }
    if (out.pairs.empty() || out.pairs.size() > 2) w.fail("a room has one or two wall pairs");
    const std::vector<double> along = numbers(j["walls"], "along", 2, w);
    out.along_min = along[0];
    out.along_max = along[1];
    return out;
  }

  // A room's outline: [[x, y], ...] relative to its centre.
  static std::vector<Vector2> outline(const Json& j, const Where& w) {
    std::vector<Vector2> out;
    if (!j.contains("outline")) return out;
    const Json& corners = j["outline"];
    if (!corners.is_array() || corners.size() < 3 || corners.size() > kMaxOutlineCorners) {
      w.fail("a room outline is a list of 3 to " + std::to_string(kMaxOutlineCorners) + " corners");
    }
    for (const Json& c : corners) {
      if (!c.is_array() || c.size() != 2 || !c[0].is_number() || !c[1].is_number())
        w.fail("an outline corner is [x, y]");
      out.emplace_back(c[0].get<double>(), c[1].get<double>());
      if (!out.back().allFinite()) w.fail("an outline corner is not finite");
    }
    return out;
  }

  // The walls along a room's outline: a list of plane keys.
  static std::vector<Key> outlineWalls(const Json& j, const Where& w) {
    std::vector<Key> out;
    if (!j.contains("outline_walls")) return out;
    if (!j["outline_walls"].is_array() || j["outline_walls"].size() > kMaxOutlineCorners) {
      w.fail("a room's outline walls are a list of plane keys");
    }
    for (const Json& k : j["outline_walls"]) {
      if (!k.is_string()) w.fail("an outline wall is a plane key");
      out.push_back(Key::parse(k.get<std::string>()));
    }
    return out;
  }

  // A room's use probabilities: {"office": p, ...}, every use named once at most.
  static RoomUseProbabilities use(const Json& j, const Where& w) {
    RoomUseProbabilities out{};
    if (!j.contains("use")) return out;
    if (!j["use"].is_object()) w.fail("a room's use is an object of probabilities by use");
    for (const auto& [name, p] : j["use"].items()) {
      const std::optional<RoomUse> u = roomUseNamed(name);
      if (!u) w.fail("unknown room use '" + name + "'");
      if (!p.is_number() || !(p.get<double>() >= 0 && p.get<double>() <= 1))
        w.fail("a room use probability is in [0, 1]");
      out[static_cast<std::size_t>(*u)] = p.get<double>();
    }
    return out;
  }

  static PlaneKind planeKind(const std::string& name, const Where& w) {
    const std::optional<PlaneKind> kind = planeKindNamed(name);
    if (!kind) w.fail("unknown plane kind '" + name + "'");
    return *kind;
  }

  static RoomKind roomKind(const std::string& name, const Where& w) {
    const std::optional<RoomKind> kind = roomKindNamed(name);
    if (!kind) w.fail("unknown room kind '" + name + "'");
    return *kind;
  }

  // Version 2: the attributes of the key's layer.
  static NodeAttributes attributes(Key k, const Json& j, const Where& w) {
    switch (k.layer()) {
      case Layer::Plane: return PlaneNode{planeKind(string(j, "kind", w), w), box(j, "extent", w)};
      case Layer::Room:
        return RoomNode{roomKind(string(j, "kind", w), w), walls(j, w), outline(j, w), outlineWalls(j, w), use(j, w)};
      case Layer::Object: return ObjectNode{string(j, "class", w), box(j, "box", w)};
      default: return defaultAttributes(k.layer());
    }
  }

  // Version 1: the label said what a plane, room or object is ("plane" for a plane not classified yet).
  static NodeAttributes attributesV1(Key k, const Json& j, const Where& w) {
    const std::string label = string(j, "label", w);
    switch (k.layer()) {
      case Layer::Plane: {
        const std::optional<PlaneKind> kind = valueNamed(kVersion1PlaneLabels, label);
        if (!kind) w.fail("unknown plane kind '" + label + "'");
        return PlaneNode{*kind, box(j, "box", w)};
      }
      case Layer::Room: return RoomNode{roomKind(label, w), walls(j, w), {}, {}, {}};
      case Layer::Object: return ObjectNode{label, box(j, "box", w)};
      default: return defaultAttributes(k.layer());
    }
  }

  // Once every children list is attached, each saved parent must agree with them.
  static void checkParent(const SceneGraph& scene, const Json& j, const Where& w) {
    const Key k = key(j, "key", w);
    std::optional<Key> saved;
    if (j.contains("parent") && !j["parent"].is_null()) saved = key(j, "parent", w);
    if (scene.node(k).parent != saved) w.fail("node " + k.toString() + ": its parent and the children lists disagree");
  }

  const std::string& source_;
  std::map<std::string, std::vector<std::size_t>> lines_;
  Json doc_;
  int version_ = 0;
};

}  // namespace

std::string sceneGraphToJson(const SceneGraph& scene) {
  const FactorGraph& g = scene.graph();
  std::vector<Json> variables, factors, nodes, doors;
  for (Key k : g.keys()) {
    const VariableType t = g.type(k);
    Json j = {{"key", k.toString()}, {"type", toString(t)}, {"value", parametersJson(g.parameters(k), ambientSize(t))}};
    if (g.isConstant(k)) j["constant"] = true;
    variables.push_back(j);
  }
  for (const auto& [id, f] : g.factors()) factors.push_back(factorJson(*f));
  for (Layer layer :
       {Layer::Building, Layer::Floor, Layer::Room, Layer::Plane, Layer::Object, Layer::Landmark, Layer::Pose}) {
    for (Key k : scene.nodes(layer)) nodes.push_back(nodeJson(scene.node(k)));
  }
  for (const Door& d : scene.doors()) {
    doors.push_back(
        {{"a", d.a.toString()}, {"b", d.b.toString()}, {"position", {d.position.x(), d.position.y(), d.position.z()}}});
  }
  std::ostringstream out;
  out << "{\n  \"format\": \"" << kFormat << "\",\n  \"version\": " << kSceneGraphJsonVersion << ",\n";
  writeSection(out, "variables", variables, false);
  writeSection(out, "factors", factors, false);
  writeSection(out, "nodes", nodes, false);
  writeSection(out, "doors", doors, true);
  out << "}\n";
  return out.str();
}

void saveSceneGraph(const SceneGraph& scene, const std::string& path) {
  const std::string text = sceneGraphToJson(scene);
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

SceneGraph sceneGraphFromJson(const std::string& text, const std::string& source) {
  return Reader(text, source).read();
}

SceneGraph loadSceneGraph(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return sceneGraphFromJson(text.str(), path);
}

}  // namespace strata
