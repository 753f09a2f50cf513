#include "strata/eval/mapper_scores.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "strata/core/angles.h"
#include "strata/mapping/room_use.h"
#include "strata/sim/metrics.h"

namespace strata::eval {
namespace {

MatchedCount matched(std::size_t found, std::size_t truth, const sim::MatchScore& s) {
  return {found, truth, s.precision, s.recall, s.f1};
}

// Wall planes against the gt walls, or horizontal planes against the gt floors and ceilings.
MatchedCount planeScores(const std::vector<MapPlane>& planes, const sim::GroundTruth& g, bool walls) {
  std::vector<sim::PlaneCandidate> estimates, truth;
  for (const MapPlane& p : planes) {
    if (p.kind == (walls ? PlaneKind::Wall : PlaneKind::Horizontal))
      estimates.push_back({p.plane, p.extent_min.z(), p.extent_max.z()});
  }
  // Inside the floor's height (walls and slabs of the floors above and below must not match it).
  constexpr double kInside = 0.2;  // [m]
  for (const auto& p : g.planes) {
    if ((p.kind == "wall") != walls) continue;
    const auto& f = g.floors[p.floor];
    truth.push_back(
        {Plane3(p.normal, p.d), f.elevation + (walls ? kInside : -kInside), f.ceiling - (walls ? kInside : -kInside)});
  }
  // Wall faces: the map's face the sensor and the ground truth's face into their rooms, so each face is matched
  // on its own side. (The ground truth's floors and ceilings carry no facing.)
  constexpr double kMaxAngleDeg = 10, kMaxOffset = 0.2;
  return matched(estimates.size(), truth.size(), sim::matchPlanes(estimates, truth, kMaxAngleDeg, kMaxOffset, walls));
}

// The map's rooms (not stairwells, which are scored with the gt stairs): keys, footprints and levels, the elevation
// of the floor they are on (else the mean bottom of their walls' patches).
struct MapRooms {
  std::vector<Key> keys;
  std::vector<sim::RoomCandidate> candidates;
};

MapRooms mapRooms(const MapperRun& run) {
  const SceneGraph& scene = run.scene;
  MapRooms out;
  for (Key room : scene.nodes(Layer::Room)) {
    const RoomNode& node = scene.get<RoomNode>(room);
    if (node.kind == RoomKind::Stairwell) continue;
    double z = 0;
    for (const auto& [a, b] : node.walls.pairs) {
      z += (scene.get<PlaneNode>(a).extent.min().z() + scene.get<PlaneNode>(b).extent.min().z()) /
           (2 * node.walls.pairs.size());
    }
    const std::optional<Key> floor = scene.floorOf(room);
    if (floor && floor->index() < run.floors.size() && std::isfinite(run.floors[floor->index()].elevation)) {
      z = run.floors[floor->index()].elevation;
    }
    out.keys.push_back(room);
    out.candidates.push_back({scene.footprint(room), z});
  }
  return out;
}

// Rooms matched one to one (sim::matchRooms), and the map room each matched true room became.
struct RoomMatches {
  MatchedCount count;
  std::map<int, Key> map_room_of;  // true room id -> map room
  std::vector<double> iou;         // of each matched pair
};

double iouOf(const std::vector<Vector2>& a, const std::vector<Vector2>& b) {
  const double inter = sim::intersectionArea(a, b);
  const double uni = sim::polygonArea(a) + sim::polygonArea(b) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

RoomMatches roomScores(const MapperRun& run, const sim::GroundTruth& g, std::size_t* stairwells) {
  std::vector<sim::RoomCandidate> truth;
  std::vector<int> truth_ids;
  *stairwells = 0;
  for (const auto& r : g.rooms) {
    if (r.type == "stairs") {
      ++*stairwells;
      continue;
    }
    truth.push_back({r.footprint, g.floors[r.floor].elevation});
    truth_ids.push_back(r.id);
  }
  const MapRooms estimates = mapRooms(run);
  const sim::MatchScore score = sim::matchRooms(estimates.candidates, truth);
  RoomMatches out;
  out.count = matched(estimates.candidates.size(), truth.size(), score);
  for (const auto& [e, t] : score.matches) {
    out.map_room_of.emplace(truth_ids[t], estimates.keys[e]);
    out.iou.push_back(iouOf(estimates.candidates[e].footprint, truth[t].footprint));
  }
  return out;
}

// A point well inside a simple polygon (of an L or U room the centroid may lie outside): of a grid over its box,
// the inside point farthest from its edges.
Vector2 interiorPoint(const std::vector<Vector2>& polygon) {
  Vector2 lo = polygon.front(), hi = polygon.front();
  for (const Vector2& p : polygon) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  auto inside = [&](const Vector2& q) {
    bool in = false;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const Vector2 &a = polygon[i], &b = polygon[j];
      if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
        in = !in;
    }
    return in;
  };
  auto clearance = [&](const Vector2& q) {
    double best = 1e300;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const Vector2 d = polygon[i] - polygon[j];
      const double t = std::clamp((q - polygon[j]).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
      best = std::min(best, (q - polygon[j] - t * d).norm());
    }
    return best;
  };
  constexpr int kGrid = 24;
  Vector2 best = 0.5 * (lo + hi);
  double best_clearance = -1;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const Vector2 q = lo + Vector2((i + 0.5) / kGrid * (hi - lo).x(), (j + 0.5) / kGrid * (hi - lo).y());
      if (!inside(q)) continue;
      const double c = clearance(q);
      if (c > best_clearance) best = q, best_clearance = c;
    }
  }
  return best;
}

