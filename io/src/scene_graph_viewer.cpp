#include "strata/io/scene_graph_viewer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "strata/core/atomic_file.h"
#include "strata/graph/between_factor.h"
#include "viewer_assets.h"

namespace strata {
namespace {

using nlohmann::json;

json xyz(const Vector3& v) { return json::array({v.x(), v.y(), v.z()}); }

// Floors in the order of their elevation (the lowest of what they hold), each with its rank in that order.
struct FloorOrder {
  std::map<Key, int> rank;
  std::map<Key, double> elevation;
};

double floorElevation(const SceneGraph& s, Key floor) {
  const AlignedBox3 box = s.boundingBox(floor);
  if (!box.isEmpty()) return box.min().z();
  const FactorGraph& g = s.graph();
  return g.contains(floor) && g.type(floor) == VariableType::Scalar ? g.scalar(floor) : 0.0;
}

FloorOrder orderFloors(const SceneGraph& s) {
  std::vector<std::pair<double, Key>> floors;
  for (Key f : s.nodes(Layer::Floor)) floors.emplace_back(floorElevation(s, f), f);
  std::sort(floors.begin(), floors.end());
  FloorOrder order;
  for (std::size_t i = 0; i < floors.size(); ++i) {
    order.rank[floors[i].second] = static_cast<int>(i);
    order.elevation[floors[i].second] = floors[i].first;
  }
  return order;
}

int rankOf(const SceneGraph& s, const FloorOrder& floors, Key key) {
  const std::optional<Key> f = s.floorOf(key);
  if (!f) return 0;
  const auto it = floors.rank.find(*f);
  return it == floors.rank.end() ? 0 : it->second;
}

// The room a node sits in: its nearest room ancestor, else the room its position falls in.
std::optional<Key> roomOf(const SceneGraph& s, Key key, const std::optional<Vector3>& where) {
  for (std::optional<Key> p = s.parent(key); p; p = s.parent(*p)) {
    if (p->layer() == Layer::Room) return p;
  }
  if (where) return s.roomAt(*where, 0.05);
  return std::nullopt;
}

json keyOrNull(const std::optional<Key>& key) { return key ? json(key->toString()) : json(nullptr); }

json floorsJson(const SceneGraph& s, const FloorOrder& floors) {
  json out = json::array();
  for (const auto& [key, rank] : floors.rank) {
    const AlignedBox3 box = s.boundingBox(key);
    const Vector3 c = box.isEmpty() ? Vector3(0, 0, floors.elevation.at(key)) : Vector3(box.center());
    const std::vector<Key> children = s.children(key);
    out.push_back({{"key", key.toString()},
                   {"rank", rank},
                   {"elevation", floors.elevation.at(key)},
                   {"center", xyz(c)},
                   {"rooms", std::count_if(children.begin(), children.end(),
                                           [](Key child) { return child.layer() == Layer::Room; })}});
  }
  std::sort(out.begin(), out.end(), [](const json& a, const json& b) { return a["rank"] < b["rank"]; });
  return out;
}

json roomJson(const SceneGraph& s, const FloorOrder& floors, Key key, const std::vector<Vector2>& footprint) {
  const RoomNode& room = s.get<RoomNode>(key);
  const AlignedBox3 box = s.boundingBox(key);
  json outline = json::array();
  Vector2 centroid = Vector2::Zero();
  for (const Vector2& c : footprint) {
    outline.push_back({c.x(), c.y()});
    centroid += c / static_cast<double>(footprint.size());
  }
  json use = json::object();
  for (std::size_t u = 0; u < kRoomUses; ++u) {
    if (room.use[u] > 0) use[toString(static_cast<RoomUse>(u))] = room.use[u];
  }
  return {{"key", key.toString()},
          {"kind", toString(room.kind)},
          {"floor", rankOf(s, floors, key)},
          {"z", box.isEmpty() ? 0.0 : box.min().z()},
          {"height", box.isEmpty() ? 0.0 : box.sizes().z()},
          {"footprint", outline},
          {"center", {centroid.x(), centroid.y()}},
          {"area", s.area(key)},
          {"use", use},
          {"objects", s.objectsIn(key).size()}};
}

// A wall as the rectangle its observed extent spans on its plane: along the wall's horizontal direction, and
// from the extent's bottom to its top.
std::optional<json> wallJson(const SceneGraph& s, const FloorOrder& floors, Key key, const PlaneNode& wall) {
  if (wall.kind != PlaneKind::Wall || wall.extent.isEmpty() || !s.graph().contains(key)) return std::nullopt;
  const Plane3 plane = s.graph().plane3(key);
  Vector3 n = plane.normal();
  n.z() = 0;
  if (n.norm() < 1e-6) return std::nullopt;
  n.normalize();
  const Vector3 u(-n.y(), n.x(), 0);
  const Vector3 c = wall.extent.center();
  // The point of the plane's trace nearest the extent's centre (at the centre's height).
  const Vector3 on = c - plane.signedDistance(c) / plane.normal().dot(n) * n;
  double lo = INFINITY, hi = -INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    const double a = u.dot(wall.extent.corner(static_cast<AlignedBox3::CornerType>(corner)) - on);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  const double z0 = wall.extent.min().z(), z1 = wall.extent.max().z();
  const Vector3 a = on + lo * u, b = on + hi * u;
  return json{{"key", key.toString()},
              {"floor", rankOf(s, floors, key)},
              {"from", xyz(Vector3(a.x(), a.y(), z0))},
              {"to", xyz(Vector3(b.x(), b.y(), z1))},
              {"normal", xyz(plane.normal())},
              {"room", keyOrNull(roomOf(s, key, std::nullopt))}};
}

// An object as its box, or a point where it has a position but no box; none where it has neither.
std::optional<json> objectJson(const SceneGraph& s, const FloorOrder& floors, Key key, const ObjectNode& object) {
  if (object.box.isEmpty() && !s.graph().contains(key)) return std::nullopt;
  const Vector3 c = object.box.isEmpty() ? s.position(key) : Vector3(object.box.center());
  const Vector3 size = object.box.isEmpty() ? Vector3::Zero() : Vector3(object.box.sizes());
  return json{{"key", key.toString()}, {"class", object.class_name}, {"floor", rankOf(s, floors, key)},
              {"center", xyz(c)},      {"size", xyz(size)},          {"room", keyOrNull(roomOf(s, key, c))}};
}

json keyframesJson(const SceneGraph& s, const FloorOrder& floors) {
  std::vector<Key> keys;
  for (Key k : s.nodes(Layer::Pose)) {
    if (s.graph().contains(k) && s.graph().type(k) == VariableType::Pose3) keys.push_back(k);
  }
  std::sort(keys.begin(), keys.end(), [](Key a, Key b) { return a.index() < b.index(); });
  json out = json::array();
  for (Key k : keys) {
    const Vector3 p = s.graph().pose3(k).translation();
    out.push_back({{"key", k.toString()},
                   {"index", k.index()},
                   {"floor", rankOf(s, floors, k)},
                   {"position", xyz(p)},
                   {"room", keyOrNull(roomOf(s, k, p))}});
  }
  return out;
}

json loopsJson(const SceneGraph& s) {
  json out = json::array();
  for (const auto& [id, factor] : s.graph().factors()) {
    if (!dynamic_cast<const BetweenFactorSE3*>(factor.get())) continue;
    const std::vector<Key>& k = factor->keys();
    if (k.size() != 2 || k[0].layer() != Layer::Pose || k[1].layer() != Layer::Pose) continue;
    const std::uint64_t i = k[0].index(), j = k[1].index();
    if ((i > j ? i - j : j - i) <= 1) continue;  // odometry
    out.push_back({k[0].toString(), k[1].toString()});
  }
  return out;
}

// Parent -> child edges of the upper layers (keyframes, landmarks and planes left out: they would hide the rest).
json hierarchyJson(const SceneGraph& s) {
  json out = json::array();
  for (Layer layer : {Layer::Building, Layer::Floor, Layer::Room}) {
    for (Key parent : s.nodes(layer)) {
      for (Key child : s.children(parent)) {
        const Layer l = child.layer();
        if (l == Layer::Floor || l == Layer::Room || l == Layer::Object) {
          out.push_back({parent.toString(), child.toString()});
        }
      }
    }
  }
  return out;
}

json truthJson(const ViewerTruth& truth) {
  json rooms = json::array(), objects = json::array(), trajectory = json::array();
  for (const ViewerTruth::Room& r : truth.rooms) {
    json outline = json::array();
    for (const Vector2& c : r.footprint) outline.push_back({c.x(), c.y()});
    rooms.push_back({{"name", r.name}, {"kind", r.kind}, {"z", r.elevation}, {"footprint", outline}});
  }
  for (const ViewerTruth::Object& o : truth.objects) {
    objects.push_back({{"class", o.class_name}, {"center", xyz(o.center)}, {"size", xyz(o.size)}, {"yaw", o.yaw}});
  }
  for (const Vector3& p : truth.trajectory) trajectory.push_back(xyz(p));
  return {{"rooms", rooms}, {"objects", objects}, {"trajectory", trajectory}};
}

// JSON inside a <script> element: "</" would end it early, so it is written as "<\/" (the same string to JSON).
std::string scriptSafe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) {
    text.insert(at + 1, "\\");
  }
  return text;
}

