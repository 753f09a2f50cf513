#include "landmark_layer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <thread>

#include "strata/core/angles.h"
#include "strata/graph/marginal_summary.h"
#include "strata/graph/point_linearity.h"

#include "strata/place/triangulation.h"
#include "strata/semantics/semantic_weight.h"

namespace strata {

std::vector<PersonSighting> personSightings(const std::vector<ObjectMeasurement>& detections, const SE3& T_world_body,
                                            const ObjectLayerOptions& options) {
  std::vector<PersonSighting> out;
  const Matrix3 axes = T_world_body.rotation().matrix().cwiseAbs();
  for (const ObjectMeasurement& m : detections) {
    // As the object layer decides: a detection whose likeliest class is dynamic is no object but a person.
    const auto top = std::max_element(m.probabilities.begin(), m.probabilities.end());
    if (top == m.probabilities.end() ||
        !isDynamicClass(options, static_cast<std::size_t>(top - m.probabilities.begin())))
      continue;
    double dynamic = 0;
    for (std::size_t c = 0; c < m.probabilities.size(); ++c)
      if (isDynamicClass(options, c)) dynamic += m.probabilities[c];
    const double sigma = std::sqrt(std::max(0.0, m.covariance.trace() / 3));
    PersonSighting s;
    s.centre = T_world_body * m.position;
    s.growth = 2 * sigma;
    s.half_extent = axes * (0.5 * m.size) + Vector3::Constant(s.growth);
    s.probability = std::min(1.0, dynamic);
    s.T_world_body = T_world_body;
    out.push_back(std::move(s));
  }
  return out;
}

namespace {

// A plane's extent is its inliers' bounding box; a point a little beyond it (the band's width and a lidar ring's
// gap along the surface) still lies on that surface.
bool onPlane(const PlaneObservation& plane, const Vector3& point, double band) {
  if (std::abs(plane.plane.signedDistance(point)) > band) return false;
  const Vector3 margin = Vector3::Constant(band + 0.2);
  return ((point - plane.extent_max).array() <= margin.array()).all() &&
         ((plane.extent_min - point).array() <= margin.array()).all();
}

// A scan point (lidar frame; `world` the same in the world) on the person of sighting s: in the box, above its
// lowest two growths (the floor under them) and on none of the scan's planes (a wall behind them).
bool onPerson(const PersonSighting& s, const Vector3& local, const Vector3& world,
              const std::vector<PlaneObservation>& planes, double plane_band) {
  const double lowest = s.centre.z() - s.half_extent.z() + 2 * s.growth;  // the floor is a growth below the person
  if (!local.allFinite() || !s.holds(world) || world.z() < lowest) return false;
  return std::none_of(planes.begin(), planes.end(),
                      [&](const PlaneObservation& plane) { return onPlane(plane, local, plane_band); });
}

}  // namespace

void addLidarReturns(std::vector<PersonSighting>* people, const std::vector<Eigen::Vector3f>& scan,
                     const SE3& T_body_lidar, const std::vector<PlaneObservation>& planes, double plane_band) {
  for (PersonSighting& s : *people) {
    const SE3 T_world_lidar = s.T_world_body * T_body_lidar;
    for (const Eigen::Vector3f& p : scan) {
      const Vector3 local = p.cast<double>();
      const Vector3 world = T_world_lidar * local;
      if (onPerson(s, local, world, planes, plane_band)) s.returns.push_back(world);
    }
  }
}

PersonPresence personPresence(const PersonSighting& person, const std::vector<Eigen::Vector3f>& scan,
                              const SE3& T_world_lidar, const std::vector<PlaneObservation>& planes, double plane_band,
                              std::vector<Vector3>* returns) {
  constexpr int kMinRaysThrough = 2;  // one ray may graze the person's edge
  const Vector3 origin = T_world_lidar.translation();
  const Vector2 centre = (person.centre - origin).head<2>();
  // From inside the box (the robot passing the person closely, as the map has them) nothing can be told.
  if ((centre.cwiseAbs() - person.half_extent.head<2>()).maxCoeff() <= 0) return PersonPresence::Unseen;
  const double core = std::min(person.half_extent.x(), person.half_extent.y()) - person.growth;
  const double top = person.centre.z() + person.half_extent.z() - person.growth;
  bool present = false;
  int aimed = 0, through = 0;
  for (const Eigen::Vector3f& p : scan) {
    const Vector3 local = p.cast<double>();
    const Vector3 world = T_world_lidar * local;
    if (onPerson(person, local, world, planes, plane_band)) {
      if (returns) returns->push_back(world);
      present = present || world.z() >= person.centre.z();
      continue;
    }
    if (!local.allFinite()) continue;
    // A ray aimed at the person's upper half: its closest approach to the box's centre, horizontally, within the
    // person's half-width, at a height in that half. It looked through their place if it ended beyond it.
    const Vector3 ray = world - origin;
    const double length2 = ray.head<2>().squaredNorm();
    if (!(length2 > 0)) continue;
    const double t = centre.dot(ray.head<2>()) / length2;
    if (t <= 0) continue;
    const double height = origin.z() + t * ray.z();
    if ((t * ray.head<2>() - centre).norm() > core || height < person.centre.z() || height > top) continue;
    ++aimed;
    through += t < 1;
  }
  if (present) return PersonPresence::Present;
  // Most of the rays aimed there looked through: with the place half hidden (a wall's end, the map's error in
  // where the box lies), the rays that pass beside what hides it tell nothing of the person.
  return through >= kMinRaysThrough && 2 * through >= aimed ? PersonPresence::Left : PersonPresence::Unseen;
}

void carryStandingPeople(const std::vector<PersonSighting>& previous, std::vector<PersonSighting>* people,
                         const std::vector<Eigen::Vector3f>& scan, const SE3& T_world_body, const SE3& T_body_lidar,
                         const std::vector<PlaneObservation>& planes, double plane_band, int max_unseen) {
  const std::size_t fresh = people->size();
  for (const PersonSighting& before : previous) {
    if (!before.confirmed) continue;  // perhaps a detector's false person
    const bool seen_anew = std::any_of(people->begin(), people->begin() + static_cast<std::ptrdiff_t>(fresh),
                                       [&](const PersonSighting& now) { return before.holds(now.centre); });
    if (seen_anew) continue;
    PersonSighting carried = before;
    carried.returns.clear();
    carried.T_world_body = T_world_body;
    carried.confirmed = false;
    carried.carried = true;
    switch (personPresence(before, scan, T_world_body * T_body_lidar, planes, plane_band, &carried.returns)) {
      case PersonPresence::Present: carried.unseen = 0; break;
      case PersonPresence::Left: continue;
      case PersonPresence::Unseen:
        if (++carried.unseen > max_unseen) continue;
        carried.returns.clear();  // what the box holds now is not shown to be the person
        break;
    }
    people->push_back(std::move(carried));
  }
}

bool PersonSighting::meets(const Vector3& origin, const Vector3& direction, double tolerance) const {
  const double level = direction.head<2>().norm();
  if (!(level > 1e-9)) return false;  // straight up or down: no bearing to compare
  const Vector2 bearing = direction.head<2>() / level;
  const double cos_tolerance = std::cos(tolerance);
  for (const Vector3& r : returns) {
    const Vector2 towards = (r - origin).head<2>();
    const double range = towards.norm();
    if (!(range > 1e-9) || bearing.dot(towards) < cos_tolerance * range) continue;
    const double height = origin.z() + direction.z() * range / level;
    if (std::abs(height - centre.z()) <= half_extent.z() - growth) return true;  // the person's height, not grown
  }
  return false;
}

LandmarkLayer::LandmarkLayer(const LandmarkLayerOptions& options, FactorGraph& graph)
    : options_(options), graph_(graph) {}

void LandmarkLayer::addKeyframe(std::size_t k, const LoopCloser* closer, std::vector<PersonSighting> people) {
  seen_.emplace_back();
  people_.push_back(std::move(people));
  const std::vector<std::pair<std::size_t, std::size_t>> confirmed = confirm(k);
  if (!options_.enabled || !closer) return;
  for (const auto& [keyframe, index] : confirmed) raysThrough(keyframe, people_[keyframe][index], *closer);
  const FeatureTracks& tracks = closer->tracks();
  const std::vector<int>& here = tracks.tracksIn(static_cast<int>(k));
  for (std::size_t feature = 0; feature < here.size(); ++feature) {
    const int track = here[feature];
    const auto known = landmarks_.find(track);
    if (known != landmarks_.end()) {
      Tracked& landmark = known->second;
      notePerson(track, personAt(graph_.point3(L(static_cast<std::uint64_t>(track))), k));
      const double weight = weightOf(*closer, track);
      reweigh(landmark, weight);
      observe(*closer, track, k, static_cast<int>(feature), weight);
    } else {
      triangulate(*closer, track);
    }
  }
  for (const auto& [keyframe, index] : confirmed) checkAround(people_[keyframe][index], k, *closer);
}

void LandmarkLayer::raysThrough(std::size_t k, const PersonSighting& sighting, const LoopCloser& closer) {
  if (sighting.returns.empty() || !(options_.person_ray_tolerance_deg > 0)) return;
  const SE3 camera = sighting.T_world_body * closer.bodyToCamera();
  const std::vector<Vector2>& pixels = closer.frame(static_cast<int>(k)).keypoints;
  const std::vector<int>& tracks = closer.tracks().tracksIn(static_cast<int>(k));
  const double tolerance = deg2rad(options_.person_ray_tolerance_deg);
  for (std::size_t feature = 0; feature < tracks.size(); ++feature) {
    const Vector3 direction = camera.rotation() * closer.camera().ray(pixels.at(feature));
    if (!sighting.meets(camera.translation(), direction, tolerance)) continue;
    const int track = tracks[feature];
    RayEvidence& rays = rays_[track];
    rays.keyframes.insert(k);
    rays.probability = std::max(rays.probability, sighting.probability);
    if (static_cast<int>(rays.keyframes.size()) < options_.person_ray_keyframes) continue;
    if (!notePerson(track, rays.probability)) continue;
    if (const auto known = landmarks_.find(track); known != landmarks_.end())
      reweigh(known->second, weightOf(closer, track));
  }
}

bool LandmarkLayer::notePerson(int track, double probability) {
  if (!(probability > 0)) return false;
  double& on_person = on_person_[track];
  if (probability <= on_person) return false;
  on_person = probability;
  if (options_.sightings_in_loop_closure) raised_.emplace_back(track, probability);
  return true;
}

std::vector<std::pair<int, double>> LandmarkLayer::takeTracksOnPeople() {
  std::vector<std::pair<int, double>> taken;
  taken.swap(raised_);
  return taken;
}

double LandmarkLayer::onPerson(int track) const {
  const auto found = on_person_.find(track);
  return found == on_person_.end() ? 0 : found->second;
}

double LandmarkLayer::weightOf(const LoopCloser& closer, int track) const {
  const double dynamic = closer.tracks().dynamicProbability(track);
  return semanticWeight(1 - (1 - dynamic) * (1 - onPerson(track)));
}

// A detector's false person is one detection at a random place; a person is seen again near where they were, in
// one of the next keyframes (standing, or a step further). A sighting counts once another keyframe's is near it.
std::vector<std::pair<std::size_t, std::size_t>> LandmarkLayer::confirm(std::size_t k) {
  std::vector<std::pair<std::size_t, std::size_t>> fresh;
  for (std::size_t a = 0; a < people_[k].size(); ++a) {
    if (!people_[k][a].carried || people_[k][a].confirmed) continue;
    people_[k][a].confirmed = true;  // it continues a confirmed sighting
    fresh.emplace_back(k, a);
  }
  const auto window = static_cast<std::size_t>(options_.person_window);
  for (std::size_t j = k > window ? k - window : 0; j < k; ++j) {
    for (std::size_t a = 0; a < people_[k].size(); ++a) {
      for (std::size_t b = 0; b < people_[j].size(); ++b) {
        PersonSighting &now = people_[k][a], &then = people_[j][b];
        if ((now.centre - then.centre).norm() > options_.person_confirm_distance) continue;
        if (!now.confirmed) fresh.emplace_back(k, a);
        if (!then.confirmed) fresh.emplace_back(j, b);
        now.confirmed = then.confirmed = true;
      }
    }
  }
  return fresh;
}

const std::vector<PersonSighting>& LandmarkLayer::lastSightings() const {
  static const std::vector<PersonSighting> kNone;
  return people_.empty() ? kNone : people_.back();
}

double LandmarkLayer::personAt(const Vector3& point, std::size_t k) const {
  double p = 0;
  for (const PersonSighting& s : people_.at(k)) {
    if (s.confirmed && s.holds(point)) p = std::max(p, s.probability);
  }
  return p;
}

// A person confirmed now was where they were seen: the landmarks seen in the last person_window keyframes are
// checked against that sighting (their views may have missed the person's detection). Not further back: those
// have left the local window, and their stretch's summary may be made (LandmarkLayerOptions::person_window).
void LandmarkLayer::checkAround(const PersonSighting& sighting, std::size_t now, const LoopCloser& closer) {
  const auto window = static_cast<std::size_t>(options_.person_window);
  std::set<int> checked;
  for (std::size_t j = now > window ? now - window : 0; j <= now; ++j) {
    for (int track : seen_[j]) {
      if (!checked.insert(track).second) continue;
      Tracked& landmark = landmarks_.at(track);
      const Vector3 point = graph_.point3(L(static_cast<std::uint64_t>(track)));
      if (!sighting.holds(point) || !notePerson(track, sighting.probability)) continue;
      reweigh(landmark, weightOf(closer, track));
    }
  }
}

// This view may have shown the point on a person: the earlier views weigh as little from now on (all of a
// landmark's views share one weight). The graph is told, so that the optimizer sees the new factors.
void LandmarkLayer::reweigh(Tracked& landmark, double weight) {
  if (landmark.views.empty() || landmark.views.front().second->weight() == weight) return;
  for (auto& [id, view] : landmark.views) {
    view = view->withWeight(weight);
    graph_.replace(id, view);
  }
}

void LandmarkLayer::triangulate(const LoopCloser& closer, int track) {
  const std::vector<FeatureTracks::Observation>& views = closer.tracks().observations(track);
  if (static_cast<int>(views.size()) < options_.min_views) return;
  std::vector<SE3> poses;
  std::vector<Vector2> pixels;
  for (const FeatureTracks::Observation& o : views) {
    poses.push_back(graph_.pose3(X(static_cast<std::size_t>(o.keyframe))) * closer.bodyToCamera());
    pixels.push_back(closer.frame(o.keyframe).keypoints.at(static_cast<std::size_t>(o.feature)));
  }
  const std::optional<TriangulatedPoint> point =
      triangulatePoint(poses, pixels, closer.camera(), options_.triangulation);
  if (!point || static_cast<int>(point->inliers.size()) < options_.min_views) return;
  const auto first = static_cast<std::size_t>(views.front().keyframe);
  const auto window = static_cast<std::size_t>(options_.person_window);
  for (std::size_t j = first > window ? first - window : 0; j < people_.size(); ++j)
    notePerson(track, personAt(point->position, j));
  const double weight = weightOf(closer, track);
  graph_.addPoint3(L(static_cast<std::uint64_t>(track)), point->position);
  for (int i : point->inliers)
    observe(closer, track, static_cast<std::size_t>(views[i].keyframe), views[i].feature, weight);
}

// A view is added when the landmark projects into it near the feature (a track can jump to another point; a view
// behind the camera cannot be evaluated at all, which would stop the solver).
void LandmarkLayer::observe(const LoopCloser& closer, int track, std::size_t keyframe, int feature, double weight) {
  const Key key = L(static_cast<std::uint64_t>(track));
  Tracked& landmark = landmarks_[track];
  const Vector2& pixel = closer.frame(static_cast<int>(keyframe)).keypoints.at(static_cast<std::size_t>(feature));
  auto f = std::make_shared<ReprojectionFactor>(X(keyframe), key, pixel, closer.camera(), closer.bodyToCamera(),
                                                options_.pixel_sigma, weight);
  if (!(f->pixels(factorSquaredError(graph_, *f)) <= options_.max_reprojection)) return;  // also behind the camera
  if (options_.loss_scale > 0) f->setLoss(RobustLoss::huber(options_.loss_scale));
  const FactorId id = graph_.add(f);
  landmark.views.emplace_back(id, std::move(f));
  seen_[keyframe].push_back(track);
  landmark.last_seen = std::max(landmark.last_seen, keyframe);
  graph_.setConstant(key, false);
}

std::vector<MapLandmark> LandmarkLayer::landmarks(const LoopCloser& closer) const {
  std::vector<MapLandmark> out;
  for (const auto& [track, landmark] : landmarks_) {
    if (landmark.views.empty()) continue;
    MapLandmark m;
    m.key = L(static_cast<std::uint64_t>(track));
    m.position = graph_.point3(m.key);
    m.weight = landmark.views.front().second->weight();
    // A track has one feature per keyframe at most: a view's keyframe names its feature.
    std::map<std::size_t, int> feature_in;
    for (const FeatureTracks::Observation& o : closer.tracks().observations(track))
      feature_in[static_cast<std::size_t>(o.keyframe)] = o.feature;
    for (const auto& view : landmark.views) {
      const std::size_t k = view.second->keys()[0].index();
      m.views.emplace_back(k, feature_in.at(k));
    }
    out.push_back(std::move(m));
  }
  return out;
}

void LandmarkLayer::setActive(std::size_t first) {
  if (first == 0) return;
  settle(first);
  for (int t : seen_[first - 1]) {
    if (landmarks_.at(t).last_seen == first - 1) graph_.setConstant(L(static_cast<std::uint64_t>(t)));
  }
}

void LandmarkLayer::releaseAll() {
  for (const auto& [track, landmark] : landmarks_) graph_.setConstant(L(static_cast<std::uint64_t>(track)), false);
}

std::optional<std::size_t> LandmarkLayer::stretchOf(const Tracked& landmark) const {
  const auto span = static_cast<std::size_t>(options_.summary_span);
  if (span == 0 || landmark.views.empty()) return std::nullopt;
  std::size_t first = landmark.last_seen;
  for (const auto& view : landmark.views) first = std::min(first, view.second->keys()[0].index());
  const std::size_t start = first / span * span;
  if (landmark.last_seen >= start + 2 * span) return std::nullopt;
  return start;
}

std::map<std::size_t, std::vector<int>> LandmarkLayer::stretches() const {
  std::map<std::size_t, std::vector<int>> out;
  for (const auto& [track, landmark] : landmarks_) {
    if (const auto start = stretchOf(landmark)) out[*start].push_back(track);
  }
  return out;
}

// A stretch whose keyframes have all left the local window keeps its values until the global optimization (nothing
// moves held variables, and its tracks have ended): its summary is made now, at the value the global optimization
// would make it at, so that the global optimization does not wait for it.
void LandmarkLayer::settle(std::size_t held) {
  const auto span = static_cast<std::size_t>(options_.summary_span);
  if (span == 0) return;
  for (; next_settled_ + 2 * span <= held; next_settled_ += span) {
    std::set<int> seen;
    for (std::size_t k = next_settled_; k < next_settled_ + 2 * span; ++k)
      seen.insert(seen_[k].begin(), seen_[k].end());
    std::vector<int> candidates;
    for (int t : seen)
      if (stretchOf(landmarks_.at(t)) == next_settled_) candidates.push_back(t);
    Summary summary = summarizeStretch(candidates);
    settled_[next_settled_] = {std::move(candidates), std::move(summary)};
  }
}

LandmarkLayer::Summary LandmarkLayer::summarizeStretch(const std::vector<int>& tracks) const {
  Summary out;
  std::set<Key> keyframes;
  for (int t : tracks) {
    std::vector<FactorId> views;
    for (const auto& view : landmarks_.at(t).views) views.push_back(view.first);
    if (!(pointLinearityIndex(graph_, L(static_cast<std::uint64_t>(t)), views) < options_.summary_max_linearity))
      continue;
    for (const auto& view : landmarks_.at(t).views) keyframes.insert(view.second->keys()[0]);
    out.views.insert(out.views.end(), views.begin(), views.end());
    out.tracks.push_back(t);
  }
  if (keyframes.size() < 2) return {};
  out.keyframes.assign(keyframes.begin(), keyframes.end());
  out.factor = summarizeOnPoses(graph_, out.views, out.keyframes);
  return out;
}

// The stretches are summarized on two threads, each into its own slot: the same summary whatever the timing.
// The settled summaries are taken as they are where their stretch's landmarks are the same.
FactorSubstitution LandmarkLayer::summarize() {
  std::vector<std::vector<int>> candidates;
  std::vector<const Summary*> settled;
  for (auto& [start, tracks] : stretches()) {
    const auto it = settled_.find(start);
    settled.push_back(it != settled_.end() && it->second.first == tracks ? &it->second.second : nullptr);
    candidates.push_back(std::move(tracks));
  }
  std::vector<Summary> fresh(candidates.size());
  auto work = [&](std::size_t from) {
    for (std::size_t i = from; i < candidates.size(); i += 2)
      if (!settled[i]) fresh[i] = summarizeStretch(candidates[i]);
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  FactorSubstitution out;
  summarized_.clear();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Summary& s = settled[i] ? *settled[i] : fresh[i];
    if (s.keyframes.empty()) continue;
    if (s.factor) out.by.push_back(s.factor);
    out.replaced.insert(out.replaced.end(), s.views.begin(), s.views.end());
    for (int t : s.tracks) summarized_.emplace_back(t, s.keyframes.front());
  }
  std::sort(out.replaced.begin(), out.replaced.end());
  return out;
}

void LandmarkLayer::follow(const std::vector<SE3>& before) {
  for (const auto& [track, anchor] : summarized_) {
    const Key key = L(static_cast<std::uint64_t>(track));
    const SE3 moved = graph_.pose3(anchor) * before.at(anchor.index()).inverse();
    graph_.setPoint3(key, moved * graph_.point3(key));
  }
  summarized_.clear();
}

}  // namespace strata
