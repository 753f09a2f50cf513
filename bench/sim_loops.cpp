// bench/sim_loops: the loop detector on a simulated building's camera keyframes, scored against the simulator's
// true revisits (sim::scoreLoops: precision over detected pairs, recall over query keyframes with a revisit).
// The vocabulary is trained on another seed of the same scene (other descriptors, other route), never on the
// sequence it is tested on. Verification is the image-only one (essential matrix at the simulated focal length),
// then the two-frame metric check; the mapper's own loop closure (docs/place.md) is scored by `strata run`.
//   sim_loops [--scene NAME] [--seed S] [--words N] [--exclude-recent N] [--min-inliers N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "strata/core/angles.h"
#include "strata/core/errors.h"
#include "strata/eval/dataset_adapter.h"
#include "strata/place/loop_detector.h"
#include "strata/place/metric_verification.h"
#include "strata/sim/metrics.h"
#include "strata/sim/simulator.h"

namespace {

using namespace strata;

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string scene = "office";
    std::uint64_t seed = 0;
    int words = 5000, exclude_recent = 50, min_inliers = 30;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (i + 1 >= argc) throw InvalidArgument(arg + " needs a value");
      const std::string value = argv[++i];
      if (arg == "--scene") scene = value;
      else if (arg == "--seed") seed = std::stoull(value);
      else if (arg == "--words") words = std::stoi(value);
      else if (arg == "--exclude-recent") exclude_recent = std::stoi(value);
      else if (arg == "--min-inliers") min_inliers = std::stoi(value);
      else throw InvalidArgument("unknown argument " + arg);
    }
    sim::SceneDescription test = sim::sceneByNameOrPath(scene), training = test;
    if (seed) test.seed = seed;
    training.seed = test.seed + 1000;
    auto start = std::chrono::steady_clock::now();
    const sim::Dataset train_data = sim::simulate(training).dataset;
    const sim::Dataset data = sim::simulate(test).dataset;
    Descriptors all(static_cast<Eigen::Index>(train_data.features.size()), sim::kDescriptorSize);
    for (std::size_t i = 0; i < train_data.features.size(); ++i) {
      for (int j = 0; j < sim::kDescriptorSize; ++j)
        all(static_cast<Eigen::Index>(i), j) = train_data.features[i].descriptor[j];
    }
    KMeansOptions o;
    o.words = words;
    o.iterations = 3;
    Vocabulary vocabulary = trainVocabulary(all, o);
    std::printf("bench/sim_loops: %s seed %llu, vocabulary of %d words from seed %llu's %zu features in %.1f s\n",
                scene.c_str(), static_cast<unsigned long long>(test.seed), words,
                static_cast<unsigned long long>(training.seed), train_data.features.size(), since(start));
    LoopDetectorOptions options;
    options.exclude_recent = exclude_recent;
    options.continuity = 2.0;  // keyframes of a robot: the sweep rule would join the whole route
    options.covisible_tracks = 1000000;
    options.verification.focal = data.info.camera.fx;
    LoopDetector detector(vocabulary, options);
    std::vector<std::pair<int, int>> loops, metric_loops;
    std::vector<double> translation_errors, rotation_errors;
    std::size_t not_revisits = 0, accurate_not_revisits = 0;  // verified loops the ground truth does not list
    const std::vector<ImageFeatures> frames = eval::cameraFrames(data);
    const PinholeCamera camera{data.info.camera.fx, data.info.camera.fy, data.info.camera.cx, data.info.camera.cy};
    auto cameraPose = [&](const std::vector<SE3>& poses, int k) { return poses[k] * data.info.T_body_camera; };
    start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const auto loop = detector.addFrame(frames[k]);
      if (!loop) continue;
      loops.emplace_back(loop->match, loop->query);
      // Metric check: the candidate's points from it and its successor, placed by the dead-reckoned odometry
      // between them (locally accurate), then PnP for the query.
      const int j = loop->match;
      const SE3 T_jn = cameraPose(data.odometry, j).inverse() * cameraPose(data.odometry, j + 1);
      MetricVerificationOptions metric_options;
      metric_options.min_points = metric_options.min_inliers = min_inliers;
      const auto metric = verifyMetric(frames[j], frames[j + 1], T_jn, frames[k], camera, metric_options);
      if (!metric) continue;
      metric_loops.emplace_back(j, loop->query);
      const SE3 truth = cameraPose(data.truth->poses, j).inverse() * cameraPose(data.truth->poses, loop->query);
      const SE3 error = truth.inverse() * metric->T_candidate_query;
      translation_errors.push_back(error.translation().norm());
      rotation_errors.push_back(rad2deg(error.rotation().log().norm()));
      const bool revisit = sim::scoreLoops({{j, loop->query}}, data.truth->revisits).correct == 1;
      if (!revisit) {
        ++not_revisits;
        accurate_not_revisits += translation_errors.back() <= 0.1 && rotation_errors.back() <= 1.0;
      }
    }
    const sim::LoopScore s = sim::scoreLoops(loops, data.truth->revisits);
    std::printf("%zu keyframes in %.1f s\n", data.odometry.size(), since(start));
    std::printf("  BoW + essential matrix: %zu loops, %zu correct; precision %.3f, recall %.3f (%zu of %zu queries)\n",
                s.detected, s.correct, s.precision, s.recall, s.queries_found, s.queries_with_revisit);
    const sim::LoopScore m = sim::scoreLoops(metric_loops, data.truth->revisits);
    std::printf(
        "  + PnP on triangulated points: %zu loops, %zu correct; precision %.3f, recall %.3f (%zu of %zu queries)\n",
        m.detected, m.correct, m.precision, m.recall, m.queries_found, m.queries_with_revisit);
    if (!translation_errors.empty()) {
      auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      std::size_t within = 0;
      for (std::size_t i = 0; i < translation_errors.size(); ++i)
        within += translation_errors[i] <= 0.05 && rotation_errors[i] <= 1.0;
      std::printf("  PnP pose error: median %.3f m, %.2f deg; within 5 cm and 1 deg: %zu of %zu\n",
                  median(translation_errors), median(rotation_errors), within, translation_errors.size());
      std::printf(
          "  verified loops the ground truth does not list as revisits: %zu, of which %zu have a pose within 10 cm "
          "and 1 deg (real re-observations its rule leaves out)\n",
          not_revisits, accurate_not_revisits);
    }
    return 0;
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "sim_loops: %s\n", e.what());
    return 1;
  }
}
