// SIFT and ORB through OpenCV on a real image (the DBoW2 demo's Bicocca frames), and clear errors for unreadable
// images.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/place/image_features.h"
#include "test_data.h"

namespace strata {

TEST(SiftFeatures, ExtractsDescriptorsInsideARealImage) {
  STRATA_REQUIRE_DATA_FILE(image, "vision/loop_closure/dbow2_demo_bicocca/image0.png");
  const ImageFeatures f = extractSift(image);
  EXPECT_EQ(f.width, 640);
  EXPECT_EQ(f.height, 480);
  EXPECT_GT(f.descriptors.rows(), 200);  // the data README measured about 481
  EXPECT_EQ(f.descriptors.cols(), 128);
  ASSERT_EQ(static_cast<Eigen::Index>(f.keypoints.size()), f.descriptors.rows());
  for (const Vector2& k : f.keypoints) EXPECT_TRUE(k.x() >= 0 && k.x() < 640 && k.y() >= 0 && k.y() < 480);
  EXPECT_LE(extractSift(image, 50).descriptors.rows(), 50);
}

TEST(OrbFeatures, ExtractsBitVectorsInsideARealImage) {
  STRATA_REQUIRE_DATA_FILE(image, "vision/loop_closure/dbow2_demo_bicocca/image0.png");
  const ImageFeatures f = extractOrb(image, 300);
  EXPECT_EQ(f.kind, DescriptorKind::Binary);
  EXPECT_GT(f.descriptors.rows(), 200);
  EXPECT_LE(f.descriptors.rows(), 300);
  EXPECT_EQ(f.descriptors.cols(), 256);
  EXPECT_TRUE(isBitVectorSet(f.descriptors));
  ASSERT_EQ(static_cast<Eigen::Index>(f.keypoints.size()), f.descriptors.rows());
  // About half the bits of a BRIEF test are set.
  const double ones = f.descriptors.sum() / static_cast<double>(f.descriptors.size());
  EXPECT_GT(ones, 0.3);
  EXPECT_LT(ones, 0.7);
  EXPECT_EQ(extractFeatures(image, DescriptorKind::Float, 50).kind, DescriptorKind::Float);
  EXPECT_THROW(extractOrb("/nonexistent/strata.png"), IoError);
}

TEST(SiftFeatures, UnreadableImagesAreIoErrors) {
  EXPECT_THROW(extractSift("/nonexistent/strata.png"), IoError);
  const auto junk = (std::filesystem::temp_directory_path() / "strata_not_an_image.png").string();
  std::ofstream(junk) << "this is not a PNG";
  EXPECT_THROW(extractSift(junk), IoError);
}

}  // namespace strata
