// The mapper's plane layer: the planes of each lidar scan associated to the map's planes (or new ones), a
// PosePlaneFactor per plane and keyframe; the planes' kinds (wall, horizontal, other); duplicated planes merged
// and walls tied to the walls they continue on the floor below.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "floor_layer.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/graph/scene_graph.h"
#include "strata/mapping/keyframe_input.h"
#include "strata/mapping/map_types.h"
#include "strata/mapping/mapper_options.h"

namespace strata {

class PlaneLayer {
 public:
  // Disabled (Odometry layers), it keeps an empty record per keyframe and no planes.
  PlaneLayer(const PlaneLayerOptions& options, bool enabled, SceneGraph& scene, const FloorLayer& floors);

  // Keyframe k's observed planes (lidar frame) into the map: each to the map plane it is (or a new one), one factor
  // per plane seen. On the stairs only walls, of the floor the robot left, and no new planes.
  void addKeyframe(std::size_t k, const SE3& T_body_lidar, const std::vector<PlaneObservation>& observed,
                   KeyframeReport* report);

  // Of the walls observed from the body pose T_world_body on the floor of keyframe `last` (the latest in the map):
  // how many there are, and how many would associate to the map's walls. An odometry step that lands where few
  // walls fit is suspect (Mapper's odometry check).
  struct WallFit {
    int walls = 0, associated = 0;
  };
  WallFit wallFit(std::size_t last, const SE3& T_world_body, const SE3& T_body_lidar,
                  const std::vector<PlaneObservation>& observed) const;
  // Where the body must be for the walls it sees to fit the map's walls near `near` (the last keyframe's pose):
  // for the best few pairs of non-parallel walls observed and every pair of map walls on that floor within
  // `radius` of it that meet at the same angle, the yaw (about the guess's, whose roll, pitch and height it keeps)
  // and position that put the observed pair on the map's. Of the poses within `max_distance` and `max_turn` [rad]
  // of `near` (a robot moves no farther in a step: a building's rooms repeat, and a pose a room away can fit as
  // well), the one where most observed walls associate, the nearest among equals. Nothing when fewer than two
  // non-parallel walls are seen or no pose is within reach.
  struct WallRegistration {
    SE3 T_world_body;
    WallFit fit;
  };
  std::optional<WallRegistration> registerWalls(std::size_t last, const SE3& guess, const SE3& near, double radius,
                                                double max_distance, double max_turn, const SE3& T_body_lidar,
                                                const std::vector<PlaneObservation>& observed) const;

  // The planes keyframes first .. last see move; every other is held.
  void setActive(std::size_t first, std::size_t last);
  void releaseAll();

  // Classifies every plane at the current estimate (PlaneLayerOptions), into the scene graph too; returns them.
  std::vector<MapPlane> classify();
  // The planes (merged ones gone) at the current estimate, with their kinds as last classified.
  std::vector<MapPlane> planes() const;

  // Folds planes of one floor that have become one surface into the older one. `before_merge` is told of each
  // plane that goes, before its factors move over (what others built on it must go first).
  void mergeDuplicates(const std::function<void(Key gone)>& before_merge);
  // Settled walls of upper floors are tied to the wall they continue below (planes as classify() gave them).
  void tieAcrossFloors(const std::vector<MapPlane>& planes);

 private:
  // The map plane of `floor` an observation (world extent lo..hi) belongs to, or -1.
  int associate(const PlaneObservation& obs, const SE3& T_lw, int floor, const Vector3& lo, const Vector3& hi) const;
  // Whether the patch lo..hi of a wall lies more than association_gap along it from map plane m's extent, with the
  // robot's path (the keyframes so far, at their estimates) crossing m's line in between: no wall runs on there.
  bool walkedBetween(std::size_t m, const Vector3& lo, const Vector3& hi) const;
  // The patch's extent in the world frame (a wall's along it at the sensor's height); up is the world's up in the
  // sensor frame.
  void worldExtent(const PlaneObservation& obs, const SE3& T_wl, const Vector3& up, Vector3* lo, Vector3* hi) const;
  int addPlane(const PlaneObservation& obs, const SE3& T_wl, const Vector3& lo, const Vector3& hi, int floor);
  void merge(int from, int into);
  void observe(std::size_t k, int plane, const Plane3& measured, const Matrix3& information);
  void setNodeExtent(const MapPlane& plane);

  PlaneLayerOptions options_;
  bool enabled_;
  SceneGraph& scene_;
  FactorGraph& graph_;
  const FloorLayer& floors_;
  std::vector<MapPlane> planes_;        // extents, counts and kinds; the planes' values live in the graph
  std::vector<bool> merged_;            // merged into another (its variable and node are gone)
  std::vector<bool> tied_;              // already tied to a wall of a lower floor
  std::vector<std::vector<int>> seen_;  // per keyframe, the map planes it observes
  std::unordered_map<FactorId, std::shared_ptr<const PosePlaneFactor>> observations_;
  std::unordered_map<FactorId, Key> ties_;  // CoplanarFactor -> its upper plane
};

}  // namespace strata
