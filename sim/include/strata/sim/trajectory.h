// The robot's route through the building and the keyframes sampled along it.
//
// Route (documented in docs/sim.md): starting in the ground floor's corridor, a depth-first tour of the rooms
// through their doors (each room entered, crossed to its centre and circled), returning through the same doors
// (so corridors are driven several times); then `revisits` rooms chosen at random are visited again along
// shortest door paths (loops of different lengths); then the stairs to the next floor, where the same repeats.
// The robot drives straight between waypoints and turns on the spot, keyframes every keyframe_distance metres
// and every keyframe_angle degrees.
#pragma once

#include <vector>

#include "strata/sim/world.h"

namespace strata::sim {

struct Waypoint {
  Vector3 position = Vector3::Zero();  // building frame, at sensor height
  int floor = 0;
};

struct Keyframe {
  double time = 0;
  SE3 pose;  // T_building_body: x forward, y left, z up, level
  int floor = 0;
  int room = -1;  // room containing the keyframe (the lower floor's stairwell on the stairs)
};

std::vector<Waypoint> planRoute(const World& world, const TrajectorySpec& spec, Rng& rng);
std::vector<Keyframe> sampleKeyframes(const World& world, const std::vector<Waypoint>& route,
                                      const TrajectorySpec& spec);

// Room containing a building-frame point on a floor, -1 if none.
int roomAt(const World& world, int floor, const Vector2& p);

// Objects of typical classes in every room, clear of the route and the doors.
void placeObjects(World& world, const std::vector<Waypoint>& route, const ObjectSpec& spec, Rng& rng);
// People (PeopleSpec): walkers and stop-and-go walkers along corridors, groups in the largest rooms, sitters in
// rooms; schedules reach `horizon` seconds (the trajectory's length), where everyone stays.
void placePeople(World& world, const PeopleSpec& spec, double horizon, Rng& rng);

}  // namespace strata::sim