MatchedCount floorScores(const MapperRun& run, const sim::GroundTruth& g) {
  std::vector<double> estimates, truth;
  for (const MapFloor& f : run.floors) {
    if (std::isfinite(f.elevation)) estimates.push_back(f.elevation);
  }
  for (const auto& f : g.floors) truth.push_back(f.elevation);
  return matched(estimates.size(), truth.size(), sim::matchFloors(estimates, truth));
}

// A loop is correct when both keyframes see this many static landmarks in common: the same place, whatever
// their distance and heading (the strict revisit rule's 15 shared landmarks decide which queries must be found).
constexpr int kSamePlaceMinSharedPoints = 5;
// A loop is meant to be right within these.
constexpr double kLoopTranslationTolerance = 0.05, kLoopRotationToleranceDeg = 1.0;

LoopScores loopScores(const MapperRun& run, const sim::Dataset& d) {
  std::vector<std::pair<int, int>> pairs;
  std::vector<double> translation, rotation;
  std::size_t within = 0, rejected = 0, injected = 0, injected_rejected = 0;
  for (const MapLoop& l : run.loops) {
    rejected += l.rejected;
    injected += l.injected;
    injected_rejected += l.injected && l.rejected;
    if (l.rejected) continue;
    pairs.emplace_back(l.match, l.query);
    const SE3 error = d.truth->poses[l.match].between(d.truth->poses[l.query]).inverse() * l.T_match_query;
    translation.push_back(error.translation().norm());
    rotation.push_back(rad2deg(error.rotation().log().norm()));
    within += translation.back() <= kLoopTranslationTolerance && rotation.back() <= kLoopRotationToleranceDeg;
  }
  const sim::LoopScore s =
      sim::scoreLoops(pairs, d.truth->revisits, sim::seeTheSamePlace(d, kSamePlaceMinSharedPoints));
  const auto largest = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  LoopScores out;
  out.rejected = rejected;
  out.injected = injected;
  out.injected_rejected = injected_rejected;
  out.found = s.detected;
  out.truth = s.queries_with_revisit;
  out.correct = s.correct;
  out.precision = s.precision;
  out.recall = s.recall;
  out.translation_error_median = percentile(translation, 0.5);
  out.translation_error_max = largest(translation);
  out.rotation_error_median = percentile(rotation, 0.5);
  out.rotation_error_max = largest(rotation);
  out.within_5cm_1deg = pairs.empty() ? 1.0 : static_cast<double>(within) / static_cast<double>(pairs.size());
  return out;
}

// Per true room, the classes of its objects seen often enough, against those of the objects under the map's room
// at that place.
void roomObjectScores(const MapperRun& run, const sim::Dataset& d, const std::map<int, int>& true_counts,
                      ObjectScores* out) {
  const sim::GroundTruth& g = *d.truth;
  constexpr double kSensorHeightAboveFloor = 1.0;  // [m] where the room is looked up, as a robot's sensor would be
  for (const auto& room : g.rooms) {
    std::multiset<std::string> expected, found;
    for (const auto& o : g.objects) {
      const auto seen = true_counts.find(o.id);
      if (o.room == room.id && seen != true_counts.end() && seen->second >= run.min_object_detections) {
        expected.insert(d.info.class_names[static_cast<std::size_t>(o.label)]);
      }
    }
    if (expected.empty()) continue;
    ++out->rooms_truth;
    const double elevation = g.floors[static_cast<std::size_t>(room.floor)].elevation;
    const Vector2 xy = interiorPoint(room.footprint);
    const Vector3 inside(xy.x(), xy.y(), elevation + kSensorHeightAboveFloor);
    if (const std::optional<Key> mapped = run.scene.roomAt(inside)) {
      for (Key o : run.scene.objectsIn(*mapped)) found.insert(run.scene.get<ObjectNode>(o).class_name);
    }
    out->rooms_correct += found == expected;
  }
}

