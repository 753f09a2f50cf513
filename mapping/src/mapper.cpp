#include "strata/mapping/mapper.h"

#include "extent.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/information.h"
#include "strata/graph/keyframe_floor_factor.h"
#include "strata/graph/pose_plane_factor.h"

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

// The two largest sides of a box: a patch smaller than the threshold in either is too small to be a wall.
double secondLargestSide(const Vector3& lo, const Vector3& hi) {
  Vector3 s = (hi - lo).cwiseAbs();
  std::sort(s.data(), s.data() + 3);
  return s[1];
}

// The points of the longest run along horizontal direction u with no gap wider than max_gap (by point count).
std::vector<Vector3> largestRunAlong(std::vector<Vector3> points, const Vector2& u, double max_gap) {
  std::sort(points.begin(), points.end(), [&](const Vector3& a, const Vector3& b) { return u.dot(a.head<2>()) < u.dot(b.head<2>()); });
  std::size_t best_begin = 0, best_end = 0, begin = 0;
  for (std::size_t i = 1; i <= points.size(); ++i) {
    if (i < points.size() && u.dot(points[i].head<2>()) - u.dot(points[i - 1].head<2>()) <= max_gap) continue;
    if (i - begin > best_end - best_begin) {
      best_begin = begin;
      best_end = i;
    }
    begin = i;
  }
  return {points.begin() + static_cast<std::ptrdiff_t>(best_begin), points.begin() + static_cast<std::ptrdiff_t>(best_end)};
}

}  // namespace

namespace {

bool isVertical(const MapPlane& p) { return std::abs(p.plane.normal().z()) < std::sin(10 * M_PI / 180); }

// The interval a vertical plane's patch covers along a horizontal direction u (from its extent box).
std::pair<double, double> span(const MapPlane& p, const Vector2& u) {
  return detail::spanAlong(p.extent_min, p.extent_max, u);
}

Vector2 alongWall(const MapPlane& p) { return Vector2(-p.plane.normal().y(), p.plane.normal().x()).normalized(); }

// Width of a vertical plane's patch along the wall (an overestimate for patches slanted to the world axes).
double horizontalWidth(const MapPlane& p) {
  const auto [lo, hi] = span(p, alongWall(p));
  return hi - lo;
}

}  // namespace

const char* toString(MapperLayers layers) {
  switch (layers) {
    case MapperLayers::Odometry: return "odometry";
    case MapperLayers::Planes: return "planes";
    case MapperLayers::Full: break;
  }
  return "full";
}

MapperLayers parseMapperLayers(const std::string& name) {
  if (name == "odometry") return MapperLayers::Odometry;
  if (name == "planes") return MapperLayers::Planes;
  if (name == "full") return MapperLayers::Full;
  throw InvalidArgument("unknown layers '" + name + "' (expected odometry, planes or full)");
}

Mapper::Mapper(MapperOptions options, SE3 first_pose) : options_(std::move(options)), first_pose_(first_pose) {
  OptimizerOptions o;
  o.max_iterations = options_.local_iterations;
  o.num_threads = 1;  // local problems are small; threads cost more than they give
  optimizer_ = std::make_unique<Optimizer>(graph_, o);
  scene_.addNode(B(0));
}

Mapper::~Mapper() = default;

void Mapper::setPlaneNode(const MapPlane& p) {
  scene_.setAttributes(p.key, PlaneNode{scene_.get<PlaneNode>(p.key).kind, AlignedBox3(p.extent_min, p.extent_max)});
}

void Mapper::setPlaneKind(Key plane, PlaneKind kind) {
  scene_.setAttributes(plane, PlaneNode{kind, scene_.get<PlaneNode>(plane).extent});
}

std::vector<SE3> Mapper::poses() const {
  std::vector<SE3> out;
  for (std::size_t k = 0; k < keyframes_; ++k) out.push_back(pose(k));
  return out;
}

