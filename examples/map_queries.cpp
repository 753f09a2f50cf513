// Ask the map questions: which room is this point in, which rooms are on floor 1, how to walk from one room to
// another, and which walls are nearest.
#include <cstdio>

#include "map_builtin_scene.h"

namespace {

std::string names(const std::vector<strata::Key>& keys) {
  std::string out;
  for (strata::Key k : keys) out += (out.empty() ? "" : " ") + k.toString();
  return out;
}

}  // namespace

int main() {
  using namespace strata;
  const auto mapper = examples::mapBuiltinScene("office");
  const SceneGraph& map = mapper->scene();

  // Where the robot is now, and where it started.
  const Vector3 here = mapper->pose(mapper->keyframes() - 1).translation();
  const Vector3 start = mapper->pose(0).translation();
  const std::optional<Key> room_here = map.roomAt(here), room_start = map.roomAt(start);
  std::printf("the robot ends in %s and started in %s\n", room_here ? room_here->toString().c_str() : "no room",
              room_start ? room_start->toString().c_str() : "no room");

  // The rooms of floor 1 (the upper floor), each with its neighbours.
  for (Key room : map.children(F(1))) {
    if (room.layer() != Layer::Room) continue;
    std::printf("  %s (%s, %.1f m2) is next to: %s\n", room.toString().c_str(), toString(map.get<RoomNode>(room).kind),
                map.area(room), names(map.adjacentRooms(room)).c_str());
  }

  // A walk through doors between the first and the last room of floor 0.
  const std::vector<Key> rooms = map.children(F(0));
  std::vector<Key> floor0;
  for (Key k : rooms) {
    if (k.layer() == Layer::Room) floor0.push_back(k);
  }
  if (floor0.size() >= 2) {
    std::printf("from %s to %s: %s\n", floor0.front().toString().c_str(), floor0.back().toString().c_str(),
                names(map.path(floor0.front(), floor0.back())).c_str());
  }

  // The three planes nearest to where the robot is.
  for (Key p : map.nearest(Layer::Plane, here, 3)) {
    std::printf("  nearby plane %s: %s\n", p.toString().c_str(), toString(map.get<PlaneNode>(p).kind));
  }
  return room_here ? 0 : 1;
}
