// nearestKeypoints against brute force on random points (inside the previous points' box and far outside it,
// clustered and spread), ties to the lowest index, empty inputs, non-finite points refused.
#include "strata/place/keypoint_neighbours.h"

#include <limits>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/place/batched_search.h"

namespace strata {
namespace {

std::vector<int> bruteForce(const std::vector<Vector2>& queries, const std::vector<Vector2>& previous) {
  std::vector<int> out;
  for (const Vector2& q : queries) {
    int best = -1;
    for (std::size_t i = 0; i < previous.size(); ++i) {
      if (best < 0 || (previous[i] - q).norm() < (previous[static_cast<std::size_t>(best)] - q).norm())
        best = static_cast<int>(i);
    }
    out.push_back(best);
  }
  return out;
}

TEST(NearestKeypoints, MatchesBruteForce) {
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector2> previous, queries;
    const int n = 1 + static_cast<int>(rng.index(400));
    for (int i = 0; i < n; ++i) {
      // Half the trials clustered in a corner of a 640 x 480 image, as features on one textured object.
      const double spread = trial % 2 ? 640 : 60;
      previous.emplace_back(rng.uniform(0, spread), rng.uniform(0, spread * 0.75));
    }
    for (int i = 0; i < 300; ++i) queries.emplace_back(rng.uniform(-200, 840), rng.uniform(-200, 680));
    EXPECT_EQ(nearestKeypoints(queries, previous), bruteForce(queries, previous)) << "trial " << trial;
  }
}

TEST(NearestKeypoints, TiesGoToTheLowestIndexAndEmptyInputsGiveNothing) {
  const std::vector<Vector2> previous{{10, 0}, {0, 10}, {-10, 0}, {5, 5}};
  EXPECT_EQ(nearestKeypoints({{0, 0}}, {{10, 0}, {0, 10}, {-10, 0}}), std::vector<int>{0});
  EXPECT_EQ(nearestKeypoints({{5, 5.1}, {100, 100}}, previous), (std::vector<int>{3, 3}));
  EXPECT_EQ(nearestKeypoints({{1, 2}}, {}), std::vector<int>{-1});
  EXPECT_TRUE(nearestKeypoints({}, previous).empty());
  const std::vector<Vector2> one_place(5, Vector2(7, 7));  // every previous point in one cell
  EXPECT_EQ(nearestKeypoints({{0, 0}}, one_place), std::vector<int>{0});
}

TEST(NearestKeypoints, RefusesPointsThatAreNotFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(nearestKeypoints({{nan, 0}}, {{0, 0}}), InvalidArgument);
  EXPECT_THROW(nearestKeypoints({{0, 0}}, {{0, std::numeric_limits<double>::infinity()}}), InvalidArgument);
}

// Random features: descriptors of a frame and of the next, where each point moved a few pixels and its descriptor a
// little; the rest of the previous frame's features are other points.
struct TwoFrames {
  ImageFeatures previous, next;
};
TwoFrames twoFrames(int n, std::uint64_t seed) {
  Rng rng(seed);
  TwoFrames f;
  f.previous.descriptors.resize(n, 32);
  f.next.descriptors.resize(n, 32);
  for (int i = 0; i < n; ++i) {
    f.previous.keypoints.emplace_back(rng.uniform(0, 640), rng.uniform(0, 480));
    f.next.keypoints.push_back(f.previous.keypoints.back() + Vector2(rng.normal(0, 3), rng.normal(0, 3)));
    for (int c = 0; c < 32; ++c) {
      f.previous.descriptors(i, c) = static_cast<float>(rng.uniform());
      f.next.descriptors(i, c) = f.previous.descriptors(i, c) + static_cast<float>(rng.normal(0, 0.05));
    }
  }
  return f;
}

TEST(RatioMatchesWithin, OverTheWholeImageItIsTheFramesRatioTest) {
  const TwoFrames f = twoFrames(300, 5);
  const RatioMatches window = ratioMatchesWithin(f.next, f.previous, 1e4);
  const RatioMatches frame = ratioMatches(f.next.descriptors, f.previous.descriptors);
  EXPECT_EQ(window.match, frame.match);
  EXPECT_EQ(window.nearest, frame.nearest);
}

TEST(RatioMatchesWithin, AWindowFindsTheMovedPointsAndOnlyLooksNearby) {
  const TwoFrames f = twoFrames(300, 6);
  // 60 px: about 11 of the previous frame's 300 points in each window.
  const RatioMatches within = ratioMatchesWithin(f.next, f.previous, 60);
  const std::vector<int>& m = within.match;
  int right = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    right += m[i] == static_cast<int>(i);
    if (m[i] >= 0) {
      EXPECT_LE((f.previous.keypoints[static_cast<std::size_t>(m[i])] - f.next.keypoints[i]).norm(), 60);
    }
  }
  EXPECT_GE(right, 290);  // 3 px of motion (sd) against a 60 px window: nearly every point finds its own view
  // A point alone in its window has nothing to compare with: no match.
  ImageFeatures one = f.next, two = f.previous;
  one.keypoints = {{0, 0}};
  one.descriptors = f.next.descriptors.topRows(1);
  two.keypoints = {{1, 0}, {500, 0}};
  two.descriptors = f.previous.descriptors.topRows(2);
  EXPECT_EQ(ratioMatchesWithin(one, two, 10).match, std::vector<int>{-1});
  EXPECT_EQ(ratioMatchesWithin(one, two, 10).nearest, std::vector<int>{0});  // still its nearest in the window
  EXPECT_EQ(ratioMatchesWithin(one, two, 1000).match, matchByRatio(one.descriptors, two.descriptors));
  one.keypoints = {{200, 200}};
  EXPECT_EQ(ratioMatchesWithin(one, two, 10).nearest, std::vector<int>{-1});  // nothing within 10 px
  EXPECT_THROW(ratioMatchesWithin(one, two, 0), InvalidArgument);
  two.descriptors = Descriptors::Zero(2, 8);
  EXPECT_THROW(ratioMatchesWithin(one, two, 10), InvalidArgument);
  two.descriptors = f.previous.descriptors.topRows(3);  // three descriptors for two keypoints
  EXPECT_THROW(ratioMatchesWithin(one, two, 10), InvalidArgument);
}

}  // namespace
}  // namespace strata