std::vector<MapPlane> Mapper::planes() const {
  std::vector<MapPlane> out;
  for (std::size_t m = 0; m < planes_.size(); ++m) {
    if (!merged_[m]) out.push_back(planes_[m]);
  }
  for (MapPlane& p : out) {
    p.plane = graph_.plane3(p.key);
    const Vector3 size = p.extent_max - p.extent_min;
    if (isVertical(p) && p.observations >= options_.min_wall_observations && horizontalWidth(p) >= 1.2 &&
        p.extent_min.z() < p.sensor_height &&
        p.extent_max.z() >= p.sensor_height + options_.wall_min_top) {
      p.kind = PlaneKind::Wall;
    } else if (std::abs(p.plane.normal().z()) > std::cos(10 * M_PI / 180) && std::min(size.x(), size.y()) >= 2.0) {
      p.kind = PlaneKind::Horizontal;
    } else {
      p.kind = PlaneKind::Other;
    }
  }
  // Furniture against a wall: a parallel, same-facing plane in front of a wider wall (d smaller by up to the depth).
  for (MapPlane& p : out) {
    if (p.kind != PlaneKind::Wall) continue;
    for (const MapPlane& q : out) {
      if (&q == &p || q.kind != PlaneKind::Wall || q.floor != p.floor) continue;
      const double offset = q.plane.distance() - p.plane.distance();
      const auto [p_lo, p_hi] = span(p, alongWall(p));
      const auto [q_lo, q_hi] = span(q, alongWall(p));
      const bool side_by_side = std::min(p_hi, q_hi) - std::max(p_lo, q_lo) > 0.5 * (p_hi - p_lo);
      if (q.plane.normal().dot(p.plane.normal()) > std::cos(5 * M_PI / 180) && offset > 0.05 &&
          offset < options_.furniture_depth && side_by_side && horizontalWidth(q) > horizontalWidth(p) &&
          q.extent_max.z() > p.extent_max.z()) {
        p.kind = PlaneKind::Other;
        break;
      }
    }
  }
  return out;
}

KeyframeReport Mapper::addKeyframe(const KeyframeInput& input) {
  const auto start = std::chrono::steady_clock::now();
  KeyframeReport report;
  const std::size_t k = keyframes_;
  if (k == 0) {
    graph_.addPose3(X(0), first_pose_);
    graph_.setConstant(X(0));
  } else {
    graph_.addPose3(X(k), pose(k - 1) * input.odometry);
    graph_.emplace<BetweenFactorSE3>(X(k - 1), X(k), input.odometry, input.odometry_information);
  }
  ++keyframes_;
  planes_seen_.emplace_back();
  if (options_.layers == MapperLayers::Full) addFloor();
  scene_.addNode(X(k), homeOf(floor_of_.empty() ? -1 : floor_of_.back()));
  // Planes serve the map (beyond odometry layers) and the loop closer (with a vocabulary).
  std::vector<PlaneObservation> observed;
  if (options_.layers != MapperLayers::Odometry || options_.vocabulary) {
    for (PlaneObservation& obs : extractPlanes(input.scan, options_.extraction)) {
      if (secondLargestSide(obs.extent_min, obs.extent_max) >= options_.min_plane_extent && !obs.sample.empty()) {
        observed.push_back(std::move(obs));
      }
    }
  }
  if (options_.layers != MapperLayers::Odometry) {
    addPlanes(input, observed, &report);
    if (options_.layers == MapperLayers::Full && options_.room_interval > 0 && (k + 1) % options_.room_interval == 0) {
      updateRooms();
    }
  }
  addObjects(input);
  const auto loop_start = std::chrono::steady_clock::now();
  closeLoops(input, observed, &report);
  report.loop_milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - loop_start).count();
  if (options_.layers != MapperLayers::Odometry || !loops_.empty() || !landmarks_.empty()) optimizeLocal();
  report.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return report;
}

