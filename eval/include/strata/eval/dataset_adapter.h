// A dataset (simulated or recorded in Strata's dataset format) as the mapper's input, keyframe by keyframe, with the
// dataset's own sensor models: the odometry's information from its noise model, each detection's covariance from
// the detector's noise, the camera's pixel noise for the loop closer and the landmarks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "strata/eval/sensor_faults.h"
#include "strata/mapping/keyframe_input.h"
#include "strata/mapping/mapper_options.h"
#include "strata/sim/dataset.h"

namespace strata::eval {

// Where the features' dynamic probabilities come from. Detector: the feature's detection box's confidence when the
// box's class is dynamic (isDynamicClass), else 0 (and the mapper's own evidence, such as its person sightings).
// GroundTruth: 1 for a feature on a person, 0 for any other: what a perfect segmentation would give, alone.
// Placebo: 1 for the features of static points drawn at random (by landmark, as many features as lie on people),
// 0 for any other: how much a map moves when as much is taken out of it at random, the noise floor of the others.
enum class DynamicEvidence { Detector, GroundTruth, Placebo };

// The evidence, and for the placebo which of its draws: each draw takes another random set of static points out
// (draw 0 the benchmark's first), so that several draws show how far chance moves one map, not one sample of it.
struct EvidenceSource {
  EvidenceSource(DynamicEvidence evidence = DynamicEvidence::Detector, std::uint64_t draw = 0)  // NOLINT: implicit
      : kind(evidence), placebo_draw(draw) {}
  DynamicEvidence kind;
  std::uint64_t placebo_draw;
};

class DatasetAdapter {
 public:
  // The keyframes carry the camera features when options.loops.vocabulary is set (their dynamic probabilities from
  // `evidence`), and the detections unless options.objects.association is None. The dataset must outlive the
  // adapter. Throws InvalidArgument for an empty dataset, GroundTruth or Placebo evidence without ground truth, or a
  // detection of a keyframe the dataset does not have.
  // `faults` are injected into the keyframes as they are asked for (sensor_faults.h; none by default).
  DatasetAdapter(const sim::Dataset& dataset, const MapperOptions& options,
                 EvidenceSource evidence = DynamicEvidence::Detector, std::vector<FaultInjection> faults = {});

  // The options with the dataset's sensor models in (pixel noise, the detector's class names): what the mapper runs
  // with.
  const MapperOptions& mapperOptions() const { return options_; }
  SE3 firstPose() const { return dataset_.odometry.front(); }
  std::size_t keyframes() const { return dataset_.odometry.size(); }
  KeyframeInput keyframe(std::size_t k) const;
  // The dataset's index of each detection the keyframes carry, in the order they give them (Mapper's order).
  const std::vector<std::size_t>& detectionOrder() const { return detection_order_; }

 private:
  void applyFaults(std::size_t k, KeyframeInput* in) const;

  const sim::Dataset& dataset_;
  MapperOptions options_;
  std::vector<std::vector<std::size_t>> detections_;  // per keyframe, dataset indices
  std::vector<std::size_t> detection_order_;
  std::vector<std::vector<const sim::FeatureObservation*>> features_;  // per keyframe, with a vocabulary
  // Per ground-truth landmark, its evidence (GroundTruth and Placebo)
  std::optional<std::map<std::int64_t, bool>> on_person_;
  std::vector<FaultInjection> faults_;
};

// The odometry information between two keyframes from the dataset's noise model (g2o's error: the rotation part is
// about half the angle, hence 4 / sigma^2).
Matrix6 odometryInformation(const sim::DatasetInfo& info, const SE3& delta);

// A detection in the body frame with the dataset's detector noise (sigma per axis growing with range; a default
// when the recording does not say).
ObjectMeasurement objectMeasurement(const sim::DatasetInfo& info, const sim::Detection& detection);

// The dataset's camera features per keyframe, in the order the keyframes give them to the mapper (CameraInput).
std::vector<std::vector<const sim::FeatureObservation*>> featuresByKeyframe(const sim::Dataset& dataset);

// The dataset's camera features, one frame per keyframe.
std::vector<ImageFeatures> cameraFrames(const sim::Dataset& dataset);

// Per keyframe and feature (in cameraFrames' order), the probability that it lies on something dynamic
// (objects.class_names must be the dataset's). Throws InvalidArgument for GroundTruth or Placebo on a dataset without
// ground truth.
std::vector<std::vector<double>> dynamicProbabilities(const sim::Dataset& dataset, const ObjectLayerOptions& objects,
                                                      EvidenceSource evidence = DynamicEvidence::Detector);

}  // namespace strata::eval
