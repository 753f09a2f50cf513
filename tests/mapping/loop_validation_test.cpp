// Loop validation in the mapper, end to end on the `small` building with odometry and loops only (the map leans
// on its loops): wrong loops injected as a fifth of all are switched off, the true ones kept, and the trajectory
// is as good as without them; with the validation off, the same wrong loops bend it. Inline, and with the loops'
// verification and validation on threads of their own (a delay of 10 keyframes).
#include <gtest/gtest.h>

#include "foreign_vocabulary.h"
#include "strata/core/errors.h"
#include "strata/eval/mapper_scores.h"

namespace strata {

class LoopValidation : public ::testing::TestWithParam<int> {};

TEST_P(LoopValidation, WrongLoopsAreSwitchedOffAndTheTrajectoryStaysAsGood) {
  const testing::DatasetWithVocabulary input = testing::datasetWithForeignVocabulary("small", 1000);
  const sim::Dataset& d = input.dataset;
  MapperOptions options;
  options.layers = MapperLayers::Odometry;
  options.loops.vocabulary = input.vocabulary;
  options.loops.closer.delay = GetParam();
  const eval::TruthScores clean = *eval::scoreMapperRun(eval::runMapper(d, options), d).truth;
  EXPECT_EQ(clean.loops->rejected, 0u);

  options.loops.wrong_loop_share = 0.2;
  const eval::MapperRun wrong = eval::runMapper(d, options);
  const eval::TruthScores s = *eval::scoreMapperRun(wrong, d).truth;
  const eval::LoopScores& loops = *s.loops;
  ASSERT_GT(loops.injected, 0u);
  const double share = static_cast<double>(loops.injected) / static_cast<double>(wrong.loops.size());
  EXPECT_NEAR(share, 0.2, 0.02);
  EXPECT_EQ(loops.injected_rejected, loops.injected);
  EXPECT_EQ(loops.rejected, loops.injected);  // no true loop switched off
  EXPECT_EQ(loops.precision, 1.0);
  EXPECT_LE(s.ate_rmse, 1.1 * clean.ate_rmse);

  options.loops.validate = false;
  const eval::TruthScores bent = *eval::scoreMapperRun(eval::runMapper(d, options), d).truth;
  EXPECT_EQ(bent.loops->rejected, 0u);
  EXPECT_GT(bent.ate_rmse, 2 * clean.ate_rmse);
}

INSTANTIATE_TEST_SUITE_P(Delay, LoopValidation, ::testing::Values(0, 10),
                         [](const ::testing::TestParamInfo<int>& p) { return "Delay" + std::to_string(p.param); });

TEST(LoopValidationOptions, TheWrongLoopShareIsChecked) {
  MapperOptions options;
  options.loops.wrong_loop_share = 0.95;
  EXPECT_THROW(validate(options), InvalidArgument);
  options.loops.wrong_loop_share = -0.1;
  EXPECT_THROW(validate(options), InvalidArgument);
}

}  // namespace strata