void Mapper::closeLoops(const KeyframeInput& input, const std::vector<PlaneObservation>& observed,
                        KeyframeReport* report) {
  if (!options_.vocabulary) return;
  if (!input.camera) {
    if (loop_closer_) throw InvalidArgument("Mapper: a keyframe without camera features after keyframes with them");
    return;
  }
  const std::size_t k = keyframes_ - 1;
  if (!loop_closer_) {
    if (k > 0) throw InvalidArgument("Mapper: camera features must come with every keyframe from the first on");
    loop_closer_ = std::make_unique<LoopCloser>(*options_.vocabulary, input.camera->camera, input.camera->T_body_camera,
                                                options_.loops);
  }
  // Keyframes older than the local window keep their poses until the global optimization.
  const int first_moving = std::max(0, static_cast<int>(k) + 1 - options_.local_window - 1);
  std::vector<PlaneMeasurement> planes;
  for (const PlaneObservation& obs : observed) {
    if (secondLargestSide(obs.extent_min, obs.extent_max) < options_.loops.plane_min_extent) continue;
    planes.push_back({obs.plane.transformedBy(input.T_body_lidar), obs.information});
  }
  static const std::vector<double> kNoEvidence;
  const std::vector<double>& dynamic = options_.semantic_weights ? input.camera->dynamic_probability : kNoEvidence;
  const auto loop = loop_closer_->addKeyframe(input.camera->features, std::move(planes),
                                              [this](int i) { return pose(static_cast<std::size_t>(i)); }, first_moving,
                                              dynamic);
  addLandmarks();
  if (!loop) return;
  auto factor = std::make_shared<BetweenFactorSE3>(X(loop->match), X(loop->query), loop->T_match_query,
                                                   betweenInformationFromTangent(loop->information));
  if (options_.loop_loss_scale > 0) factor->setLoss(RobustLoss::huber(options_.loop_loss_scale));
  graph_.add(factor);
  loops_.push_back(*loop);
  report->loop_closed = true;
}

namespace {

// The lowest level surface within reach below the sensor (tables and desks are higher; the floor below, seen
// through a stairwell, is out of reach) seen at least twice; NaN when none. The floor need not be the most seen:
// RANSAC can join desks of one height into a plane seen from everywhere. Heights are taken at the patch (a plane
// tilted by a degree is far off at the origin).
double floorElevation(const std::vector<MapPlane>& planes, int floor, double max_sensor_height) {
  double elevation = std::numeric_limits<double>::quiet_NaN();
  for (const MapPlane& p : planes) {
    const Vector3 centre = 0.5 * (p.extent_min + p.extent_max);
    const Vector3& n = p.plane.normal();
    const double height = -(n.x() * centre.x() + n.y() * centre.y() + p.plane.distance()) / n.z();
    if (p.kind != PlaneKind::Horizontal || p.floor != floor || n.z() < 0.9 || p.observations < 2 ||
        height > p.sensor_height - 0.2 || height < p.sensor_height - max_sensor_height) {
      continue;
    }
    if (!(height >= elevation)) elevation = height;  // NaN at first
  }
  return elevation;
}

}  // namespace

std::vector<MapFloor> Mapper::floors() const {
  std::vector<MapFloor> out = floors_;
  const std::vector<MapPlane> map_planes = planes();
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].travel_height = graph_.scalar(out[i].key);
    out[i].elevation = floorElevation(map_planes, static_cast<int>(i), options_.max_sensor_height);
  }
  return out;
}

void Mapper::addFloor() {
  const std::size_t k = keyframes_ - 1;
  const double z = pose(k).translation().z();
  floor_of_.push_back(-1);
  if (k > 0 && std::abs(z - pose(k - 1).translation().z()) > options_.level_step) return;  // on the stairs
  int floor = -1;
  for (std::size_t f = 0; f < floors_.size(); ++f) {
    if (std::abs(graph_.scalar(floors_[f].key) - z) < options_.floor_separation / 2) floor = static_cast<int>(f);
  }
  if (floor < 0) {
    MapFloor f;
    f.key = F(floors_.size());
    graph_.addScalar(f.key, z);
    floor = static_cast<int>(floors_.size());
    floors_.push_back(f);
    scene_.addNode(f.key, B(0));
  }
  ++floors_[floor].keyframes;
  floor_of_.back() = floor;
  graph_.emplace<KeyframeFloorFactor>(X(k), floors_[floor].key, options_.floor_sigma);
}

