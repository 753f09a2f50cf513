// Where the features' dynamic probabilities come from (eval/dataset_adapter.h): the ground truth's people, and the
// placebo's draws of static points, on a dataset built by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <vector>

#include "strata/core/errors.h"
#include "strata/eval/dataset_adapter.h"

namespace strata::eval {
namespace {

// 2,000 landmarks, the first 200 on a person; each seen once in each of two keyframes (4,000 features, 400 on people).
sim::Dataset twoKeyframes() {
  sim::Dataset d;
  d.odometry = {SE3(), SE3()};
  sim::GroundTruth truth;
  for (std::int64_t id = 0; id < 2000; ++id) {
    truth.landmarks.push_back({id, Vector3::Zero(), id < 200 ? 0 : -1});
    for (std::uint32_t k = 0; k < 2; ++k) {
      sim::FeatureObservation f;
      f.keyframe = k;
      f.landmark = id;
      d.features.push_back(f);
    }
  }
  d.truth = truth;
  return d;
}

// The ids of the landmarks whose features are marked dynamic (each landmark's two features agree, checked).
std::vector<std::int64_t> marked(const sim::Dataset& d, EvidenceSource evidence) {
  const std::vector<std::vector<double>> p = dynamicProbabilities(d, ObjectLayerOptions{}, evidence);
  EXPECT_EQ(p.size(), 2u);
  std::vector<std::int64_t> ids;
  for (std::size_t i = 0; i < p[0].size(); ++i) {
    EXPECT_EQ(p[0][i], p[1][i]);
    EXPECT_TRUE(p[0][i] == 0.0 || p[0][i] == 1.0);
    if (p[0][i] == 1.0) ids.push_back(static_cast<std::int64_t>(i));  // feature i of a keyframe is landmark i
  }
  return ids;
}

TEST(DynamicEvidence, TheGroundTruthMarksThePeopleAndNothingElse) {
  const std::vector<std::int64_t> ids = marked(twoKeyframes(), DynamicEvidence::GroundTruth);
  ASSERT_EQ(ids.size(), 200u);
  EXPECT_EQ(ids.front(), 0);
  EXPECT_EQ(ids.back(), 199);
}

TEST(DynamicEvidence, EachPlaceboDrawTakesAsManyStaticPointsAndAnotherSetOfThem) {
  const sim::Dataset d = twoKeyframes();
  std::vector<std::vector<std::int64_t>> draws;
  for (std::uint64_t draw = 0; draw < 3; ++draw) {
    draws.push_back(marked(d, {DynamicEvidence::Placebo, draw}));
    const std::vector<std::int64_t>& ids = draws.back();
    // Static points only, each with chance 200 / 1800: 200 expected, binomial sigma 13.3; 4 sigma either way.
    EXPECT_GE(ids.front(), 200);
    EXPECT_NEAR(static_cast<double>(ids.size()), 200.0, 54.0);
    EXPECT_EQ(marked(d, {DynamicEvidence::Placebo, draw}), ids);  // a draw is the same draw each time
  }
  // Different draws share about 1/9 of their points (independent), far from all of them.
  for (std::size_t a = 0; a < draws.size(); ++a) {
    for (std::size_t b = a + 1; b < draws.size(); ++b) {
      std::vector<std::int64_t> both;
      std::set_intersection(draws[a].begin(), draws[a].end(), draws[b].begin(), draws[b].end(),
                            std::back_inserter(both));
      EXPECT_LT(static_cast<double>(both.size()), 0.3 * static_cast<double>(draws[a].size()));
    }
  }
  // The detector's evidence marks nothing here (no feature falls in a box).
  EXPECT_TRUE(marked(d, DynamicEvidence::Detector).empty());
}

TEST(DynamicEvidence, TheGroundTruthsAndThePlacebosNeedTheGroundTruth) {
  sim::Dataset d = twoKeyframes();
  d.truth.reset();
  EXPECT_THROW(dynamicProbabilities(d, ObjectLayerOptions{}, DynamicEvidence::GroundTruth), InvalidArgument);
  EXPECT_THROW(dynamicProbabilities(d, ObjectLayerOptions{}, {DynamicEvidence::Placebo, 1}), InvalidArgument);
}

}  // namespace
}  // namespace strata::eval
