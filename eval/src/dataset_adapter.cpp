#include "strata/eval/dataset_adapter.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata::eval {
namespace {

// The dataset's detections per keyframe, as indices.
std::vector<std::vector<std::size_t>> detectionsByKeyframe(const sim::Dataset& d) {
  std::vector<std::vector<std::size_t>> out(d.odometry.size());
  for (std::size_t i = 0; i < d.detections.size(); ++i) {
    if (d.detections[i].keyframe >= out.size()) {
      throw InvalidArgument("detection " + std::to_string(i) + " names keyframe " +
                            std::to_string(d.detections[i].keyframe) + " of " + std::to_string(out.size()));
    }
    out[d.detections[i].keyframe].push_back(i);
  }
  return out;
}

ImageFeatures imageFeatures(const std::vector<const sim::FeatureObservation*>& features, const sim::DatasetInfo& info) {
  ImageFeatures frame;
  frame.width = info.camera.width;
  frame.height = info.camera.height;
  frame.descriptors.resize(static_cast<Eigen::Index>(features.size()), sim::kDescriptorSize);
  for (std::size_t i = 0; i < features.size(); ++i) {
    const sim::FeatureObservation& f = *features[i];
    frame.keypoints.emplace_back(f.u, f.v);
    for (int j = 0; j < sim::kDescriptorSize; ++j) frame.descriptors(static_cast<Eigen::Index>(i), j) = f.descriptor[j];
  }
  return frame;
}

// Per ground-truth landmark, whether it lies on a person (GroundTruth), or whether it is one of the static ones
// drawn (Placebo).
std::map<std::int64_t, bool> evidenceByLandmark(const sim::Dataset& d, EvidenceSource evidence) {
  if (!d.truth) throw InvalidArgument("dynamic probabilities from the ground truth: the dataset has none");
  std::map<std::int64_t, bool> on_person;
  for (const sim::GroundTruth::Landmark& l : d.truth->landmarks) on_person[l.id] = l.person >= 0;
  if (evidence.kind != DynamicEvidence::Placebo) return on_person;
  double people = 0, all = 0;
  for (const sim::FeatureObservation& f : d.features) {
    const auto it = on_person.find(f.landmark);
    people += it != on_person.end() && it->second;
    ++all;
  }
  const double share = all > people ? people / (all - people) : 0;  // of the static features
  // Draw 0 hashes the landmark's id alone (the placebo before it had draws); each other draw salts the id.
  const std::uint64_t salt = evidence.placebo_draw == 0 ? 0 : splitMix64(evidence.placebo_draw);
  std::map<std::int64_t, bool> drawn;
  for (const auto& [id, person] : on_person) {
    const double u = static_cast<double>(splitMix64(static_cast<std::uint64_t>(id) ^ salt) >> 11) * 0x1.0p-53;
    drawn[id] = !person && u < share;
  }
  return drawn;
}

// One feature's probability of lying on something dynamic: its landmark's evidence (on_person given), else the
// detector's confidence in the dynamic box it falls in.
double dynamicProbability(const sim::FeatureObservation& f, const ObjectLayerOptions& objects,
                          const std::map<std::int64_t, bool>* on_person) {
  if (on_person) {
    const auto it = on_person->find(f.landmark);
    return it != on_person->end() && it->second ? 1.0 : 0.0;
  }
  const bool dynamic = f.semantic_class >= 0 && isDynamicClass(objects, static_cast<std::size_t>(f.semantic_class));
  return dynamic ? f.semantic_probability : 0.0;
}

}  // namespace

DatasetAdapter::DatasetAdapter(const sim::Dataset& dataset, const MapperOptions& options, EvidenceSource evidence,
                               std::vector<FaultInjection> faults)
    : dataset_(dataset), options_(options), detections_(detectionsByKeyframe(dataset)), faults_(std::move(faults)) {
  if (dataset.odometry.empty()) throw InvalidArgument("the dataset has no keyframes");
  // The camera's pixel noise from the dataset's sensor model, as the odometry's information is.
  if (dataset.info.pixel_noise > 0) {
    options_.loops.closer.verification.pixel_sigma = options_.landmarks.pixel_sigma = dataset.info.pixel_noise;
  }
  options_.objects.class_names = dataset.info.class_names;
  // The oracle's and the placebo's evidence are theirs alone: not the detector's people too.
  if (evidence.kind != DynamicEvidence::Detector) {
    on_person_ = evidenceByLandmark(dataset, evidence);
    options_.landmarks.person_sightings = false;
  }
  // Each keyframe's features are copied out of the dataset when it is asked for: the mapper keeps its own.
  if (options_.loops.vocabulary) features_ = featuresByKeyframe(dataset);
  if (options_.objects.association != ObjectAssociation::None) {
    for (const auto& in_keyframe : detections_) {
      detection_order_.insert(detection_order_.end(), in_keyframe.begin(), in_keyframe.end());
    }
  }
}

