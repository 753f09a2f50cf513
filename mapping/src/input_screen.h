// The mapper's first step for each keyframe: sensor faults found and made harmless before any layer sees the data,
// each with a warning (input_warning.h). A real robot's lidar drops scans, sticks and returns NaN; its camera
// drops frames; its clocks repeat and jump back; its detector goes quiet.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "strata/mapping/keyframe_input.h"

namespace strata {

class InputScreen {
 public:
  // The keyframe as the layers may take it; what was wrong goes to `warnings`.
  KeyframeInput screen(const KeyframeInput& input, std::size_t keyframe, std::vector<InputWarning>* warnings);

 private:
  void screenScan(KeyframeInput* input, std::size_t keyframe, std::vector<InputWarning>* warnings);
  void screenCamera(KeyframeInput* input, std::size_t keyframe, std::vector<InputWarning>* warnings);
  void screenTime(const KeyframeInput& input, std::size_t keyframe, std::vector<InputWarning>* warnings);

  std::optional<std::uint64_t> last_scan_hash_;  // of the last keyframe's scan, when it had points
  std::optional<CameraInput> last_camera_;       // intrinsics and mounting, features left out
  std::optional<double> last_time_;              // the latest timestamp given
  std::optional<double> last_detection_time_;    // when the detector last reported something
  bool silence_warned_ = false;                  // for the current silence
};

}  // namespace strata
