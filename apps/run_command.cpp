#include "run_command.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"
#include "strata/mapping/mapper.h"
#include "strata/sim/dataset.h"
#include "strata/sim/metrics.h"
#include "strata/sim/simulator.h"

namespace strata::cli {
namespace {

bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

sim::Dataset loadDataset(const std::string& input) {
  if (isDirectory(input)) return sim::readDataset(input);
  const sim::SceneDescription scene = sim::isBuiltinScene(input)
                                          ? sim::parseScene(sim::builtinSceneYaml(input), input + " (built-in)")
                                          : sim::loadScene(input);
  return sim::simulate(scene).dataset;
}

// The information of the odometry between two keyframes, from the dataset's noise model (g2o's error: the rotation
// part is about half the angle, hence 4 / sigma^2).
Matrix6 odometryInformation(const sim::DatasetInfo& info, const SE3& delta) {
  const double d = delta.translation().norm();
  const double st = std::max(info.odometry_min_translation_noise, info.odometry_translation_noise * d);
  const double sr = std::max(info.odometry_min_rotation_noise, info.odometry_rotation_noise * d);
  Matrix6 information = Matrix6::Zero();
  information.diagonal() << Vector3::Constant(1 / (st * st)), Vector3::Constant(4 / (sr * sr));
  return information;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0))];
}

void writeTrajectory(const std::string& path, const std::vector<double>& stamps, const std::vector<SE3>& poses) {
  writeFileAtomically(path, [&](std::ostream& out) {
    char line[512];
    out << "# timestamp tx ty tz qx qy qz qw\n";
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Vector3& t = poses[i].translation();
      const Quaternion& q = poses[i].rotation().quaternion();
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", stamps[i], t.x(), t.y(),
                    t.z(), q.x(), q.y(), q.z(), q.w());
      out << line;
    }
  });
}

// Wall planes against the gt walls, and horizontal planes against the gt floors and ceilings.
nlohmann::json planeScores(const std::vector<MapPlane>& planes, const sim::GroundTruth& g) {
  nlohmann::json j;
  for (const bool walls : {true, false}) {
    std::vector<sim::PlaneCandidate> estimates, truth;
    for (const MapPlane& p : planes) {
      if (p.kind == (walls ? PlaneKind::Wall : PlaneKind::Horizontal)) {
        estimates.push_back({p.plane, p.extent_min.z(), p.extent_max.z()});
      }
    }
    for (const auto& p : g.planes) {
      if ((p.kind == "wall") != walls) continue;
      const auto& f = g.floors[p.floor];
      // Inside the floor's height (walls and slabs of the floors above and below must not match it).
      truth.push_back({Plane3(p.normal, p.d), f.elevation + (walls ? 0.2 : -0.2), f.ceiling - (walls ? 0.2 : -0.2)});
    }
    const sim::MatchScore s = sim::matchPlanes(estimates, truth);
    const std::string prefix = walls ? "planes" : "horizontal";
    j[prefix + "_found"] = estimates.size();
    j[prefix + "_true"] = truth.size();
    j[prefix + "_precision"] = s.precision;
    j[prefix + "_recall"] = s.recall;
    j[prefix + "_f1"] = s.f1;
  }
  return j;
}

}  // namespace

void addRunCommand(CLI::App& app, RunArguments& args) {
  CLI::App* cmd = app.add_subcommand("run", "Run the mapper on a scene (small, office, tower, dynamic, SCENE.yaml) or a dataset directory");
  cmd->add_option("input", args.input, "Built-in scene, scene YAML file or dataset directory")->required();
  cmd->add_option("-o,--output", args.output, "Directory for the estimated trajectory and map");
  cmd->add_option("--layers", args.layers, "What the mapper uses: odometry, planes, or full (planes and floors)")
      ->check(CLI::IsMember({"odometry", "planes", "full"}));
  cmd->add_flag("--json", args.json, "Print one JSON summary object as the last line of standard output");
}

