// Loop closure in the mapper, end to end on the `small` building: a vocabulary trained on another seed's features,
// then the mapper with odometry and loops only (no planes), scored against the simulator's revisits.
#include <gtest/gtest.h>

#include "foreign_vocabulary.h"
#include "strata/eval/dataset_adapter.h"
#include "strata/eval/mapper_scores.h"
#include "strata/mapping/loop_closer.h"

namespace strata {

TEST(LoopClosure, ClosesTheSmallBuildingsRevisitsWithAccuratePoses) {
  const testing::DatasetWithVocabulary input = testing::datasetWithForeignVocabulary("small", 1000);
  const sim::Dataset& d = input.dataset;
  MapperOptions options;
  options.layers = MapperLayers::Odometry;
  const eval::MapperRun without = eval::runMapper(d, options);
  options.loops.vocabulary = input.vocabulary;
  const eval::MapperRun with = eval::runMapper(d, options);
  const eval::TruthScores s = *eval::scoreMapperRun(with, d).truth;
  const eval::LoopScores& loops = *s.loops;
  ASSERT_GT(loops.truth, 0u);
  EXPECT_GT(loops.found, 0u);
  EXPECT_EQ(loops.precision, 1.0);
  EXPECT_GE(loops.recall, 0.5);
  EXPECT_LT(loops.translation_error_median, 0.03);
  EXPECT_LT(loops.rotation_error_median, 0.5);
  // The loops pull the dead-reckoned route back together.
  EXPECT_LT(s.ate_rmse, 0.5 * eval::scoreMapperRun(without, d).truth->ate_rmse);
  EXPECT_EQ(with.loops.size(), loops.found);
  // The same input gives the same map, bit for bit.
  const eval::MapperRun again = eval::runMapper(d, options);
  ASSERT_EQ(again.poses.size(), with.poses.size());
  for (std::size_t k = 0; k < with.poses.size(); ++k) {
    ASSERT_EQ(again.poses[k].translation(), with.poses[k].translation()) << "keyframe " << k;
  }
}

namespace {

// The closer over the dataset's keyframes, the poses those of the odometry alone (fixed: what the closer is given
// cannot depend on when its loops come back). Per keyframe the loop returned, then those finish() returns. With
// on_person > 0, each keyframe's tracks whose ids are multiples of `every` are then noted on a person that likely
// (LoopCloser::notePeople).
std::vector<std::optional<MapLoop>> closeLoops(const testing::DatasetWithVocabulary& input, int delay,
                                               double on_person = 0, int every = 1) {
  MapperOptions options;
  options.layers = MapperLayers::Odometry;
  options.loops.vocabulary = input.vocabulary;
  const eval::DatasetAdapter adapter(input.dataset, options);
  LoopClosureOptions o = options.loops.closer;
  o.delay = delay;
  std::vector<SE3> poses{adapter.firstPose()};
  std::optional<LoopCloser> closer;
  std::vector<std::optional<MapLoop>> out;
  for (std::size_t k = 0; k < adapter.keyframes(); ++k) {
    const KeyframeInput in = adapter.keyframe(k);
    if (k > 0) poses.push_back(poses.back() * in.odometry);
    if (!closer) closer.emplace(*input.vocabulary, in.camera->camera, in.camera->T_body_camera, o);
    out.push_back(closer->addKeyframe(
        in.camera->features, {}, [&](int i) { return poses.at(i); }, std::max(0, static_cast<int>(k) - 15)));
    if (on_person > 0) {
      std::vector<std::pair<int, double>> people;
      for (int track : closer->tracks().tracksIn(static_cast<int>(k))) {
        if (track % every == 0) people.emplace_back(track, on_person);
      }
      closer->notePeople(std::move(people));
    }
  }
  for (const MapLoop& loop : closer->finish()) out.emplace_back(loop);
  return out;
}

std::vector<MapLoop> loopsOf(const std::vector<std::optional<MapLoop>>& returned) {
  std::vector<MapLoop> loops;
  for (const auto& l : returned) {
    if (l) loops.push_back(*l);
  }
  return loops;
}

}  // namespace

// The worker thread changes when a loop comes back, not which loop: with a delay of d keyframes, keyframe k's loop
// is the one inline verification gives, returned by keyframe k + d (or by finish()).
TEST(LoopClosure, AWorkerThreadReturnsTheInlineLoopsDelayKeyframesLater) {
  const testing::DatasetWithVocabulary input = testing::datasetWithForeignVocabulary("small", 1000);
  const std::vector<std::optional<MapLoop>> inline_loops = closeLoops(input, 0);
  const int delay = 7;
  const std::vector<std::optional<MapLoop>> delayed = closeLoops(input, delay);
  std::vector<MapLoop> a, b;
  for (const auto& l : inline_loops) {
    if (l) a.push_back(*l);
  }
  for (std::size_t k = 0; k < delayed.size(); ++k) {
    if (!delayed[k]) continue;
    b.push_back(*delayed[k]);
    // Returned `delay` keyframes after its query (those finish() returns come after the last keyframe).
    if (k < inline_loops.size()) {
      EXPECT_EQ(delayed[k]->query + delay, static_cast<int>(k));
    }
  }
  ASSERT_GT(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].query, b[i].query);
    EXPECT_EQ(a[i].match, b[i].match);
    EXPECT_EQ(a[i].T_match_query.translation(), b[i].T_match_query.translation()) << i;
    EXPECT_EQ(a[i].information, b[i].information) << i;
  }
}

// Tracks the caller places on people (the mapper's person sightings) are weighed in the verification as their
// views' own evidence is: more likely moving than LoopClosureOptions::max_dynamic_probability, they give no
// landmark, so that a loop cannot rest on a person who stood in the same place on both visits (bench/dynamic busy
// seed 8, camera-led: a loop on two standing people, 10 of its 13 inliers). Less likely, they are down-weighted,
// and the loops are the same whatever the worker's timing.
TEST(LoopClosure, TracksNotedOnPeopleAreWeighedByTheVerification) {
  const testing::DatasetWithVocabulary input = testing::datasetWithForeignVocabulary("small", 1000);
  const std::vector<MapLoop> plain = loopsOf(closeLoops(input, 0));
  ASSERT_GT(plain.size(), 10u);
  EXPECT_TRUE(loopsOf(closeLoops(input, 0, 0.9)).empty()) << "every landmark on a person: nothing to close a loop";
  const std::vector<MapLoop> inline_loops = loopsOf(closeLoops(input, 0, 0.4, 2));  // half the tracks
  const std::vector<MapLoop> delayed = loopsOf(closeLoops(input, 5, 0.4, 2));
  ASSERT_GT(inline_loops.size(), 10u);
  ASSERT_EQ(inline_loops.size(), delayed.size());
  bool weighed = false;  // the down-weighting moved some loop's pose
  for (std::size_t i = 0; i < inline_loops.size(); ++i) {
    EXPECT_EQ(inline_loops[i].query, delayed[i].query);
    EXPECT_EQ(inline_loops[i].T_match_query.translation(), delayed[i].T_match_query.translation()) << i;
    for (const MapLoop& p : plain) {
      if (p.query == inline_loops[i].query && p.match == inline_loops[i].match)
        weighed |= p.T_match_query.translation() != inline_loops[i].T_match_query.translation();
    }
  }
  EXPECT_TRUE(weighed);
}

}  // namespace strata
