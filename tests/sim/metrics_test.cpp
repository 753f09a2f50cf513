#include "strata/sim/metrics.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata::sim {
namespace {

std::vector<SE3> randomTrajectory(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<SE3> out{SE3()};
  for (int i = 1; i < n; ++i) {
    Vector6 xi;
    xi << rng.normal3(0.5), rng.normal3(0.1);
    out.push_back(out.back() * SE3::exp(xi));
  }
  return out;
}

std::vector<Vector2> square(double x0, double y0, double side) {
  return {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
}

}  // namespace

TEST(Metrics, IdenticalTrajectoriesHaveNoError) {
  const auto t = randomTrajectory(50, 1);
  EXPECT_NEAR(absoluteTrajectoryError(t, t).rmse, 0, 1e-9);
  EXPECT_NEAR(relativePoseError(t, t).rmse, 0, 1e-9);
}

TEST(Metrics, AlignmentRemovesARigidOffset) {
  const auto truth = randomTrajectory(60, 2);
  const SE3 offset(SO3::exp(Vector3(0.1, -0.3, 1.2)), Vector3(5, -2, 1));
  std::vector<SE3> moved;
  for (const SE3& p : truth) moved.push_back(offset * p);
  EXPECT_NEAR(absoluteTrajectoryError(moved, truth).rmse, 0, 1e-9);
  EXPECT_GT(absoluteTrajectoryError(moved, truth, false).rmse, 1.0);
  // RPE is blind to a global offset.
  EXPECT_NEAR(relativePoseError(moved, truth).rmse, 0, 1e-9);
  const SE3 T = umeyamaAlignment(
      {moved[0].translation(), moved[7].translation(), moved[20].translation(), moved[40].translation()},
      {truth[0].translation(), truth[7].translation(), truth[20].translation(), truth[40].translation()});
  EXPECT_TRUE((T * offset).isApprox(SE3(), 1e-9));
}

TEST(Metrics, KnownTranslationErrors) {
  std::vector<SE3> truth, estimate;
  for (int i = 0; i < 4; ++i) {
    truth.push_back(SE3(SO3(), Vector3(i, 0, 0)));
    estimate.push_back(SE3(SO3(), Vector3(i, i % 2 ? 0.3 : -0.3, 0)));  // a zig-zag of +-0.3 m
  }
  const ErrorStatistics ate = absoluteTrajectoryError(estimate, truth, false);
  EXPECT_NEAR(ate.rmse, 0.3, 1e-12);
  EXPECT_NEAR(ate.max, 0.3, 1e-12);
  // Each step moves 0.6 m sideways.
  EXPECT_NEAR(relativePoseError(estimate, truth).rmse, 0.6, 1e-12);
  EXPECT_THROW(absoluteTrajectoryError(estimate, {truth[0]}), InvalidArgument);
}

TEST(Metrics, AdjustedRandIndexOfKnownLabelings) {
  const std::vector<int> a{0, 0, 0, 1, 1, 1};
  EXPECT_DOUBLE_EQ(adjustedRandIndex(a, a), 1.0);
  EXPECT_DOUBLE_EQ(adjustedRandIndex(a, {5, 5, 5, 2, 2, 2}), 1.0);  // permuted names
  // Hand-computed: contingency [[2,1,0],[0,1,2]]: index 2, expected 6*3/15 = 1.2, max 4.5 -> 0.8 / 3.3.
  EXPECT_NEAR(adjustedRandIndex(a, {0, 0, 1, 1, 2, 2}), 0.8 / 3.3, 1e-12);
  EXPECT_NEAR(adjustedRandIndex({0, 0, 1, 1}, {0, 0, 1, 2}), 0.5714285714285714, 1e-12);
  EXPECT_LT(adjustedRandIndex({0, 0, 1, 1}, {0, 1, 0, 1}), 0.0);
  EXPECT_THROW(adjustedRandIndex({0}, {0, 1}), InvalidArgument);
  EXPECT_DOUBLE_EQ(countError(95, 100), 0.05);
}

TEST(Metrics, PlanesMatchWithinAngleAndOffsetWhateverTheSign) {
  const std::vector<PlaneCandidate> truth{
      {Plane3(Vector3::UnitX(), -2)}, {Plane3(Vector3::UnitY(), 3)}, {Plane3(Vector3::UnitZ(), 0)}};
  const std::vector<PlaneCandidate> estimates{
      {Plane3(-Vector3::UnitX(), 2.05)},   // the first, opposite sign, 5 cm off
      {Plane3(Vector3(0, 1, 0.05), 3.0)},  // the second, 2.9 degrees off
      {Plane3(Vector3::UnitY(), -1)},      // nothing
  };
  const MatchScore s = matchPlanes(estimates, truth);
  EXPECT_EQ(s.true_positives, 2u);
  EXPECT_EQ(s.false_positives, 1u);
  EXPECT_EQ(s.false_negatives, 1u);
  EXPECT_NEAR(s.precision, 2.0 / 3, 1e-12);
  EXPECT_NEAR(s.f1, 2.0 / 3, 1e-12);
  // Height ranges that do not overlap never match (the same wall line on another floor).
  PlaneCandidate upstairs{Plane3(Vector3::UnitX(), -2), 3.0, 6.0};
  PlaneCandidate downstairs{Plane3(Vector3::UnitX(), -2), 0.0, 2.7};
  EXPECT_EQ(matchPlanes({upstairs}, {downstairs}).true_positives, 0u);
  PlaneCandidate reaching_down{Plane3(Vector3::UnitX(), -2), 2.2, 6.0};  // overlaps downstairs by 0.5 m of 2.7
  EXPECT_EQ(matchPlanes({reaching_down}, {downstairs}).true_positives, 0u);
  EXPECT_EQ(matchPlanes({reaching_down}, {upstairs}).true_positives, 1u);
}

TEST(Metrics, FacesOfAWallMatchOnlyTheirOwnSideWhenAsked) {
  // A 0.1 m wall: face A at x = 2 facing -x, face B at x = 2.1 facing +x; the estimate of A is 0.08 m too far.
  const std::vector<PlaneCandidate> truth{{Plane3(-Vector3::UnitX(), 2)}, {Plane3(Vector3::UnitX(), -2.1)}};
  const std::vector<PlaneCandidate> estimate_a{{Plane3(-Vector3::UnitX(), 2.08)}};
  const MatchScore either = matchPlanes(estimate_a, truth);
  ASSERT_EQ(either.matches.size(), 1u);
  EXPECT_EQ(either.matches[0].second, 1);  // B's plane is nearer, whatever the facing
  const MatchScore facing = matchPlanes(estimate_a, truth, 10, 0.2, true);
  ASSERT_EQ(facing.matches.size(), 1u);
  EXPECT_EQ(facing.matches[0].second, 0);
  EXPECT_EQ(matchPlanes({{Plane3(Vector3::UnitX(), -2)}}, {truth[0]}, 10, 0.2, true).true_positives, 0u);
}

TEST(Metrics, RoomsMatchByFootprintOverlap) {
  EXPECT_NEAR(intersectionArea(square(0, 0, 2), square(1, 1, 2)), 1.0, 1e-12);
  EXPECT_NEAR(polygonArea(square(0, 0, 3)), 9.0, 1e-12);
  const std::vector<RoomCandidate> truth{{square(0, 0, 4), 0}, {square(4, 0, 4), 0}, {square(0, 0, 4), 3}};
  const std::vector<RoomCandidate> estimates{{square(0.3, 0.2, 4), 0}, {square(6, 2, 4), 0}, {square(0, 0, 4), 3.2}};
  const MatchScore s = matchRooms(estimates, truth);
  EXPECT_EQ(s.true_positives, 2u);  // the second estimate overlaps its room by IoU 4/28
  EXPECT_EQ(s.matches, (std::vector<std::pair<int, int>>{{0, 0}, {2, 2}}));
}

TEST(Metrics, InsetAreaIsTheFloorInsideTheWalls) {
  EXPECT_NEAR(insetArea(square(0, 0, 4), 0.1), 3.8 * 3.8, 1e-9);
  // An L of 8 x 8 without its 4 x 4 corner (48 m^2): inset by 0.5, 7 x 3 plus 3 x 4 (33 m^2), either orientation.
  std::vector<Vector2> l{{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 8}, {0, 8}};
  EXPECT_NEAR(insetArea(l, 0.5), 33, 1e-4);
  std::reverse(l.begin(), l.end());
  EXPECT_NEAR(insetArea(l, 0.5), 33, 1e-4);
  EXPECT_NEAR(insetArea(square(0, 0, 1), 0.6), 0, 1e-12);  // nothing left
  EXPECT_EQ(insetArea({{0, 0}, {1, 0}}, 0.1), 0);          // no polygon
}

TEST(Metrics, FloorsMatchByElevation) {
  const MatchScore s = matchFloors({0.1, 3.3, 9.0}, {0.0, 3.0, 6.0});
  EXPECT_EQ(s.true_positives, 2u);
  EXPECT_NEAR(s.recall, 2.0 / 3, 1e-12);
}

TEST(Metrics, LoopClosurePrecisionAndRecall) {
  const std::vector<std::pair<int, int>> truth{{1, 60}, {2, 60}, {5, 80}, {10, 100}};
  const LoopScore s = scoreLoops({{60, 2}, {80, 40}, {100, 10}}, truth);
  EXPECT_EQ(s.correct, 2u);
  EXPECT_NEAR(s.precision, 2.0 / 3, 1e-12);
  EXPECT_EQ(s.queries_with_revisit, 3u);
  EXPECT_NEAR(s.recall, 2.0 / 3, 1e-12);
}

TEST(Metrics, LoopClosureReobservationsCountAsCorrectButNotAsRecall) {
  const std::vector<std::pair<int, int>> truth{{1, 60}, {10, 100}};
  // (40, 80) sees the same place although the strict rule does not list it; 80 has no strict revisit.
  const auto same_place = [](int i, int j) { return i == 40 && j == 80; };
  const LoopScore s = scoreLoops({{80, 40}, {100, 10}, {70, 3}}, truth, same_place);
  EXPECT_EQ(s.correct, 2u);
  EXPECT_NEAR(s.precision, 2.0 / 3, 1e-12);
  EXPECT_EQ(s.queries_with_revisit, 2u);
  EXPECT_EQ(s.queries_found, 1u);
}

TEST(Metrics, SeeTheSamePlaceCountsSharedStaticLandmarks) {
  Dataset d;
  d.odometry.resize(3);
  d.truth.emplace();
  d.truth->landmarks = {
      {1, Vector3::Zero(), -1}, {2, Vector3::Zero(), -1}, {3, Vector3::Zero(), 0}};  // 3 is on a person
  auto see = [&](std::uint32_t k, std::int64_t l) {
    FeatureObservation f;
    f.keyframe = k;
    f.landmark = l;
    d.features.push_back(f);
  };
  see(0, 1), see(0, 2), see(0, 3), see(1, 1), see(1, 2), see(2, 3), see(2, 1);
  const auto two = seeTheSamePlace(d, 2);
  EXPECT_TRUE(two(0, 1));
  EXPECT_FALSE(two(0, 2));  // one static landmark and one on a person in common
  EXPECT_TRUE(seeTheSamePlace(d, 1)(0, 2));
  EXPECT_FALSE(two(0, 7));  // no such keyframe
  EXPECT_THROW(seeTheSamePlace(Dataset{}, 1), InvalidArgument);
}

}  // namespace strata::sim