// Per true object seen often enough whose true room the map found: whether the map object most of its detections
// went to hangs under that map room.
void objectRoomScores(const MapperRun& run, const sim::Dataset& d, const std::map<int, int>& true_counts,
                      const std::map<int, Key>& map_room_of, ObjectScores* out) {
  std::map<int, std::map<int, int>> votes;  // true object -> map object -> detections
  for (std::size_t i = 0; i < d.detections.size(); ++i) {
    const sim::Detection& det = d.detections[i];
    if (det.object >= 0 && det.person < 0 && run.detection_objects[i] >= 0)
      ++votes[det.object][run.detection_objects[i]];
  }
  for (const auto& o : d.truth->objects) {
    const auto seen = true_counts.find(o.id);
    const auto room = map_room_of.find(o.room);
    if (seen == true_counts.end() || seen->second < run.min_object_detections || room == map_room_of.end()) continue;
    ++out->in_found_rooms;
    const auto v = votes.find(o.id);
    if (v == votes.end()) continue;
    const int map_object = std::max_element(v->second.begin(), v->second.end(), [](const auto& a, const auto& b) {
                             return a.second < b.second;
                           })->first;
    const SceneNode* node = run.scene.findNode(O(static_cast<std::uint64_t>(map_object)));  // detectionObjects()
    const std::optional<Key> parent = node ? node->parent : std::nullopt;
    out->in_right_room += parent && *parent == room->second;
  }
}

// Per true room holding two true objects or more (seen often enough): whether its map room's likeliest use is its
// use (a room the map did not find has no use right).
void roomUseScores(const MapperRun& run, const sim::Dataset& d, const std::map<int, int>& true_counts,
                   const std::map<int, Key>& map_room_of, ObjectScores* out) {
  constexpr std::size_t kMinObjects = 2;
  std::map<int, std::vector<std::string>> objects_in;  // true room -> the classes of its objects seen often enough
  for (const auto& o : d.truth->objects) {
    const auto seen = true_counts.find(o.id);
    if (seen != true_counts.end() && seen->second >= run.min_object_detections) {
      objects_in[o.room].push_back(d.info.class_names.at(static_cast<std::size_t>(o.label)));
    }
  }
  for (const auto& room : d.truth->rooms) {
    const auto n = objects_in.find(room.id);
    const std::optional<RoomUse> truth = roomUseNamed(room.use);
    if (n == objects_in.end() || n->second.size() < kMinObjects || !truth) continue;
    ++out->use_rooms;
    const RoomKind kind = room.type == "corridor" ? RoomKind::Corridor
                          : room.type == "stairs" ? RoomKind::Stairwell
                                                  : RoomKind::Room;
    out->use_oracle_correct +=
        likeliestUse(inferRoomUse(kind, sim::polygonArea(room.footprint), n->second, run.room_use)) == *truth;
    const auto mapped = map_room_of.find(room.id);
    if (mapped == map_room_of.end()) {
      ++out->use_room_missing;
      continue;
    }
    const RoomNode& node = run.scene.get<RoomNode>(mapped->second);
    out->use_correct += likeliestUse(node.use) == *truth;
    out->use_called_corridor += kind != RoomKind::Corridor && likeliestUse(node.use) == RoomUse::Corridor;
  }
}

