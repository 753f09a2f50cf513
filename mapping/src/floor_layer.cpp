#include "floor_layer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/graph/keyframe_floor_factor.h"

namespace strata {
namespace {

// The lowest level surface within reach below the sensor (tables and desks are higher; the floor below, seen
// through a stairwell, is out of reach) seen often enough; NaN when none. The floor need not be the most seen:
// RANSAC can join desks of one height into a plane seen from everywhere. Heights are taken at the patch (a plane
// tilted by a degree is far off at the origin).
double floorElevation(const std::vector<MapPlane>& planes, int floor, const FloorLayerOptions& o) {
  double elevation = std::numeric_limits<double>::quiet_NaN();
  for (const MapPlane& p : planes) {
    const Vector3 centre = 0.5 * (p.extent_min + p.extent_max);
    const Vector3& n = p.plane.normal();
    const double height = -(n.x() * centre.x() + n.y() * centre.y() + p.plane.distance()) / n.z();
    if (p.kind != PlaneKind::Horizontal || p.floor != floor || n.z() < o.surface_min_normal_z ||
        p.observations < o.surface_min_observations || height > p.sensor_height - o.surface_min_depth ||
        height < p.sensor_height - o.max_sensor_height) {
      continue;
    }
    if (!(height >= elevation)) elevation = height;  // NaN at first
  }
  return elevation;
}

}  // namespace

FloorLayer::FloorLayer(const FloorLayerOptions& options, bool tracking, SceneGraph& scene)
    : options_(options), tracking_(tracking), scene_(scene), graph_(scene.graph()) {}

int FloorLayer::addKeyframe(std::size_t k) {
  floor_of_.push_back(-1);
  measurement_.emplace_back();
  if (!tracking_) return -1;
  const double z = graph_.pose3(X(k)).translation().z();
  if (k > 0 && std::abs(z - graph_.pose3(X(k - 1)).translation().z()) > options_.level_step) return -1;  // stairs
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
    held_.emplace_back();
    by_slot_.push_back(-1);
    scene_.addNode(f.key, B(0));
  }
  ++floors_[static_cast<std::size_t>(floor)].keyframes;
  floor_of_.back() = floor;
  measurement_.back() = graph_.emplace<KeyframeFloorFactor>(X(k), key(floor), options_.floor_sigma);
  return floor;
}

void FloorLayer::hold(std::size_t k) {
  if (k >= measurement_.size() || !measurement_[k]) return;
  const auto floor = static_cast<std::size_t>(floor_of_[k]);
  held_[floor].add(graph_.pose3(X(k)).translation().z(), options_.floor_sigma);
  std::vector<FactorId>& replaced = held_measurements_.replaced;
  // Keyframes leave the window in order, so this is nearly always an append.
  replaced.insert(std::upper_bound(replaced.begin(), replaced.end(), *measurement_[k]), *measurement_[k]);
  auto sum = std::make_shared<ScalarMeasurementsFactor>(floors_[floor].key, held_[floor]);
  if (by_slot_[floor] < 0) {
    by_slot_[floor] = static_cast<int>(held_measurements_.by.size());
    held_measurements_.by.push_back(std::move(sum));
  } else {
    held_measurements_.by[static_cast<std::size_t>(by_slot_[floor])] = std::move(sum);
  }
}

int FloorLayer::lastFloor(std::size_t k) const {
  for (std::size_t i = k + 1; i-- > 0;) {
    if (floor_of_.at(i) >= 0) return floor_of_[i];
  }
  return -1;
}

Key FloorLayer::home(int floor) const {
  if (floor >= 0 && floor < static_cast<int>(floors_.size())) return key(floor);
  return B(0);
}

double FloorLayer::travelHeight(int floor) const { return graph_.scalar(key(floor)); }

void FloorLayer::releaseAll() {
  for (ScalarMeasurementSum& h : held_) h = ScalarMeasurementSum{};
  held_measurements_ = FactorSubstitution{};
  for (int& slot : by_slot_) slot = -1;
  for (const MapFloor& f : floors_) graph_.setConstant(f.key, false);
}

std::vector<MapFloor> FloorLayer::floors(const std::vector<MapPlane>& planes) const {
  std::vector<MapFloor> out = floors_;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].travel_height = graph_.scalar(out[i].key);
    out[i].elevation = floorElevation(planes, static_cast<int>(i), options_);
  }
  return out;
}

}  // namespace strata
