// bench/mapper: the mapper on synthetic scenes with each set of layers, and with loop closure, side by side: ATE,
// RPE, wall-plane F1, floors, loop precision and recall with the share of loops within 5 cm and 1 degree, and
// per-keyframe time (median and p99). The loop vocabulary is trained once on another building (simulatedVocabulary).
//
//   mapper [--scene small|office|tower|dynamic|SCENE.yaml ...]   (default: office)
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "strata/core/errors.h"
#include "strata/eval/mapper_scores.h"
#include "strata/eval/vocabularies.h"
#include "strata/sim/simulator.h"

int main(int argc, char** argv) {
  using namespace strata;
  try {
    std::vector<std::string> scenes;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--scene" && i + 1 < argc) scenes.push_back(argv[++i]);
      else throw InvalidArgument("unknown argument " + arg + " (usage: mapper [--scene NAME_OR_YAML ...])");
    }
    if (scenes.empty()) scenes.push_back("office");
    const auto vocabulary = std::make_shared<const Vocabulary>(eval::simulatedVocabulary());
    std::printf("%-10s %-15s %9s %9s %9s %8s %8s %8s %7s %8s %8s %8s %10s %9s %8s\n", "scene", "layers", "keyframes",
                "ATE [m]", "RPE [m]", "ATE/odo", "wall F1", "room F1", "floors", "loop P", "loop R", "5cm/1deg",
                "median ms", "p99 ms", "total s");
    for (const std::string& name : scenes) {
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
