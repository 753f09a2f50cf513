#include "strata/mapping/mapper.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "extent.h"
#include "floor_layer.h"
#include "input_screen.h"
#include "landmark_layer.h"
#include "loop_layer.h"
#include "object_layer.h"
#include "plane_layer.h"
#include "room_layer.h"
#include "strata/core/angles.h"
#include "strata/graph/between_factor.h"

namespace strata {
namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Two solves in a row reported as one.
OptimizationSummary resumed(const OptimizationSummary& first, OptimizationSummary then) {
  then.iterations += first.iterations;
  then.initial_cost = first.initial_cost;
  then.seconds += first.seconds;
  return then;
}

}  // namespace

Mapper::Mapper(MapperOptions options, SE3 first_pose) : options_(std::move(options)), first_pose_(first_pose) {
  validate(options_);
  OptimizerOptions local;
  local.max_iterations = options_.local_iterations;
  local.num_threads = 1;  // local problems are small; threads cost more than they give
  local_optimizer_ = std::make_unique<LocalOptimizer>(scene_.graph(), local);
  // Not the landmarks: with their priors too, tower_long's last-500 median was no lower (21.2 ms against 19.1-21.6)
  // and its first-500 one rose (16.9 against 13.7 ms): a landmark's held views are few, and its prior costs more
  // than they do.
  local_optimizer_->setHeldPriors(options_.local_held_priors, [](Key key) { return key.layer() != Layer::Landmark; });
  OptimizerOptions global;
  global.max_iterations = options_.global_iterations;
  // With the landmarks summarized (LandmarkLayerOptions::summary_span), sparse Cholesky of the whole system; on one
  // thread, so that the same map comes whatever the timing (tower: no faster on two).
  global.linear_solver = OptimizerOptions::LinearSolver::SparseNormalCholesky;
  global.num_threads = 1;
  // The local windows leave the map right in the small and wrong in the large (each loop bent only its window):
  // the correction is smooth along the trajectory, where the system's curvature is small, and Ceres' default
  // damping held it back for iterations (office: 8 at 1e4, 5 at 1e8; tower: 14 and 12; the same ATE).
  global.initial_trust_region_radius = 1e8;
  // Once an iteration gains less than a unit of chi^2, the robust losses' reweighting tail is all that is left
  // (tower: 10 iterations instead of 15, the poses within 1.2 mm rms of the full problem's optimum).
  global.objective_tolerance = 1.0;
  // A problem of its own at each global optimization (nothing kept up with the graph between them), with the
  // landmarks summarized.
  global_optimizer_ = std::make_unique<LocalOptimizer>(scene_.graph(), global);
  scene_.addNode(B(0));
  floors_ = std::make_unique<FloorLayer>(options_.floors, options_.layers == MapperLayers::Full, scene_);
  planes_ = std::make_unique<PlaneLayer>(options_.planes, options_.layers != MapperLayers::Odometry, scene_, *floors_);
  rooms_ = std::make_unique<RoomLayer>(options_.rooms, scene_, *floors_);
  objects_ = std::make_unique<ObjectLayer>(options_.objects, scene_, *floors_);
  loops_ = std::make_unique<LoopLayer>(options_.loops, scene_.graph());
  landmarks_ = std::make_unique<LandmarkLayer>(options_.landmarks, scene_.graph());
  screen_ = std::make_unique<InputScreen>();
}

Mapper::~Mapper() = default;

