// Map the `office` scene and print its hierarchy: building -> floors -> rooms, with each room's size, its walls
// and how many keyframes the robot spent in it.
#include <cstdio>

#include "map_builtin_scene.h"

int main() {
  using namespace strata;
  const auto mapper = examples::mapBuiltinScene("office");
  const SceneGraph& map = mapper->scene();
  for (Key floor : map.children(B(0))) {
    std::printf("%s: %s, the sensor travels at %.2f m\n", floor.toString().c_str(), describe(map.node(floor)).c_str(),
                map.graph().scalar(floor));
    for (Key child : map.children(floor)) {
      if (child.layer() != Layer::Room) continue;
      int keyframes = 0;
      for (Key c : map.children(child)) keyframes += c.layer() == Layer::Pose;
      std::string walls;
      const RoomNode& room = map.get<RoomNode>(child);
      for (const auto& [a, b] : room.walls.pairs) walls += " " + a.toString() + "|" + b.toString();
      const Vector3 centre = map.position(child);
      std::printf("  %-4s %-9s %5.1f m2 at (%5.1f, %5.1f), walls%s, %d keyframes\n", child.toString().c_str(),
                  toString(room.kind), map.area(child), centre.x(), centre.y(), walls.c_str(), keyframes);
    }
  }
  return map.nodes(Layer::Room).empty() ? 1 : 0;
}
