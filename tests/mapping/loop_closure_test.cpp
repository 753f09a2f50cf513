// Loop closure in the mapper, end to end on the `small` building: a vocabulary trained on another seed's features,
// then the mapper with odometry and loops only (no planes), scored against the simulator's revisits.
#include <gtest/gtest.h>

#include "foreign_vocabulary.h"
#include "strata/eval/mapper_scores.h"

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

}  // namespace strata