// The data flow of one keyframe, layer by layer; each layer keeps its own record of the keyframe.
KeyframeReport Mapper::addKeyframe(const KeyframeInput& given) {
  const Clock::time_point start = Clock::now();
  // A keyframe the layers cannot take is refused before any of them changes: the map stays as it was.
  objects_->check(given.objects);
  KeyframeReport report;
  InputScreen screen = *screen_;  // committed once the keyframe is taken
  KeyframeInput input = screen.screen(given, keyframes_, &report.warnings);
  loops_->check(keyframes_, input);
  *screen_ = std::move(screen);
  const std::vector<PlaneObservation> observed = planesInScan(input);
  if (!distrustOdometry(observed, &input, &report.warnings) && keyframes_ > 0) {
    largest_step_ = std::max(largest_step_, input.odometry.translation().norm());
    largest_turn_ = std::max(largest_turn_, input.odometry.rotation().log().norm());
  }
  warnings_.insert(warnings_.end(), report.warnings.begin(), report.warnings.end());
  const std::size_t k = addPose(input);
  const int floor = floors_->addKeyframe(k);
  scene_.addNode(X(k), floors_->home(floor));
  planes_->addKeyframe(k, input.T_body_lidar, observed, &report);
  if (options_.layers == MapperLayers::Full) rooms_->addKeyframe(k, input.scan, input.T_body_lidar);
  if (revisionDue(k)) revise();
  objects_->addKeyframe(k, input.objects);
  const Clock::time_point loop_start = Clock::now();
  static const std::vector<double> kNoEvidence;
  const bool evidence = options_.semantic_weights && input.camera;
  const int first_moving = std::max(0, static_cast<int>(k) + 1 - options_.local_window - 1);
  const std::optional<MapLoop> loop =
      loops_->detect(input, observed, first_moving, evidence ? input.camera->dynamic_probability : kNoEvidence);
  std::vector<PersonSighting> people;
  if (evidence && options_.landmarks.person_sightings) {
    people = personSightings(input.objects, pose(k), options_.objects);
    const double band = options_.planes.extraction.distance_threshold;
    if (options_.landmarks.person_ray_tolerance_deg > 0)
      addLidarReturns(&people, input.scan, input.T_body_lidar, observed, band);
    if (options_.landmarks.carry_standing_people) {
      carryStandingPeople(landmarks_->lastSightings(), &people, input.scan, pose(k), input.T_body_lidar, observed, band,
                          options_.landmarks.person_window);
    }
  }
  landmarks_->addKeyframe(k, loops_->closer(), std::move(people));
  if (options_.landmarks.sightings_in_loop_closure) loops_->notePeople(landmarks_->takeTracksOnPeople());
  if (loop) loops_->add(*loop);
  report.loop_closed = loop.has_value();
  report.loop_milliseconds = millisecondsSince(loop_start);
  report.loop_backlog = loops_->backlog();
  if (solvesMap()) optimizeLocal(k);
  report.milliseconds = millisecondsSince(start);
  return report;
}

// An odometry step is distrusted when at most a quarter of the walls the scan sees fit the map where it lands: the
// wheels slipped or the odometry jumped, or the robot entered a part of the building the map has not seen. The
// walls tell which: if a pose near the last one (registerWalls) fits at least half of them, the keyframe takes the
// step to that pose, with almost no weight, so that its planes (and later loops) place it.
bool Mapper::distrustOdometry(const std::vector<PlaneObservation>& observed, KeyframeInput* input,
                              std::vector<InputWarning>* warnings) const {
  constexpr int kMinWalls = 3;                // fewer walls seen say too little either way
  constexpr double kDistrustedWeight = 1e-6;  // of the step's information: sigmas a thousand times larger
  const std::size_t k = keyframes_;
  if (k < 2) return false;
  const SE3 guess = pose(k - 1) * input->odometry;
  const PlaneLayer::WallFit by_odometry = planes_->wallFit(k - 1, guess, input->T_body_lidar, observed);
  if (by_odometry.walls < kMinWalls || 4 * by_odometry.associated > by_odometry.walls) return false;
  // The walls a scan sees lie within its range of the sensor; the robot is within a step or two of the last pose.
  double range = 0;
  for (const PlaneObservation& obs : observed) {
    for (const Vector3& q : obs.sample) range = std::max(range, q.norm());
  }
  // The robot moves in a step no farther, nor turns more, than twice the most it did in any trusted step before.
  const std::optional<PlaneLayer::WallRegistration> fit =
      planes_->registerWalls(k - 1, guess, pose(k - 1), range + 2 * largest_step_, 2 * largest_step_, 2 * largest_turn_,
                             input->T_body_lidar, observed);
  if (!fit || 2 * fit->fit.associated < fit->fit.walls || fit->fit.associated < kMinWalls) return false;
  const SE3 step = pose(k - 1).between(fit->T_world_body);
  char message[320];
  std::snprintf(message, sizeof message,
                "the odometry step (%.2f m, %.1f deg) lands where %d of %d walls fit the map; a step of %.2f m, "
                "%.1f deg fits %d: taken instead, with almost no weight",
                input->odometry.translation().norm(), rad2deg(input->odometry.rotation().log().norm()),
                by_odometry.associated, by_odometry.walls, step.translation().norm(),
                rad2deg(step.rotation().log().norm()), fit->fit.associated);
  warnings->push_back({k, InputProblem::OdometryJump, message});
  input->odometry = step;
  input->odometry_information *= kDistrustedWeight;
  return true;
}

std::size_t Mapper::addPose(const KeyframeInput& input) {
  const std::size_t k = keyframes_++;
  FactorGraph& graph = scene_.graph();
  if (k == 0) {
    graph.addPose3(X(0), first_pose_);
    graph.setConstant(X(0));
  } else {
    graph.addPose3(X(k), pose(k - 1) * input.odometry);
    graph.emplace<BetweenFactorSE3>(X(k - 1), X(k), input.odometry, input.odometry_information);
    loops_->addOdometry(input.odometry, input.odometry_information);
  }
  return k;
}

