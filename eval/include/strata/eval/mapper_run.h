// One run of the Mapper over a whole dataset (DatasetAdapter), and what it left: the map and the per-keyframe times.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "strata/eval/dataset_adapter.h"
#include "strata/mapping/mapper.h"

namespace strata::eval {

struct MapperRun {
  std::vector<SE3> poses;
  std::vector<MapPlane> planes;
  std::vector<MapFloor> floors;
  SceneGraph scene;  // the map as the mapper left it
  std::vector<MapLoop> loops;
  bool loops_enabled = false;          // a vocabulary was given
  std::vector<MapObject> objects;      // confirmed
  std::vector<int> detection_objects;  // per dataset detection: its object's index (-1: dynamic or not given)
  bool objects_enabled = false;
  std::vector<MapLandmark> landmarks;  // Mapper::landmarks()
  int min_object_detections = 3;
  RoomUseOptions room_use;  // what the mapper inferred room use with
  std::vector<double> keyframe_ms;
  std::vector<double> loop_ms;            // the part of keyframe_ms spent on loop closure and landmarks
  std::vector<std::size_t> loop_backlog;  // per keyframe, KeyframeReport::loop_backlog
  std::vector<InputWarning> warnings;     // the mapper's, about its input (Mapper::warnings())
  double peak_rss_mb = 0;                 // the process's peak resident memory when the run ended
  OptimizationSummary global;
  double global_seconds = 0;
  double total_seconds = 0;
};

// Every keyframe to the mapper, then its global optimization. progress(done, total) after each keyframe.
MapperRun runMapper(const sim::Dataset& dataset, const MapperOptions& options,
                    const std::function<void(std::size_t, std::size_t)>& progress = {},
                    EvidenceSource evidence = DynamicEvidence::Detector,
                    const std::vector<FaultInjection>& faults = {});

}  // namespace strata::eval
