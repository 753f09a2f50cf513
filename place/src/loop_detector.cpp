#include "strata/place/loop_detector.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include "strata/core/errors.h"
#include "strata/place/batched_search.h"

namespace strata {

LoopDetector::LoopDetector(const Vocabulary& vocabulary, LoopDetectorOptions options)
    : vocabulary_(vocabulary), options_(options), quantizer_(vocabulary.words, vocabulary.graph, options.quantizer) {}

std::vector<int> LoopDetector::quantize(const ImageFeatures& frame, const RatioMatches& previous) {
  const Descriptors& d = frame.descriptors;
  std::vector<int> words(d.rows());
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    QuantizeHint hint{-1, static_cast<std::uint64_t>(frames_.size() * 100003 + i)};
    if (previous.match[i] >= 0) {
      hint.start_word = previous_words_[previous.match[i]];
    } else if (options_.weak_seeds && previous.nearest[i] >= 0) {
      hint.start_word = previous_words_[previous.nearest[i]];
      hint.weak = true;
    }
    const Quantized q = quantizer_.quantize(d.row(i).data(), hint);
    words[i] = q.word;
  }
  return words;
}

int LoopDetector::firstCovisible(const std::vector<int>& origins) const {
  const int current = static_cast<int>(database_.size());
  std::vector<int> sorted = origins;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t k = static_cast<std::size_t>(std::max(1, options_.covisible_tracks));
  return sorted.size() >= k ? std::min(sorted[k - 1], current) : current;
}

FrameLookup LoopDetector::lookUp(const ImageFeatures& frame) {
  if (frame.kind != vocabulary_.kind) {
    throw InvalidArgument(std::string("loop detector: ") + (frame.kind == DescriptorKind::Binary ? "binary" : "float") +
                          " descriptors for a " + (vocabulary_.kind == DescriptorKind::Binary ? "binary" : "float") +
                          " vocabulary");
  }
  if (frame.descriptors.rows() > 0 && frame.descriptors.cols() != vocabulary_.words.cols()) {
    throw InvalidArgument("loop detector: descriptors of " + std::to_string(frame.descriptors.cols()) +
                          " dimensions for a vocabulary of " + std::to_string(vocabulary_.words.cols()) +
                          " (SIFT has 128, ORB bits 256)");
  }
  FrameLookup out;
  out.frame = static_cast<int>(database_.size());
  // Each feature's nearest feature and ratio-test match in the previous frame: its SGNNS seed and its track.
  const RatioMatches previous =
      frames_.empty()
          ? RatioMatches{std::vector<int>(frame.descriptors.rows(), -1), std::vector<int>(frame.descriptors.rows(), -1)}
          : ratioMatches(frame.descriptors, frames_.back()->descriptors, options_.verification.ratio, frame.kind);
  out.previous_match = previous.match;
  const std::vector<int>& match = out.previous_match;
  const std::vector<int> words = quantize(frame, previous);
  const BowVector v = bowVector(words, vocabulary_.idf);
  const int id = out.frame;
  std::vector<int> origins(words.size(), id);
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (match[i] >= 0) origins[i] = previous_origins_[match[i]];
  }
  const long matched = std::count_if(match.begin(), match.end(), [](int m) { return m >= 0; });
  const double smaller =
      frames_.empty() ? 0.0
                      : static_cast<double>(std::min(frame.descriptors.rows(), frames_.back()->descriptors.rows()));
  if (frames_.empty() || smaller == 0 || matched < options_.continuity * smaller) sweep_start_ = id;
  const int before = std::min({id - std::max(1, options_.exclude_recent), firstCovisible(origins), sweep_start_});
  for (const BowMatch& m : database_.query(v, options_.candidates, before)) {
    if (m.score < options_.min_score) break;
    out.candidates.push_back(m);
  }
  database_.add(v);
  frames_.push_back(std::make_shared<const ImageFeatures>(frame));
  previous_words_ = words;
  previous_origins_ = origins;
  return out;
}

std::optional<LoopClosure> LoopDetector::addFrame(const ImageFeatures& frame) {
  const FrameLookup lookup = lookUp(frame);
  std::optional<LoopClosure> found;
  for (const BowMatch& m : lookup.candidates) {
    const Verification check = verifyPair(*frames_[m.image], frame, options_.verification);
    if (!check.accepted) continue;
    found = LoopClosure{lookup.frame, m.image, m.score, check};
    break;
  }
  // Temporal consistency: the same place found again by consecutive frames.
  if (found && pending_ && std::abs(found->match - pending_->match) <= options_.consistency_window) ++agreeing_;
  else agreeing_ = found ? 1 : 0;
  pending_ = found;
  if (found && agreeing_ >= options_.consistency) return found;
  return std::nullopt;
}

}  // namespace strata
