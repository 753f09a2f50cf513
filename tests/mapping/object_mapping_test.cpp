// The object layer end to end on the `small` building: detections with misses, false positives and class
// confusion (the simulator's defaults), associated by the Dirichlet process and by the nearest-neighbour baseline,
// scored against the ground truth.
#include <gtest/gtest.h>

#include "mapper_evaluation.h"
#include "strata/core/errors.h"
#include "strata/sim/simulator.h"

namespace strata {

TEST(ObjectMapping, TheDirichletProcessFindsTheSmallBuildingsObjects) {
  const sim::Dataset d = sim::simulate(sim::sceneByNameOrPath("small")).dataset;
  MapperOptions options;
  const nlohmann::json dp = cli::summarize(cli::runMapperOnDataset(d, options), d);
  options.association = ObjectAssociation::NearestNeighbour;
  const nlohmann::json nearest = cli::summarize(cli::runMapperOnDataset(d, options), d);
  ASSERT_GT(dp["objects_true"].get<int>(), 5) << dp.dump();
  EXPECT_GE(dp["object_ari"].get<double>(), 0.95) << dp.dump();
  EXPECT_LE(dp["object_count_error"].get<double>(), 0.05) << dp.dump();
  EXPECT_GT(dp["object_ari"].get<double>(), nearest["object_ari"].get<double>()) << nearest.dump();
  // Every room holds the objects it should, by class.
  EXPECT_EQ(dp["object_rooms_correct"], dp["object_rooms_true"]) << dp.dump();
}

TEST(ObjectMapping, RejectsUnknownAssociations) { EXPECT_THROW(parseObjectAssociation("kmeans"), InvalidArgument); }

}  // namespace strata
