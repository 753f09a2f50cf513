#include "mapper_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "strata/core/errors.h"
#include "strata/place/bow_database.h"
#include "strata/sim/metrics.h"
#include "strata/sim/simulator.h"

namespace strata::cli {
namespace {

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
    // Wall faces: the map's face the sensor and the ground truth's face into their rooms, so each face is matched
    // on its own side. (The ground truth's floors and ceilings carry no facing.)
    const sim::MatchScore s = sim::matchPlanes(estimates, truth, 10, 0.2, walls);
    const std::string prefix = walls ? "planes" : "horizontal";
    j[prefix + "_found"] = estimates.size();
    j[prefix + "_true"] = truth.size();
    j[prefix + "_precision"] = s.precision;
    j[prefix + "_recall"] = s.recall;
    j[prefix + "_f1"] = s.f1;
  }
  return j;
}

// The map's rooms: footprint and level, the elevation of the floor they are on (else the mean bottom of their
// walls' patches).
std::vector<sim::RoomCandidate> mapRooms(const MapperRun& run) {
  const SceneGraph& scene = run.scene;
  std::vector<sim::RoomCandidate> out;
  for (Key room : scene.nodes(Layer::Room)) {
    const RoomNode& node = scene.get<RoomNode>(room);
    if (node.kind == RoomKind::Stairwell) continue;  // scored with the gt stairs, not the rooms
    const RoomWalls& walls = node.walls;
    double z = 0;
    for (const auto& [a, b] : walls.pairs) {
      z += (scene.get<PlaneNode>(a).extent.min().z() + scene.get<PlaneNode>(b).extent.min().z()) / (2 * walls.pairs.size());
    }
    const std::optional<Key> floor = scene.floorOf(room);
    if (floor && floor->index() < run.floors.size() && std::isfinite(run.floors[floor->index()].elevation)) {
      z = run.floors[floor->index()].elevation;
    }
    out.push_back({scene.footprint(room), z});
  }
  return out;
}

// Rooms against the gt rooms and corridors (footprint IoU >= 0.5 on the same level).
nlohmann::json roomScores(const MapperRun& run, const sim::GroundTruth& g) {
  std::vector<sim::RoomCandidate> truth;
  for (const auto& r : g.rooms) {
    if (r.type == "stairs") continue;
    truth.push_back({r.footprint, g.floors[r.floor].elevation});
  }
  const sim::MatchScore s = sim::matchRooms(mapRooms(run), truth);
  std::size_t stairs = 0;
  for (const auto& r : g.rooms) stairs += r.type == "stairs";
  return {{"rooms_true", truth.size()}, {"stairwells_true", stairs}, {"rooms_precision", s.precision}, {"rooms_recall", s.recall}, {"rooms_f1", s.f1}};
}

// Floors by elevation (within 0.5 m) against the gt floors.
nlohmann::json floorScores(const MapperRun& run, const sim::GroundTruth& g) {
  std::vector<double> estimates, truth;
  for (const MapFloor& f : run.floors) {
    if (std::isfinite(f.elevation)) estimates.push_back(f.elevation);
  }
  for (const auto& f : g.floors) truth.push_back(f.elevation);
  const sim::MatchScore s = sim::matchFloors(estimates, truth);
  return {{"floors_true", truth.size()}, {"floors_precision", s.precision}, {"floors_recall", s.recall}, {"floors_f1", s.f1}};
}

// A loop is correct when both keyframes see this many static landmarks in common: the same place, whatever
// their distance and heading (the strict revisit rule's 15 shared landmarks decide which queries must be found).
constexpr int kSamePlaceMinSharedPoints = 5;

