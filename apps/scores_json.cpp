#include "scores_json.h"

#include <string>

namespace strata::cli {
namespace {

void addMatched(nlohmann::json& j, const std::string& prefix, const eval::MatchedCount& m, bool with_found) {
  if (with_found) j[prefix + "_found"] = m.found;
  j[prefix + "_true"] = m.truth;
  j[prefix + "_precision"] = m.precision;
  j[prefix + "_recall"] = m.recall;
  j[prefix + "_f1"] = m.f1;
}

void addLoops(nlohmann::json& j, const eval::LoopScores& l) {
  j["loops_found"] = l.found;
  j["loops_rejected"] = l.rejected;
  j["loops_injected"] = l.injected;
  j["loops_injected_rejected"] = l.injected_rejected;
  j["loops_true"] = l.truth;
  j["loops_correct"] = l.correct;
  j["loop_precision"] = l.precision;
  j["loop_recall"] = l.recall;
  j["loop_translation_error_median"] = l.translation_error_median;
  j["loop_translation_error_max"] = l.translation_error_max;
  j["loop_rotation_error_median"] = l.rotation_error_median;
  j["loop_rotation_error_max"] = l.rotation_error_max;
  j["loops_within_5cm_1deg"] = l.within_5cm_1deg;
}

void addObjects(nlohmann::json& j, const eval::ObjectScores& o) {
  j["objects_found"] = o.found;
  j["objects_true"] = o.truth;
  j["object_count_error"] = o.count_error;
  j["object_ari"] = o.ari;
  j["object_detections"] = o.detections;
  j["object_rooms_true"] = o.rooms_truth;
  j["object_rooms_correct"] = o.rooms_correct;
  j["objects_in_found_rooms"] = o.in_found_rooms;
  j["objects_in_right_room"] = o.in_right_room;
  j["room_use_rooms"] = o.use_rooms;
  j["room_use_correct"] = o.use_correct;
  j["room_use_oracle_correct"] = o.use_oracle_correct;
  j["room_use_room_missing"] = o.use_room_missing;
  j["room_use_called_corridor"] = o.use_called_corridor;
}

void addLandmarks(nlohmann::json& j, const eval::LandmarkScores& l) {
  j["map_landmarks"] = l.landmarks;
  j["landmarks_on_people"] = l.on_people;
  j["landmark_views"] = l.views;
  j["landmark_views_on_people"] = l.views_on_people;
  j["landmark_weighted_views"] = l.weighted_views;
  j["landmark_weighted_views_on_people"] = l.weighted_views_on_people;
}

}  // namespace

nlohmann::json toJson(const eval::MapperScores& s) {
  nlohmann::json j;
  j["keyframes"] = s.keyframes;
  j["map_planes"] = s.map_planes;
  j["floors_found"] = s.floors_found;
  j["rooms_found"] = s.rooms_found;
  j["stairwells_found"] = s.stairwells_found;
  j["keyframe_ms_median"] = s.keyframe_ms_median;
  j["keyframe_ms_p99"] = s.keyframe_ms_p99;
  j["loop_ms_median"] = s.loop_ms_median;
  j["loop_ms_p99"] = s.loop_ms_p99;
  j["global_seconds"] = s.global_seconds;
  j["global_iterations"] = s.global_iterations;
  j["total_seconds"] = s.total_seconds;
  j["loop_backlog_max"] = s.loop_backlog_max;
  j["loop_backlog_mean"] = s.loop_backlog_mean;
  j["peak_rss_mb"] = s.peak_rss_mb;
  if (!s.truth) return j;
  const eval::TruthScores& t = *s.truth;
  j["ate_rmse"] = t.ate_rmse;
  j["ate_rmse_odometry"] = t.ate_rmse_odometry;
  j["rpe_trans"] = t.rpe_trans;
  addMatched(j, "planes", t.walls, true);
  addMatched(j, "horizontal", t.horizontal, true);
  addMatched(j, "rooms", t.rooms, false);
  j["room_iou_median"] = t.room_iou_median;
  j["stairwells_true"] = t.stairwells_truth;
  addMatched(j, "floors", t.floors, false);
  if (t.loops) addLoops(j, *t.loops);
  if (t.objects) addObjects(j, *t.objects);
  if (t.landmarks) addLandmarks(j, *t.landmarks);
  return j;
}

}  // namespace strata::cli
