// Feature tracks on hand-made matches: continued, started, split where two features claim one.
#include "strata/mapping/feature_tracks.h"

#include <gtest/gtest.h>

namespace strata {

TEST(FeatureTracks, ContinuesMatchedFeaturesAndStartsTheOthers) {
  FeatureTracks tracks;
  tracks.addKeyframe({-1, -1, -1});  // three new tracks: 0, 1, 2
  tracks.addKeyframe({2, -1, 0});    // feature 0 continues track 2, feature 1 starts track 3, feature 2 continues 0
  tracks.addKeyframe({0, 0, 1});     // two features claim feature 0 of keyframe 1: the second starts track 4
  EXPECT_EQ(tracks.size(), 5u);
  EXPECT_EQ(tracks.tracksIn(1), (std::vector<int>{2, 3, 0}));
  EXPECT_EQ(tracks.tracksIn(2), (std::vector<int>{2, 4, 3}));
  const auto& long_track = tracks.observations(2);
  ASSERT_EQ(long_track.size(), 3u);
  EXPECT_EQ(long_track[0].keyframe, 0);
  EXPECT_EQ(long_track[0].feature, 2);
  EXPECT_EQ(long_track[2].keyframe, 2);
  EXPECT_EQ(long_track[2].feature, 0);
  EXPECT_EQ(tracks.observations(1).size(), 1u);  // feature 1 of keyframe 0 was never matched again
  EXPECT_EQ(tracks.trackOf(2, 1), 4);
}

TEST(FeatureTracks, IgnoresMatchesOutsideThePreviousKeyframe) {
  FeatureTracks tracks;
  tracks.addKeyframe({-1});
  tracks.addKeyframe({5, 0});  // feature 0 names a feature keyframe 0 does not have
  EXPECT_EQ(tracks.tracksIn(1), (std::vector<int>{1, 0}));
}

}  // namespace strata

namespace strata {

TEST(FeatureTracks, ContinuesAcrossAKeyframeThatMissedThePoint) {
  FeatureTracks tracks;
  tracks.addKeyframe({-1, -1});         // tracks 0, 1
  tracks.addKeyframe({1});              // track 1 continues; track 0 missed
  tracks.addKeyframe({-1, 0}, {0, 1});  // feature 0: track 0 across the gap; feature 1 continues track 1 directly
  EXPECT_EQ(tracks.tracksIn(2), (std::vector<int>{0, 1}));
  EXPECT_EQ(tracks.observations(0).size(), 2u);
  // A track the previous keyframe continued is not taken again from the one before.
  tracks.addKeyframe({-1}, {1});
  EXPECT_EQ(tracks.tracksIn(3), (std::vector<int>{2}));
}

}  // namespace strata

namespace strata {

TEST(FeatureTracks, EachViewsDynamicEvidenceAddsUp) {
  FeatureTracks tracks;
  tracks.addKeyframe({-1, -1}, {}, {0.0, 0.5});  // tracks 0 (static so far), 1 (on a person)
  tracks.addKeyframe({0, 1}, {}, {0.2, 0.0});    // the person detector missed track 1's person this time
  tracks.addKeyframe({0, 1});                    // no semantic evidence at all
  EXPECT_DOUBLE_EQ(tracks.dynamicProbability(0), 0.2);
  EXPECT_DOUBLE_EQ(tracks.dynamicProbability(1), 0.5);
  tracks.addKeyframe({0, 1}, {}, {0.0, 0.5});  // seen on the person again: 1 - 0.5 * 0.5
  EXPECT_DOUBLE_EQ(tracks.dynamicProbability(1), 0.75);
  EXPECT_DOUBLE_EQ(tracks.dynamicProbability(0), 0.2);
  tracks.addKeyframe({-1}, {}, {1.5});  // out of range: clamped
  EXPECT_DOUBLE_EQ(tracks.dynamicProbability(2), 1.0);
}

}  // namespace strata