ObjectScores objectScores(const MapperRun& run, const sim::Dataset& d, const std::map<int, Key>& map_room_of) {
  std::vector<int> truth, predicted;
  std::map<int, int> true_counts;
  int next_singleton = -2;
  for (std::size_t i = 0; i < d.detections.size(); ++i) {
    const sim::Detection& det = d.detections[i];
    if (det.person >= 0) continue;  // people are not objects of the map
    truth.push_back(det.object >= 0 ? det.object : next_singleton--);
    if (det.object >= 0) ++true_counts[det.object];
    predicted.push_back(run.detection_objects[i] >= 0 ? run.detection_objects[i] : next_singleton--);
  }
  ObjectScores out;
  for (const auto& [object, count] : true_counts) out.truth += count >= run.min_object_detections;
  out.found = run.objects.size();
  out.count_error = sim::countError(out.found, out.truth);
  out.ari = truth.empty() ? 1.0 : sim::adjustedRandIndex(truth, predicted);
  out.detections = truth.size();
  roomObjectScores(run, d, true_counts, &out);
  objectRoomScores(run, d, true_counts, map_room_of, &out);
  roomUseScores(run, d, true_counts, map_room_of, &out);
  return out;
}

LandmarkScores landmarkScores(const MapperRun& run, const sim::Dataset& d) {
  std::set<std::int64_t> on_person;
  for (const sim::GroundTruth::Landmark& l : d.truth->landmarks) {
    if (l.person >= 0) on_person.insert(l.id);
  }
  const std::vector<std::vector<const sim::FeatureObservation*>> features = featuresByKeyframe(d);
  LandmarkScores out;
  for (const MapLandmark& l : run.landmarks) {
    std::size_t views_on_person = 0;
    for (const auto& [keyframe, feature] : l.views) {
      views_on_person += on_person.count(features.at(keyframe).at(static_cast<std::size_t>(feature))->landmark);
    }
    const bool person = 2 * views_on_person > l.views.size();
    ++out.landmarks;
    out.views += l.views.size();
    out.weighted_views += l.weight * static_cast<double>(l.views.size());
    if (!person) continue;
    ++out.on_people;
    out.views_on_people += l.views.size();
    out.weighted_views_on_people += l.weight * static_cast<double>(l.views.size());
  }
  return out;
}

TruthScores truthScores(const MapperRun& run, const sim::Dataset& d) {
  const sim::GroundTruth& g = *d.truth;
  TruthScores t;
  t.ate_rmse = sim::absoluteTrajectoryError(run.poses, g.poses).rmse;
  t.ate_rmse_odometry = sim::absoluteTrajectoryError(d.odometry, g.poses).rmse;
  t.rpe_trans = sim::relativePoseError(run.poses, g.poses).rmse;
  t.walls = planeScores(run.planes, g, true);
  t.horizontal = planeScores(run.planes, g, false);
  const RoomMatches rooms = roomScores(run, g, &t.stairwells_truth);
  t.rooms = rooms.count;
  t.room_iou_median = percentile(rooms.iou, 0.5);
  t.floors = floorScores(run, g);
  if (!run.loops.empty() || run.loops_enabled) t.loops = loopScores(run, d);
  if (run.objects_enabled) t.objects = objectScores(run, d, rooms.map_room_of);
  if (run.loops_enabled) t.landmarks = landmarkScores(run, d);
  return t;
}

}  // namespace

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(q * v.size()));
  return v[std::min(v.size() - 1, rank > 0 ? rank - 1 : 0)];
}

MapperScores scoreMapperRun(const MapperRun& run, const sim::Dataset& d) {
  MapperScores s;
  s.keyframes = run.poses.size();
  s.map_planes = run.planes.size();
  s.floors_found = run.floors.size();
  for (Key r : run.scene.nodes(Layer::Room))
    s.stairwells_found += run.scene.get<RoomNode>(r).kind == RoomKind::Stairwell;
  s.rooms_found = run.scene.nodes(Layer::Room).size() - s.stairwells_found;
  s.doors = run.scene.doors().size();
  s.keyframe_ms_median = percentile(run.keyframe_ms, 0.5);
  s.keyframe_ms_p99 = percentile(run.keyframe_ms, 0.99);
  s.loop_ms_median = percentile(run.loop_ms, 0.5);
  s.loop_ms_p99 = percentile(run.loop_ms, 0.99);
  s.global_seconds = run.global_seconds;
  s.global_iterations = run.global.iterations;
  s.total_seconds = run.total_seconds;
  for (std::size_t b : run.loop_backlog) {
    s.loop_backlog_max = std::max(s.loop_backlog_max, b);
    s.loop_backlog_mean += static_cast<double>(b);
  }
  if (!run.loop_backlog.empty()) s.loop_backlog_mean /= static_cast<double>(run.loop_backlog.size());
  s.peak_rss_mb = run.peak_rss_mb;
  if (d.truth) s.truth = truthScores(run, d);
  return s;
}

}  // namespace strata::eval
