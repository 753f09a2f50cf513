// bench/sim_loops: the loop detector on a simulated building's camera keyframes, scored against the simulator's
// true revisits (sim::scoreLoops: precision over detected pairs, recall over query keyframes with a revisit).
// The vocabulary is trained on another seed of the same scene (other descriptors, other route), never on the
// sequence it is tested on. Verification is the image-only one (essential matrix at the simulated focal length);
// the metric pose from PnP for the mapper's loop factors is not built yet.
//   sim_loops [--scene NAME] [--seed S] [--words N] [--exclude-recent N]
#include <chrono>
#include <cstdio>
#include <string>

#include "strata/core/errors.h"
#include "strata/place/loop_detector.h"
#include "strata/sim/metrics.h"
#include "strata/sim/simulator.h"

namespace {

using namespace strata;

std::vector<ImageFeatures> framesOf(const sim::Dataset& d) {
  std::vector<ImageFeatures> frames(d.odometry.size());
  std::vector<std::vector<const sim::FeatureObservation*>> by_frame(d.odometry.size());
  for (const sim::FeatureObservation& f : d.features) by_frame[f.keyframe].push_back(&f);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k].width = d.info.camera.width;
    frames[k].height = d.info.camera.height;
    frames[k].descriptors.resize(static_cast<Eigen::Index>(by_frame[k].size()), sim::kDescriptorSize);
    for (std::size_t i = 0; i < by_frame[k].size(); ++i) {
      const sim::FeatureObservation& f = *by_frame[k][i];
      frames[k].keypoints.emplace_back(f.u, f.v);
      for (int j = 0; j < sim::kDescriptorSize; ++j) frames[k].descriptors(static_cast<Eigen::Index>(i), j) = f.descriptor[j];
    }
  }
  return frames;
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string scene = "office";
    std::uint64_t seed = 0;
    int words = 5000, exclude_recent = 50;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (i + 1 >= argc) throw InvalidArgument(arg + " needs a value");
      const std::string value = argv[++i];
      if (arg == "--scene") scene = value;
      else if (arg == "--seed") seed = std::stoull(value);
      else if (arg == "--words") words = std::stoi(value);
      else if (arg == "--exclude-recent") exclude_recent = std::stoi(value);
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
      for (int j = 0; j < sim::kDescriptorSize; ++j) all(static_cast<Eigen::Index>(i), j) = train_data.features[i].descriptor[j];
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
    std::vector<std::pair<int, int>> loops;
    start = std::chrono::steady_clock::now();
    for (const ImageFeatures& frame : framesOf(data)) {
      const auto loop = detector.addFrame(frame);
      if (loop) loops.emplace_back(loop->match, loop->query);
    }
    const sim::LoopScore s = sim::scoreLoops(loops, data.truth->revisits);
    std::printf("%zu keyframes in %.1f s: %zu loops, %zu correct; precision %.3f, recall %.3f (%zu of %zu queries with a revisit)\n",
                data.odometry.size(), since(start), s.detected, s.correct, s.precision, s.recall, s.queries_found,
                s.queries_with_revisit);
    return 0;
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "sim_loops: %s\n", e.what());
    return 1;
  }
}
