// The objects of the office building's map: what each room holds, by class, and the chair nearest to a point.
#include <cstdio>
#include <map>

#include "map_builtin_scene.h"

int main() {
  using namespace strata;
  const auto mapper = examples::mapBuiltinScene("office");
  const SceneGraph& map = mapper->scene();
  std::printf("%zu objects in the map\n", map.nodes(Layer::Object).size());

  // Each room's objects, counted by class.
  for (Key room : map.nodes(Layer::Room)) {
    std::map<std::string, int> by_class;
    for (Key object : map.objectsIn(room)) ++by_class[map.get<ObjectNode>(object).class_name];
    if (by_class.empty()) continue;
    std::printf("  %s (%s):", room.toString().c_str(), toString(map.get<RoomNode>(room).kind));
    for (const auto& [class_name, count] : by_class) std::printf(" %d %s", count, class_name.c_str());
    std::printf("\n");
  }

  // The chair nearest to where the robot stopped: the nearest objects, nearest first, until one is a chair.
  const Vector3 here = mapper->pose(mapper->keyframes() - 1).translation();
  const std::vector<Key> near = map.nearest(Layer::Object, here, map.nodes(Layer::Object).size());
  for (Key object : near) {
    if (map.get<ObjectNode>(object).class_name != "chair") continue;
    const Vector3 at = map.position(object);
    const std::optional<Key> room = map.roomAt(at);
    std::printf("nearest chair to (%.1f, %.1f, %.1f): %s at (%.2f, %.2f, %.2f), %.1f m away, in %s\n", here.x(),
                here.y(), here.z(), object.toString().c_str(), at.x(), at.y(), at.z(), (at - here).norm(),
                room ? room->toString().c_str() : "no room");
    return 0;
  }
  std::printf("no chair in the map\n");
  return 1;
}
