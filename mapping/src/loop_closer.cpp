#include "strata/mapping/loop_closer.h"

#include <algorithm>

#include "loop_verifier.h"
#include "serial_worker.h"
#include "strata/core/errors.h"
#include "strata/place/batched_search.h"

namespace strata {

LoopCloser::LoopCloser(const Vocabulary& vocabulary, const PinholeCamera& camera, const SE3& T_body_camera,
                       LoopClosureOptions options)
    : camera_(camera),
      T_body_camera_(T_body_camera),
      options_(options),
      detector_(vocabulary, options.detector),
      verifier_(std::make_unique<detail::LoopVerifier>(camera, T_body_camera, options)) {
  if (options_.delay < 0) throw InvalidArgument("loop closure delay must be >= 0");
  if (options_.delay > 0) {
    worker_ = std::make_unique<Worker>([this](detail::VerificationJob& job) { return verifier_->add(job); });
  }
}

// The worker goes first: it may be using the verifier.
LoopCloser::~LoopCloser() { worker_.reset(); }

std::optional<MapLoop> LoopCloser::addKeyframe(const ImageFeatures& features, std::vector<PlaneMeasurement> planes,
                                               const std::function<SE3(int)>& body_pose, int first_moving,
                                               const std::vector<double>& dynamic_probability) {
  FrameLookup lookup = detector_.lookUp(features);
  // Features the previous keyframe missed may be in the one before: their tracks continue across the gap.
  std::vector<int> second(lookup.previous_match.size(), -1);
  if (lookup.frame >= 2) {
    const std::vector<int> to_second = matchByRatio(features.descriptors, detector_.frame(lookup.frame - 2).descriptors,
                                                    options_.detector.verification.ratio, features.kind);
    for (std::size_t i = 0; i < second.size(); ++i) {
      if (lookup.previous_match[i] < 0) second[i] = to_second[i];
    }
  }
  tracks_.addKeyframe(lookup.previous_match, second, dynamic_probability);
  detail::VerificationJob job;
  job.frame = detector_.sharedFrame(lookup.frame);
  job.previous_match = std::move(lookup.previous_match);
  job.second_match = std::move(second);
  job.dynamic_probability = dynamic_probability;
  job.tracks_on_people.swap(people_);
  job.planes = std::move(planes);
  job.candidates = std::move(lookup.candidates);
  job.first_moving = std::clamp(first_moving, 0, lookup.frame);
  for (int i = job.first_moving; i <= lookup.frame; ++i) job.poses.push_back(body_pose(i));
  if (!worker_) return verifier_->add(job);
  worker_->submit(std::move(job));
  ++awaited_;
  if (awaited_ <= static_cast<std::size_t>(options_.delay)) return std::nullopt;
  --awaited_;
  return worker_->take();
}

void LoopCloser::notePeople(std::vector<std::pair<int, double>> tracks) {
  people_.insert(people_.end(), tracks.begin(), tracks.end());
}

std::vector<MapLoop> LoopCloser::finish() {
  std::vector<MapLoop> loops;
  for (; awaited_ > 0; --awaited_) {
    if (std::optional<MapLoop> loop = worker_->take()) loops.push_back(std::move(*loop));
  }
  return loops;
}

void LoopCloser::posesChanged(const std::function<SE3(int)>& body_pose) {
  if (awaited_ > 0) throw InvalidArgument("LoopCloser::posesChanged: finish() the keyframes being verified first");
  std::vector<SE3> poses;
  for (int i = 0; i < static_cast<int>(keyframes()); ++i) poses.push_back(body_pose(i));
  verifier_->setPoses(std::move(poses));
}

std::size_t LoopCloser::backlog() const { return worker_ ? worker_->unfinished() : 0; }

}  // namespace strata
