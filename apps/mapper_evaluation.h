// Running the Mapper over a dataset and scoring it against the dataset's ground truth; shared by `strata run` and
// bench/mapper (internal to the tools: the library's mapper never depends on sim/).
#pragma once

#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "strata/mapping/mapper.h"
#include "strata/place/vocabulary.h"
#include "strata/sim/dataset.h"

namespace strata::cli {

struct MapperRun {
  std::vector<SE3> poses;
  std::vector<MapPlane> planes;
  std::vector<MapFloor> floors;
  SceneGraph scene;  // the map as the mapper left it
  std::vector<MapLoop> loops;
  bool loops_enabled = false;  // a vocabulary was given
  std::vector<MapObject> objects;      // confirmed
  std::vector<int> detection_objects;  // per dataset detection: its object's index (-1: dynamic or not given)
  bool objects_enabled = false;
  std::vector<double> keyframe_ms;
  std::vector<double> loop_ms;  // the part of keyframe_ms spent on loop closure
  OptimizationSummary global;
  double global_seconds = 0;
  double total_seconds = 0;
};

// The dataset's camera features, one frame per keyframe.
std::vector<ImageFeatures> cameraFrames(const sim::Dataset& dataset);
// Where the features' dynamic probabilities come from. Detector: the feature's detection box's confidence when the
// box's class is dynamic (isDynamicClass; options.class_names must be the dataset's), else 0. GroundTruth: 1 for a
// feature on a person, 0 for any other: what a perfect segmentation would give.
enum class DynamicEvidence { Detector, GroundTruth };

// Per keyframe and feature (in cameraFrames' order), the probability that it lies on something dynamic. Throws
// InvalidArgument for GroundTruth on a dataset without ground truth.
std::vector<std::vector<double>> dynamicProbabilities(const sim::Dataset& dataset, const MapperOptions& options,
                                                      DynamicEvidence evidence = DynamicEvidence::Detector);

// A vocabulary for simulated datasets, trained on the camera features of a building no built-in scene drives
// (the office layout at seed 1001; its appearance prototypes are that seed's, as a real vocabulary comes from other
// images than the ones it indexes), idf over its keyframes. Deterministic.
Vocabulary simulatedVocabulary(int words = 3000);

// k-means (3 Lloyd iterations) on the camera features of every keyframe_stride-th keyframe, idf over all of them.
Vocabulary vocabularyFromDataset(const sim::Dataset& dataset, int words, int keyframe_stride = 1);

// progress(done, total) after each keyframe. The keyframes carry the camera features when options.vocabulary is
// set, with their dynamic probabilities from `evidence`.
MapperRun runMapperOnDataset(const sim::Dataset& dataset, const MapperOptions& options,
                             const std::function<void(std::size_t, std::size_t)>& progress = {},
                             DynamicEvidence evidence = DynamicEvidence::Detector);

// The odometry information between two keyframes from the dataset's noise model (g2o's error: the rotation part is
// about half the angle, hence 4 / sigma^2).
Matrix6 odometryInformation(const sim::DatasetInfo& info, const SE3& delta);

// keyframes, map_planes, rooms_found, floors_found, keyframe_ms_median / _p99, global_seconds, total_seconds, and
// with ground truth: ate_rmse, ate_rmse_odometry, rpe_trans, planes_* (walls), horizontal_* (floors and ceilings),
// rooms_* (rooms and corridors), floors_true, floors_precision / _recall / _f1 (by elevation), and loops_found,
// loops_true (keyframes with a true revisit), loop_precision, loop_recall (sim::scoreLoops, a loop between keyframes
// that see the same place counting as correct), loop_translation_error_median / _max [m],
// loop_rotation_error_median / _max [deg], loops_within_5cm_1deg (share of the loops), and with objects:
// objects_found (confirmed), objects_true (true objects with at least min_object_detections detections),
// object_count_error, object_ari (over the detections of static objects and false positives, each false positive
// its own true object; a detection taken for dynamic is its own object), object_detections (their count),
// object_rooms_true (true rooms with such objects) and object_rooms_correct (those whose map room holds objects of
// exactly the same classes, SceneGraph::objectsIn).
nlohmann::json summarize(const MapperRun& run, const sim::Dataset& dataset, int min_object_detections = 3);

double percentile(std::vector<double> values, double q);

}  // namespace strata::cli
