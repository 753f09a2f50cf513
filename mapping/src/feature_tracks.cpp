#include "strata/mapping/feature_tracks.h"

namespace strata {

void FeatureTracks::addKeyframe(const std::vector<int>& previous_match) {
  const int keyframe = static_cast<int>(track_of_.size());
  std::vector<int> tracks(previous_match.size(), -1);
  for (std::size_t i = 0; i < previous_match.size(); ++i) {
    const int m = previous_match[i];
    int t = keyframe > 0 && m >= 0 && m < static_cast<int>(track_of_.back().size()) ? track_of_.back()[m] : -1;
    if (t >= 0 && tracks_[t].back().keyframe == keyframe) t = -1;  // already continued by another feature
    if (t < 0) {
      t = static_cast<int>(tracks_.size());
      tracks_.emplace_back();
    }
    tracks_[t].push_back({keyframe, static_cast<int>(i)});
    tracks[i] = t;
  }
  track_of_.push_back(std::move(tracks));
}

}  // namespace strata
