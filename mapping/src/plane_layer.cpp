#include "plane_layer.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "extent.h"
#include "strata/core/angles.h"
#include "strata/graph/coplanar_factor.h"

namespace strata {
namespace {

// The bounding box, in frame w, of points given in frame s.
void boundingBox(const SE3& T_ws, const std::vector<Vector3>& points, Vector3* lo, Vector3* hi) {
  *lo = Vector3::Constant(1e300);
  *hi = -*lo;
  for (const Vector3& p : points) {
    const Vector3 q = T_ws * p;
    *lo = lo->cwiseMin(q);
    *hi = hi->cwiseMax(q);
  }
}

// The points of the longest run along horizontal direction u with no gap wider than max_gap (by point count).
std::vector<Vector3> largestRunAlong(std::vector<Vector3> points, const Vector2& u, double max_gap) {
  std::sort(points.begin(), points.end(),
            [&](const Vector3& a, const Vector3& b) { return u.dot(a.head<2>()) < u.dot(b.head<2>()); });
  std::size_t best_begin = 0, best_end = 0, begin = 0;
  for (std::size_t i = 1; i <= points.size(); ++i) {
    if (i < points.size() && u.dot(points[i].head<2>()) - u.dot(points[i - 1].head<2>()) <= max_gap) continue;
    if (i - begin > best_end - best_begin) {
      best_begin = begin;
      best_end = i;
    }
    begin = i;
  }
  return {points.begin() + static_cast<std::ptrdiff_t>(best_begin),
          points.begin() + static_cast<std::ptrdiff_t>(best_end)};
}

// The interval a vertical plane's patch covers along a horizontal direction u (from its extent box).
std::pair<double, double> span(const MapPlane& p, const Vector2& u) {
  return detail::spanAlong(p.extent_min, p.extent_max, u);
}

// The horizontal direction along a vertical plane of normal n.
Vector2 alongNormal(const Vector3& n) { return Vector2(-n.y(), n.x()).normalized(); }

Vector2 alongWall(const MapPlane& p) { return alongNormal(p.plane.normal()); }

// Width of a vertical plane's patch along the wall (an overestimate for patches slanted to the world axes).
double horizontalWidth(const MapPlane& p) {
  const auto [lo, hi] = span(p, alongWall(p));
  return hi - lo;
}

// Wall, Horizontal or Other by the plane's own shape (PlaneLayerOptions), before the furniture check.
PlaneKind kindByShape(const MapPlane& p, const PlaneLayerOptions& o) {
  const double tolerance = deg2rad(o.level_tolerance_deg);
  const Vector3 size = p.extent_max - p.extent_min;
  if (std::abs(p.plane.normal().z()) < std::sin(tolerance) && p.observations >= o.min_wall_observations &&
      horizontalWidth(p) >= o.wall_min_width && p.extent_min.z() < p.sensor_height &&
      p.extent_max.z() >= p.sensor_height + o.wall_min_top) {
    return PlaneKind::Wall;
  }
  if (std::abs(p.plane.normal().z()) > std::cos(tolerance) && std::min(size.x(), size.y()) >= o.horizontal_min_size) {
    return PlaneKind::Horizontal;
  }
  return PlaneKind::Other;
}

// Furniture against a wall: a parallel, same-facing plane in front of a wider wall (d smaller by up to the depth).
bool standsBefore(const MapPlane& p, const MapPlane& wall, const PlaneLayerOptions& o) {
  const double offset = wall.plane.distance() - p.plane.distance();
  const auto [p_lo, p_hi] = span(p, alongWall(p));
  const auto [q_lo, q_hi] = span(wall, alongWall(p));
  const bool side_by_side = std::min(p_hi, q_hi) - std::max(p_lo, q_lo) > o.furniture_min_overlap * (p_hi - p_lo);
  return wall.plane.normal().dot(p.plane.normal()) > std::cos(deg2rad(o.furniture_parallel_deg)) &&
         offset > o.furniture_min_offset && offset < o.furniture_depth && side_by_side &&
         horizontalWidth(wall) > horizontalWidth(p) && wall.extent_max.z() > p.extent_max.z();
}

}  // namespace

PlaneLayer::PlaneLayer(const PlaneLayerOptions& options, bool enabled, SceneGraph& scene, const FloorLayer& floors)
    : options_(options), enabled_(enabled), scene_(scene), graph_(scene.graph()), floors_(floors) {}

void PlaneLayer::addKeyframe(std::size_t k, const SE3& T_body_lidar, const std::vector<PlaneObservation>& observed,
                             KeyframeReport* report) {
  seen_.emplace_back();
  if (!enabled_) return;
  const SE3 T_wl = graph_.pose3(X(k)) * T_body_lidar;
  const SE3 T_lw = T_wl.inverse();
  // On the stairs the keyframe belongs to no floor: it keeps observing the walls of the floor it left (a
  // stairwell's walls run on), and adds no new planes until it arrives.
  const bool on_stairs = floors_.onStairs(k);
  const int floor = floors_.lastFloor(k);
  const Vector3 up = T_lw.rotation() * Vector3::UnitZ();  // the world's up in the sensor frame
  std::set<int> used;
  for (const PlaneObservation& obs : observed) {
    if (on_stairs && std::abs(obs.plane.normal().dot(up)) > options_.wall_max_up_component) continue;  // walls only
    ++report->planes_observed;
    Vector3 lo, hi;
    worldExtent(obs, T_wl, up, &lo, &hi);
    int best = associate(obs, T_lw, floor, lo, hi);
    if (best < 0 && on_stairs) continue;
    if (best < 0) {
      best = addPlane(obs, T_wl, lo, hi, floor);
      ++report->planes_new;
    } else {
      if (!on_stairs) {  // from the stairs the patch may reach into the next floor: it does not grow the extent
        MapPlane& p = planes_[static_cast<std::size_t>(best)];
        p.extent_min = p.extent_min.cwiseMin(lo);
        p.extent_max = p.extent_max.cwiseMax(hi);
        setNodeExtent(p);
      }
      ++report->planes_associated;
    }
    // RANSAC may return one wall as several patches (split by a door): one factor per plane and keyframe.
    if (!used.insert(best).second) continue;
    ++planes_[static_cast<std::size_t>(best)].observations;
    // The measurement in the body frame (the factor's pose is the body's).
    observe(k, best, obs.plane.transformedBy(T_body_lidar), obs.information);
  }
}

PlaneLayer::WallFit PlaneLayer::wallFit(std::size_t last, const SE3& T_world_body, const SE3& T_body_lidar,
                                        const std::vector<PlaneObservation>& observed) const {
  WallFit fit;
  if (!enabled_ || floors_.onStairs(last)) return fit;
  const SE3 T_wl = T_world_body * T_body_lidar;
  const SE3 T_lw = T_wl.inverse();
  const Vector3 up = T_lw.rotation() * Vector3::UnitZ();
  for (const PlaneObservation& obs : observed) {
    if (!(std::abs(obs.plane.normal().dot(up)) < options_.wall_max_up_component)) continue;
    ++fit.walls;
    Vector3 lo, hi;
    worldExtent(obs, T_wl, up, &lo, &hi);
    fit.associated += associate(obs, T_lw, floors_.lastFloor(last), lo, hi) >= 0;
  }
  return fit;
}

std::optional<PlaneLayer::WallRegistration> PlaneLayer::registerWalls(
    std::size_t last, const SE3& guess, const SE3& near, double radius, double max_distance, double max_turn,
    const SE3& T_body_lidar, const std::vector<PlaneObservation>& observed) const {
  constexpr std::size_t kObservedPairs = 3;       // the pairs of the largest walls tried
  const double min_sine = std::sin(deg2rad(30));  // walls meeting at less say little about the position
  const double gate = deg2rad(options_.angle_gate_deg);
  if (!enabled_ || floors_.onStairs(last)) return std::nullopt;
  const int floor = floors_.lastFloor(last);
  // The observed walls in the body frame, largest first.
  std::vector<Plane3> seen;
  {
    std::vector<std::pair<int, Plane3>> walls;
    const Vector3 up = (guess * T_body_lidar).inverse().rotation() * Vector3::UnitZ();
    for (const PlaneObservation& obs : observed) {
      if (std::abs(obs.plane.normal().dot(up)) < options_.wall_max_up_component) {
        walls.emplace_back(obs.inliers, obs.plane.transformedBy(T_body_lidar));
      }
    }
    std::stable_sort(walls.begin(), walls.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& w : walls) seen.push_back(w.second);
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < seen.size() && pairs.size() < kObservedPairs; ++a) {
    for (std::size_t b = a + 1; b < seen.size() && pairs.size() < kObservedPairs; ++b) {
      if (seen[a].normal().cross(seen[b].normal()).norm() > min_sine) pairs.emplace_back(a, b);
    }
  }
  if (pairs.empty()) return std::nullopt;
  // The map's walls of the floor near the last pose (world frame).
  std::vector<Plane3> walls;
  const Vector2 at = near.translation().head<2>();
  for (std::size_t m = 0; m < planes_.size(); ++m) {
    const MapPlane& p = planes_[m];
    if (merged_[m] || p.floor != floor) continue;
    const Plane3 plane = graph_.plane3(p.key);
    if (std::abs(plane.normal().z()) >= options_.wall_max_up_component) continue;
    const Vector2 lo = p.extent_min.head<2>(), hi = p.extent_max.head<2>();
    if ((at.cwiseMax(lo).cwiseMin(hi) - at).norm() <= radius) walls.push_back(plane);
  }
  auto yawOf = [](const Vector3& v) { return std::atan2(v.y(), v.x()); };
  std::optional<WallRegistration> best;
  double best_distance = 0;
  for (const auto& [a, b] : pairs) {
    const Vector3 na = guess.rotation() * seen[a].normal(), nb = guess.rotation() * seen[b].normal();
    for (const Plane3& ma : walls) {
      const double yaw = yawOf(ma.normal()) - yawOf(na);
      const SO3 turn = SO3::exp(Vector3(0, 0, yaw));
      for (const Plane3& mb : walls) {
        if ((turn * nb).dot(mb.normal()) < std::cos(gate)) continue;  // the pair does not meet at this angle
        const SO3 R = turn * guess.rotation();
        // Each wall's distance fixes the position along its normal: m . t = d_body - d_map (height kept).
        Eigen::Matrix2d A;
        A << ma.normal().x(), ma.normal().y(), mb.normal().x(), mb.normal().y();
        const double z = guess.translation().z();
        const Eigen::Vector2d rhs(seen[a].distance() - ma.distance() - ma.normal().z() * z,
                                  seen[b].distance() - mb.distance() - mb.normal().z() * z);
        const Eigen::Vector2d xy = A.partialPivLu().solve(rhs);
        const SE3 pose(R, Vector3(xy.x(), xy.y(), z));
        const double distance = (pose.translation() - near.translation()).norm();
        if (distance > max_distance || near.rotation().between(pose.rotation()).log().norm() > max_turn) continue;
        const WallFit fit = wallFit(last, pose, T_body_lidar, observed);
        if (!best || fit.associated > best->fit.associated ||
            (fit.associated == best->fit.associated && distance < best_distance)) {
          best = WallRegistration{pose, fit};
          best_distance = distance;
        }
      }
    }
  }
  return best;
}

void PlaneLayer::worldExtent(const PlaneObservation& obs, const SE3& T_wl, const Vector3& up, Vector3* lo,
                             Vector3* hi) const {
  boundingBox(T_wl, obs.sample, lo, hi);
  if (!(std::abs(obs.plane.normal().dot(up)) < options_.wall_max_up_component)) return;
  // A wall's patch can run on along the floor (its lidar rings inside the band, joined at the wall's foot): its
  // horizontal extent is taken at the sensor's height, where the wall is. The floor strip can also join the wall
  // to a coplanar piece of another wall across the room (a door jamb in line with it): at sensor height the two
  // are apart, and only the larger run along the wall is kept.
  std::vector<Vector3> middle;
  for (const Vector3& q : obs.sample) {
    if (std::abs(q.dot(up)) < options_.wall_band_height) middle.push_back(T_wl * q);
  }
  if (middle.empty()) return;
  const Vector3 n = T_wl.rotation() * obs.plane.normal();
  middle = largestRunAlong(middle, Vector2(-n.y(), n.x()).normalized(),
                           options_.extraction.cluster_tolerance + options_.wall_run_gap_margin);
  Vector3 mid_lo, mid_hi;
  boundingBox(SE3(), middle, &mid_lo, &mid_hi);
  lo->head<2>() = mid_lo.head<2>();
  hi->head<2>() = mid_hi.head<2>();
}

int PlaneLayer::addPlane(const PlaneObservation& obs, const SE3& T_wl, const Vector3& lo, const Vector3& hi,
                         int floor) {
  MapPlane p;
  p.key = P(planes_.size());
  graph_.addPlane3(p.key, obs.plane.transformedBy(T_wl));
  p.extent_min = lo;
  p.extent_max = hi;
  p.floor = floor;
  p.sensor_height = T_wl.translation().z();
  planes_.push_back(p);
  merged_.push_back(false);
  tied_.push_back(false);
  scene_.addNode(p.key, PlaneNode{PlaneKind::Other, AlignedBox3(lo, hi)}, floors_.home(floor));
  return static_cast<int>(planes_.size()) - 1;
}

void PlaneLayer::observe(std::size_t k, int plane, const Plane3& measured, const Matrix3& information) {
  auto factor =
      std::make_shared<PosePlaneFactor>(X(k), planes_[static_cast<std::size_t>(plane)].key, measured, information);
  // A wrong association must not drag the trajectory: beyond loss_scale sigmas the factor counts linearly.
  if (options_.loss_scale > 0) factor->setLoss(RobustLoss::huber(options_.loss_scale));
  observations_[graph_.add(factor)] = factor;
  seen_[k].push_back(plane);
}

void PlaneLayer::setNodeExtent(const MapPlane& p) {
  scene_.setAttributes(p.key, PlaneNode{scene_.get<PlaneNode>(p.key).kind, AlignedBox3(p.extent_min, p.extent_max)});
}

int PlaneLayer::associate(const PlaneObservation& obs, const SE3& T_lw, int floor, const Vector3& lo,
                          const Vector3& hi) const {
  const double cos_gate = std::cos(deg2rad(options_.angle_gate_deg));
  // Innovation covariance: the measurement's, plus what the prediction may be off by (the pose since the plane was
  // last seen, the plane's own estimate), in the residual's coordinates [tilt (2), offset].
  const double sa = deg2rad(options_.association_angle_sigma_deg), sd = options_.association_distance_sigma;
  const Matrix3 S = obs.information.inverse() + Vector3(sa * sa, sa * sa, sd * sd).asDiagonal().toDenseMatrix();
  const Matrix3 S_inverse = S.inverse();
  const Eigen::Matrix<double, 3, 2> B = obs.plane.tangentBasis();
  int best = -1;
  double best_cost = options_.association_chi2;
  for (std::size_t m = 0; m < planes_.size(); ++m) {
    if (merged_[m] || planes_[m].floor != floor) continue;  // each floor has its own walls, even where they line up
    const Plane3 predicted = graph_.plane3(planes_[m].key).transformedBy(T_lw);
    if (predicted.normal().dot(obs.plane.normal()) < cos_gate) continue;  // same side only: the face seen
    // Coplanar faces of one floor are one plane (as in the ground truth); other floors are told apart by height.
    const double margin = options_.extent_margin;
    if (lo.z() > planes_[m].extent_max.z() + margin || hi.z() < planes_[m].extent_min.z() - margin) continue;
    Vector3 r;
    r.head<2>() = B.transpose() * predicted.normal();
    r.z() = predicted.distance() - obs.plane.distance();
    const double mahalanobis2 = r.dot(S_inverse * r);  // PosePlaneFactor's residual before whitening
    // Past a stretch of the plane's line the robot walked through, the patch is another wall (across a corridor),
    // however near its offset: walls on either side of a corridor may be in line to a few centimetres.
    if (mahalanobis2 < best_cost && !walkedBetween(m, lo, hi)) {
      best_cost = mahalanobis2;
      best = static_cast<int>(m);
    }
  }
  return best;
}

bool PlaneLayer::walkedBetween(std::size_t m, const Vector3& lo, const Vector3& hi) const {
  const Plane3 plane = graph_.plane3(planes_[m].key);
  const Vector3& n = plane.normal();
  if (std::abs(n.z()) > options_.wall_max_up_component) return false;  // floors and ceilings: the offset alone
  const Vector2 u = alongNormal(n);  // of the graph's estimate (planes_[m].plane is not kept)
  const auto [a_lo, a_hi] = span(planes_[m], u);
  const auto [b_lo, b_hi] = detail::spanAlong(lo, hi, u);
  const double gap_lo = std::min(a_hi, b_hi), gap_hi = std::max(a_lo, b_lo);
  if (gap_hi - gap_lo <= options_.association_gap || seen_.empty()) return false;
  // Where the path between two keyframes crosses the plane's line, inside the gap and within the plane's heights.
  Vector3 previous = graph_.pose3(X(0)).translation();
  for (std::size_t k = 1; k < seen_.size(); ++k) {
    const Vector3 current = graph_.pose3(X(k)).translation();
    const double s0 = plane.signedDistance(previous), s1 = plane.signedDistance(current);
    if ((s0 <= 0) != (s1 <= 0)) {
      const Vector3 crossing = previous + (current - previous) * (s0 / (s0 - s1));
      const double along = u.dot(crossing.head<2>());
      if (along > gap_lo && along < gap_hi && crossing.z() > planes_[m].extent_min.z() &&
          crossing.z() < planes_[m].extent_max.z()) {
        return true;
      }
    }
    previous = current;
  }
  return false;
}

void PlaneLayer::setActive(std::size_t first, std::size_t last) {
  std::set<int> active;
  for (std::size_t i = first; i <= last; ++i) active.insert(seen_[i].begin(), seen_[i].end());
  for (std::size_t m = 0; m < planes_.size(); ++m) {
    if (!merged_[m]) graph_.setConstant(planes_[m].key, !active.count(static_cast<int>(m)));
  }
}

void PlaneLayer::releaseAll() {
  for (std::size_t m = 0; m < planes_.size(); ++m) {
    if (!merged_[m]) graph_.setConstant(planes_[m].key, false);
  }
}

std::vector<MapPlane> PlaneLayer::planes() const {
  std::vector<MapPlane> out;
  for (std::size_t m = 0; m < planes_.size(); ++m) {
    if (merged_[m]) continue;
    out.push_back(planes_[m]);
    out.back().plane = graph_.plane3(planes_[m].key);
  }
  return out;
}

std::vector<MapPlane> PlaneLayer::classify() {
  std::vector<MapPlane> out = planes();
  for (MapPlane& p : out) p.kind = kindByShape(p, options_);
  for (MapPlane& p : out) {
    if (p.kind != PlaneKind::Wall) continue;
    const bool furniture = std::any_of(out.begin(), out.end(), [&](const MapPlane& q) {
      return &q != &p && q.kind == PlaneKind::Wall && q.floor == p.floor && standsBefore(p, q, options_);
    });
    if (furniture) p.kind = PlaneKind::Other;
  }
  for (const MapPlane& p : out) {
    planes_[p.key.index()].kind = p.kind;
    scene_.setAttributes(p.key, PlaneNode{p.kind, scene_.get<PlaneNode>(p.key).extent});
  }
  return out;
}

// Association compares an observation with the map as it is; while the map is off (before a room or a tie pulls
// it in), one wall can start a second plane. Once optimization brings the two onto one surface, the younger is
// folded into the older: its observations move over, and whatever was built on it (rooms, ties across floors)
// goes, to be found again on the plane that remains.
void PlaneLayer::mergeDuplicates(const std::function<void(Key gone)>& before_merge) {
  const double cos_gate = std::cos(deg2rad(options_.merge_angle_deg));
  for (std::size_t a = 0; a < planes_.size(); ++a) {
    if (merged_[a]) continue;
    const Plane3 pa = graph_.plane3(planes_[a].key);
    for (std::size_t b = a + 1; b < planes_.size(); ++b) {
      if (merged_[b] || planes_[b].floor != planes_[a].floor) continue;
      const Plane3 pb = graph_.plane3(planes_[b].key);
      if (pa.normal().dot(pb.normal()) < cos_gate ||
          std::abs(pa.distance() - pb.distance()) > options_.merge_distance) {
        continue;
      }
      const double margin = options_.extent_margin;
      if (planes_[b].extent_min.z() > planes_[a].extent_max.z() + margin ||
          planes_[b].extent_max.z() < planes_[a].extent_min.z() - margin) {
        continue;
      }
      // Two walls in line across a walked gap (a corridor's two sides) are two, as association keeps them.
      if (walkedBetween(a, planes_[b].extent_min, planes_[b].extent_max)) continue;
      before_merge(planes_[b].key);
      merge(static_cast<int>(b), static_cast<int>(a));
    }
  }
}

void PlaneLayer::merge(int from, int into) {
  MapPlane &gone = planes_[static_cast<std::size_t>(from)], &kept = planes_[static_cast<std::size_t>(into)];
  for (FactorId id : std::vector<FactorId>(graph_.factorsOf(gone.key))) {
    graph_.remove(id);
    if (const auto tie = ties_.find(id); tie != ties_.end()) {
      // A tie across floors (lower plane first): the upper plane, if it stays, may be tied anew.
      if (tie->second != gone.key) tied_[tie->second.index()] = false;
      ties_.erase(tie);
      continue;
    }
    const auto observation = observations_.find(id);
    if (observation == observations_.end()) continue;
    const std::shared_ptr<const PosePlaneFactor> f = observation->second;
    observations_.erase(observation);
    const Key pose = f->keys()[0];
    const std::vector<int>& seen = seen_[pose.index()];
    if (std::find(seen.begin(), seen.end(), into) != seen.end()) continue;  // that keyframe saw both: one factor
    auto moved = std::make_shared<PosePlaneFactor>(pose, kept.key, f->measured(), f->information());
    moved->setLoss(f->loss());
    observations_[graph_.add(moved)] = moved;
    seen_[pose.index()].push_back(into);
  }
  for (auto& seen : seen_) seen.erase(std::remove(seen.begin(), seen.end(), from), seen.end());
  for (Key child : scene_.children(gone.key)) scene_.setParent(child, scene_.parent(kept.key));
  scene_.removeNode(gone.key);
  graph_.removeVariable(gone.key);
  kept.extent_min = kept.extent_min.cwiseMin(gone.extent_min);
  kept.extent_max = kept.extent_max.cwiseMax(gone.extent_max);
  kept.observations += gone.observations;
  setNodeExtent(kept);
  merged_[static_cast<std::size_t>(from)] = true;
}

void PlaneLayer::tieAcrossFloors(const std::vector<MapPlane>& planes) {
  const double cos_gate = std::cos(deg2rad(options_.tie_angle_deg));
  for (const MapPlane& p : planes) {
    if (tied_[p.key.index()] || p.kind != PlaneKind::Wall || p.floor <= 0 ||
        p.observations < options_.tie_min_observations) {
      continue;
    }
    const Vector2 u = Vector2(-p.plane.normal().y(), p.plane.normal().x()).normalized();
    const auto [p0, p1] = detail::spanAlong(p.extent_min, p.extent_max, u);
    // The nearest floor below with a matching wall, the best-aligned one there.
    const MapPlane* best = nullptr;
    double best_offset = options_.tie_distance_gate;
    for (const MapPlane& q : planes) {
      if (q.kind != PlaneKind::Wall || q.floor >= p.floor || (best && q.floor < best->floor)) continue;
      if (q.plane.normal().dot(p.plane.normal()) < cos_gate) continue;
      const double offset = std::abs(q.plane.distance() - p.plane.distance());
      const auto [q0, q1] = detail::spanAlong(q.extent_min, q.extent_max, u);
      if (std::min(p1, q1) - std::max(p0, q0) < options_.tie_min_overlap) continue;
      if ((best && q.floor > best->floor) || offset < best_offset) {
        if (offset >= options_.tie_distance_gate) continue;
        best = &q;
        best_offset = offset;
      }
    }
    if (!best) continue;
    auto tie =
        std::make_shared<CoplanarFactor>(best->key, p.key, options_.tie_normal_sigma, options_.tie_distance_sigma);
    tie->setLoss(RobustLoss::huber(options_.tie_loss_scale));
    ties_.emplace(graph_.add(tie), p.key);
    tied_[p.key.index()] = true;
  }
}

}  // namespace strata