std::string htmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The template with each @STRATA_NAME@ marker replaced by its value; only the template is searched, never what
// replaced a marker (a class name or a script may hold anything).
std::string filled(const std::string& page, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t from = 0;
  for (std::size_t at = page.find("@STRATA_"); at != std::string::npos; at = page.find("@STRATA_", from)) {
    const std::size_t end = page.find('@', at + 1);
    if (end == std::string::npos) break;
    const std::string marker = page.substr(at, end + 1 - at);
    const auto value = values.find(marker);
    out.append(page, from, at - from);
    out += value == values.end() ? marker : value->second;
    from = end + 1;
  }
  out.append(page, from, std::string::npos);
  return out;
}

}  // namespace

std::string sceneGraphViewJson(const SceneGraph& s, const ViewerTruth* truth) {
  const FloorOrder floors = orderFloors(s);
  json rooms = json::array(), walls = json::array(), objects = json::array();
  for (Key r : s.nodes(Layer::Room)) {
    if (const auto footprint = s.findFootprint(r)) rooms.push_back(roomJson(s, floors, r, *footprint));
  }
  for (Key p : s.nodes(Layer::Plane)) {
    if (auto wall = wallJson(s, floors, p, s.get<PlaneNode>(p))) walls.push_back(std::move(*wall));
  }
  for (Key o : s.nodes(Layer::Object)) {
    if (auto object = objectJson(s, floors, o, s.get<ObjectNode>(o))) objects.push_back(std::move(*object));
  }
  json buildings = json::array();
  for (Key b : s.nodes(Layer::Building)) buildings.push_back(b.toString());
  json view = {{"format", "strata-scene-view"},
               {"version", 1},
               {"buildings", buildings},
               {"floors", floorsJson(s, floors)},
               {"rooms", rooms},
               {"walls", walls},
               {"objects", objects},
               {"keyframes", keyframesJson(s, floors)},
               {"loops", loopsJson(s)},
               {"hierarchy", hierarchyJson(s)},
               {"truth", truth ? truthJson(*truth) : json(nullptr)}};
  return view.dump();
}

std::string sceneGraphViewerPage(const SceneGraph& scene, const std::string& title, const ViewerTruth* truth) {
  return filled(viewer_assets::page(), {{"@STRATA_TITLE@", htmlEscaped(title)},
                                        {"@STRATA_VIEW_JSON@", scriptSafe(sceneGraphViewJson(scene, truth))},
                                        {"@STRATA_VIEWER_SCRIPT@", viewer_assets::viewerScript()},
                                        {"@STRATA_ORBIT_CONTROLS@", viewer_assets::orbitControls()},
                                        {"@STRATA_THREE@", viewer_assets::three()}});
}

void writeSceneGraphViewer(const std::string& path, const SceneGraph& scene, const std::string& title,
                           const ViewerTruth* truth) {
  const std::string page = sceneGraphViewerPage(scene, title, truth);
  writeFileAtomically(path, [&](std::ostream& out) { out << page; });
}

}  // namespace strata
