#include "input_screen.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "strata/core/enum_names.h"

namespace strata {
namespace {

constexpr NameTable<InputProblem, 8> kProblemNames{{{InputProblem::NonFinitePoints, "non_finite_points"},
                                                    {InputProblem::NoLidarPoints, "no_lidar_points"},
                                                    {InputProblem::RepeatedScan, "repeated_scan"},
                                                    {InputProblem::MissingCameraFrame, "missing_camera_frame"},
                                                    {InputProblem::RepeatedTimestamp, "repeated_timestamp"},
                                                    {InputProblem::TimestampBackwards, "timestamp_backwards"},
                                                    {InputProblem::SilentDetector, "silent_detector"},
                                                    {InputProblem::OdometryJump, "odometry_jump"}}};

// FNV-1a over the points' bytes: a stuck lidar repeats its scan bit for bit, a working one never does.
std::uint64_t hashOf(const std::vector<Eigen::Vector3f>& points) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const Eigen::Vector3f& p : points) {
    std::uint32_t words[3];
    std::memcpy(words, p.data(), sizeof words);
    for (std::uint32_t w : words) h = (h ^ w) * 1099511628211ULL;
  }
  return h;
}

void warn(std::vector<InputWarning>* warnings, std::size_t keyframe, InputProblem problem, std::string message) {
  warnings->push_back({keyframe, problem, std::move(message)});
}

}  // namespace

const char* toString(InputProblem problem) { return nameOf(kProblemNames, problem); }

KeyframeInput InputScreen::screen(const KeyframeInput& input, std::size_t keyframe,
                                  std::vector<InputWarning>* warnings) {
  KeyframeInput out = input;
  screenScan(&out, keyframe, warnings);
  screenCamera(&out, keyframe, warnings);
  screenTime(out, keyframe, warnings);
  return out;
}

void InputScreen::screenScan(KeyframeInput* input, std::size_t keyframe, std::vector<InputWarning>* warnings) {
  std::vector<Eigen::Vector3f>& scan = input->scan;
  const std::size_t given = scan.size();
  scan.erase(std::remove_if(scan.begin(), scan.end(), [](const Eigen::Vector3f& p) { return !p.allFinite(); }),
             scan.end());
  if (scan.size() < given) {
    warn(warnings, keyframe, InputProblem::NonFinitePoints,
         std::to_string(given - scan.size()) + " of " + std::to_string(given) +
             " lidar points are not finite (NaN or Inf): dropped");
  }
  if (scan.empty()) {
    last_scan_hash_.reset();
    warn(warnings, keyframe, InputProblem::NoLidarPoints, "no lidar points: mapped from odometry and camera only");
    return;
  }
  const std::uint64_t hash = hashOf(scan);
  if (last_scan_hash_ == hash) {
    scan.clear();
    warn(warnings, keyframe, InputProblem::RepeatedScan,
         "the lidar repeated the last keyframe's scan point for point (stuck?): ignored");
    return;  // the hash stays: a lidar stuck for many keyframes repeats the same scan
  }
  last_scan_hash_ = hash;
}

void InputScreen::screenCamera(KeyframeInput* input, std::size_t keyframe, std::vector<InputWarning>* warnings) {
  if (input->camera) {
    last_camera_ = CameraInput{ImageFeatures{}, input->camera->camera, input->camera->T_body_camera, {}};
    last_camera_->features.width = input->camera->features.width;
    last_camera_->features.height = input->camera->features.height;
    last_camera_->features.descriptors.resize(0, input->camera->features.descriptors.cols());
    last_camera_->features.kind = input->camera->features.kind;
    return;
  }
  if (!last_camera_) return;  // a robot without a camera
  input->camera = last_camera_;
  warn(warnings, keyframe, InputProblem::MissingCameraFrame,
       "no camera frame after keyframes with one: an empty frame stands in (no features, no loop)");
}

void InputScreen::screenTime(const KeyframeInput& input, std::size_t keyframe, std::vector<InputWarning>* warnings) {
  if (!input.timestamp) return;
  const double t = *input.timestamp;
  if (last_time_ && t == *last_time_) {
    warn(warnings, keyframe, InputProblem::RepeatedTimestamp,
         "the same timestamp as the keyframe before (" + std::to_string(t) + " s)");
  } else if (last_time_ && t < *last_time_) {
    warn(warnings, keyframe, InputProblem::TimestampBackwards,
         "timestamp " + std::to_string(t) + " s is before the keyframe before's " + std::to_string(*last_time_) +
             " s: kept in the order given");
  }
  last_time_ = std::max(t, last_time_.value_or(t));
  if (!input.objects.empty()) {
    last_detection_time_ = *last_time_;
    silence_warned_ = false;
  } else if (last_detection_time_ && !silence_warned_ &&
             *last_time_ - *last_detection_time_ >= kSilentDetectorSeconds) {
    silence_warned_ = true;
    warn(warnings, keyframe, InputProblem::SilentDetector,
         "no detections for " + std::to_string(static_cast<int>(*last_time_ - *last_detection_time_)) +
             " s after the detector had reported objects");
  }
}

}  // namespace strata
