#include "strata/eval/sensor_faults.h"

#include <charconv>

#include "strata/core/angles.h"
#include "strata/core/enum_names.h"
#include "strata/core/errors.h"

namespace strata::eval {
namespace {

constexpr NameTable<SensorFault, 8> kFaultNames{{{SensorFault::DroppedScans, "dropped_scans"},
                                                 {SensorFault::DroppedCameraFrames, "dropped_camera_frames"},
                                                 {SensorFault::OdometrySpike, "odometry_spike"},
                                                 {SensorFault::StuckLidar, "stuck_lidar"},
                                                 {SensorFault::NonFinitePoints, "non_finite_points"},
                                                 {SensorFault::DuplicatedTimestamps, "duplicated_timestamps"},
                                                 {SensorFault::BackwardTimestamps, "backward_timestamps"},
                                                 {SensorFault::SilentDetector, "silent_detector"}}};

std::size_t count(const std::string& text, const std::string& what, const std::string& whole) {
  std::size_t value = 0;
  const char* end = text.data() + text.size();
  const auto [at, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || at != end) {
    throw InvalidArgument("sensor fault '" + whole + "': " + what + " '" + text + "' is not a count");
  }
  return value;
}

}  // namespace

const char* toString(SensorFault fault) { return nameOf(kFaultNames, fault); }
std::optional<SensorFault> sensorFaultNamed(const std::string& name) { return valueNamed(kFaultNames, name); }
std::string sensorFaultNames() { return namesOf(kFaultNames); }

FaultInjection parseFaultInjection(const std::string& text) {
  const std::size_t at = text.find('@');
  if (at == std::string::npos) {
    throw InvalidArgument("sensor fault '" + text + "': expected KIND@FIRST[+COUNT], KIND one of " +
                          sensorFaultNames());
  }
  const std::optional<SensorFault> fault = sensorFaultNamed(text.substr(0, at));
  if (!fault) {
    throw InvalidArgument("sensor fault '" + text + "': no kind '" + text.substr(0, at) + "' (" + sensorFaultNames() +
                          ")");
  }
  const std::string range = text.substr(at + 1);
  const std::size_t plus = range.find('+');
  FaultInjection injection;
  injection.fault = *fault;
  injection.first = count(range.substr(0, plus), "the first keyframe", text);
  injection.count = plus == std::string::npos ? 1 : count(range.substr(plus + 1), "the keyframe count", text);
  if (injection.count == 0) throw InvalidArgument("sensor fault '" + text + "': the count must be at least 1");
  return injection;
}

SE3 odometrySpike() { return SE3(SO3::exp(Vector3(0, 0, deg2rad(10))), Vector3(0, 1, 0)); }

}  // namespace strata::eval
