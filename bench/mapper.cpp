// bench/mapper: the mapper on synthetic scenes with each set of layers, side by side: ATE, RPE, wall-plane F1,
// floors, and per-keyframe time (median and p99).
//
//   mapper [--scene small|office|tower|dynamic|SCENE.yaml ...]   (default: office)
#include <cstdio>
#include <string>
#include <vector>

#include "mapper_evaluation.h"
#include "strata/core/errors.h"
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
    std::printf("%-10s %-9s %9s %9s %9s %8s %8s %8s %7s %10s %9s %8s\n", "scene", "layers", "keyframes", "ATE [m]",
                "RPE [m]", "ATE/odo", "wall F1", "room F1", "floors", "median ms", "p99 ms", "total s");
    for (const std::string& name : scenes) {
      const sim::SceneDescription scene = sim::sceneByNameOrPath(name);
      const sim::Dataset d = sim::simulate(scene).dataset;
      for (MapperLayers layers : {MapperLayers::Odometry, MapperLayers::Planes, MapperLayers::Full}) {
        MapperOptions options;
        options.layers = layers;
        const nlohmann::json j = cli::summarize(cli::runMapperOnDataset(d, options), d);
        const double ate = j["ate_rmse"].get<double>(), odo = j["ate_rmse_odometry"].get<double>();
        std::printf("%-10s %-9s %9zu %9.3f %9.3f %8.2f %8.3f %8.3f %4zu/%-2zu %10.1f %9.1f %8.1f\n", scene.name.c_str(),
                    toString(layers), j["keyframes"].get<std::size_t>(), ate, j["rpe_trans"].get<double>(), ate / odo,
                    j["planes_f1"].get<double>(), j["rooms_f1"].get<double>(), j["floors_found"].get<std::size_t>(),
                    j["floors_true"].get<std::size_t>(),
                    j["keyframe_ms_median"].get<double>(), j["keyframe_ms_p99"].get<double>(),
                    j["total_seconds"].get<double>());
        std::fflush(stdout);
      }
    }
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "mapper: %s\n", e.what());
    return 1;
  }
}