// The loops against the ground truth: which are re-observations, and how far their relative poses are off.
nlohmann::json loopScores(const MapperRun& run, const sim::Dataset& d) {
  std::vector<std::pair<int, int>> pairs;
  std::vector<double> translation, rotation;
  std::size_t within = 0;
  for (const MapLoop& l : run.loops) {
    pairs.emplace_back(l.match, l.query);
    const SE3 error = d.truth->poses[l.match].between(d.truth->poses[l.query]).inverse() * l.T_match_query;
    translation.push_back(error.translation().norm());
    rotation.push_back(error.rotation().log().norm() * 180 / M_PI);
    within += translation.back() <= 0.05 && rotation.back() <= 1.0;
  }
  const sim::LoopScore s = sim::scoreLoops(pairs, d.truth->revisits, sim::seeTheSamePlace(d, kSamePlaceMinSharedPoints));
  auto largest = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  return {{"loops_found", s.detected},
          {"loops_true", s.queries_with_revisit},
          {"loops_correct", s.correct},
          {"loop_precision", s.precision},
          {"loop_recall", s.recall},
          {"loop_translation_error_median", percentile(translation, 0.5)},
          {"loop_translation_error_max", largest(translation)},
          {"loop_rotation_error_median", percentile(rotation, 0.5)},
          {"loop_rotation_error_max", largest(rotation)},
          {"loops_within_5cm_1deg", run.loops.empty() ? 1.0 : static_cast<double>(within) / static_cast<double>(run.loops.size())}};
}


// The dataset's detections per keyframe, as indices.
std::vector<std::vector<std::size_t>> detectionsByKeyframe(const sim::Dataset& d) {
  std::vector<std::vector<std::size_t>> out(d.odometry.size());
  for (std::size_t i = 0; i < d.detections.size(); ++i) {
    if (d.detections[i].keyframe >= out.size()) {
      throw InvalidArgument("detection " + std::to_string(i) + " names keyframe " + std::to_string(d.detections[i].keyframe) +
                            " of " + std::to_string(out.size()));
    }
    out[d.detections[i].keyframe].push_back(i);
  }
  return out;
}

// A detection in the body frame with the dataset's detector noise (sigma per axis growing with range; a default
// when the recording does not say).
ObjectMeasurement objectMeasurement(const sim::DatasetInfo& info, const sim::Detection& det) {
  constexpr double kDefaultNoisePerMetre = 0.05, kMinSigma = 0.02;
  const double per_metre = info.detection_position_noise > 0 ? info.detection_position_noise : kDefaultNoisePerMetre;
  const double sigma = std::max(kMinSigma, per_metre * det.position.norm());
  ObjectMeasurement m;
  m.position = info.T_body_camera * det.position;
  m.covariance = sigma * sigma * Matrix3::Identity();  // isotropic: the same in any frame
  m.size = info.T_body_camera.rotation().matrix().cwiseAbs() * det.size;
  m.probabilities = det.probabilities;
  return m;
}

// The object layer against the ground truth (see summarize()).
nlohmann::json objectScores(const MapperRun& run, const sim::Dataset& d, int min_detections) {
  std::vector<int> truth, predicted;
  std::map<int, int> true_counts;
  int next_singleton = -2;
  for (std::size_t i = 0; i < d.detections.size(); ++i) {
    const sim::Detection& det = d.detections[i];
    if (det.person >= 0) continue;  // people are not objects of the map
    truth.push_back(det.object >= 0 ? det.object : next_singleton--);
    if (det.object >= 0) ++true_counts[det.object];
    predicted.push_back(run.detection_objects[i] >= 0 ? run.detection_objects[i] : next_singleton--);
  }
  std::size_t objects_true = 0;
  for (const auto& [object, count] : true_counts) objects_true += count >= min_detections;
  // objectsIn(room) against the truth: per true room, the classes of its objects that were seen often enough,
  // against those of the objects under the map's room at that place.
  std::size_t rooms_true = 0, rooms_correct = 0;
  const sim::GroundTruth& g = *d.truth;
  for (const auto& room : g.rooms) {
    std::multiset<std::string> expected, found;
    for (const auto& o : g.objects) {
      const auto seen = true_counts.find(o.id);
      if (o.room == room.id && seen != true_counts.end() && seen->second >= min_detections) {
        expected.insert(d.info.class_names[static_cast<std::size_t>(o.label)]);
      }
    }
    if (expected.empty()) continue;
    ++rooms_true;
    const Vector3 inside(room.center.x(), room.center.y(), g.floors[static_cast<std::size_t>(room.floor)].elevation + 1.0);
    if (const std::optional<Key> mapped = run.scene.roomAt(inside)) {
      for (Key o : run.scene.objectsIn(*mapped)) found.insert(run.scene.get<ObjectNode>(o).class_name);
    }
    rooms_correct += found == expected;
  }
  return {{"objects_found", run.objects.size()},
          {"object_rooms_true", rooms_true},
          {"object_rooms_correct", rooms_correct},
          {"objects_true", objects_true},
          {"object_count_error", sim::countError(run.objects.size(), objects_true)},
          {"object_ari", truth.empty() ? 1.0 : sim::adjustedRandIndex(truth, predicted)},
          {"object_detections", truth.size()}};
}

}  // namespace

