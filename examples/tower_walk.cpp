// Map the five-floor `tower` and retell the robot's walk as the map sees it: the sequence of floors and rooms it
// went through, from the keyframes' places in the hierarchy.
#include <cstdio>

#include "map_builtin_scene.h"

int main() {
  using namespace strata;
  const auto mapper = examples::mapBuiltinScene("tower");
  const SceneGraph& map = mapper->scene();
  std::printf("%zu floors, %zu rooms, %zu doors\n", map.nodes(Layer::Floor).size(), map.nodes(Layer::Room).size(),
              map.doors().size());
  std::optional<Key> floor, place;
  for (std::size_t k = 0; k < mapper->keyframes(); ++k) {
    const std::optional<Key> f = map.floorOf(X(k));
    const std::optional<Key> p = map.parent(X(k));
    if (f != floor && f) std::printf("\nfloor %s:", f->toString().c_str());
    if (!f && floor) std::printf("\n(stairs)");
    if (p != place && p && p->layer() == Layer::Room) std::printf(" %s", p->toString().c_str());
    floor = f ? f : floor;
    place = p;
  }
  std::printf("\n");
  return map.nodes(Layer::Floor).size() == 5 ? 0 : 1;
}
