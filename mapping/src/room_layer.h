// The mapper's room layer (Full layers): rooms and corridors from the room detector as Point3 centres tied to their
// walls and floor, kept while re-detected on the same walls and dropped when not; after a global optimization,
// stairwells, each keyframe in the room it is in, and the doors the robot walked through.
#pragma once

#include <map>
#include <optional>
#include <vector>

#include "floor_layer.h"
#include "strata/graph/scene_graph.h"
#include "strata/mapping/free_space.h"
#include "strata/mapping/map_types.h"
#include "strata/mapping/mapper_options.h"
#include "strata/mapping/room_detector.h"

namespace strata {

class RoomLayer {
 public:
  RoomLayer(const RoomLayerOptions& options, SceneGraph& scene, const FloorLayer& floors);

  // Keyframe k's scan, summarized for the free-space rooms (one record per keyframe).
  void addKeyframe(std::size_t k, const std::vector<Eigen::Vector3f>& scan, const SE3& T_body_lidar);

  // Rooms detected on the planes (as classified) along the robot's path over its first `keyframes` keyframes:
  // the same walls keep their room, new ones get one, rooms not found again (or whose walls cut out no polygon)
  // go.
  void detect(const std::vector<MapPlane>& planes, std::size_t keyframes);
  // The rooms built on a plane that is about to go.
  void dropRoomsOn(Key wall);
  // Each wall under the (first) room it bounds, the other planes under their floor.
  void adoptPlanes(const std::vector<MapPlane>& planes);

  // A room moves while one of its walls does.
  void setActive();
  void releaseAll();

  // After a global optimization: rooms whose walls no longer cut out a polygon go; stairwells are told from rooms;
  // keyframes go under the rooms that contain them; doors where the robot changed rooms.
  void placeKeyframes(std::size_t keyframes);
  // Once the objects are placed: each room's use from the objects under it (room_use.h).
  void inferUses();

 private:
  struct MapRoom {
    Key key = R(0);
    int floor = -1;
    std::vector<Key> walls;    // sorted, for matching re-detections
    FactorId planes_factor{};  // RoomPlanesFactor, or RoomWallsFactor for a room of any shape
    std::optional<FactorId> floor_factor;
    bool any_shape = false;  // found from free space: an outline, not wall pairs
    bool corridor = false;   // its kind when it is not found to be a stairwell
  };
  using Regions = std::map<int, std::vector<FreeSpaceRegion>>;  // by floor
  // One floor's free-space regions and what they were cut from: a floor the robot is not on keeps its keyframes,
  // their poses and its walls between global optimizations, and its regions are not cut again.
  struct FloorFreeSpace {
    std::vector<std::size_t> keyframes;
    std::vector<Matrix4> poses;
    std::vector<WallSegment> walls;
    std::vector<std::vector<Vector2>> flights;
    std::vector<FreeSpaceRegion> regions;
  };
  // Keyframes on the stairs this many apart or fewer are on one flight (one off a floor in between is noise).
  static constexpr std::size_t kStairGap = 2;

  std::vector<RobotPath> paths(std::size_t keyframes) const;
  void keepWallPairRoom(const DetectedRoom& d, const std::vector<MapPlane>& planes, std::vector<bool>* kept);
  // The free space of each floor, cut into regions.
  Regions freeSpaceRegions(const std::vector<MapPlane>& planes, std::size_t keyframes) const;
  std::vector<std::vector<Vector2>> flightsNear(int floor,
                                               const std::vector<std::pair<std::size_t, Vector3>>& on_stairs) const;
  // Wall-pair rooms that span two regions or more are no rooms.
  void dropContradicted(std::vector<DetectedRoom>* detected, const Regions& regions) const;
  void dropDuplicates(std::vector<DetectedRoom>* detected, const std::vector<MapPlane>& planes) const;
  // A region no wall-pair room matches becomes (or stays) a room of its shape.
  void keepRegionRoom(int floor, const FreeSpaceRegion& region, const std::vector<MapPlane>& planes,
                      std::vector<bool>* kept);
  std::vector<Key> boundingWalls(int floor, const FreeSpaceRegion& region, const std::vector<MapPlane>& planes) const;
  FactorId tieToWalls(Key room, const std::vector<Key>& walls);
  // A new room on its walls (a corridor's centre held at `along`, see RoomPlanesFactor).
  Key add(const std::vector<std::pair<Key, Key>>& pairs, int floor, bool corridor, double along, double height);
  void drop(std::size_t index);
  double storeyHeight(int floor) const;
  void classifyStairwells(const std::vector<Vector3>& positions);
  void placeInRooms(const std::vector<Vector3>& positions);

  RoomLayerOptions options_;
  SceneGraph& scene_;
  FactorGraph& graph_;
  const FloorLayer& floors_;
  std::vector<MapRoom> rooms_;
  std::size_t next_room_ = 0;
  std::vector<FreeSpaceScan> scans_;  // per keyframe
  mutable std::map<int, FloorFreeSpace> free_space_;  // by floor, as last cut
};

}  // namespace strata
