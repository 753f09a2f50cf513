// The object layer end to end on the `small` building: detections with misses, false positives and class
// confusion (the simulator's defaults), associated by the Dirichlet process and by the nearest-neighbour baseline,
// scored against the ground truth.
#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/eval/mapper_scores.h"
#include "strata/sim/simulator.h"

namespace strata {

TEST(ObjectMapping, TheDirichletProcessFindsTheSmallBuildingsObjects) {
  const sim::Dataset d = sim::simulate(sim::sceneByNameOrPath("small")).dataset;
  MapperOptions options;
  const eval::ObjectScores dp = *eval::scoreMapperRun(eval::runMapper(d, options), d).truth->objects;
  options.objects.association = ObjectAssociation::NearestNeighbour;
  const eval::ObjectScores nearest = *eval::scoreMapperRun(eval::runMapper(d, options), d).truth->objects;
  ASSERT_GT(dp.truth, 5u);
  EXPECT_GE(dp.ari, 0.95);
  EXPECT_LE(dp.count_error, 0.05);
  EXPECT_GT(dp.ari, nearest.ari);
  // Every room holds the objects it should, by class.
  EXPECT_EQ(dp.rooms_correct, dp.rooms_truth);
}

TEST(ObjectMapping, RejectsUnknownAssociations) { EXPECT_THROW(parseObjectAssociation("kmeans"), InvalidArgument); }

}  // namespace strata
