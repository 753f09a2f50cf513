// bench/objects: the object layer on synthetic scenes (default detector: misses, false positives, class
// confusion), Dirichlet-process association against the nearest-neighbour baseline in the same run — ARI, object
// count error, rooms holding the right objects — over several seeds of each scene (other buildings of the same
// layout), and the ratio of their ARIs. Loops off: association does not need them.
//
//   objects [--scene small|office|tower|dynamic|SCENE.yaml ...] [--seeds N]   (default: office and tower, 1 seed)
#include <cstdio>
#include <string>
#include <vector>

#include "strata/core/errors.h"
#include "strata/graph/linear_algebra_threads.h"
#include "strata/eval/mapper_scores.h"
#include "strata/sim/simulator.h"

namespace {

struct Scores {
  double ari = 0, count_error = 0;
  std::size_t found = 0, truth = 0, rooms_correct = 0, rooms_true = 0;
};

Scores score(const strata::sim::Dataset& d, strata::ObjectAssociation association) {
  strata::MapperOptions options;
  options.objects.association = association;
  const strata::eval::ObjectScores o =
      *strata::eval::scoreMapperRun(strata::eval::runMapper(d, options), d).truth->objects;
  return {o.ari, o.count_error, o.found, o.truth, o.rooms_correct, o.rooms_truth};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace strata;
  try {
    setLinearAlgebraThreads(1);  // as the strata tool runs
    std::vector<std::string> scenes;
    int seeds = 1;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--scene" && i + 1 < argc) scenes.push_back(argv[++i]);
      else if (arg == "--seeds" && i + 1 < argc) seeds = std::stoi(argv[++i]);
      else
        throw InvalidArgument("unknown argument " + arg + " (usage: objects [--scene NAME_OR_YAML ...] [--seeds N])");
    }
    if (scenes.empty()) scenes = {"office", "tower"};
    std::printf("%-10s %6s %-8s %8s %8s %8s %8s %11s\n", "scene", "seed", "assoc", "found", "true", "count err", "ARI",
                "rooms ok");
    for (const std::string& name : scenes) {
      for (int s = 0; s < seeds; ++s) {
        sim::SceneDescription scene = sim::sceneByNameOrPath(name);
        scene.seed += static_cast<std::uint64_t>(s);
        const sim::Dataset d = sim::simulate(scene).dataset;
        const Scores dp = score(d, ObjectAssociation::DirichletProcess);
        const Scores nn = score(d, ObjectAssociation::NearestNeighbour);
        for (const auto& [label, x] : {std::pair<const char*, const Scores&>{"dp", dp}, {"nearest", nn}}) {
          std::printf("%-10s %6llu %-8s %8zu %8zu %8.3f %8.3f %6zu/%-4zu\n", scene.name.c_str(),
                      static_cast<unsigned long long>(scene.seed), label, x.found, x.truth, x.count_error, x.ari,
                      x.rooms_correct, x.rooms_true);
        }
        std::printf("%-10s %6llu ARI dp/nearest %.3f, count error dp %.3f vs nearest %.3f\n", scene.name.c_str(),
                    static_cast<unsigned long long>(scene.seed), dp.ari / nn.ari, dp.count_error, nn.count_error);
        std::fflush(stdout);
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "objects: %s\n", e.what());
    return 1;
  }
}
