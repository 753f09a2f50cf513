// Loop closure for the mapper: each keyframe's camera features go to the BoW loop detector (SGNNS quantization,
// covisible keyframes left out); each candidate it returns is verified metrically against the landmarks of the
// candidate's neighbourhood — the feature tracks of keyframes candidate - window .. candidate + window,
// triangulated with the mapper's current poses — by PnP with RANSAC (or, when that fails, the candidate against
// the landmarks of the keyframes just before the query), then a bundle adjustment, which also takes the planes the
// two keyframes' lidar scans share, when they have them. The first candidate that passes gives a relative pose
// between the two keyframes' bodies with an information matrix, for a BetweenFactorSE3.
//
// The candidate's landmarks are triangulated with poses from one stretch of the route, so the measurement is
// independent of the drift accumulated between the two visits: that drift is what the loop corrects.
//
// Detection (tracking, quantization, the BoW query) runs in addKeyframe; verification, the slow part, can run on a
// worker thread (LoopClosureOptions::delay), with its own copy of what it reads: a slow verification then does not
// hold up its keyframe, and the caller waits only when the worker falls `delay` keyframes behind.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "strata/core/pinhole_camera.h"
#include "strata/mapping/feature_tracks.h"
#include "strata/mapping/plane_measurement.h"
#include "strata/place/loop_detector.h"
#include "strata/place/metric_verification.h"
#include "strata/place/triangulation.h"

namespace strata {
namespace detail {
class LoopVerifier;
struct VerificationJob;
template <class Job, class Result>
class SerialWorker;
}  // namespace detail

struct LoopClosureOptions {
  LoopDetectorOptions detector = [] {
    LoopDetectorOptions d;
    d.exclude_recent = 30;  // keyframes: a robot's recent keyframes are tied by odometry and the local window
    d.candidates = 8;
    d.continuity = 2.0;  // keyframes are sparse: every keyframe would continue a "sweep"
    d.covisible_tracks = 10;
    return d;
  }();
  int window = 4;  // keyframes on each side of the candidate whose landmarks verify it
  // After PnP, the candidate side's landmarks projected into the query find more matches (matchByProjection,
  // within this radius [px] and no farther by descriptor than the PnP inliers), for the bundle adjustment.
  bool match_by_projection = true;
  double projection_radius = 4.0;
  // Of the landmarks the query's views rest on, this many must be seen by the candidate keyframe itself (the
  // others by its neighbours): the two keyframes of a loop see the same place.
  int min_shared_landmarks = 5;
  // The query's views (PnP inliers and matches by projection) the bundle adjustment must keep. PnP itself needs
  // fewer (verification below): the matches by projection come after it.
  int min_views = 15;
  // Planes of the two keyframes' scans are one when, under PnP's solution, their normals agree within
  // plane_angle_gate_deg and their offsets within plane_distance_gate (and nothing else of either is as close).
  double plane_angle_gate_deg = 6;
  double plane_distance_gate = 0.2;  // [m]
  // Only patches at least this wide (second largest side) serve loops: walls, floors and ceilings. Furniture tops
  // and fronts are smaller, their fits tilt by degrees, and many alike stand at one height, which a loop could take
  // for one another. Applied by the mapper, which has the patches' extents.
  double plane_min_extent = 1.5;  // [m]
  // A loop whose relative pose is this uncertain (square root of the covariance's trace, translation and rotation
  // apart) is not kept: a loop is meant to be right within 5 cm and 1 degree, and these are half of that (two
  // sigmas). Another candidate, or the next keyframe, may close the loop better.
  double max_translation_sigma = 0.025;  // [m]
  double max_rotation_sigma_deg = 0.5;
  // Tracks more likely on a moving thing than this (FeatureTracks::dynamicProbability) give no landmark: PnP's
  // RANSAC samples cannot be weighed, and a person standing in the same place on both visits would agree.
  double max_dynamic_probability = 0.5;
  // Keyframes between a keyframe and the return of its loop. 0: each keyframe's candidates are verified before
  // addKeyframe returns. d > 0: they are verified on a worker thread while the caller goes on, and keyframe k's
  // loop comes back from the call for keyframe k + d (which waits for it if need be): the same loops whatever the
  // threads' timing, each d keyframes later.
  int delay = 0;
  TriangulationOptions triangulation;
  MetricVerificationOptions verification = [] {
    MetricVerificationOptions v;
    v.min_points = 10;
    v.min_inliers = 10;
    v.min_inlier_ratio = 0.0;
    return v;
  }();
};

// A verified loop: keyframe `query` seen from keyframe `match`'s place.
struct MapLoop {
  int match = -1, query = -1;
  SE3 T_match_query;  // body frames
  // Of a right perturbation T_match_query Exp([rho; phi]) (betweenInformationFromTangent gives the factor's).
  Matrix6 information;
  double score = 0;
  int inliers = 0;
  int shared_planes = 0;  // planes of both keyframes' scans in the solution
  double rms_reprojection = 0;
  bool from_query_side = false;  // verified by the query's landmarks (the candidate's could not place it)
  bool rejected = false;         // switched off by the loop validation (LoopLayerOptions::validate): not in the map
  bool injected = false;         // a wrong loop added by the test switch LoopLayerOptions::wrong_loop_share
};

class LoopCloser {
 public:
  // The vocabulary must outlive the closer. Throws InvalidArgument for a negative delay.
  LoopCloser(const Vocabulary& vocabulary, const PinholeCamera& camera, const SE3& T_body_camera,
             LoopClosureOptions options = {});
  ~LoopCloser();
  LoopCloser(const LoopCloser&) = delete;
  LoopCloser& operator=(const LoopCloser&) = delete;

