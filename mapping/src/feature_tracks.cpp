#include "strata/mapping/feature_tracks.h"

#include <algorithm>

namespace strata {

void FeatureTracks::addKeyframe(const std::vector<int>& previous_match, const std::vector<int>& second_match,
                                const std::vector<double>& dynamic_probability) {
  const int keyframe = static_cast<int>(track_of_.size());
  std::vector<int> tracks(previous_match.size(), -1);
  // The track of feature m of keyframe `back` (1: the previous one, 2: the one before), if it may continue here.
  auto continuable = [&](int back, int m) {
    if (keyframe < back || m < 0 || m >= static_cast<int>(track_of_[keyframe - back].size())) return -1;
    const int t = track_of_[keyframe - back][m];
    return tracks_[t].back().keyframe == keyframe - back ? t : -1;  // not already continued since
  };
  for (std::size_t i = 0; i < previous_match.size(); ++i) {
    int t = continuable(1, previous_match[i]);
    if (t < 0 && i < second_match.size()) t = continuable(2, second_match[i]);
    if (t < 0) {
      t = static_cast<int>(tracks_.size());
      tracks_.emplace_back();
      dynamic_.push_back(0.0);
    }
    tracks_[t].push_back({keyframe, static_cast<int>(i)});
    if (i < dynamic_probability.size()) {
      dynamic_[t] = 1 - (1 - dynamic_[t]) * (1 - std::clamp(dynamic_probability[i], 0.0, 1.0));
    }
    tracks[i] = t;
  }
  track_of_.push_back(std::move(tracks));
}

}  // namespace strata
