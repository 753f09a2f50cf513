// The mapper's loop layer: each keyframe's camera features (and its scan's large planes) to the loop closer, and
// each verified loop into the graph as a BetweenFactorSE3, unless the loop validation (GNC over the keyframes'
// pose graph) finds that the odometry and the other loops contradict it.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "strata/core/random.h"
#include "strata/graph/factor_graph.h"
#include "strata/graph/pose_graph.h"
#include "strata/mapping/keyframe_input.h"
#include "strata/mapping/loop_closer.h"
#include "strata/mapping/mapper_options.h"

namespace strata {
namespace detail {
template <class Job, class Result>
class SerialWorker;
}  // namespace detail

class LoopLayer {
 public:
  LoopLayer(const LoopLayerOptions& options, FactorGraph& graph);
  ~LoopLayer();

  // Throws InvalidArgument when keyframe k cannot go to the closer: with a vocabulary, camera features must come
  // with every keyframe from the first on.
  void check(std::size_t k, const KeyframeInput& input) const;
  // The next keyframe (checked) to the closer: the loop it closes, if one is verified. Keyframes before first_moving
  // keep their poses until posesChanged(); dynamic_probability is the features' evidence of moving (may be empty).
  // With a delay, a validation started `delay` keyframes ago takes effect first.
  std::optional<MapLoop> detect(const KeyframeInput& input, const std::vector<PlaneObservation>& observed,
                                int first_moving, const std::vector<double>& dynamic_probability);
  // Tracks found on people (LandmarkLayer::takeTracksOnPeople), for the next keyframe's verification on.
  void notePeople(std::vector<std::pair<int, double>> tracks);
  // Keyframe k's odometry from k - 1, for the validation's pose graph (call for k = 1, 2, ... in order).
  void addOdometry(const SE3& odometry, const Matrix6& information);
  // The loop, and with the test switch the wrong loops due: each into the map if it passes the gate (gateChi2),
  // then GNC over all loops when enough have come since its last run: inline, or with a delay on a thread of its
  // own, its verdict on the loops it saw taking effect `delay` keyframes later (so the map never depends on timing).
  void add(const MapLoop& loop);
  // The loops of the keyframes still being verified (LoopClosureOptions::delay), waited for and added, then the
  // loops added since the last validation validated: inline, or with a delay started on the validation's thread
  // (the mapper's global optimization calls it first, and settle() when it has solved the map as it is).
  void finishAll();
  // The validation finishAll() started, waited for and its verdict applied: true when that changed which loops
  // are in the map (the map is then to be solved again).
  bool settle();
  // Every pose may have moved (a global optimization).
  void posesChanged();
  // Keyframes whose verification is still running on the worker.
  std::size_t backlog() const { return closer_ ? closer_->backlog() : 0; }

  const LoopCloser* closer() const { return closer_.get(); }
  // Every loop verified (and injected), those switched off included (MapLoop::rejected).
  const std::vector<MapLoop>& loops() const { return loops_; }

 private:
  FactorId addFactor(const MapLoop& loop);
  // The loop's chi2 against the map, with the odometry chain's covariance between its keyframes.
  double gateChi2(const MapLoop& loop) const;
  void insert(const MapLoop& loop);
  MapLoop wrongLoop(const MapLoop& verified);
  // The loop (and the wrong loops due) into the map, not yet validated.
  void record(const MapLoop& loop);
  // GNC on the keyframes' pose graph decides which loops are in the map: the graph of the loops so far and the
  // map's poses now.
  PoseGraph3D validationGraph() const;
  void validate();
  // The loops' verdicts (rejected or not, for the first verdicts.size() loops) into the map: true when a loop's
  // factor left or entered it.
  bool apply(const std::vector<bool>& rejected);
  // The graph of the loops so far to the validation's thread.
  void startValidation();
  // The validation running on the thread, waited for and applied.
  void joinValidation();

  LoopLayerOptions options_;
  FactorGraph& graph_;
  std::unique_ptr<LoopCloser> closer_;  // made at the first keyframe with camera features
  std::vector<MapLoop> loops_;
  std::vector<std::optional<FactorId>> factors_;  // per loop, its factor while it is in the map
  PoseGraph3D skeleton_;                          // the odometry chain (no poses: they come from the map)
  Rng wrong_loop_rng_;
  std::size_t wrong_loops_ = 0;
  std::size_t unvalidated_ = 0;  // loops added since the last validation
  using Validator = detail::SerialWorker<PoseGraph3D, std::vector<bool>>;
  std::unique_ptr<Validator> validator_;       // with a delay
  std::optional<std::size_t> validation_due_;  // the keyframe at which the running validation takes effect
  bool final_validation_ = false;              // finishAll() started one on the thread
};

}  // namespace strata
