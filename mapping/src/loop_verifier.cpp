#include "loop_verifier.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "loop_refinement.h"
#include "strata/core/angles.h"
#include "strata/place/batched_search.h"
#include "strata/semantics/semantic_weight.h"

namespace strata::detail {
namespace {

// The largest squared descriptor distance among matches already accepted: how far apart true matches'
// descriptors are in this data, whatever the descriptor.
float largestDescriptorDistance(const std::vector<std::pair<int, int>>& matches, const ImageFeatures& query,
                                const Descriptors& point_descriptors) {
  float largest = 0;
  for (const auto& [feature, point] : matches) {
    largest =
        std::max(largest, squaredDistance(query.descriptors.row(feature).data(), point_descriptors.row(point).data(),
                                          static_cast<int>(point_descriptors.cols())));
  }
  return largest;
}

// Landmarks the query's views rest on that the candidate (the neighbourhood's anchor) itself observes. The
// neighbourhood's other keyframes may place the query as well, but a loop between two keyframes that share no
// landmark is a loop to somewhere else.
int landmarksSharedWithAnchor(const detail::LoopProblem& problem) {
  std::set<int> shared;
  for (const auto& [landmark, pixel] : problem.query_views) {
    const auto& views = problem.landmarks[static_cast<std::size_t>(landmark)].views;
    const bool seen = std::any_of(views.begin(), views.end(), [&](const auto& v) { return v.first == problem.anchor; });
    if (seen) shared.insert(landmark);
  }
  return static_cast<int>(shared.size());
}

}  // namespace

std::optional<MapLoop> LoopVerifier::add(const VerificationJob& job) {
  const int query = static_cast<int>(frames_.size());
  frames_.push_back(job.frame);
  tracks_.addKeyframe(job.previous_match, job.second_match, job.dynamic_probability);
  for (const auto& [track, probability] : job.tracks_on_people) {
    double& on_person = on_person_[track];
    on_person = std::max(on_person, std::clamp(probability, 0.0, 1.0));
  }
  planes_.push_back(job.planes);
  poses_.resize(frames_.size());
  const int first_moving = std::clamp(job.first_moving, 0, query);
  std::copy(job.poses.begin(), job.poses.end(), poses_.begin() + first_moving);
  // A candidate within `window` keyframes of one that failed is the same place (its neighbourhood holds nearly
  // the same tracks): it is skipped, as DBoW2 checks one candidate per island of consecutive matches.
  std::vector<int> failed;
  for (const BowMatch& candidate : job.candidates) {
    const bool same_place = std::any_of(failed.begin(), failed.end(),
                                        [&](int f) { return std::abs(f - candidate.image) <= options_.window; });
    if (same_place) continue;
    std::optional<MapLoop> loop = verify(candidate.image, query, first_moving);
    if (!loop) {
      failed.push_back(candidate.image);
      continue;
    }
    loop->score = candidate.score;
    return loop;
  }
  return std::nullopt;
}

void LoopVerifier::setPoses(std::vector<SE3> poses) {
  poses_ = std::move(poses);
  landmark_cache_.clear();
}

std::optional<MapLoop> LoopVerifier::verify(int match, int query, int first_moving) {
  const int w = 2 * options_.window;
  if (auto loop =
          locate(match, query, std::max(0, match - w), std::min(query - 1, match + w), options_.window, first_moving)) {
    return loop;
  }
  // The other way round: the candidate placed against the landmarks the query sees, triangulated with the
  // keyframes just before it. Either side may lack parallax (a turn on the spot triangulates nothing).
  auto back = locate(query, match, std::max(match + w + 1, query - w), query, 0, first_moving);
  if (!back) return std::nullopt;
  // T_match_query = T_query_match^-1; a right perturbation d of T_query_match is -Ad(T_query_match) d of it.
  const Matrix6 ad = back->T_match_query.adjoint();
  const Matrix6 covariance = ad * back->information.inverse() * ad.transpose();
  back->T_match_query = back->T_match_query.inverse();
  back->information = covariance.inverse();
  std::swap(back->match, back->query);
  back->from_query_side = true;
  return back;
}

void LoopVerifier::triangulateNeighbourhood(const std::set<int>& tracks, int match, int first, int first_moving,
                                            LoopProblem* problem, std::vector<Vector3>* points,
                                            Descriptors* descriptors) {
  const int last = first + static_cast<int>(problem->neighbourhood.size()) - 1;
  const SE3 T_match_world = (problem->neighbourhood[problem->anchor] * T_body_camera_).inverse();
  std::vector<FeatureTracks::Observation> described;
  for (int t : tracks) {
    const double dynamic = dynamicProbability(t);
    if (dynamic > options_.max_dynamic_probability) continue;
    std::vector<FeatureTracks::Observation> views;
    std::vector<SE3> poses;
    std::vector<Vector2> pixels;
    for (const FeatureTracks::Observation& o : tracks_.observations(t)) {
      if (o.keyframe < first || o.keyframe > last) continue;
      views.push_back(o);
      poses.push_back(problem->neighbourhood[o.keyframe - first] * T_body_camera_);
      pixels.push_back(frame(o.keyframe).keypoints[o.feature]);
    }
    const std::optional<TriangulatedPoint> p = triangulateTrack(t, first, last, first_moving, poses, pixels);
    if (!p) continue;
    detail::LocalLandmark landmark;
    landmark.position = p->position;
    landmark.weight = semanticWeight(dynamic);
    for (int i : p->inliers) landmark.views.emplace_back(views[i].keyframe - first, pixels[i]);
    problem->landmarks.push_back(std::move(landmark));
    points->push_back(T_match_world * p->position);
    const auto nearest = std::min_element(p->inliers.begin(), p->inliers.end(), [&](int a, int b) {
      return std::abs(views[a].keyframe - match) < std::abs(views[b].keyframe - match);
    });
    described.push_back(views[*nearest]);
  }
  descriptors->resize(static_cast<Eigen::Index>(described.size()), frame(match).descriptors.cols());
  for (std::size_t r = 0; r < described.size(); ++r) {
    descriptors->row(static_cast<Eigen::Index>(r)) = frame(described[r].keyframe).descriptors.row(described[r].feature);
  }
}

double LoopVerifier::dynamicProbability(int track) const {
  const auto found = on_person_.find(track);
  const double on_person = found == on_person_.end() ? 0 : found->second;
  return 1 - (1 - tracks_.dynamicProbability(track)) * (1 - on_person);
}

std::optional<TriangulatedPoint> LoopVerifier::triangulateTrack(int track, int first, int last, int first_moving,
                                                                const std::vector<SE3>& poses,
                                                                const std::vector<Vector2>& pixels) {
  const bool settled = last < first_moving;
  const auto key = std::make_tuple(track, first, last);
  if (settled) {
    const auto cached = landmark_cache_.find(key);
    if (cached != landmark_cache_.end()) return cached->second;
  }
  std::optional<TriangulatedPoint> p;
  if (pixels.size() >= 2) p = triangulatePoint(poses, pixels, camera_, options_.triangulation);
  if (settled) {
    if (landmark_cache_.size() > 500000) landmark_cache_.clear();  // bounded memory on long runs
    landmark_cache_.emplace(key, p);
  }
  return p;
}

std::optional<MapLoop> LoopVerifier::locate(int match, int query, int first, int last, int track_window,
                                            int first_moving) {
  // The landmarks of the tracks seen within track_window keyframes of `match`, triangulated from their views in
  // first .. last (the neighbourhood) with the mapper's poses; each described by its view nearest `match`.
  if (first > match || last < match) return std::nullopt;
  std::set<int> tracks;
  for (int k = std::max(first, match - track_window); k <= std::min(last, match + track_window); ++k) {
    tracks.insert(tracks_.tracksIn(k).begin(), tracks_.tracksIn(k).end());
  }
  LoopProblem problem;
  for (int k = first; k <= last; ++k) problem.neighbourhood.push_back(poses_[static_cast<std::size_t>(k)]);
  problem.anchor = match - first;
  problem.camera = camera_;
  problem.T_body_camera = T_body_camera_;
  problem.pixel_sigma = options_.verification.pixel_sigma;
  problem.max_reprojection = options_.verification.max_reprojection;
  problem.min_query_views = options_.min_views;
  problem.anchor_planes = planes_[static_cast<std::size_t>(match)];
  problem.query_planes = planes_[static_cast<std::size_t>(query)];
  problem.plane_angle_gate = deg2rad(options_.plane_angle_gate_deg);
  problem.plane_distance_gate = options_.plane_distance_gate;
  std::vector<Vector3> points;  // in the camera frame of `match`
  Descriptors descriptors;
  triangulateNeighbourhood(tracks, match, first, first_moving, &problem, &points, &descriptors);
  const ImageFeatures& query_frame = frame(query);
  const auto v = locateQuery(points, descriptors, query_frame, camera_, options_.verification);
  if (!v) return std::nullopt;
  for (const auto& [feature, landmark] : v->inlier_matches)
    problem.query_views.emplace_back(landmark, query_frame.keypoints[feature]);
  if (options_.match_by_projection) {
    for (const auto& [feature, landmark] : matchByProjection(
             points, descriptors, query_frame, camera_, v->T_candidate_query, v->inlier_matches,
             options_.projection_radius, largestDescriptorDistance(v->inlier_matches, query_frame, descriptors))) {
      problem.query_views.emplace_back(landmark, query_frame.keypoints[feature]);
    }
  }
  if (landmarksSharedWithAnchor(problem) < options_.min_shared_landmarks) return std::nullopt;
  problem.query =
      problem.neighbourhood[problem.anchor] * T_body_camera_ * v->T_candidate_query * T_body_camera_.inverse();
  const auto refined = detail::refineLoop(problem);
  if (!refined || refined->rms_reprojection > options_.verification.max_reprojection) return std::nullopt;
  const Matrix6& covariance = refined->covariance;
  if (std::sqrt(covariance.topLeftCorner<3, 3>().trace()) > options_.max_translation_sigma ||
      std::sqrt(covariance.bottomRightCorner<3, 3>().trace()) > deg2rad(options_.max_rotation_sigma_deg)) {
    return std::nullopt;
  }
  MapLoop loop;
  loop.match = match;
  loop.query = query;
  loop.T_match_query = refined->T_anchor_query;
  loop.information = covariance.inverse();
  loop.inliers = v->inliers;
  loop.rms_reprojection = refined->rms_reprojection;
  loop.shared_planes = refined->shared_planes;
  return loop;
}

}  // namespace strata::detail