  // The next keyframe's features and the planes of its scan (none without a lidar); body_pose(i) is keyframe i's
  // current estimate (for every keyframe so far, this one included), and keyframes before first_moving keep their
  // poses until posesChanged() (their landmarks are triangulated once). dynamic_probability (per feature,
  // optional) is how likely each feature lies on something that moves: a landmark is weighed in the bundle
  // adjustment by semanticWeight of its track's dynamic probability, and one more likely moving than not (above
  // max_dynamic_probability) is not used at all. Returns the loop that keyframe (this one, or with a delay the
  // one `delay` keyframes back) closes, if one is verified.
  std::optional<MapLoop> addKeyframe(const ImageFeatures& features, std::vector<PlaneMeasurement> planes,
                                     const std::function<SE3(int)>& body_pose, int first_moving = 0,
                                     const std::vector<double>& dynamic_probability = {});
  // Tracks (FeatureTracks' ids) the caller has placed on people since its last call, each with how likely (the
  // mapper's person sightings: a landmark in a person's box, a ray through the person; clamped to [0, 1]): from the
  // next keyframe's verification on, a track counts as moving with 1 - (1 - p)(1 - its views' dynamic probability), as
  // the mapper's landmarks weigh it. The verification runs on what it was told before each keyframe, whatever a worker
  // thread's timing.
  void notePeople(std::vector<std::pair<int, double>> tracks);
  // With a delay: waits for the keyframes whose loops have not come back yet and returns them, in keyframe order.
  std::vector<MapLoop> finish();
  // Every pose may have moved (a global optimization): landmarks are triangulated anew from body_pose. Call
  // finish() first.
  void posesChanged(const std::function<SE3(int)>& body_pose);
  // Keyframes handed to the worker whose verification has not finished (0 without a delay).
  std::size_t backlog() const;

  std::size_t keyframes() const { return tracks_.keyframes(); }
  const FeatureTracks& tracks() const { return tracks_; }
  const ImageFeatures& frame(int keyframe) const { return detector_.frame(keyframe); }
  const PinholeCamera& camera() const { return camera_; }
  const SE3& bodyToCamera() const { return T_body_camera_; }

 private:
  using Worker = detail::SerialWorker<detail::VerificationJob, std::optional<MapLoop>>;

  PinholeCamera camera_;
  SE3 T_body_camera_;
  LoopClosureOptions options_;
  LoopDetector detector_;
  FeatureTracks tracks_;  // the caller's (landmarks); the verifier keeps its own
  std::unique_ptr<detail::LoopVerifier> verifier_;
  std::unique_ptr<Worker> worker_;              // with a delay
  std::size_t awaited_ = 0;                     // keyframes handed to the worker whose loops have not been taken
  std::vector<std::pair<int, double>> people_;  // notePeople's since the last keyframe, for its job
};

}  // namespace strata