// Planes serve the map (beyond odometry layers) and the loop closer (with a vocabulary).
std::vector<PlaneObservation> Mapper::planesInScan(const KeyframeInput& input) const {
  std::vector<PlaneObservation> observed;
  if (options_.layers == MapperLayers::Odometry && !options_.loops.vocabulary) return observed;
  for (PlaneObservation& obs : extractPlanes(input.scan, options_.planes.extraction)) {
    if (detail::secondLargestSide(obs.extent_min, obs.extent_max) >= options_.planes.min_extent &&
        !obs.sample.empty()) {
      observed.push_back(std::move(obs));
    }
  }
  return observed;
}

bool Mapper::revisionDue(std::size_t keyframe) const {
  return options_.layers != MapperLayers::Odometry && options_.revision_interval > 0 &&
         (keyframe + 1) % static_cast<std::size_t>(options_.revision_interval) == 0;
}

void Mapper::revise() {
  const bool full = options_.layers == MapperLayers::Full;
  if (full) planes_->mergeDuplicates([this](Key gone) { rooms_->dropRoomsOn(gone); });
  const std::vector<MapPlane> planes = planes_->classify();
  if (!full) return;
  rooms_->detect(planes, keyframes_);
  planes_->tieAcrossFloors(planes);
  rooms_->adoptPlanes(planes);
}

// The map has more than the odometry chain to optimize: planes, loops or landmarks.
bool Mapper::solvesMap() const {
  return options_.layers != MapperLayers::Odometry || !loops_->loops().empty() || !landmarks_->empty();
}

// Only the last local_window keyframes and what they see move; everything older is held.
void Mapper::optimizeLocal(std::size_t k) {
  const auto window = static_cast<std::size_t>(options_.local_window);
  const std::size_t first = k + 1 > window ? k + 1 - window : 0;
  if (first > 0) {
    scene_.graph().setConstant(X(first - 1));
    floors_->hold(first - 1);
  }
  planes_->setActive(first, k);
  rooms_->setActive();
  objects_->setActive(first, k);
  landmarks_->setActive(first);
  if (k > 0) local_optimizer_->optimize(floors_->heldMeasurements());
}

OptimizationSummary Mapper::optimizeGlobal() {
  loops_->finishAll();
  if (options_.layers == MapperLayers::Full) revise();
  rooms_->releaseAll();
  for (std::size_t k = 1; k < keyframes_; ++k) scene_.graph().setConstant(X(k), false);
  planes_->releaseAll();
  floors_->releaseAll();
  objects_->revise();
  objects_->releaseAll();
  landmarks_->releaseAll();
  OptimizationSummary summary;
  if (solvesMap()) {
    summary = solveGlobal();
    // The last loops' validation ran beside the solve; only a verdict that changed the loops costs another.
    if (loops_->settle()) summary = resumed(summary, solveGlobal());
  } else {
    summary.termination = "CONVERGENCE";
    summary.message = "only the odometry chain: nothing to optimize";
    summary.converged = true;
  }
  planes_->classify();
  rooms_->placeKeyframes(keyframes_);
  objects_->place();
  if (options_.layers == MapperLayers::Full) rooms_->inferUses();
  loops_->posesChanged();
  return summary;
}

// Everything free; the landmarks a few keyframes alone see enter as their summary on those keyframes, and follow
// them afterwards.
OptimizationSummary Mapper::solveGlobal() {
  const std::vector<SE3> before = poses();
  const OptimizationSummary summary = global_optimizer_->optimize(landmarks_->summarize());
  landmarks_->follow(before);
  return summary;
}

std::vector<SE3> Mapper::poses() const {
  std::vector<SE3> out;
  for (std::size_t k = 0; k < keyframes_; ++k) out.push_back(pose(k));
  return out;
}

std::vector<MapPlane> Mapper::planes() const { return planes_->planes(); }

std::vector<MapFloor> Mapper::floors() const { return floors_->floors(planes_->planes()); }

const std::vector<MapLoop>& Mapper::loops() const { return loops_->loops(); }

std::vector<MapObject> Mapper::objects() const { return objects_->objects(); }

std::vector<MapLandmark> Mapper::landmarks() const {
  const LoopCloser* closer = loops_->closer();
  return closer ? landmarks_->landmarks(*closer) : std::vector<MapLandmark>{};
}

std::vector<int> Mapper::detectionObjects() const { return objects_->detectionObjects(); }

}  // namespace strata
