#include "loop_layer.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "extent.h"
#include "serial_worker.h"
#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/information.h"
#include "strata/graph/outlier_loops.h"
#include "strata/graph/pose_graph_reduction.h"
#include "strata/graph/robust_pose_graph.h"

namespace strata {

namespace {

// Wrong loops reach at least this many keyframes back, as a false place match would (the closer's own window
// keeps true loops that far apart too).
constexpr int kWrongLoopMinGap = 20;
// GNC runs when the loops added since its last run are at least 1/kValidationBatch of all.
constexpr std::size_t kValidationBatch = 10;
// The chi-square 99.9% quantile with 6 degrees of freedom: the gate a new loop passes before its factor enters.
constexpr double kGateChi2 = 22.458;

// Per loop edge of the graph (those after the odometry's), whether GNC switches it off. GNC solves the graph
// reduced to the loops' keyframes (pose_graph_reduction.h), and first by least squares from the map's poses: when
// that leaves every loop an inlier (as it does unless a wrong loop came), GNC's dozens of solves are not needed
// (tower_long's validation graph at 6,252 keyframes: GNC 2.4 s, least squares from the map's poses 0.27 s).
std::vector<bool> rejectedLoops(const PoseGraph3D& graph, std::size_t odometry_edges) {
  const ReducedPoseGraph reduced = reduceOdometryChains(graph);
  GncOptions gnc;
  gnc.least_squares_first = true;
  const auto robust = optimizeRobustPoseGraph(reduced.graph, PoseGraphOptions{}, RobustMethod::Gnc, gnc);
  const std::size_t runs = reduced.original_id.size() - 1;
  std::vector<bool> rejected(graph.edges.size() - odometry_edges, false);
  for (std::size_t e : robust.rejected) {
    if (e >= runs) rejected[reduced.original_edge[e - runs] - odometry_edges] = true;
  }
  return rejected;
}

}  // namespace

LoopLayer::LoopLayer(const LoopLayerOptions& options, FactorGraph& graph)
    : options_(options), graph_(graph), wrong_loop_rng_(options.wrong_loop_seed) {
  if (options_.validate && options_.closer.delay > 0) {
    validator_ = std::make_unique<Validator>([](PoseGraph3D& g) { return rejectedLoops(g, g.poses.size() - 1); });
  }
}

LoopLayer::~LoopLayer() = default;

std::optional<MapLoop> LoopLayer::detect(const KeyframeInput& input, const std::vector<PlaneObservation>& observed,
                                         int first_moving, const std::vector<double>& dynamic_probability) {
  if (validation_due_ && skeleton_.edges.size() >= *validation_due_) joinValidation();
  if (!options_.vocabulary || !input.camera) return std::nullopt;
  if (!closer_) {
    closer_ = std::make_unique<LoopCloser>(*options_.vocabulary, input.camera->camera, input.camera->T_body_camera,
                                           options_.closer);
  }
  std::vector<PlaneMeasurement> planes;
  for (const PlaneObservation& obs : observed) {
    if (detail::secondLargestSide(obs.extent_min, obs.extent_max) < options_.closer.plane_min_extent) continue;
    planes.push_back({obs.plane.transformedBy(input.T_body_lidar), obs.information});
  }
  return closer_->addKeyframe(
      input.camera->features, std::move(planes), [this](int i) { return graph_.pose3(X(static_cast<std::size_t>(i))); },
      first_moving, dynamic_probability);
}

void LoopLayer::notePeople(std::vector<std::pair<int, double>> tracks) {
  if (closer_ && !tracks.empty()) closer_->notePeople(std::move(tracks));
}

void LoopLayer::check(std::size_t k, const KeyframeInput& input) const {
  if (!options_.vocabulary) return;
  if (!input.camera && closer_)
    throw InvalidArgument("Mapper: a keyframe without camera features after keyframes with them");
  if (input.camera && !closer_ && k > 0) {
    throw InvalidArgument("Mapper: camera features must come with every keyframe from the first on");
  }
}

void LoopLayer::addOdometry(const SE3& odometry, const Matrix6& information) {
  const std::uint64_t k = skeleton_.edges.size();
  skeleton_.edges.push_back({k, k + 1, odometry, information, 0});
}

void LoopLayer::add(const MapLoop& loop) {
  record(loop);
  // The validation solves a pose graph of the loops' keyframes: after each of the first loops, then when the loops
  // not yet validated are a tenth of all, so that its cost per loop stays bounded as the map grows. One runs on
  // the thread at a time; loops that come meanwhile wait for the next.
  if (!options_.validate || unvalidated_ * kValidationBatch < loops_.size()) return;
  if (!validator_) {
    validate();
  } else if (!validation_due_) {
    startValidation();
    validation_due_ = skeleton_.edges.size() + static_cast<std::size_t>(options_.closer.delay);
  }
}

void LoopLayer::record(const MapLoop& loop) {
  insert(loop);
  // Wrong loops so that they are the share s of all: after n verified ones, round(n s / (1 - s)) in all.
  const double share = options_.wrong_loop_share;
  const std::size_t verified = loops_.size() - wrong_loops_;
  const auto due = static_cast<std::size_t>(std::lround(static_cast<double>(verified) * share / (1 - share)));
  while (share > 0 && wrong_loops_ < due && loop.query > kWrongLoopMinGap) {
    insert(wrongLoop(loop));
    ++wrong_loops_;
  }
  ++unvalidated_;
}

void LoopLayer::finishAll() {
  joinValidation();
  if (closer_) {
    for (const MapLoop& loop : closer_->finish()) record(loop);
  }
  if (!options_.validate || unvalidated_ == 0) return;
  if (!validator_) {
    validate();
    return;
  }
  // The verdict depends only on the loops and the poses now: it is the same whichever thread computes it.
  startValidation();
  final_validation_ = true;
}

bool LoopLayer::settle() {
  if (!final_validation_) return false;
  final_validation_ = false;
  return apply(validator_->take());
}

FactorId LoopLayer::addFactor(const MapLoop& loop) {
  auto factor = std::make_shared<BetweenFactorSE3>(X(loop.match), X(loop.query), loop.T_match_query,
                                                   betweenInformationFromTangent(loop.information));
  if (options_.loss_scale > 0) factor->setLoss(RobustLoss::huber(options_.loss_scale));
  return graph_.add(factor);
}

// The loop's measurement against the map's relative pose of its two keyframes: the Mahalanobis distance with the
// loop's covariance plus that of the odometry chain between them (right perturbations of T_match_query, in the
// query's frame). The chain's covariance ignores what other loops tightened, so the gate is loose for true loops
// and still shuts out most wrong ones before they can bend the local window; GNC decides the rest.
double LoopLayer::gateChi2(const MapLoop& loop) const {
  const auto pose = [this](int k) { return graph_.pose3(X(static_cast<std::size_t>(k))); };
  const Vector6 e = loop.T_match_query.between(pose(loop.match).between(pose(loop.query))).log();
  const Matrix6 covariance =
      loop.information.inverse() +
      composeOdometry(skeleton_.edges, static_cast<std::size_t>(loop.match), static_cast<std::size_t>(loop.query))
          .covariance;
  return e.dot(covariance.ldlt().solve(e));
}

void LoopLayer::insert(const MapLoop& loop) {
  const bool admitted = !options_.validate || gateChi2(loop) <= kGateChi2;
  factors_.push_back(admitted ? std::optional<FactorId>(addFactor(loop)) : std::nullopt);
  loops_.push_back(loop);
  loops_.back().rejected = !admitted;
}

MapLoop LoopLayer::wrongLoop(const MapLoop& verified) {
  MapLoop wrong = verified;
  const auto older = static_cast<std::uint64_t>(verified.query - kWrongLoopMinGap);
  wrong.match = static_cast<int>(wrong_loop_rng_.index(older));
  // Within the distance the loop's two keyframes have between them, as a wrong place match at any distance.
  const SE3 T = graph_.pose3(X(static_cast<std::size_t>(wrong.match)))
                    .between(graph_.pose3(X(static_cast<std::size_t>(verified.query))));
  wrong.T_match_query = randomPose<SE3>(wrong_loop_rng_, std::max(1.0, T.translation().norm()));
  wrong.injected = true;
  return wrong;
}

PoseGraph3D LoopLayer::validationGraph() const {
  PoseGraph3D g = skeleton_;
  for (const MapLoop& l : loops_) {
    g.edges.push_back({static_cast<std::uint64_t>(l.match), static_cast<std::uint64_t>(l.query), l.T_match_query,
                       betweenInformationFromTangent(l.information), 0});
  }
  for (std::uint64_t k = 0; k <= skeleton_.edges.size(); ++k) g.poses[k] = graph_.pose3(X(static_cast<std::size_t>(k)));
  g.fixed.insert(0);
  return g;
}

void LoopLayer::validate() {
  unvalidated_ = 0;
  apply(rejectedLoops(validationGraph(), skeleton_.edges.size()));
}

void LoopLayer::startValidation() {
  unvalidated_ = 0;
  validator_->submit(validationGraph());
}

void LoopLayer::joinValidation() {
  if (!validation_due_) return;
  validation_due_.reset();
  apply(validator_->take());
}

bool LoopLayer::apply(const std::vector<bool>& rejected) {
  bool changed = false;
  for (std::size_t i = 0; i < rejected.size(); ++i) {
    MapLoop& l = loops_[i];
    if (rejected[i] && factors_[i]) {
      graph_.remove(*factors_[i]);
      factors_[i].reset();
      changed = true;
    } else if (!rejected[i] && !factors_[i]) {
      factors_[i] = addFactor(l);
      changed = true;
    }
    l.rejected = rejected[i];
  }
  return changed;
}

void LoopLayer::posesChanged() {
  if (closer_) closer_->posesChanged([this](int k) { return graph_.pose3(X(static_cast<std::size_t>(k))); });
}

}  // namespace strata
