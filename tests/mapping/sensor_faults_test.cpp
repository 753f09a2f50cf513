// Sensor faults injected into `small` through the dataset adapter (eval/sensor_faults.h): each run completes, the
// mapper warns of the fault, and the map stays about as good as the clean run's.
#include <gtest/gtest.h>

#include <algorithm>

#include "foreign_vocabulary.h"
#include "strata/core/errors.h"
#include "strata/eval/mapper_run.h"
#include "strata/eval/mapper_scores.h"

namespace strata {
namespace {

struct FaultRun {
  double ate = 0;
  std::vector<InputWarning> warnings;
};

class SensorFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    input_ = new testing::DatasetWithVocabulary(testing::datasetWithForeignVocabulary("small", 1000));
    clean_ = new FaultRun(run({}));
  }
  static void TearDownTestSuite() {
    delete clean_;
    delete input_;
  }

  static FaultRun run(const std::vector<eval::FaultInjection>& faults) {
    MapperOptions options;
    options.loops.vocabulary = input_->vocabulary;
    const eval::MapperRun r = eval::runMapper(input_->dataset, options, {}, eval::DynamicEvidence::Detector, faults);
    return {eval::scoreMapperRun(r, input_->dataset).truth->ate_rmse, r.warnings};
  }

  // The fault over `count` keyframes from a third of the way in: the run warns `problem` `warnings` times, within
  // those keyframes, and its ATE is within `factor` of the clean run's.
  static void expectSurvived(eval::SensorFault fault, std::size_t count, InputProblem problem, std::size_t warnings,
                             double factor = 2.0) {
    const std::size_t first = input_->dataset.odometry.size() / 3;
    const FaultRun faulty = run({{fault, first, count}});
    EXPECT_LE(faulty.ate, factor * clean_->ate) << eval::toString(fault) << ": clean ATE " << clean_->ate;
    std::vector<std::size_t> warned;
    for (const InputWarning& w : faulty.warnings) {
      EXPECT_EQ(w.problem, problem) << eval::toString(fault) << ": " << w.message;
      if (w.problem == problem) warned.push_back(w.keyframe);
    }
    ASSERT_EQ(warned.size(), warnings) << eval::toString(fault) << ": " << toString(problem) << " warnings";
    EXPECT_GE(warned.front(), first) << eval::toString(fault);
    EXPECT_LT(warned.back(), first + count) << eval::toString(fault);
  }

  static testing::DatasetWithVocabulary* input_;
  static FaultRun* clean_;
};

testing::DatasetWithVocabulary* SensorFaults::input_ = nullptr;
FaultRun* SensorFaults::clean_ = nullptr;

TEST_F(SensorFaults, TheCleanRunHasNoWarnings) { EXPECT_TRUE(clean_->warnings.empty()); }

TEST_F(SensorFaults, DroppedScansAreWarnedAndMappedThrough) {
  expectSurvived(eval::SensorFault::DroppedScans, 20, InputProblem::NoLidarPoints, 20);
  expectSurvived(eval::SensorFault::DroppedScans, 1, InputProblem::NoLidarPoints, 1);  // one empty scan
}

TEST_F(SensorFaults, DroppedCameraFramesAreReplacedByEmptyOnes) {
  expectSurvived(eval::SensorFault::DroppedCameraFrames, 20, InputProblem::MissingCameraFrame, 20);
}

TEST_F(SensorFaults, AStuckLidarsRepeatedScansAreIgnored) {
  expectSurvived(eval::SensorFault::StuckLidar, 20, InputProblem::RepeatedScan, 20);
}

TEST_F(SensorFaults, NonFinitePointsAreDropped) {
  expectSurvived(eval::SensorFault::NonFinitePoints, 20, InputProblem::NonFinitePoints, 20);
}

TEST_F(SensorFaults, TimestampsOutOfOrderAreWarned) {
  expectSurvived(eval::SensorFault::DuplicatedTimestamps, 5, InputProblem::RepeatedTimestamp, 5);
  expectSurvived(eval::SensorFault::BackwardTimestamps, 5, InputProblem::TimestampBackwards, 5);
}

TEST_F(SensorFaults, ADetectorSilentForAMinuteIsWarned) {
  const std::vector<double>& t = input_->dataset.timestamps;
  const std::size_t first = t.size() / 3;
  std::size_t count = 1;
  while (first + count < t.size() && t[first + count] - t[first] < 1.5 * kSilentDetectorSeconds) ++count;
  ASSERT_LT(first + count, t.size()) << "the scene is too short for a minute's silence";
  expectSurvived(eval::SensorFault::SilentDetector, count, InputProblem::SilentDetector, 1);
}

TEST_F(SensorFaults, AnOdometrySpikeIsAbsorbedOnceALoopCloses) {
  expectSurvived(eval::SensorFault::OdometrySpike, 1, InputProblem::OdometryJump, 1, 1.2);
}

TEST(SensorFaultSpec, ParsesAndNamesItsProblems) {
  const eval::FaultInjection f = eval::parseFaultInjection("dropped_scans@300+20");
  EXPECT_EQ(f.fault, eval::SensorFault::DroppedScans);
  EXPECT_EQ(f.first, 300u);
  EXPECT_EQ(f.count, 20u);
  EXPECT_EQ(eval::parseFaultInjection("odometry_spike@7").count, 1u);
  auto error = [](const std::string& spec) {
    try {
      eval::parseFaultInjection(spec);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("dropped_scans").find("expected KIND@FIRST[+COUNT]"), std::string::npos);
  EXPECT_NE(error("gremlins@3").find("no kind 'gremlins'"), std::string::npos);
  EXPECT_NE(error("stuck_lidar@x").find("'x' is not a count"), std::string::npos);
  EXPECT_NE(error("stuck_lidar@3+0").find("at least 1"), std::string::npos);
  EXPECT_NE(error("stuck_lidar@3+-2").find("'-2' is not a count"), std::string::npos);
}

}  // namespace
}  // namespace strata
