// The mapper's landmark layer: the loop closer's feature tracks, triangulated once seen from enough keyframes,
// become Point3 landmarks with a ReprojectionFactor per view, weighted by how likely the track is on something
// that moves.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "strata/graph/local_optimizer.h"
#include "strata/graph/relative_poses_factor.h"
#include "strata/graph/reprojection_factor.h"
#include "strata/graph/scene_graph.h"
#include "strata/mapping/keyframe_input.h"
#include "strata/mapping/loop_closer.h"
#include "strata/mapping/map_types.h"
#include "strata/mapping/mapper_options.h"
#include "strata/semantics/plane_extractor.h"

namespace strata {

// A person the detector saw at a keyframe, in the world frame (at the keyframe's estimate then): its box, grown by
// the detection's uncertainty, and how likely the detection is a person (or another dynamic class).
struct PersonSighting {
  Vector3 centre = Vector3::Zero();
  Vector3 half_extent = Vector3::Zero();
  double probability = 0;
  double growth = 0;       // [m] how much the box was grown on each side for the detection's uncertainty
  bool confirmed = false;  // the layer's: another keyframe's sighting is near it
  // Carried from the keyframe before (carryStandingPeople): no detection of this keyframe, but the person was
  // confirmed there and is still (or, for `unseen` keyframes, may still be) where they stood.
  bool carried = false;
  int unseen = 0;  // keyframes since the lidar last showed the person there
  // What the keyframe's lidar saw of the person: its returns inside the box, off the scan's planes (world frame, at
  // the keyframe's estimate then, as the box), and that estimate, from which the keyframe's camera looked.
  std::vector<Vector3> returns;
  SE3 T_world_body;
  bool holds(const Vector3& point) const { return ((point - centre).cwiseAbs() - half_extent).maxCoeff() <= 0; }
  // Whether the ray from `origin` along `direction` meets the person: it passes within `tolerance` [rad],
  // horizontally, of one of the lidar's returns on them, at a height within the detected box (not grown: above a
  // person's head is the wall behind) at that return's range. A person stands upright and hides what is behind
  // them, so a feature on such a ray is on the person, whatever the depth its landmark was triangulated at (a
  // walking person's is anywhere along the ray).
  bool meets(const Vector3& origin, const Vector3& direction, double tolerance) const;
};

// The detections of keyframe k (at T_world_body) whose likeliest class is dynamic, as sightings: the box grown by
// twice the detection's standard deviation, the probability the sum of its dynamic classes'.
std::vector<PersonSighting> personSightings(const std::vector<ObjectMeasurement>& detections, const SE3& T_world_body,
                                            const ObjectLayerOptions& options);

// Each sighting's lidar returns: the scan's points (lidar frame, T_world_body * T_body_lidar) inside its box, but for
// those within plane_band of one of the scan's planes (lidar frame) near its extent and those in the lowest two
// growths of the box: the floor under a person and a wall behind them that the grown box reaches are not the person.
void addLidarReturns(std::vector<PersonSighting>* people, const std::vector<Eigen::Vector3f>& scan,
                     const SE3& T_body_lidar, const std::vector<PlaneObservation>& planes, double plane_band);

// Whether a person sighted at an earlier keyframe still stands where they were, by this keyframe's scan (lidar
// frame, at T_world_lidar): Present when a return off the scan's planes lies in the upper half of their box (their
// torso and head; the furniture a grown box reaches is lower), Left when none does and the lidar looked through
// that upper half, past the person's place (two rays at least, within their half-width of the box's centre, and
// at least half of those aimed there), Unseen otherwise (out of range, hidden behind something nearer, or the lidar
// inside the box). `returns` (optional) receives the returns in the box, as addLidarReturns finds them.
enum class PersonPresence { Present, Left, Unseen };
PersonPresence personPresence(const PersonSighting& person, const std::vector<Eigen::Vector3f>& scan,
                              const SE3& T_world_lidar, const std::vector<PlaneObservation>& planes, double plane_band,
                              std::vector<Vector3>* returns = nullptr);

// A detector misses a person now and then, and one past its range or half out of the image always, while the
// camera still sees their points: so each of the last keyframe's confirmed sightings (`previous`) is carried into
// this keyframe's (`people`, at T_world_body) while the scan shows the person still there, and for up to
// max_unseen keyframes while it shows nothing there either way; not once the lidar has seen the place empty, nor
// where one of this keyframe's own sightings has its centre (the person is seen anew).
void carryStandingPeople(const std::vector<PersonSighting>& previous, std::vector<PersonSighting>* people,
                         const std::vector<Eigen::Vector3f>& scan, const SE3& T_world_body, const SE3& T_body_lidar,
                         const std::vector<PlaneObservation>& planes, double plane_band, int max_unseen);

class LandmarkLayer {
 public:
  LandmarkLayer(const LandmarkLayerOptions& options, FactorGraph& graph);

