// simulate(): from a scene description to a dataset with ground truth. Deterministic: the same scene and seed give
// the same dataset bit for bit (per-keyframe random streams are derived from the seed, so threads do not matter).
#pragma once

#include <functional>

#include "strata/sim/dataset.h"
#include "strata/sim/trajectory.h"

namespace strata::sim {

struct Simulation {
  World world;
  std::vector<Keyframe> keyframes;  // building frame
  Dataset dataset;                  // world frame
};

// progress(done, total) is called as keyframes are simulated.
Simulation simulate(const SceneDescription& scene, const std::function<void(std::size_t, std::size_t)>& progress = {});

// The gt revisit rule (docs/sim.md): keyframes i < j on the same floor, at least kRevisitMinFrames and
// kRevisitMinSeconds apart, within kRevisitMaxDistance metres and kRevisitMaxAngleDeg of heading, whose camera
// features share at least kRevisitMinSharedPoints static landmarks.
constexpr int kRevisitMinFrames = 50;
constexpr double kRevisitMinSeconds = 20;
constexpr double kRevisitMaxDistance = 2.0;
constexpr double kRevisitMaxAngleDeg = 30;
constexpr int kRevisitMinSharedPoints = 15;

}  // namespace strata::sim
