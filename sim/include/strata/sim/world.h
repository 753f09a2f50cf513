// World: a building built from a SceneDescription — floors, rooms, walls with doors, stairs, objects, people —
// in the building frame (axis-aligned), with the transform T_world_building that yaws it into the world.
#pragma once

#include <string>
#include <vector>

#include "strata/core/plane3.h"
#include "strata/core/random.h"
#include "strata/core/se3.h"
#include "strata/sim/room_shape.h"
#include "strata/sim/scene.h"

namespace strata::sim {

// Indoor object classes; "person" is the dynamic class. Index = class id in every output.
const std::vector<std::string>& classNames();
constexpr int kPersonClass = 7;

// An axis-aligned box in the building frame.
struct Box {
  Vector3 min = Vector3::Zero(), max = Vector3::Zero();
  Vector3 center() const { return 0.5 * (min + max); }
  Vector3 size() const { return max - min; }
  bool contains(const Vector3& p, double margin = 0) const {
    return (p.array() >= min.array() - margin).all() && (p.array() <= max.array() + margin).all();
  }
};

enum class SurfaceKind { Wall, Floor, Ceiling, Object, Person, Stairs };
const char* toString(SurfaceKind kind);

// A solid of the building: what the lidar and camera see. `plane` is the gt plane of the surface it carries
// (walls, floors, ceilings; -1 for others), `owner` the object, person or room it belongs to.
struct Solid {
  Box box;
  SurfaceKind kind = SurfaceKind::Wall;
  int floor = 0;
  int owner = -1;
};

// What a room is used for: the simulator furnishes it accordingly, and the ground truth records it.
enum class RoomUse { Office, Meeting, Lounge, Bedroom, Storage, Corridor, Stairwell };
const char* toString(RoomUse use);

struct Room {
  int id = 0;
  std::string name;
  RoomType type = RoomType::Room;
  RoomUse use = RoomUse::Office;  // set when the room is furnished (corridors and stairwells from their type)
  int floor = 0;
  std::vector<Rect> parts;             // wall centre lines; one rectangle or an L, U, T union (room_shape.h)
  std::vector<BoundaryEdge> boundary;  // of the parts' union, in boundaryEdges() order
  std::vector<int> walls;              // gt plane ids of the faces looking into the room, one per boundary edge
  Rect bounds() const { return sim::bounds(parts); }
};

struct Door {
  int floor = 0;
  int room_a = 0, room_b = 0;
  Vector2 center = Vector2::Zero();  // on the wall centre line
  bool wall_along_x = true;          // the wall runs along x (the door is crossed along y)
  double width = 0.9;
};

// A ground-truth plane (infinite), in the building frame; world planes are T_wb applied to it.
struct PlaneInfo {
  int id = 0;
  int floor = 0;
  SurfaceKind kind = SurfaceKind::Wall;
  Plane3 plane{Vector3::UnitX(), 0};  // normal points into the free space it bounds
  std::vector<int> rooms;             // rooms whose boundary it is
};

struct Object {
  int id = 0;
  int label = 0;  // class index
  int room = 0;
  int floor = 0;
  Box box;         // building frame
  double yaw = 0;  // building frame, multiple of pi/2 (objects stand parallel to walls)
};

// A walker going back and forth along a polyline on one floor at constant speed.
struct Person {
  int id = 0;
  int floor = 0;
  std::vector<Vector2> path;
  double speed = 1.0;
  double phase = 0;  // [m] along the ping-pong path at t = 0
  Vector3 size{0.5, 0.5, 1.75};
  Box boxAt(double t, double floor_z) const;
};

struct FloorInfo {
  int index = 0;
  double elevation = 0;  // top of the slab, where people stand
  double height = 3;     // floor to floor
  double ceiling_z = 0;  // underside of the slab above
};

// One flight of stairs from `floor` to floor + 1, in its lane of the stairwell.
struct StairFlight {
  int floor = 0;
  int stairwell = 0;                                       // room id on the lower floor
  Vector2 start = Vector2::Zero(), end = Vector2::Zero();  // lane centre line, bottom to top
  double width = 1.2;
};

struct World {
  std::string name;
  SE3 T_world_building;
  double wall_thickness = 0.15;
  double slab_thickness = 0.25;
  double door_height = 2.1;
  std::vector<FloorInfo> floors;
  std::vector<Room> rooms;
  std::vector<Door> doors;
  std::vector<PlaneInfo> planes;
  std::vector<Object> objects;
  std::vector<Person> people;
  std::vector<StairFlight> flights;
  std::vector<Solid> solids;       // walls, slabs, stairs, objects (people move: see Person::boxAt)
  int stairwell(int floor) const;  // room id of the stairwell on a floor, -1 if none

  // Rooms adjacent through doors, as (door index) lists per room.
  std::vector<std::vector<int>> doorsOfRoom() const;
};

// Builds the building (layout, walls, doors, slabs, stairs) and validates it: overlapping rooms, doors wider than
// their wall or between rooms that share no wall, unknown room names, stairs that do not fit. Objects and
// people are placed later (they must stay clear of the planned route): see placeObjects, placePeople.
World buildWorld(const SceneDescription& scene, Rng& rng);

}  // namespace strata::sim
