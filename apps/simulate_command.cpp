#include "simulate_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "strata/core/errors.h"
#include "strata/sim/dataset.h"
#include "strata/sim/render.h"
#include "strata/sim/simulator.h"

namespace strata::cli {


int runSimulate(const SimulateArguments& args) {
  using namespace strata::sim;
  if (args.print_scene) {
    std::cout << builtinSceneYaml(args.scene);
    return 0;
  }
  if (args.output.empty()) throw InvalidArgument("simulate needs -o DIR");
  SceneDescription scene = sceneByNameOrPath(args.scene);
  if (args.seed) scene.seed = *args.seed;
  const bool tty = ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  const Simulation s = simulate(scene, [&](std::size_t done, std::size_t total) {
    if (tty && (done % 50 == 0 || done == total)) std::fprintf(stderr, "\r  simulating keyframe %zu/%zu", done, total);
  });
  if (tty) std::fprintf(stderr, "\r%50s\r", "");
  const double sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writeDataset(args.output, s.dataset);
  std::vector<std::string> plans;
  if (args.render) plans = renderFloorPlans(s, args.output);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const GroundTruth& g = *s.dataset.truth;
  std::size_t rooms = 0, points = 0;
  for (const auto& r : g.rooms) rooms += r.type == "room";
  for (const auto& scan : s.dataset.scans) points += scan.points.size();
  nlohmann::json j;
  j["scene"] = scene.name;
  j["seed"] = scene.seed;
  j["output"] = args.output;
  j["floors"] = g.floors.size();
  j["rooms"] = rooms;
  j["corridors_and_stairs"] = g.rooms.size() - rooms;
  j["planes"] = g.planes.size();
  j["objects"] = g.objects.size();
  j["people"] = g.people.size();
  j["keyframes"] = s.dataset.timestamps.size();
  j["duration_seconds"] = s.dataset.timestamps.empty() ? 0.0 : s.dataset.timestamps.back();
  j["lidar_points"] = points;
  j["features"] = s.dataset.features.size();
  j["landmarks"] = g.landmarks.size();
  j["detections"] = s.dataset.detections.size();
  j["revisits"] = g.revisits.size();
  j["simulate_seconds"] = sim_seconds;
  j["total_seconds"] = total;
  j["floor_plans"] = plans;
  std::printf("strata simulate: %s (seed %llu) -> %s\n", scene.name.c_str(),
              static_cast<unsigned long long>(scene.seed), args.output.c_str());
  std::printf("  %zu floors, %zu rooms (+%zu corridors and stairwells), %zu planes, %zu objects, %zu people\n",
              g.floors.size(), rooms, g.rooms.size() - rooms, g.planes.size(), g.objects.size(), g.people.size());
  std::printf("  %zu keyframes over %.0f s; %zu lidar points, %zu camera features of %zu landmarks, %zu detections\n",
              s.dataset.timestamps.size(), j["duration_seconds"].get<double>(), points, s.dataset.features.size(),
              g.landmarks.size(), s.dataset.detections.size());
  std::printf("  %zu true revisit pairs; simulated in %.2f s, %.2f s with writing\n", g.revisits.size(), sim_seconds,
              total);
  for (const std::string& p : plans) std::printf("  wrote %s\n", p.c_str());
  if (args.json) std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace strata::cli
