// Internal: first hits of rays against boxes, each axis-aligned in its frame (a wing's are turned), through a
// bounding-volume hierarchy.
#pragma once

#include <vector>

#include "strata/sim/world.h"

namespace strata::sim::detail {

struct Hit {
  double distance = 0;
  int box = -1;  // index into the boxes given to the Raycaster (or -1 - i for the i-th extra box)
  int axis = 0;  // face hit: its normal is sign * e_axis, in the box's frame
  int sign = 1;
};

class Raycaster {
 public:
  explicit Raycaster(std::vector<Box> boxes);
  // Box i is axis-aligned in frames[box_frames[i]] (frames[0] need not be the identity).
  Raycaster(std::vector<Box> boxes, const std::vector<int>& box_frames, std::vector<Frame> frames);
  // First hit with distance in (min_distance, max_distance], over the static boxes and `extra` (moving ones).
  bool cast(const Vector3& origin, const Vector3& direction, double max_distance, Hit* hit,
            const std::vector<Box>& extra = {}, double min_distance = 1e-9) const;

 private:
  struct Node {
    Box bounds;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int begin = 0, end = 0;     // leaf: range in order_
  };
  int build(int begin, int end);
  bool hits(int box, const Vector3& origin, const Vector3& direction, const Vector3& inv_direction, double best,
            double min_distance, double* t, int* axis, int* sign) const;
  std::vector<Box> boxes_;   // in their frames
  std::vector<Box> bounds_;  // in the building frame
  std::vector<int> frame_of_;
  std::vector<Frame> frames_;
  std::vector<Eigen::Matrix2d> to_frame_;  // per frame: building directions into it (R^T)
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

// Slab test: entry distance of the ray into the box (and the face), or false.
bool intersect(const Box& b, const Vector3& origin, const Vector3& inv_direction, double max_distance,
               double min_distance, double* t_hit, int* axis, int* sign);

}  // namespace strata::sim::detail
