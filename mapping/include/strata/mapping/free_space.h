// Rooms from free space (after the occupancy-grid room segmentations compared by Bormann et al., ICRA 2016): the
// floor area each keyframe's scan swept, rasterized at the keyframes' current poses, with the map's walls drawn
// across it (so that a wall's plane closes the doors in it); the free space falls apart into regions, one per room,
// and a region that is still joined to another through a passage narrower than a door is cut there. Each region's
// outline is any simple polygon.
#pragma once

#include <vector>

#include "strata/core/se3.h"
#include "strata/core/types.h"

namespace strata {

struct FreeSpaceOptions {
  int azimuth_bins = 180;           // of a scan's summary (2 degrees each)
  double band_low = 0.3;            // [m] above the floor: scan points between band_low and band_high are obstacles
  double band_high = 1.95;          // [m] (below door height, so that lintels do not close the doors)
  double drop_depth = 0.3;          // [m] below the floor: a point this low lies past the edge of a drop (a
                                    // stairwell's opening, a hole in the slab), where the floor ends
  double max_range = 15;            // [m] free space is not trusted farther (sparse rays)
  double cell = 0.1;                // [m] grid resolution
  double wall_half_width = 0;       // [m] a wall segment is drawn this thick on either side of its line (0: one cell)
  double door_width = 1.0;          // [m] passages narrower than this between two large regions are cut
  double max_door_width = 1.5;      // [m] a wall is not drawn where the scans saw through it for longer (no door)
  double min_area = 1.5;            // [m^2] smaller regions are no rooms (corners behind furniture, scan noise)
  double max_clutter_area = 10;     // [m^2] furniture (and the floor it hides) up to this size joins the room around it
  double outline_tolerance = 0.12;  // [m] of the polygon simplification (Douglas-Peucker)
  int min_free_hits = 1;            // rays through a cell before it counts as free
};

// One keyframe's scan, summarized: per azimuth bin (around the lidar, in the body frame's x-y plane), how far the
// floor was seen free, and whether that range ended at an obstacle in the band.
struct FreeSpaceScan {
  Vector2 origin = Vector2::Zero();  // the lidar in the body frame (x-y)
  std::vector<float> range;          // [m] per bin, 0 when nothing was seen
};

// `scan` in the lidar frame; `floor_below` the floor's height below the lidar [m] (the band is measured from it);
// 0 or less: estimated from the scan (the depth below the lidar of its lowest 2% of points, the floor's).
FreeSpaceScan summarizeScan(const std::vector<Eigen::Vector3f>& scan, const SE3& T_body_lidar, double floor_below,
                            const FreeSpaceOptions& options = {});

// A wall of the map as a segment in world x-y.
struct WallSegment {
  Vector2 a = Vector2::Zero(), b = Vector2::Zero();
};

struct FreeSpaceRegion {
  std::vector<Vector2> outline;      // counter-clockwise, world x-y, of the free cells' boundary
  double area = 0;                   // [m^2] of its free cells
  Vector2 inside = Vector2::Zero();  // the free cell farthest from the region's edge
  double clearance = 0;              // [m] its distance from the edge (half the widest inscribed circle)
};

// The regions of one floor, largest first. `poses` are T_world_body of the keyframes whose `scans` these are.
// `flights` are the robot's paths (world x-y, one point per keyframe) on the stairs that climb to or from this floor:
// a region that one passes over and that no keyframe stands in (the stairwell's opening, cut off by its edge) is one
// with the region next to it along the flight.
std::vector<FreeSpaceRegion> segmentFreeSpace(const std::vector<SE3>& poses, const std::vector<FreeSpaceScan>& scans,
                                              const std::vector<WallSegment>& walls,
                                              const FreeSpaceOptions& options = {},
                                              const std::vector<std::vector<Vector2>>& flights = {});

}  // namespace strata