KeyframeInput DatasetAdapter::keyframe(std::size_t k) const {
  const sim::Dataset& d = dataset_;
  KeyframeInput in;
  if (k > 0) {
    in.odometry = d.odometry[k - 1].between(d.odometry[k]);
    in.odometry_information = odometryInformation(d.info, in.odometry);
  }
  in.scan = d.scans.at(k).points;
  in.T_body_lidar = d.info.T_body_lidar;
  if (!features_.empty()) {
    const sim::PinholeIntrinsics& c = d.info.camera;
    std::vector<double> dynamic;
    for (const sim::FeatureObservation* f : features_[k]) {
      dynamic.push_back(dynamicProbability(*f, options_.objects, on_person_ ? &*on_person_ : nullptr));
    }
    in.camera = CameraInput{imageFeatures(features_[k], d.info), PinholeCamera{c.fx, c.fy, c.cx, c.cy},
                            d.info.T_body_camera, std::move(dynamic)};
  }
  if (options_.objects.association != ObjectAssociation::None) {
    for (std::size_t i : detections_[k]) in.objects.push_back(objectMeasurement(d.info, d.detections[i]));
  }
  if (k < d.timestamps.size()) in.timestamp = d.timestamps[k];
  applyFaults(k, &in);
  return in;
}

void DatasetAdapter::applyFaults(std::size_t k, KeyframeInput* in) const {
  for (const FaultInjection& f : faults_) {
    if (k < f.first || k - f.first >= f.count) continue;
    // The time before the run: a clock stuck there, or going back from it a tenth of a second per keyframe.
    const std::optional<double> before = f.first > 0 && f.first - 1 < dataset_.timestamps.size()
                                             ? std::optional<double>(dataset_.timestamps[f.first - 1])
                                             : std::nullopt;
    switch (f.fault) {
      case SensorFault::DroppedScans: in->scan.clear(); break;
      case SensorFault::DroppedCameraFrames: in->camera.reset(); break;
      case SensorFault::OdometrySpike:
        if (k == f.first && k > 0) in->odometry = in->odometry * odometrySpike();
        break;
      case SensorFault::StuckLidar:
        if (f.first > 0) in->scan = dataset_.scans.at(f.first - 1).points;
        break;
      case SensorFault::NonFinitePoints:
        for (std::size_t i = 0; i < in->scan.size(); i += 10) in->scan[i].x() = std::numeric_limits<float>::quiet_NaN();
        for (std::size_t i = 5; i < in->scan.size(); i += 10) in->scan[i].z() = std::numeric_limits<float>::infinity();
        break;
      case SensorFault::DuplicatedTimestamps:
        if (before) in->timestamp = before;
        break;
      case SensorFault::BackwardTimestamps:
        if (before) in->timestamp = *before - 0.1 * static_cast<double>(k - f.first + 1);
        break;
      case SensorFault::SilentDetector: in->objects.clear(); break;
    }
  }
}

// In the dataset's order; features of keyframes it does not have are left out.
std::vector<std::vector<const sim::FeatureObservation*>> featuresByKeyframe(const sim::Dataset& d) {
  std::vector<std::vector<const sim::FeatureObservation*>> out(d.odometry.size());
  for (const sim::FeatureObservation& f : d.features) {
    if (f.keyframe < out.size()) out[f.keyframe].push_back(&f);
  }
  return out;
}

Matrix6 odometryInformation(const sim::DatasetInfo& info, const SE3& delta) {
  const double d = delta.translation().norm();
  const double st = std::max(info.odometry_min_translation_noise, info.odometry_translation_noise * d);
  const double sr = std::max(info.odometry_min_rotation_noise, info.odometry_rotation_noise * d);
  Matrix6 information = Matrix6::Zero();
  information.diagonal() << Vector3::Constant(1 / (st * st)), Vector3::Constant(4 / (sr * sr));
  return information;
}

ObjectMeasurement objectMeasurement(const sim::DatasetInfo& info, const sim::Detection& det) {
  constexpr double kDefaultNoisePerMetre = 0.05, kMinSigma = 0.02;
  const double per_metre = info.detection_position_noise > 0 ? info.detection_position_noise : kDefaultNoisePerMetre;
  const double sigma = std::max(kMinSigma, per_metre * det.position.norm());
  ObjectMeasurement m;
  m.position = info.T_body_camera * det.position;
  m.covariance = sigma * sigma * Matrix3::Identity();  // isotropic: the same in any frame
  m.size = info.T_body_camera.rotation().matrix().cwiseAbs() * det.size;
  m.probabilities = det.probabilities;
  return m;
}

std::vector<ImageFeatures> cameraFrames(const sim::Dataset& d) {
  std::vector<ImageFeatures> frames;
  for (const auto& features : featuresByKeyframe(d)) frames.push_back(imageFeatures(features, d.info));
  return frames;
}

std::vector<std::vector<double>> dynamicProbabilities(const sim::Dataset& d, const ObjectLayerOptions& objects,
                                                      EvidenceSource evidence) {
  std::optional<std::map<std::int64_t, bool>> on_person;
  if (evidence.kind != DynamicEvidence::Detector) on_person = evidenceByLandmark(d, evidence);
  std::vector<std::vector<double>> out;
  for (const auto& features : featuresByKeyframe(d)) {
    out.emplace_back();
    for (const sim::FeatureObservation* f : features) {
      out.back().push_back(dynamicProbability(*f, objects, on_person ? &*on_person : nullptr));
    }
  }
  return out;
}

}  // namespace strata::eval
