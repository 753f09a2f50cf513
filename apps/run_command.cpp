#include "run_command.h"
#include "map_dataset.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "map_plan.h"
#include "strata/io/scene_graph_dot.h"
#include "strata/io/scene_graph_json.h"
#include "strata/io/scene_graph_viewer.h"
#include "viewer_truth.h"

#include "file_paths.h"
#include "scores_json.h"
#include "strata/core/angles.h"
#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"
#include "strata/eval/mapper_run.h"
#include "strata/eval/mapper_scores.h"
#include "strata/eval/vocabularies.h"
#include "strata/mapping/mapper.h"
#include "strata/place/vocabulary_io.h"
#include "strata/sim/dataset.h"
#include "strata/sim/simulator.h"

namespace strata::cli {
namespace {

sim::Dataset loadDataset(const std::string& input) {
  if (isDirectory(input)) return sim::readDataset(input);
  return sim::simulate(sim::sceneByNameOrPath(input)).dataset;
}

}  // namespace

namespace {

MapperOptions mapperOptions(const RunArguments& args, const sim::Dataset& d) {
  MapperOptions options;
  options.layers = parseMapperLayers(args.layers);
  options.objects.association = parseObjectAssociation(args.association);
  options.semantic_weights = args.semantic_weights != "off";
  options.landmarks.enabled = args.landmarks == "on";
  options.loops.validate = args.loop_validation == "on";
  options.loops.wrong_loop_share = args.wrong_loops;
  options.loops.wrong_loop_seed = args.wrong_loop_seed;
  if (args.loop_delay >= 0) options.loops.closer.delay = args.loop_delay;
  if (args.loops == "on" && !d.features.empty()) {
    const auto start = std::chrono::steady_clock::now();
    options.loops.vocabulary = std::make_shared<const Vocabulary>(
        args.vocabulary.empty() ? eval::simulatedVocabulary() : loadVocabulary(args.vocabulary));
    std::fprintf(stderr, "  vocabulary of %ld words %s in %.1f s\n",
                 static_cast<long>(options.loops.vocabulary->words.rows()),
                 args.vocabulary.empty() ? "trained on another simulated building" : "loaded",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return options;
}

nlohmann::json planesJson(const std::vector<MapPlane>& planes) {
  nlohmann::json map = nlohmann::json::array();
  for (const MapPlane& p : planes) {
    map.push_back({{"key", p.key.toString()},
                   {"kind", toString(p.kind)},
                   {"floor", p.floor},
                   {"observations", p.observations},
                   {"normal", {p.plane.normal().x(), p.plane.normal().y(), p.plane.normal().z()}},
                   {"d", p.plane.distance()},
                   {"extent_min", {p.extent_min.x(), p.extent_min.y(), p.extent_min.z()}},
                   {"extent_max", {p.extent_max.x(), p.extent_max.y(), p.extent_max.z()}}});
  }
  return map;
}

nlohmann::json loopsJson(const std::vector<MapLoop>& loops) {
  nlohmann::json out = nlohmann::json::array();
  for (const MapLoop& l : loops) {
    const Matrix6 covariance = l.information.inverse();
    const Vector3 t = l.T_match_query.translation(), r = l.T_match_query.rotation().log();
    out.push_back({{"match", l.match},
                   {"query", l.query},
                   {"score", l.score},
                   {"inliers", l.inliers},
                   {"rms_reprojection_px", l.rms_reprojection},
                   {"verified_by", l.from_query_side ? "query side" : "match side"},
                   {"rejected", l.rejected},
                   {"injected", l.injected},
                   {"translation", {t.x(), t.y(), t.z()}},
                   {"rotation_vector", {r.x(), r.y(), r.z()}},
                   {"sigma_translation_m", std::sqrt(covariance.topLeftCorner<3, 3>().trace())},
                   {"sigma_rotation_deg", rad2deg(std::sqrt(covariance.bottomRightCorner<3, 3>().trace()))}});
  }
  return out;
}

void writeMap(const eval::MapperRun& run, const sim::Dataset& d, const std::string& dir) {
  makeDirectories(dir);
  sim::writeTum(dir + "/trajectory.tum", d.timestamps, run.poses);
  const nlohmann::json planes = planesJson(run.planes), loops = loopsJson(run.loops);
  writeFileAtomically(dir + "/planes.json", [&](std::ostream& out) { out << planes.dump(1) << "\n"; });
  writeFileAtomically(dir + "/loops.json", [&](std::ostream& out) { out << loops.dump(1) << "\n"; });
  saveSceneGraph(run.scene, dir + "/scene_graph.json");
  writeSceneGraphDot(dir + "/scene_graph.dot", run.scene);
  writeMapPlans(run.scene, dir);
  // The ground truth beside the map, for `strata view` to overlay; and the page itself.
  std::optional<ViewerTruth> truth;
  if (d.truth) {
    sim::writeGroundTruth(dir + "/groundtruth", d.timestamps, *d.truth);
    truth = viewerTruth(*d.truth);
  }
  writeSceneGraphViewer(dir + "/view.html", run.scene, d.info.name, truth ? &*truth : nullptr);
}

void printTruth(const eval::TruthScores& t, std::size_t floors_found, const std::string& association) {
  std::printf("  ATE %.3f m (odometry alone %.3f m), RPE %.3f m\n", t.ate_rmse, t.ate_rmse_odometry, t.rpe_trans);
  std::printf("  wall planes: %zu found, %zu true, precision %.3f, recall %.3f, F1 %.3f\n", t.walls.found,
              t.walls.truth, t.walls.precision, t.walls.recall, t.walls.f1);
  std::printf("  floors and ceilings: %zu found, %zu true, F1 %.3f; floors (by elevation): %zu of %zu, F1 %.3f\n",
              t.horizontal.found, t.horizontal.truth, t.horizontal.f1, floors_found, t.floors.truth, t.floors.f1);
  std::printf(
      "  rooms (and corridors): %zu found, %zu true, precision %.3f, recall %.3f, F1 %.3f; footprint IoU median "
      "%.3f\n",
      t.rooms.found, t.rooms.truth, t.rooms.precision, t.rooms.recall, t.rooms.f1, t.room_iou_median);
  if (t.loops) {
    const eval::LoopScores& l = *t.loops;
    std::printf(
        "  loops: %zu found, %zu keyframes with a true revisit; precision %.3f, recall %.3f; pose error median "
        "%.3f m %.2f deg, max %.3f m %.2f deg, %.1f%% within 5 cm and 1 deg\n",
        l.found, l.truth, l.precision, l.recall, l.translation_error_median, l.rotation_error_median,
        l.translation_error_max, l.rotation_error_max, 100 * l.within_5cm_1deg);
    if (l.rejected > 0 || l.injected > 0) {
      std::printf("  loops switched off by the validation: %zu (of the %zu wrong ones injected: %zu)\n", l.rejected,
                  l.injected, l.injected_rejected);
    }
  }
  if (t.landmarks) {
    const eval::LandmarkScores& l = *t.landmarks;
    std::printf("  landmarks: %zu with %zu views; on people %zu with %zu views, weighing as %.1f views\n", l.landmarks,
                l.views, l.on_people, l.views_on_people, l.weighted_views_on_people);
  }
  if (t.objects) {
    const eval::ObjectScores& o = *t.objects;
    std::printf(
        "  objects (%s): %zu found, %zu true, count error %.3f, ARI %.3f over %zu detections; rooms with the "
        "right objects %zu of %zu; objects in the right room %zu of %zu in found rooms; room use right for %zu of "
        "%zu rooms with two objects or more\n",
        association.c_str(), o.found, o.truth, o.count_error, o.ari, o.detections, o.rooms_correct, o.rooms_truth,
        o.in_right_room, o.in_found_rooms, o.use_correct, o.use_rooms);
  }
}

void printSummary(const RunArguments& args, const eval::MapperScores& s) {
  std::printf("strata run: %s, layers %s\n", args.input.c_str(), args.layers.c_str());
  std::printf(
      "  %zu keyframes, %zu planes in the map, %zu rooms and corridors, %zu stairwells, %zu doors, %zu floors\n",
      s.keyframes, s.map_planes, s.rooms_found, s.stairwells_found, s.doors, s.floors_found);
  if (s.truth) printTruth(*s.truth, s.floors_found, args.association);
  std::printf(
      "  per keyframe: median %.1f ms, p99 %.1f ms (loop closure %.1f / %.1f); global optimization %.2f s (%d "
      "iterations); total %.2f s\n",
      s.keyframe_ms_median, s.keyframe_ms_p99, s.loop_ms_median, s.loop_ms_p99, s.global_seconds, s.global_iterations,
      s.total_seconds);
  std::printf("  loop verification backlog: at most %zu keyframes (mean %.2f); peak memory %.0f MB\n",
              s.loop_backlog_max, s.loop_backlog_mean, s.peak_rss_mb);
  if (!args.output.empty()) {
    std::printf(
        "  wrote %s/{scene_graph.json, scene_graph.dot, map_floor_*.png, trajectory.tum, planes.json, loops.json%s}\n"
        "  viewer: %s/view.html (open it in a browser; it needs no network)\n",
        args.output.c_str(), s.truth ? ", groundtruth/" : "", args.output.c_str());
  }
}

// How many keyframes had each kind of input problem.
nlohmann::json warningCounts(const std::vector<InputWarning>& warnings) {
  nlohmann::json counts = nlohmann::json::object();
  for (const InputWarning& w : warnings) {
    const std::string name = toString(w.problem);
    counts[name] = counts.value(name, 0) + 1;
  }
  return counts;
}

// One line per kind of input warning, on stderr: how many keyframes, which, and what the mapper did.
void printWarnings(const std::vector<InputWarning>& warnings) {
  std::map<InputProblem, std::vector<const InputWarning*>> by_problem;
  for (const InputWarning& w : warnings) by_problem[w.problem].push_back(&w);
  for (const auto& [problem, list] : by_problem) {
    std::fprintf(stderr, "strata run: warning: %zu keyframe(s), %zu to %zu: %s\n", list.size(), list.front()->keyframe,
                 list.back()->keyframe, list.front()->message.c_str());
  }
}

}  // namespace

MappedDataset mapDataset(const RunArguments& args, const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  const sim::Dataset d = loadDataset(args.input);
  const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return mapDataset(d, args, load_seconds, progress);
}

MappedDataset mapDataset(const sim::Dataset& d, const RunArguments& args, double load_seconds,
                         const std::function<void(std::size_t, std::size_t)>& progress) {
  if (d.odometry.empty()) throw InvalidArgument(args.input + ": the dataset has no keyframes");
  const eval::DynamicEvidence evidence =
      args.semantic_weights == "truth" ? eval::DynamicEvidence::GroundTruth : eval::DynamicEvidence::Detector;
  if (evidence == eval::DynamicEvidence::GroundTruth && !d.truth) {
    throw InvalidArgument(args.input + ": --semantic-weights truth needs a dataset with ground truth");
  }
  std::vector<eval::FaultInjection> faults;
  for (const std::string& spec : args.sensor_faults) faults.push_back(eval::parseFaultInjection(spec));
  const MapperOptions options = mapperOptions(args, d);
  MappedDataset out{eval::runMapper(d, options, progress, evidence, faults), {}, {}};
  out.scores = eval::scoreMapperRun(out.run, d);
  nlohmann::json j = toJson(out.scores);
  j["input"] = args.input;
  j["layers"] = args.layers;
  j["association"] = args.association;
  j["semantic_weights"] = args.semantic_weights;
  j["landmarks"] = options.landmarks.enabled;
  j["loops"] = options.loops.vocabulary != nullptr;
  j["load_seconds"] = load_seconds;
  j["input_warnings"] = warningCounts(out.run.warnings);
  if (!args.output.empty()) {
    writeMap(out.run, d, args.output);
    j["output"] = args.output;
  }
  out.summary_json = j.dump();
  return out;
}

int runMapper(const RunArguments& args) {
  const bool tty = ::isatty(STDERR_FILENO);
  const MappedDataset mapped = mapDataset(args, [&](std::size_t done, std::size_t total) {
    if (tty && (done % 25 == 0 || done == total)) std::fprintf(stderr, "\r  keyframe %zu/%zu", done, total);
  });
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  printWarnings(mapped.run.warnings);
  printSummary(args, mapped.scores);
  if (args.json) std::cout << mapped.summary_json << std::endl;
  return 0;
}

}  // namespace strata::cli