int runMapper(const RunArguments& args) {
  const auto start = std::chrono::steady_clock::now();
  const sim::Dataset d = loadDataset(args.input);
  const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (d.odometry.empty()) throw InvalidArgument(args.input + ": the dataset has no keyframes");
  MapperOptions options;
  options.layers = parseMapperLayers(args.layers);
  Mapper mapper(options, d.odometry.front());
  std::vector<double> ms;
  const bool tty = ::isatty(STDERR_FILENO);
  const auto map_start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < d.odometry.size(); ++k) {
    KeyframeInput in;
    in.time = d.timestamps[k];
    if (k > 0) {
      in.odometry = d.odometry[k - 1].between(d.odometry[k]);
      in.odometry_information = odometryInformation(d.info, in.odometry);
    }
    in.scan = d.scans[k].points;
    in.T_body_lidar = d.info.T_body_lidar;
    ms.push_back(mapper.addKeyframe(in).milliseconds);
    if (tty && (k % 25 == 0 || k + 1 == d.odometry.size())) {
      std::fprintf(stderr, "\r  keyframe %zu/%zu, %zu planes", k + 1, d.odometry.size(), mapper.planes().size());
    }
  }
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  const auto global_start = std::chrono::steady_clock::now();
  const OptimizationSummary global = options.layers == MapperLayers::Odometry ? OptimizationSummary{} : mapper.optimizeGlobal();
  const double global_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - global_start).count();
  const double map_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - map_start).count();
  const std::vector<SE3> poses = mapper.poses();
  const std::vector<MapPlane> planes = mapper.planes();

  nlohmann::json j;
  j["input"] = args.input;
  j["layers"] = args.layers;
  j["keyframes"] = poses.size();
  j["map_planes"] = planes.size();
  j["floors_found"] = mapper.floors().size();
  j["keyframe_ms_median"] = percentile(ms, 0.5);
  j["keyframe_ms_p99"] = percentile(ms, 0.99);
  j["global_seconds"] = global_seconds;
  j["load_seconds"] = load_seconds;
  j["total_seconds"] = map_seconds;
  if (d.truth) {
    j["ate_rmse"] = sim::absoluteTrajectoryError(poses, d.truth->poses).rmse;
    j["ate_rmse_odometry"] = sim::absoluteTrajectoryError(d.odometry, d.truth->poses).rmse;
    j["rpe_trans"] = sim::relativePoseError(poses, d.truth->poses).rmse;
    j.update(planeScores(planes, *d.truth));
    j["floors_true"] = d.truth->floors.size();
  }
  if (!args.output.empty()) {
    ::mkdir(args.output.c_str(), 0755);
    writeTrajectory(args.output + "/trajectory.tum", d.timestamps, poses);
    nlohmann::json map = nlohmann::json::array();
    for (const MapPlane& p : planes) {
      map.push_back({{"key", p.key.toString()}, {"kind", toString(p.kind)}, {"observations", p.observations},
                     {"normal", {p.plane.normal().x(), p.plane.normal().y(), p.plane.normal().z()}}, {"d", p.plane.distance()},
                     {"extent_min", {p.extent_min.x(), p.extent_min.y(), p.extent_min.z()}},
                     {"extent_max", {p.extent_max.x(), p.extent_max.y(), p.extent_max.z()}}});
    }
    writeFileAtomically(args.output + "/planes.json", [&](std::ostream& out) { out << map.dump(1) << "\n"; });
    j["output"] = args.output;
  }
  std::printf("strata run: %s, layers %s\n", args.input.c_str(), args.layers.c_str());
  std::printf("  %zu keyframes, %zu planes in the map\n", poses.size(), planes.size());
  if (d.truth) {
    std::printf("  ATE %.3f m (odometry alone %.3f m), RPE %.3f m\n", j["ate_rmse"].get<double>(),
                j["ate_rmse_odometry"].get<double>(), j["rpe_trans"].get<double>());
    std::printf("  wall planes: %zu found, %zu true, precision %.3f, recall %.3f, F1 %.3f\n",
                j["planes_found"].get<std::size_t>(), j["planes_true"].get<std::size_t>(),
                j["planes_precision"].get<double>(), j["planes_recall"].get<double>(), j["planes_f1"].get<double>());
    std::printf("  floors and ceilings: %zu found, %zu true, F1 %.3f\n", j["horizontal_found"].get<std::size_t>(),
                j["horizontal_true"].get<std::size_t>(), j["horizontal_f1"].get<double>());
  }
  std::printf("  per keyframe: median %.1f ms, p99 %.1f ms; global optimization %.2f s (%d iterations); total %.2f s\n",
              j["keyframe_ms_median"].get<double>(), j["keyframe_ms_p99"].get<double>(), global_seconds, global.iterations,
              map_seconds);
  if (args.json) std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace strata::cli