void Mapper::addPlanes(const KeyframeInput& input, const std::vector<PlaneObservation>& observed,
                       KeyframeReport* report) {
  const std::size_t k = keyframes_ - 1;
  const SE3 T_wl = pose(k) * input.T_body_lidar;
  const SE3 T_lw = T_wl.inverse();
  // On the stairs the keyframe belongs to no floor: it keeps observing the walls of the floor it left (a
  // stairwell's walls run on), and adds no new planes until it arrives.
  int floor = floor_of_.empty() ? -1 : floor_of_.back();
  const bool on_stairs = !floor_of_.empty() && floor < 0;
  if (on_stairs) {
    for (auto it = floor_of_.rbegin(); it != floor_of_.rend() && floor < 0; ++it) floor = *it;
  }
  const Vector3 up = T_lw.rotation() * Vector3::UnitZ();  // the world's up in the sensor frame
  std::set<int> used;
  for (const PlaneObservation& obs : observed) {
    if (on_stairs && std::abs(obs.plane.normal().dot(up)) > 0.2) continue;  // only walls on the stairs
    ++report->planes_observed;
    Vector3 lo, hi, mid_lo, mid_hi;
    boundingBox(T_wl, obs.sample, &lo, &hi);
    if (std::abs(obs.plane.normal().dot(up)) < 0.2) {
      // A wall's patch can run on along the floor (its lidar rings inside the band, joined at the wall's foot):
      // its horizontal extent is taken at the sensor's height, where the wall is.
      // The floor strip can also join the wall to a coplanar piece of another wall across the room (a door jamb
      // in line with it): at sensor height the two are apart, and only the larger run along the wall is kept.
      std::vector<Vector3> middle;
      for (const Vector3& q : obs.sample) {
        if (std::abs(q.dot(up)) < 0.9) middle.push_back(T_wl * q);
      }
      if (!middle.empty()) {
        const Vector3 n = T_wl.rotation() * obs.plane.normal();
        middle = largestRunAlong(middle, Vector2(-n.y(), n.x()).normalized(), options_.extraction.cluster_tolerance + 0.2);
        boundingBox(SE3(), middle, &mid_lo, &mid_hi);
        lo.head<2>() = mid_lo.head<2>();
        hi.head<2>() = mid_hi.head<2>();
      }
    }
    int best = associate(obs, T_lw, floor, lo, hi);
    // The measurement in the body frame (the factor's pose is the body's).
    const Plane3 measured = obs.plane.transformedBy(input.T_body_lidar);
    if (best < 0 && on_stairs) continue;
    if (best < 0) {
      MapPlane p;
      p.key = P(planes_.size());
      graph_.addPlane3(p.key, obs.plane.transformedBy(T_wl));
      p.extent_min = lo;
      p.extent_max = hi;
      p.floor = floor;
      p.sensor_height = T_wl.translation().z();
      best = static_cast<int>(planes_.size());
      planes_.push_back(p);
      merged_.push_back(false);
      scene_.addNode(p.key, PlaneNode{PlaneKind::Other, AlignedBox3(lo, hi)}, homeOf(floor));
      ++report->planes_new;
    } else {
      if (!on_stairs) {  // from the stairs the patch may reach into the next floor: it does not grow the extent
        planes_[best].extent_min = planes_[best].extent_min.cwiseMin(lo);
        planes_[best].extent_max = planes_[best].extent_max.cwiseMax(hi);
        setPlaneNode(planes_[best]);
      }
      ++report->planes_associated;
    }
    // RANSAC may return one wall as several patches (split by a door): one factor per plane and keyframe.
    if (!used.insert(best).second) continue;
    ++planes_[best].observations;
    auto factor = std::make_shared<PosePlaneFactor>(X(k), planes_[best].key, measured, obs.information);
    // A wrong association must not drag the trajectory: beyond plane_loss_scale sigmas the factor counts linearly.
    if (options_.plane_loss_scale > 0) factor->setLoss(RobustLoss::huber(options_.plane_loss_scale));
    graph_.add(factor);
    planes_seen_[k].push_back(best);
  }
}

