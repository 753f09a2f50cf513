// Feature tracks over a keyframe sequence: a feature matched to one of the previous keyframe continues that
// feature's track; one matched only to a feature of the keyframe before (whose track the previous keyframe did
// not continue: the point was missed once) continues that track; any other starts a new one. A track is one landmark
// seen from consecutive keyframes; its observations triangulate it with the keyframes' current poses.
#pragma once

#include <vector>

namespace strata {

class FeatureTracks {
 public:
  struct Observation {
    int keyframe = 0, feature = 0;
  };

  // The next keyframe's features; previous_match[i] is feature i's match in the previous keyframe, or -1, and
  // second_match[i] (optional) its match in the keyframe before that. Two features matched to one feature: the
  // first continues its track, the second starts its own. dynamic_probability[i] (optional; 0 when absent) is how
  // likely feature i lies on something that moves.
  void addKeyframe(const std::vector<int>& previous_match, const std::vector<int>& second_match = {},
                   const std::vector<double>& dynamic_probability = {});

  std::size_t keyframes() const { return track_of_.size(); }
  std::size_t size() const { return tracks_.size(); }
  int trackOf(int keyframe, int feature) const { return track_of_.at(keyframe).at(feature); }
  const std::vector<int>& tracksIn(int keyframe) const { return track_of_.at(keyframe); }
  const std::vector<Observation>& observations(int track) const { return tracks_.at(track); }
  // How likely the track lies on something that moves, from its views so far taken as independent looks: it is
  // static only if every view's evidence that it moves is wrong, 1 - prod_i (1 - p_i). A point on a person is on
  // the person in every view, though a detector finds the person in some views only and near the box's edge less
  // surely; a view without a dynamic detection (p_i = 0) leaves the probability as it was.
  double dynamicProbability(int track) const { return dynamic_.at(track); }

 private:
  std::vector<std::vector<int>> track_of_;        // per keyframe, per feature
  std::vector<std::vector<Observation>> tracks_;  // in keyframe order
  std::vector<double> dynamic_;                   // per track
};

}  // namespace strata
