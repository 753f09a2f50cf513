// The mapper's input screening (mapping/src/input_screen.h) on hand-made keyframes whose faults are known.
#include "input_screen.h"

#include <gtest/gtest.h>

#include <limits>

namespace strata {
namespace {

KeyframeInput keyframe(double t, float offset = 0) {
  KeyframeInput in;
  in.timestamp = t;
  for (int i = 0; i < 10; ++i) in.scan.emplace_back(1.0f + offset, static_cast<float>(i), 0.5f);
  return in;
}

std::vector<InputProblem> problems(const std::vector<InputWarning>& warnings) {
  std::vector<InputProblem> out;
  for (const InputWarning& w : warnings) out.push_back(w.problem);
  return out;
}

}  // namespace

TEST(InputScreen, DropsNonFinitePointsAndIgnoresARepeatedScan) {
  InputScreen screen;
  std::vector<InputWarning> w;
  KeyframeInput first = keyframe(0);
  first.scan[3].x() = std::numeric_limits<float>::quiet_NaN();
  first.scan[7].z() = std::numeric_limits<float>::infinity();
  EXPECT_EQ(screen.screen(first, 0, &w).scan.size(), 8u);
  EXPECT_EQ(problems(w), std::vector<InputProblem>{InputProblem::NonFinitePoints});
  EXPECT_NE(w[0].message.find("2 of 10"), std::string::npos) << w[0].message;
  w.clear();
  KeyframeInput again = first;  // the same points a second later: stuck
  again.timestamp = 1;
  EXPECT_TRUE(screen.screen(again, 1, &w).scan.empty());
  EXPECT_EQ(problems(w), (std::vector<InputProblem>{InputProblem::NonFinitePoints, InputProblem::RepeatedScan}));
  w.clear();
  EXPECT_EQ(screen.screen(keyframe(2, 0.01f), 2, &w).scan.size(), 10u);  // moved on: a scan again
  EXPECT_TRUE(w.empty());
  KeyframeInput empty;
  empty.timestamp = 3;
  EXPECT_TRUE(screen.screen(empty, 3, &w).scan.empty());
  EXPECT_EQ(problems(w), std::vector<InputProblem>{InputProblem::NoLidarPoints});
}

TEST(InputScreen, AMissingCameraFrameIsReplacedByAnEmptyOne) {
  InputScreen screen;
  std::vector<InputWarning> w;
  EXPECT_FALSE(screen.screen(keyframe(0), 0, &w).camera);  // no camera at all: nothing to say
  KeyframeInput with = keyframe(1, 0.1f);
  with.camera = CameraInput{};
  with.camera->camera = PinholeCamera{400, 410, 320, 240};
  with.camera->features.keypoints = {Vector2(10, 20)};
  with.camera->features.descriptors = Descriptors::Ones(1, 8);
  screen.screen(with, 1, &w);
  EXPECT_TRUE(w.empty());
  const KeyframeInput stood_in = screen.screen(keyframe(2, 0.2f), 2, &w);
  ASSERT_TRUE(stood_in.camera);
  EXPECT_EQ(stood_in.camera->camera.fx, 400);
  EXPECT_TRUE(stood_in.camera->features.keypoints.empty());
  EXPECT_EQ(stood_in.camera->features.descriptors.rows(), 0);
  EXPECT_EQ(stood_in.camera->features.descriptors.cols(), 8);
  EXPECT_EQ(problems(w), std::vector<InputProblem>{InputProblem::MissingCameraFrame});
}

TEST(InputScreen, TimestampsOutOfOrderAndASilentDetectorAreNoted) {
  InputScreen screen;
  std::vector<InputWarning> w;
  KeyframeInput seen = keyframe(0);
  seen.objects.resize(1);
  screen.screen(seen, 0, &w);
  screen.screen(keyframe(0, 0.1f), 1, &w);
  screen.screen(keyframe(-1, 0.2f), 2, &w);
  EXPECT_EQ(problems(w),
            (std::vector<InputProblem>{InputProblem::RepeatedTimestamp, InputProblem::TimestampBackwards}));
  w.clear();
  screen.screen(keyframe(kSilentDetectorSeconds - 1, 0.3f), 3, &w);
  EXPECT_TRUE(w.empty());
  screen.screen(keyframe(kSilentDetectorSeconds, 0.4f), 4, &w);
  screen.screen(keyframe(kSilentDetectorSeconds + 5, 0.5f), 5, &w);  // warned once per silence
  EXPECT_EQ(problems(w), std::vector<InputProblem>{InputProblem::SilentDetector});
  EXPECT_EQ(w[0].keyframe, 4u);
}

}  // namespace strata