std::vector<ImageFeatures> cameraFrames(const sim::Dataset& d) {
  std::vector<ImageFeatures> frames(d.odometry.size());
  std::vector<std::vector<const sim::FeatureObservation*>> by_frame(d.odometry.size());
  for (const sim::FeatureObservation& f : d.features) {
    if (f.keyframe < by_frame.size()) by_frame[f.keyframe].push_back(&f);
  }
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

std::vector<std::vector<double>> dynamicProbabilities(const sim::Dataset& d, const MapperOptions& options,
                                                      DynamicEvidence evidence) {
  std::map<std::int64_t, bool> on_person;
  if (evidence == DynamicEvidence::GroundTruth) {
    if (!d.truth) throw InvalidArgument("dynamic probabilities from the ground truth: the dataset has none");
    for (const sim::GroundTruth::Landmark& l : d.truth->landmarks) on_person[l.id] = l.person >= 0;
  }
  std::vector<std::vector<double>> out(d.odometry.size());
  for (const sim::FeatureObservation& f : d.features) {
    if (f.keyframe >= out.size()) continue;
    if (evidence == DynamicEvidence::GroundTruth) {
      const auto it = on_person.find(f.landmark);
      out[f.keyframe].push_back(it != on_person.end() && it->second ? 1.0 : 0.0);
      continue;
    }
    const bool dynamic = f.semantic_class >= 0 && isDynamicClass(options, static_cast<std::size_t>(f.semantic_class));
    out[f.keyframe].push_back(dynamic ? f.semantic_probability : 0.0);
  }
  return out;
}

Vocabulary vocabularyFromDataset(const sim::Dataset& dataset, int words, int keyframe_stride) {
  const std::vector<ImageFeatures> frames = cameraFrames(dataset);
  std::vector<const Descriptors*> parts;
  for (std::size_t k = 0; k < frames.size(); k += static_cast<std::size_t>(std::max(1, keyframe_stride))) {
    parts.push_back(&frames[k].descriptors);
  }
  KMeansOptions o;
  o.words = words;
  o.iterations = 3;
  Vocabulary vocabulary = trainVocabulary(stackRows(parts), o);
  vocabulary.idf = inverseDocumentFrequency(vocabulary, frames);
  return vocabulary;
}

Vocabulary simulatedVocabulary(int words) {
  sim::SceneDescription scene = sim::sceneByNameOrPath("office");
  scene.seed = 1001;
  // k-means on every third keyframe's features (about 40,000 descriptors, 13 per word): a third of the time, and
  // the idf still counts every keyframe.
  return vocabularyFromDataset(sim::simulate(scene).dataset, words, 3);
}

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
  const std::size_t rank = static_cast<std::size_t>(std::ceil(q * v.size()));
  return v[std::min(v.size() - 1, rank > 0 ? rank - 1 : 0)];
}

