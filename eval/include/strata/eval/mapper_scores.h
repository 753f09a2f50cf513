// A mapper run scored against its dataset's ground truth: trajectory errors, walls, floors and ceilings, rooms,
// floors, loops and objects, each as precision / recall / F1 or the field's usual error figures.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "strata/eval/mapper_run.h"
#include "strata/sim/dataset.h"

namespace strata::eval {

// Found against true by one-to-one matching (sim/metrics.h).
struct MatchedCount {
  std::size_t found = 0, truth = 0;
  double precision = 0, recall = 0, f1 = 0;
};

// The loops in the map (those the validation kept) against the true revisits (sim::scoreLoops): a loop between
// keyframes that see the same place counts as correct; the relative pose's error against the ground truth's.
struct LoopScores {
  std::size_t found = 0;     // in the map
  std::size_t rejected = 0;  // switched off by the validation (MapLoop::rejected)
  std::size_t injected = 0;  // wrong loops from the test switch, and how many of them were switched off
  std::size_t injected_rejected = 0;
  std::size_t truth = 0;  // keyframes with a true revisit
  std::size_t correct = 0;
  double precision = 0, recall = 0;
  double translation_error_median = 0, translation_error_max = 0;  // [m]
  double rotation_error_median = 0, rotation_error_max = 0;        // [deg]
  double within_5cm_1deg = 1;                                      // share of the loops
};

// Objects: the true objects are those with at least min_object_detections detections; the ARI is over the
// detections of static objects and false positives (each false positive its own true object; a detection taken
// for dynamic its own object). Rooms: true rooms with such objects, and those whose map room holds objects of
// exactly the same classes (SceneGraph::objectsIn).
struct ObjectScores {
  std::size_t found = 0, truth = 0;
  double count_error = 0;
  double ari = 1;
  std::size_t detections = 0;
  std::size_t rooms_truth = 0, rooms_correct = 0;
  // True objects seen often enough whose true room the map found, and of those, the ones whose map object (the one
  // most of their detections went to) the map puts in that room.
  std::size_t in_found_rooms = 0, in_right_room = 0;
  // True rooms holding two such objects or more (with a known use), and those whose map room's likeliest use is
  // theirs (RoomNode::use). The oracle: those whose use inferRoomUse gives from the true room (its type and area)
  // and the classes of those true objects, the most the inference can do on a perfect map.
  std::size_t use_rooms = 0, use_correct = 0, use_oracle_correct = 0;
  // Where the misses come from: rooms the map did not find, and furnished rooms (not corridors) it calls corridors.
  std::size_t use_room_missing = 0, use_called_corridor = 0;
};

// The map's landmarks against the ground truth: a landmark is on a person when most of its views' features are
// points on people. Their weighted views (weight x views) are what the people put into the map; with the ground
// truth as the weights, min_weight of their views.
struct LandmarkScores {
  std::size_t landmarks = 0, on_people = 0;
  std::size_t views = 0, views_on_people = 0;
  double weighted_views = 0, weighted_views_on_people = 0;
};

struct TruthScores {
  double ate_rmse = 0, ate_rmse_odometry = 0, rpe_trans = 0;  // [m]
  MatchedCount walls;                                         // wall planes against the true walls (each face its own)
  MatchedCount horizontal;                                    // floors and ceilings
  MatchedCount rooms;          // rooms and corridors (footprint IoU >= 0.5 on the same level); stairwells apart
  double room_iou_median = 0;  // footprint IoU of the matched rooms (0 when none matched)
  std::size_t stairwells_truth = 0;
  MatchedCount floors;                      // by elevation within 0.5 m
  std::optional<LoopScores> loops;          // with loop closure
  std::optional<ObjectScores> objects;      // with the object layer
  std::optional<LandmarkScores> landmarks;  // with loop closure (the landmarks use its tracks)
};

struct MapperScores {
  std::size_t keyframes = 0, map_planes = 0, floors_found = 0, rooms_found = 0, stairwells_found = 0, doors = 0;
  double keyframe_ms_median = 0, keyframe_ms_p99 = 0, loop_ms_median = 0, loop_ms_p99 = 0;
  double global_seconds = 0, total_seconds = 0;
  int global_iterations = 0;
  // Keyframes whose loop verification was still running when a keyframe returned: the most, and the mean.
  std::size_t loop_backlog_max = 0;
  double loop_backlog_mean = 0;
  double peak_rss_mb = 0;
  std::optional<TruthScores> truth;  // when the dataset has ground truth
};

MapperScores scoreMapperRun(const MapperRun& run, const sim::Dataset& dataset);

// The q-quantile (0..1) by the nearest-rank rule; 0 for no values.
double percentile(std::vector<double> values, double q);

}  // namespace strata::eval
