#include "run_command.h"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "map_plan.h"
#include "strata/io/scene_graph_dot.h"
#include "strata/io/scene_graph_json.h"

#include "mapper_evaluation.h"
#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"
#include "strata/mapping/mapper.h"
#include "strata/place/vocabulary_io.h"
#include "strata/sim/dataset.h"
#include "strata/sim/simulator.h"

namespace strata::cli {
namespace {

bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

sim::Dataset loadDataset(const std::string& input) {
  if (isDirectory(input)) return sim::readDataset(input);
  return sim::simulate(sim::sceneByNameOrPath(input)).dataset;
}

}  // namespace

void addRunCommand(CLI::App& app, RunArguments& args) {
  CLI::App* cmd = app.add_subcommand("run", "Run the mapper on a scene (small, office, tower, dynamic, SCENE.yaml) or a dataset directory");
  cmd->add_option("input", args.input, "Built-in scene, scene YAML file or dataset directory")->required();
  cmd->add_option("-o,--output", args.output, "Directory for the estimated trajectory and map");
  cmd->add_option("--layers", args.layers, "What the mapper uses: odometry, planes, or full (planes and floors)")
      ->check(CLI::IsMember({"odometry", "planes", "full"}));
  cmd->add_option("--loops", args.loops, "Loop closure from the camera features: on or off")->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--vocab", args.vocabulary,
                  "Vocabulary for loop closure (strata vocab train); default: one trained on another simulated building");
  cmd->add_option("--association", args.association,
                  "Object data association: dp (Dirichlet process), nearest (nearest-neighbour gating) or none")
      ->check(CLI::IsMember({"dp", "nearest", "none"}));
  cmd->add_option("--semantic-weights", args.semantic_weights,
                  "Weigh camera observations by how likely they lie on a person: on, off, or truth (the simulator's "
                  "ground truth as the probabilities, as a perfect segmentation would give them)")
      ->check(CLI::IsMember({"on", "off", "truth"}));
  cmd->add_option("--landmarks", args.landmarks, "Landmarks from the loop closer's feature tracks in the map: on or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_flag("--json", args.json, "Print one JSON summary object as the last line of standard output");
}

int runMapper(const RunArguments& args) {
  const auto start = std::chrono::steady_clock::now();
  const sim::Dataset d = loadDataset(args.input);
  const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (d.odometry.empty()) throw InvalidArgument(args.input + ": the dataset has no keyframes");
  MapperOptions options;
  options.layers = parseMapperLayers(args.layers);
  options.association = parseObjectAssociation(args.association);
  options.semantic_weights = args.semantic_weights != "off";
  const DynamicEvidence evidence = args.semantic_weights == "truth" ? DynamicEvidence::GroundTruth : DynamicEvidence::Detector;
  if (evidence == DynamicEvidence::GroundTruth && !d.truth) {
    throw InvalidArgument(args.input + ": --semantic-weights truth needs a dataset with ground truth");
  }
  options.landmarks = args.landmarks == "on";
  const bool tty = ::isatty(STDERR_FILENO);
  if (args.loops == "on" && !d.features.empty()) {
    const auto vocabulary_start = std::chrono::steady_clock::now();
    options.vocabulary = std::make_shared<const Vocabulary>(args.vocabulary.empty() ? simulatedVocabulary()
                                                                                    : loadVocabulary(args.vocabulary));
    std::fprintf(stderr, "  vocabulary of %ld words %s in %.1f s\n", static_cast<long>(options.vocabulary->words.rows()),
                 args.vocabulary.empty() ? "trained on another simulated building" : "loaded",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - vocabulary_start).count());
  }
  const MapperRun run = runMapperOnDataset(d, options, [&](std::size_t done, std::size_t total) {
    if (tty && (done % 25 == 0 || done == total)) std::fprintf(stderr, "\r  keyframe %zu/%zu", done, total);
  }, evidence);
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  nlohmann::json j = summarize(run, d);
  j["input"] = args.input;
  j["layers"] = args.layers;
  j["association"] = args.association;
  j["semantic_weights"] = args.semantic_weights;
  j["landmarks"] = options.landmarks;
  j["loops"] = options.vocabulary != nullptr;
  j["load_seconds"] = load_seconds;
  if (!args.output.empty()) {
    ::mkdir(args.output.c_str(), 0755);
    sim::writeTum(args.output + "/trajectory.tum", d.timestamps, run.poses);
    nlohmann::json map = nlohmann::json::array();
    for (const MapPlane& p : run.planes) {
      map.push_back({{"key", p.key.toString()}, {"kind", toString(p.kind)}, {"floor", p.floor}, {"observations", p.observations},
                     {"normal", {p.plane.normal().x(), p.plane.normal().y(), p.plane.normal().z()}}, {"d", p.plane.distance()},
                     {"extent_min", {p.extent_min.x(), p.extent_min.y(), p.extent_min.z()}},
                     {"extent_max", {p.extent_max.x(), p.extent_max.y(), p.extent_max.z()}}});
    }
    writeFileAtomically(args.output + "/planes.json", [&](std::ostream& out) { out << map.dump(1) << "\n"; });
    nlohmann::json loops = nlohmann::json::array();
    for (const MapLoop& l : run.loops) {
      const Matrix6 covariance = l.information.inverse();
      const Vector3 t = l.T_match_query.translation(), r = l.T_match_query.rotation().log();
      loops.push_back({{"match", l.match}, {"query", l.query}, {"score", l.score}, {"inliers", l.inliers},
                       {"rms_reprojection_px", l.rms_reprojection},
                       {"verified_by", l.from_query_side ? "query side" : "match side"}, {"translation", {t.x(), t.y(), t.z()}},
                       {"rotation_vector", {r.x(), r.y(), r.z()}},
                       {"sigma_translation_m", std::sqrt(covariance.topLeftCorner<3, 3>().trace())},
                       {"sigma_rotation_deg", std::sqrt(covariance.bottomRightCorner<3, 3>().trace()) * 180 / M_PI}});
    }
    writeFileAtomically(args.output + "/loops.json", [&](std::ostream& out) { out << loops.dump(1) << "\n"; });
    saveSceneGraph(run.scene, args.output + "/scene_graph.json");
    writeSceneGraphDot(args.output + "/scene_graph.dot", run.scene);
    writeMapPlans(run.scene, args.output);
    j["output"] = args.output;
  }
  std::printf("strata run: %s, layers %s\n", args.input.c_str(), args.layers.c_str());
  std::printf("  %zu keyframes, %zu planes in the map, %zu rooms and corridors, %zu stairwells, %zu doors, %zu floors\n",
              run.poses.size(), run.planes.size(), j["rooms_found"].get<std::size_t>(),
              j["stairwells_found"].get<std::size_t>(), run.scene.doors().size(), run.floors.size());
  if (d.truth) {
    std::printf("  ATE %.3f m (odometry alone %.3f m), RPE %.3f m\n", j["ate_rmse"].get<double>(),
                j["ate_rmse_odometry"].get<double>(), j["rpe_trans"].get<double>());
    std::printf("  wall planes: %zu found, %zu true, precision %.3f, recall %.3f, F1 %.3f\n",
                j["planes_found"].get<std::size_t>(), j["planes_true"].get<std::size_t>(),
                j["planes_precision"].get<double>(), j["planes_recall"].get<double>(), j["planes_f1"].get<double>());
    std::printf("  floors and ceilings: %zu found, %zu true, F1 %.3f; floors (by elevation): %zu of %zu, F1 %.3f\n",
                j["horizontal_found"].get<std::size_t>(), j["horizontal_true"].get<std::size_t>(),
                j["horizontal_f1"].get<double>(), run.floors.size(), d.truth->floors.size(), j["floors_f1"].get<double>());
  }
  if (d.truth) {
    std::printf("  rooms (and corridors): %zu found, %zu true, precision %.3f, recall %.3f, F1 %.3f\n",
                j["rooms_found"].get<std::size_t>(), j["rooms_true"].get<std::size_t>(), j["rooms_precision"].get<double>(),
                j["rooms_recall"].get<double>(), j["rooms_f1"].get<double>());
    if (j.contains("loops_found")) {
      std::printf("  loops: %zu found, %zu keyframes with a true revisit; precision %.3f, recall %.3f; pose error median "
                  "%.3f m %.2f deg, max %.3f m %.2f deg, %.1f%% within 5 cm and 1 deg\n",
                  j["loops_found"].get<std::size_t>(), j["loops_true"].get<std::size_t>(), j["loop_precision"].get<double>(),
                  j["loop_recall"].get<double>(), j["loop_translation_error_median"].get<double>(),
                  j["loop_rotation_error_median"].get<double>(), j["loop_translation_error_max"].get<double>(),
                  j["loop_rotation_error_max"].get<double>(), 100 * j["loops_within_5cm_1deg"].get<double>());
    }
    if (j.contains("objects_found")) {
      std::printf("  objects (%s): %zu found, %zu true, count error %.3f, ARI %.3f over %zu detections; rooms with the "
                  "right objects %zu of %zu\n",
                  args.association.c_str(), j["objects_found"].get<std::size_t>(), j["objects_true"].get<std::size_t>(),
                  j["object_count_error"].get<double>(), j["object_ari"].get<double>(),
                  j["object_detections"].get<std::size_t>(), j["object_rooms_correct"].get<std::size_t>(),
                  j["object_rooms_true"].get<std::size_t>());
    }
  }
  std::printf("  per keyframe: median %.1f ms, p99 %.1f ms (loop closure %.1f / %.1f); global optimization %.2f s (%d "
              "iterations); total %.2f s\n",
              j["keyframe_ms_median"].get<double>(), j["keyframe_ms_p99"].get<double>(), j["loop_ms_median"].get<double>(),
              j["loop_ms_p99"].get<double>(), run.global_seconds,
              run.global.iterations, run.total_seconds);
  if (!args.output.empty()) {
    std::printf("  wrote %s/{scene_graph.json, scene_graph.dot, map_floor_*.png, trajectory.tum, planes.json, loops.json}\n",
                args.output.c_str());
  }
  if (args.json) std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace strata::cli