int Mapper::associate(const PlaneObservation& obs, const SE3& T_lw, int floor, const Vector3& lo, const Vector3& hi) const {
  const double cos_gate = std::cos(options_.plane_angle_gate_deg * M_PI / 180);
  // Innovation covariance: the measurement's, plus what the prediction may be off by (the pose since the plane was
  // last seen, the plane's own estimate), in the residual's coordinates [tilt (2), offset].
  const double sa = options_.association_angle_sigma_deg * M_PI / 180, sd = options_.association_distance_sigma;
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
    const double margin = options_.plane_extent_margin;
    if (lo.z() > planes_[m].extent_max.z() + margin || hi.z() < planes_[m].extent_min.z() - margin) continue;
    Vector3 r;
    r.head<2>() = B.transpose() * predicted.normal();
    r.z() = predicted.distance() - obs.plane.distance();
    const double mahalanobis2 = r.dot(S_inverse * r);  // PosePlaneFactor's residual before whitening
    if (mahalanobis2 < best_cost) {
      best_cost = mahalanobis2;
      best = static_cast<int>(m);
    }
  }
  return best;
}

// Only the last local_window keyframes and the planes they see move; everything older is held.
void Mapper::optimizeLocal() {
  const std::size_t k = keyframes_ - 1;
  const std::size_t first = k + 1 > static_cast<std::size_t>(options_.local_window) ? k + 1 - options_.local_window : 0;
  if (first > 0) graph_.setConstant(X(first - 1));
  std::set<int> active;
  for (std::size_t i = first; i <= k; ++i) active.insert(planes_seen_[i].begin(), planes_seen_[i].end());
  for (std::size_t m = 0; m < planes_.size(); ++m) {
    if (!merged_[m]) graph_.setConstant(planes_[m].key, !active.count(static_cast<int>(m)));
  }
  for (const MapRoom& r : rooms_) {
    const bool moving = std::any_of(r.walls.begin(), r.walls.end(), [&](Key w) { return !graph_.isConstant(w); });
    graph_.setConstant(r.key, !moving);
  }
  std::set<int> seen;
  for (std::size_t i = first; i <= k; ++i) {
    for (std::size_t d : detections_in_[i]) seen.insert(detections_[d].object);
  }
  for (int id : object_variables_) graph_.setConstant(O(static_cast<std::uint64_t>(id)), !seen.count(id));
  // Landmarks last seen by the keyframe that just left the window are held from now on.
  if (first > 0 && first - 1 < landmarks_seen_.size()) {
    for (int t : landmarks_seen_[first - 1]) {
      if (landmarks_.at(t).last_seen == first - 1) graph_.setConstant(L(static_cast<std::uint64_t>(t)));
    }
  }
  if (k > 0) {
    OptimizerOptions o = optimizer_->options();
    o.max_iterations = options_.local_iterations;
    optimizer_->setOptions(o);
    optimizer_->optimize();
  }
}

OptimizationSummary Mapper::optimizeGlobal() {
  if (options_.layers == MapperLayers::Full) updateRooms();
  for (const MapRoom& r : rooms_) graph_.setConstant(r.key, false);
  for (std::size_t k = 1; k < keyframes_; ++k) graph_.setConstant(X(k), false);
  for (std::size_t m = 0; m < planes_.size(); ++m) {
    if (!merged_[m]) graph_.setConstant(planes_[m].key, false);
  }
  for (const MapFloor& f : floors_) graph_.setConstant(f.key, false);
  refineObjects(true);
  for (int id : object_variables_) graph_.setConstant(O(static_cast<std::uint64_t>(id)), false);
  for (const auto& [track, landmark] : landmarks_) graph_.setConstant(L(static_cast<std::uint64_t>(track)), false);
  OptimizerOptions o = optimizer_->options();
  o.max_iterations = options_.global_iterations;
  o.num_threads = 0;
  optimizer_->setOptions(o);
  const OptimizationSummary s = optimizer_->optimize();
  o.num_threads = 1;
  optimizer_->setOptions(o);
  placeInRooms();
  placeObjects();
  if (loop_closer_) loop_closer_->posesChanged();
  return s;
}

}  // namespace strata
