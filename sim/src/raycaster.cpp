#include "raycaster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::sim::detail {

bool intersect(const Box& b, const Vector3& o, const Vector3& inv, double max_distance, double min_distance,
               double* t_hit, int* axis, int* sign) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  int enter_axis = 0, enter_sign = 1;
  for (int a = 0; a < 3; ++a) {
    double lo = (b.min[a] - o[a]) * inv[a], hi = (b.max[a] - o[a]) * inv[a];
    int s = -1;  // entering through the min face: its outward normal is -e_a
    if (std::isnan(lo) || std::isnan(hi)) {
      // Ray parallel to the slab and on its boundary: treat as inside the slab.
      lo = -std::numeric_limits<double>::infinity();
      hi = std::numeric_limits<double>::infinity();
    }
    if (lo > hi) {
      std::swap(lo, hi);
      s = 1;
    }
    if (lo > t0) {
      t0 = lo;
      enter_axis = a;
      enter_sign = s;
    }
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  if (t0 <= min_distance || t0 > max_distance) return false;  // origin inside, or too far
  *t_hit = t0;
  *axis = enter_axis;
  *sign = enter_sign;
  return true;
}

Raycaster::Raycaster(std::vector<Box> boxes) : Raycaster(std::move(boxes), {}, {}) {}

Raycaster::Raycaster(std::vector<Box> boxes, const std::vector<int>& box_frames, std::vector<Frame> frames)
    : boxes_(std::move(boxes)), frame_of_(box_frames), frames_(std::move(frames)) {
  frame_of_.resize(boxes_.size(), -1);
  for (const Frame& f : frames_) {
    const double c = std::cos(f.yaw), s = std::sin(f.yaw);
    Eigen::Matrix2d r;
    r << c, s, -s, c;
    to_frame_.push_back(r);
  }
  bounds_ = boxes_;
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if (frame_of_[i] < 0) continue;
    const Frame& f = frames_.at(static_cast<std::size_t>(frame_of_[i]));
    if (f.yaw == 0 && f.origin.isZero()) {
      frame_of_[i] = -1;  // the building's own frame: tested as it is
      continue;
    }
    Box& b = bounds_[i];
    b.min.head<2>() = Vector2::Constant(std::numeric_limits<double>::infinity());
    b.max.head<2>() = -b.min.head<2>();
    for (int corner = 0; corner < 4; ++corner) {
      const Vector2 p(corner & 1 ? boxes_[i].max.x() : boxes_[i].min.x(),
                      corner & 2 ? boxes_[i].max.y() : boxes_[i].min.y());
      const Vector2 q = f.toBuilding(p);
      b.min.head<2>() = b.min.head<2>().cwiseMin(q);
      b.max.head<2>() = b.max.head<2>().cwiseMax(q);
    }
  }
  order_.resize(boxes_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  if (!boxes_.empty()) build(0, static_cast<int>(boxes_.size()));
}

int Raycaster::build(int begin, int end) {
  Node node;
  node.bounds.min = Vector3::Constant(std::numeric_limits<double>::infinity());
  node.bounds.max = -node.bounds.min;
  for (int i = begin; i < end; ++i) {
    node.bounds.min = node.bounds.min.cwiseMin(bounds_[order_[i]].min);
    node.bounds.max = node.bounds.max.cwiseMax(bounds_[order_[i]].max);
  }
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  if (end - begin <= 4) {
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    return id;
  }
  // Split at the median of the box centres along the longest axis.
  Eigen::Index axis;
  (node.bounds.max - node.bounds.min).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return bounds_[a].center()[axis] < bounds_[b].center()[axis]; });
  const int left = build(begin, mid);
  const int right = build(mid, end);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

bool Raycaster::hits(int box, const Vector3& origin, const Vector3& direction, const Vector3& inv_direction,
                     double best, double min_distance, double* t, int* axis, int* sign) const {
  const int frame = frame_of_[static_cast<std::size_t>(box)];
  if (frame < 0) return intersect(boxes_[box], origin, inv_direction, best, min_distance, t, axis, sign);
  // In the box's frame: the ray's origin and direction turned back (distances along it are the same).
  const Eigen::Matrix2d& r = to_frame_[static_cast<std::size_t>(frame)];
  const Vector2 o = r * (origin.head<2>() - frames_[static_cast<std::size_t>(frame)].origin);
  const Vector2 d = r * direction.head<2>();
  const Vector3 local_origin(o.x(), o.y(), origin.z()), local(d.x(), d.y(), direction.z());
  return intersect(boxes_[box], local_origin, local.cwiseInverse(), best, min_distance, t, axis, sign);
}

bool Raycaster::cast(const Vector3& origin, const Vector3& direction, double max_distance, Hit* hit,
                     const std::vector<Box>& extra, double min_distance) const {
  const Vector3 inv = direction.cwiseInverse();
  double best = max_distance;
  bool found = false;
  double t;
  int axis, sign;
  if (!nodes_.empty()) {
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      // Skip nodes the ray cannot reach before the best hit (or that contain the origin: test them anyway).
      if (!n.bounds.contains(origin) && !intersect(n.bounds, origin, inv, best, -1.0, &t, &axis, &sign)) continue;
      if (n.left < 0) {
        for (int i = n.begin; i < n.end; ++i) {
          if (hits(order_[i], origin, direction, inv, best, min_distance, &t, &axis, &sign)) {
            best = t;
            *hit = {t, order_[i], axis, sign};
            found = true;
          }
        }
      } else {
        stack[top++] = n.left;
        stack[top++] = n.right;
      }
    }
  }
  for (std::size_t i = 0; i < extra.size(); ++i) {
    if (intersect(extra[i], origin, inv, best, min_distance, &t, &axis, &sign)) {
      best = t;
      *hit = {t, -1 - static_cast<int>(i), axis, sign};
      found = true;
    }
  }
  return found;
}

}  // namespace strata::sim::detail
