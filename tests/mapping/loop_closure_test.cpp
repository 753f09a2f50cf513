// Loop closure in the mapper, end to end on the `small` building: a vocabulary trained on another seed's features,
// then the mapper with odometry and loops only (no planes), scored against the simulator's revisits.
#include <gtest/gtest.h>

#include "mapper_evaluation.h"
#include "strata/sim/simulator.h"

namespace strata {

TEST(LoopClosure, ClosesTheSmallBuildingsRevisitsWithAccuratePoses) {
  sim::SceneDescription scene = sim::sceneByNameOrPath("small");
  sim::SceneDescription other = scene;
  other.seed = scene.seed + 500;
  const sim::Dataset d = sim::simulate(scene).dataset;
  MapperOptions options;
  options.layers = MapperLayers::Odometry;
  const cli::MapperRun without = cli::runMapperOnDataset(d, options);
  options.vocabulary = std::make_shared<const Vocabulary>(cli::vocabularyFromDataset(sim::simulate(other).dataset, 1000));
  const cli::MapperRun with = cli::runMapperOnDataset(d, options);
  const nlohmann::json s = cli::summarize(with, d);
  ASSERT_GT(s["loops_true"].get<int>(), 0);
  EXPECT_GT(s["loops_found"].get<int>(), 0);
  EXPECT_EQ(s["loop_precision"].get<double>(), 1.0) << s.dump();
  EXPECT_GE(s["loop_recall"].get<double>(), 0.5) << s.dump();
  EXPECT_LT(s["loop_translation_error_median"].get<double>(), 0.03) << s.dump();
  EXPECT_LT(s["loop_rotation_error_median"].get<double>(), 0.5) << s.dump();
  // The loops pull the dead-reckoned route back together.
  EXPECT_LT(s["ate_rmse"].get<double>(), 0.5 * cli::summarize(without, d)["ate_rmse"].get<double>()) << s.dump();
  EXPECT_EQ(with.loops.size(), s["loops_found"].get<std::size_t>());
  // The same input gives the same map, bit for bit.
  const cli::MapperRun again = cli::runMapperOnDataset(d, options);
  ASSERT_EQ(again.poses.size(), with.poses.size());
  for (std::size_t k = 0; k < with.poses.size(); ++k) {
    ASSERT_EQ(again.poses[k].translation(), with.poses[k].translation()) << "keyframe " << k;
  }
}

}  // namespace strata

