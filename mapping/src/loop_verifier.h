// LoopVerifier (internal to the loop closer): the metric verification of a keyframe's BoW candidates, with the
// state it reads kept apart from the mapper's: its own copy of the feature tracks, the frames (shared, immutable),
// the planes of each scan, and the body poses as they were when each keyframe was handed over. So it can run on a
// worker thread while the mapper goes on, and give the same loops as it would inline.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <tuple>
#include <vector>

#include "strata/mapping/loop_closer.h"

namespace strata::detail {

struct LoopProblem;

// One keyframe handed to the verifier: what it needs to extend its state and check the candidates.
struct VerificationJob {
  std::shared_ptr<const ImageFeatures> frame;
  std::vector<int> previous_match, second_match;  // FeatureTracks::addKeyframe's
  std::vector<double> dynamic_probability;
  std::vector<std::pair<int, double>> tracks_on_people;  // LoopCloser::notePeople's before this keyframe
  std::vector<PlaneMeasurement> planes;
  std::vector<BowMatch> candidates;  // best first
  // Keyframes before first_moving keep the poses the verifier has for them; `poses` are those of first_moving ..
  // this keyframe, now.
  int first_moving = 0;
  std::vector<SE3> poses;
};

class LoopVerifier {
 public:
  LoopVerifier(const PinholeCamera& camera, const SE3& T_body_camera, const LoopClosureOptions& options)
      : camera_(camera), T_body_camera_(T_body_camera), options_(options) {}

  // The next keyframe: the loop its first candidate to pass closes, if any.
  std::optional<MapLoop> add(const VerificationJob& job);
  // Every pose may have moved (a global optimization): the poses of every keyframe so far, in order; landmarks are
  // triangulated anew.
  void setPoses(std::vector<SE3> poses);

 private:
  std::optional<MapLoop> verify(int match, int query, int first_moving);
  // Keyframe `query` placed against the landmarks seen within track_window keyframes of `match`, triangulated in
  // its neighbourhood first .. last (which holds match).
  std::optional<MapLoop> locate(int match, int query, int first, int last, int track_window, int first_moving);
  // The tracks' points in the neighbourhood problem->neighbourhood (keyframes from `first`), into problem's
  // landmarks, with their positions in match's camera frame and one descriptor row each.
  void triangulateNeighbourhood(const std::set<int>& tracks, int match, int first, int first_moving,
                                LoopProblem* problem, std::vector<Vector3>* points, Descriptors* descriptors);
  // One track's point from its views in first .. last; cached when those keyframes are settled.
  std::optional<TriangulatedPoint> triangulateTrack(int track, int first, int last, int first_moving,
                                                    const std::vector<SE3>& poses, const std::vector<Vector2>& pixels);
  const ImageFeatures& frame(int keyframe) const { return *frames_[static_cast<std::size_t>(keyframe)]; }
  // The track's views' evidence of moving, and the caller's of its being on a person (LoopCloser::notePeople).
  double dynamicProbability(int track) const;

  PinholeCamera camera_;
  SE3 T_body_camera_;
  LoopClosureOptions options_;
  FeatureTracks tracks_;
  std::map<int, double> on_person_;  // per track, the likeliest notePeople gave
  std::vector<std::shared_ptr<const ImageFeatures>> frames_;
  std::vector<std::vector<PlaneMeasurement>> planes_;  // per keyframe
  std::vector<SE3> poses_;                             // per keyframe, body
  // (track, first, last keyframe of the views used) -> its triangulation, for settled neighbourhoods.
  std::map<std::tuple<int, int, int>, std::optional<TriangulatedPoint>> landmark_cache_;
};

}  // namespace strata::detail