  // Keyframe k's tracked features (the closer has seen keyframe k; null without loop closure) into landmarks and
  // their views. `people` are keyframe k's sightings: a landmark inside one, or inside one of a keyframe within
  // LandmarkLayerOptions::person_window of its views, is on that person with the sighting's probability, once
  // a sighting of another keyframe in that window is within person_confirm_distance of it; so is a track whose rays
  // met confirmed sightings' lidar returns (addLidarReturns) in person_ray_keyframes keyframes.
  void addKeyframe(std::size_t k, const LoopCloser* closer, std::vector<PersonSighting> people = {});
  // Landmarks last seen by the keyframe just before `first` (which left the local window) are held from now on.
  void setActive(std::size_t first);
  void releaseAll();
  bool empty() const { return landmarks_.empty(); }
  // The last keyframe's sightings (none before the first keyframe).
  const std::vector<PersonSighting>& lastSightings() const;
  // The tracks whose probability of being on a person rose since the last call, each with its probability now
  // (for the loop closer's verification: LoopCloser::notePeople; recorded only with sightings_in_loop_closure).
  std::vector<std::pair<int, double>> takeTracksOnPeople();
  // The landmarks with views, at their current estimates; closer is the one addKeyframe was given.
  std::vector<MapLandmark> landmarks(const LoopCloser& closer) const;

  // For the global optimization: the views of the landmarks that a stretch of keyframes alone sees, replaced by their
  // summary on those keyframes (LandmarkLayerOptions::summary_span). Those landmarks are left out of the solve; after
  // it, follow() carries each along with its stretch's first keyframe, from where `before` had the keyframes.
  FactorSubstitution summarize();
  void follow(const std::vector<SE3>& before);

 private:
  struct Tracked {
    std::size_t last_seen = 0;  // the last keyframe observing it
    // One weight for all: semanticWeight of the track's dynamic probability.
    std::vector<std::pair<FactorId, std::shared_ptr<const ReprojectionFactor>>> views;
  };

  // A view of track's landmark from `keyframe`, if the landmark projects near its feature there.
  void observe(const LoopCloser& closer, int track, std::size_t keyframe, int feature, double weight);
  void reweigh(Tracked& landmark, double weight);
  void triangulate(const LoopCloser& closer, int track);
  // The most likely of keyframe k's confirmed sightings that holds `point` (0: none).
  double personAt(const Vector3& point, std::size_t k) const;
  // A sighting of that probability placed the track on a person; returns whether the track's probability of being
  // on one rose. The likeliest sighting counts, not their product: the ray test (PersonSighting::meets) also takes
  // the static points just beside a person, which beside a group standing for minutes are met in many keyframes
  // (with the product, crowd seed 3's camera-led map went from 0.030 to 0.125 m).
  bool notePerson(int track, double probability);
  double onPerson(int track) const;
  // Sightings of keyframe k and those of the person_window keyframes before it that confirm each other; returns
  // the newly confirmed ones (keyframe, index).
  std::vector<std::pair<std::size_t, std::size_t>> confirm(std::size_t k);
  void checkAround(const PersonSighting& sighting, std::size_t now, const LoopCloser& closer);
  double weightOf(const LoopCloser& closer, int track) const;
  // The features of keyframe k whose rays meet the confirmed sighting (of keyframe k): a track whose rays met a
  // person in LandmarkLayerOptions::person_ray_keyframes keyframes is on that person, and so is its landmark, now
  // or when triangulated later.
  void raysThrough(std::size_t k, const PersonSighting& sighting, const LoopCloser& closer);

  LandmarkLayerOptions options_;
  FactorGraph& graph_;
  // The first keyframe of the stretch that alone sees the landmark, if one does; all such landmarks (tracks, in
  // order) by their stretch's first keyframe.
  std::optional<std::size_t> stretchOf(const Tracked& landmark) const;
  std::map<std::size_t, std::vector<int>> stretches() const;
  // One stretch's summary: of its landmarks linear enough to summarize, their views and keyframes (none: nothing to
  // summarize).
  struct Summary {
    std::vector<int> tracks;
    std::vector<FactorId> views;
    std::vector<Key> keyframes;
    std::shared_ptr<RelativePosesFactor> factor;  // null when the views fix no relative pose
  };
  Summary summarizeStretch(const std::vector<int>& tracks) const;
  // Summarizes the stretches whose keyframes are all before `held` (held constant from now on).
  void settle(std::size_t held);

  std::map<int, Tracked> landmarks_;             // per track with a landmark L(track)
  std::vector<std::pair<int, Key>> summarized_;  // by the last summarize(): landmark (track) and its anchor
  std::size_t next_settled_ = 0;                 // the first stretch not settled
  // By stretch, its landmarks (tracks) when it settled and their summary.
  std::map<std::size_t, std::pair<std::vector<int>, Summary>> settled_;
  std::vector<std::vector<int>> seen_;               // per keyframe, the landmarks (tracks) it observes
  std::vector<std::vector<PersonSighting>> people_;  // per keyframe
  // Per track, the likeliest sighting that placed it on a person (its landmark inside the box, or one of its rays
  // meeting the person), also for tracks not yet triangulated.
  std::map<int, double> on_person_;
  std::vector<std::pair<int, double>> raised_;  // on_person_'s rises since takeTracksOnPeople()
  // Per track, the keyframes whose rays met a person and the likeliest of those sightings.
  struct RayEvidence {
    std::set<std::size_t> keyframes;
    double probability = 0;
  };
  std::map<int, RayEvidence> rays_;
};

}  // namespace strata