MapperRun runMapperOnDataset(const sim::Dataset& d, const MapperOptions& options,
                             const std::function<void(std::size_t, std::size_t)>& progress, DynamicEvidence evidence) {
  const auto start = std::chrono::steady_clock::now();
  MapperOptions with_noise = options;
  // The camera's pixel noise from the dataset's sensor model, as the odometry's information is.
  if (d.info.pixel_noise > 0) with_noise.loops.verification.pixel_sigma = with_noise.landmark_pixel_sigma = d.info.pixel_noise;
  with_noise.class_names = d.info.class_names;
  Mapper mapper(with_noise, d.odometry.front());
  MapperRun run;
  const std::vector<std::vector<std::size_t>> detections = detectionsByKeyframe(d);
  std::vector<std::size_t> detection_order;  // dataset indices in the order the mapper was given them
  std::vector<ImageFeatures> frames;
  std::vector<std::vector<double>> dynamic;
  if (options.vocabulary) {
    frames = cameraFrames(d);
    dynamic = dynamicProbabilities(d, with_noise, evidence);
  }
  const sim::PinholeIntrinsics& c = d.info.camera;
  for (std::size_t k = 0; k < d.odometry.size(); ++k) {
    KeyframeInput in;
    in.time = d.timestamps[k];
    if (k > 0) {
      in.odometry = d.odometry[k - 1].between(d.odometry[k]);
      in.odometry_information = odometryInformation(d.info, in.odometry);
    }
    in.scan = d.scans[k].points;
    in.T_body_lidar = d.info.T_body_lidar;
    if (!frames.empty()) {
      in.camera = CameraInput{std::move(frames[k]), PinholeCamera{c.fx, c.fy, c.cx, c.cy}, d.info.T_body_camera, std::move(dynamic[k])};
    }
    if (options.association != ObjectAssociation::None) {
      for (std::size_t i : detections[k]) {
        in.objects.push_back(objectMeasurement(d.info, d.detections[i]));
        detection_order.push_back(i);
      }
    }
    const KeyframeReport report = mapper.addKeyframe(in);
    run.keyframe_ms.push_back(report.milliseconds);
    run.loop_ms.push_back(report.loop_milliseconds);
    if (progress) progress(k + 1, d.odometry.size());
  }
  const auto global_start = std::chrono::steady_clock::now();
  if (options.layers != MapperLayers::Odometry || !mapper.loops().empty()) run.global = mapper.optimizeGlobal();
  run.global_seconds = since(global_start);
  run.total_seconds = since(start);
  run.poses = mapper.poses();
  run.planes = mapper.planes();
  run.floors = mapper.floors();
  run.scene = mapper.scene();
  run.loops = mapper.loops();
  run.loops_enabled = options.vocabulary != nullptr;
  run.objects = mapper.objects();
  run.objects_enabled = options.association != ObjectAssociation::None;
  run.detection_objects.assign(d.detections.size(), -1);
  const std::vector<int> assigned = mapper.detectionObjects();
  for (std::size_t n = 0; n < assigned.size(); ++n) run.detection_objects[detection_order[n]] = assigned[n];
  return run;
}

nlohmann::json summarize(const MapperRun& run, const sim::Dataset& d, int min_object_detections) {
  nlohmann::json j;
  j["keyframes"] = run.poses.size();
  j["map_planes"] = run.planes.size();
  j["floors_found"] = run.floors.size();
  std::size_t stairwells = 0;
  for (Key r : run.scene.nodes(Layer::Room)) stairwells += run.scene.get<RoomNode>(r).kind == RoomKind::Stairwell;
  j["rooms_found"] = run.scene.nodes(Layer::Room).size() - stairwells;
  j["stairwells_found"] = stairwells;
  j["keyframe_ms_median"] = percentile(run.keyframe_ms, 0.5);
  j["keyframe_ms_p99"] = percentile(run.keyframe_ms, 0.99);
  j["loop_ms_median"] = percentile(run.loop_ms, 0.5);
  j["loop_ms_p99"] = percentile(run.loop_ms, 0.99);
  j["global_seconds"] = run.global_seconds;
  j["global_iterations"] = run.global.iterations;
  j["total_seconds"] = run.total_seconds;
  if (d.truth) {
    j["ate_rmse"] = sim::absoluteTrajectoryError(run.poses, d.truth->poses).rmse;
    j["ate_rmse_odometry"] = sim::absoluteTrajectoryError(d.odometry, d.truth->poses).rmse;
    j["rpe_trans"] = sim::relativePoseError(run.poses, d.truth->poses).rmse;
    j.update(planeScores(run.planes, *d.truth));
    j.update(roomScores(run, *d.truth));
    j.update(floorScores(run, *d.truth));
    if (!run.loops.empty() || run.loops_enabled) j.update(loopScores(run, d));
    if (run.objects_enabled) j.update(objectScores(run, d, min_object_detections));
  }
  return j;
}

}  // namespace strata::cli
