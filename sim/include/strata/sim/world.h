// World: a building built from a SceneDescription — floors, rooms, walls with doors, stairs, objects, people —
// in the building frame, with the transform T_world_building that yaws it into the world. A wing turned against
// the building has a frame of its own (World::frames): its rooms, walls, doors and furniture are axis-aligned there.
#pragma once

#include <string>
#include <vector>

#include "strata/core/plane3.h"
#include "strata/core/random.h"
#include "strata/core/se3.h"
#include "strata/sim/person_schedule.h"
#include "strata/sim/room_shape.h"
#include "strata/sim/scene.h"

namespace strata::sim {

// Indoor object classes; "person" is the dynamic class. Index = class id in every output.
const std::vector<std::string>& classNames();
constexpr int kPersonClass = 7;

// A part of the building whose walls are axis-aligned: frame 0 is the building's own (the identity); a wing's
// frame is turned by `yaw` about z, its origin at `origin` in the building frame.
struct Frame {
  Vector2 origin = Vector2::Zero();
  double yaw = 0;
  Vector2 rotate(const Vector2& v) const;  // a direction of this frame in the building frame
  Vector2 toBuilding(const Vector2& p) const;
  Vector2 fromBuilding(const Vector2& p) const;
  Vector3 toBuilding(const Vector3& p) const;  // z unchanged
  Vector3 fromBuilding(const Vector3& p) const;
  SE3 pose() const;  // T_building_frame
};

// An axis-aligned box in its frame (the building's unless told otherwise).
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
  Box box;  // in World::frames[frame]
  SurfaceKind kind = SurfaceKind::Wall;
  int floor = 0;
  int owner = -1;
  int frame = 0;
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
  int frame = 0;                       // parts, boundary, and the room's furniture are in World::frames[frame]
  std::vector<Rect> parts;             // wall centre lines; one rectangle or an L, U, T union (room_shape.h)
  std::vector<BoundaryEdge> boundary;  // of the parts' union, in boundaryEdges() order
  std::vector<int> walls;              // gt plane ids of the faces looking into the room, one per boundary edge
  Rect bounds() const { return sim::bounds(parts); }
};

struct Door {
  int floor = 0;
  int room_a = 0, room_b = 0;
  int frame = 0;                     // center and wall_along_x are in World::frames[frame]
  Vector2 center = Vector2::Zero();  // on the wall centre line
  bool wall_along_x = true;          // the wall runs along x (the door is crossed along y)
  double width = 0.9;
  bool lintel = true;  // false: open to the ceiling (where a wing's passage runs into the building)
};

// A gap cut in a wall that is not a door of its own: where a wing's passage, a part of the wing's corridor, runs
// through the building's outer wall into the room its door opens onto.
struct WallOpening {
  int floor = 0;
  int frame = 0;
  Vector2 center = Vector2::Zero();
  bool wall_along_x = true;
  double width = 0;
};

// A ground-truth plane (infinite), in the building frame; world planes are T_wb applied to it.
struct PlaneInfo {
  int id = 0;
  int floor = 0;
  SurfaceKind kind = SurfaceKind::Wall;
  Plane3 plane{Vector3::UnitX(), 0};  // building frame; normal points into the free space it bounds
  std::vector<int> rooms;             // rooms whose boundary it is
  int frame = 0;                      // the frame its normal is axis-aligned in
};

struct Object {
  int id = 0;
  int label = 0;  // class index
  int room = 0;
  int floor = 0;
  int frame = 0;   // its room's
  Box box;         // in World::frames[frame]
  double yaw = 0;  // in that frame, multiple of pi/2 (objects stand parallel to walls)
};

// A person on one floor (building frame). A walker goes back and forth along `path` at constant speed; the others
// follow `legs`, back to back from t = 0 (before the first leg at its start, after the last at its end).
struct Person {
  int id = 0;
  int floor = 0;
  PersonKind kind = PersonKind::Walker;
  std::vector<Vector2> path;
  double speed = 1.0;
  double phase = 0;  // [m] along the ping-pong path at t = 0
  std::vector<PersonLeg> legs;
  Vector3 size{0.5, 0.5, 1.75};  // a sitter's is a seated person's, 1.3 m tall
  Vector2 positionAt(double t) const;
  bool movingAt(double t) const;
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
  std::vector<Frame> frames{Frame{}};  // [0]: the building's
  std::vector<Door> doors;
  std::vector<WallOpening> openings;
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
