// bench/mapper: the mapper on synthetic scenes with each set of layers, and with loop closure, side by side: ATE,
// RPE, wall-plane F1, floors, loop precision and recall with the share of loops within 5 cm and 1 degree, and
// per-keyframe time (median and p99). The loop vocabulary is trained once on another building (simulatedVocabulary).
//
// --timeline instead runs the default mapper (every layer, loops, objects, landmarks) once per scene and shows how
// its cost grows with the map: the per-keyframe time against the keyframe index (PNG, with a running median), the
// medians over the first 500 keyframes after the first 100 and over the last 500 and their ratio, the p99, the loop
// verification backlog, the global optimization's time, the mapping's total and the peak memory.
//
//   mapper [--scene small|office|tower|dynamic|SCENE.yaml ...] [--timeline] [--png PREFIX]   (default: office)
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plot.h"
#include "strata/core/errors.h"
#include "strata/eval/mapper_scores.h"
#include "strata/eval/vocabularies.h"
#include "strata/sim/simulator.h"

namespace {

using namespace strata;

struct Arguments {
  std::vector<std::string> scenes;
  bool timeline = false;
  std::string png = "mapper";
};

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scene" && i + 1 < argc) a.scenes.push_back(argv[++i]);
    else if (arg == "--timeline") a.timeline = true;
    else if (arg == "--png" && i + 1 < argc) a.png = argv[++i];
    else throw InvalidArgument("unknown argument " + arg + " (usage: mapper [--scene NAME ...] [--timeline] [--png P])");
  }
  if (a.scenes.empty()) a.scenes.push_back("office");
  return a;
}

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The median of ms[first, last).
double medianOver(const std::vector<double>& ms, std::size_t first, std::size_t last) {
  first = std::min(first, ms.size());
  last = std::clamp(last, first, ms.size());
  return medianOf(std::vector<double>(ms.begin() + static_cast<long>(first), ms.begin() + static_cast<long>(last)));
}

void timeline(const std::string& name, const std::shared_ptr<const Vocabulary>& vocabulary, const std::string& png) {
  const sim::SceneDescription scene = sim::sceneByNameOrPath(name);
  const sim::Dataset d = sim::simulate(scene).dataset;
  MapperOptions options;
  options.loops.vocabulary = vocabulary;
  const eval::MapperRun run = eval::runMapper(d, options);
  const eval::MapperScores s = eval::scoreMapperRun(run, d);
  const std::vector<double>& ms = run.keyframe_ms;
  const std::size_t n = ms.size();
  // The first 500 after the first 100 (the map still empty), and the last 500; shorter runs split what they have.
  const std::size_t skip = std::min<std::size_t>(100, n / 10), window = std::min<std::size_t>(500, (n - skip) / 2);
  const double first = medianOver(ms, skip, skip + window), last = medianOver(ms, n - window, n);
  std::printf("%-10s %9zu %10.1f %9.1f %11.1f %11.1f %7.2f %8zu %8.2f %9.2f %9.1f %8.0f\n", name.c_str(), n,
              s.keyframe_ms_median, s.keyframe_ms_p99, first, last, first > 0 ? last / first : 0.0,
              s.loop_backlog_max, s.loop_backlog_mean, s.global_seconds, s.total_seconds, s.peak_rss_mb);
  bench::Series raw{"per keyframe", {}}, running{"median of 51", {}};
  for (std::size_t k = 0; k < n; ++k) {
    raw.points.emplace_back(static_cast<double>(k), ms[k]);
    running.points.emplace_back(static_cast<double>(k), medianOver(ms, k >= 25 ? k - 25 : 0, k + 26));
  }
  const std::string path = png + "_" + scene.name + "_keyframe_ms.png";
  bench::writeLinePlot(path, "Mapper time per keyframe, " + scene.name + " (" + std::to_string(n) + " keyframes)",
                       "keyframe", "ms", {raw, running}, 0, std::max(100.0, 1.2 * s.keyframe_ms_p99));
  std::printf("wrote %s\n", path.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parseArguments(argc, argv);
    const auto vocabulary = std::make_shared<const Vocabulary>(eval::simulatedVocabulary());
    if (args.timeline) {
      std::printf("%-10s %9s %10s %9s %11s %11s %7s %8s %8s %9s %9s %8s\n", "scene", "keyframes", "median ms",
                  "p99 ms", "first500 ms", "last500 ms", "ratio", "backlog", "bkl mean", "global s", "total s",
                  "peak MB");
      for (const std::string& name : args.scenes) timeline(name, vocabulary, args.png);
      return 0;
    }
    std::printf("%-10s %-15s %9s %9s %9s %8s %8s %8s %7s %8s %8s %8s %10s %9s %8s\n", "scene", "layers", "keyframes",
                "ATE [m]", "RPE [m]", "ATE/odo", "wall F1", "room F1", "floors", "loop P", "loop R", "5cm/1deg",
                "median ms", "p99 ms", "total s");
    for (const std::string& name : args.scenes) {
      const sim::SceneDescription scene = sim::sceneByNameOrPath(name);
      const sim::Dataset d = sim::simulate(scene).dataset;
      const std::vector<std::pair<MapperLayers, bool>> runs{{MapperLayers::Odometry, false},
                                                            {MapperLayers::Planes, false},
                                                            {MapperLayers::Full, false},
                                                            {MapperLayers::Odometry, true},
                                                            {MapperLayers::Full, true}};
      for (const auto& [layers, loops] : runs) {
        MapperOptions options;
        options.layers = layers;
        if (loops) options.loops.vocabulary = vocabulary;
        const eval::MapperScores s = eval::scoreMapperRun(eval::runMapper(d, options), d);
        const eval::TruthScores& t = *s.truth;
        const eval::LoopScores l = t.loops.value_or(eval::LoopScores{0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
        const std::string label = std::string(toString(layers)) + (loops ? "+loops" : "");
        std::printf("%-10s %-15s %9zu %9.3f %9.3f %8.2f %8.3f %8.3f %4zu/%-2zu %8.3f %8.3f %8.3f %10.1f %9.1f %8.1f\n",
                    scene.name.c_str(), label.c_str(), s.keyframes, t.ate_rmse, t.rpe_trans,
                    t.ate_rmse / t.ate_rmse_odometry, t.walls.f1, t.rooms.f1, s.floors_found, t.floors.truth,
                    l.precision, l.recall, l.within_5cm_1deg, s.keyframe_ms_median, s.keyframe_ms_p99, s.total_seconds);
        std::fflush(stdout);
      }
    }
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "mapper: %s\n", e.what());
    return 1;
  }
}
