#include "strata/place/image_features.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "strata/core/errors.h"

namespace strata {

namespace {

cv::Mat readGray(const std::string& image_path) {
  cv::Mat image = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw IoError("cannot read image " + image_path);
  return image;
}

ImageFeatures withKeypoints(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints) {
  ImageFeatures out;
  out.width = image.cols;
  out.height = image.rows;
  for (const cv::KeyPoint& k : keypoints) out.keypoints.emplace_back(k.pt.x, k.pt.y);
  return out;
}

}  // namespace

ImageFeatures extractSift(const std::string& image_path, int max_features) {
  const cv::Mat image = readGray(image_path);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  cv::SIFT::create(max_features)->detectAndCompute(image, cv::noArray(), keypoints, descriptors);
  ImageFeatures out = withKeypoints(image, keypoints);
  out.descriptors.resize(descriptors.rows, 128);
  for (int i = 0; i < descriptors.rows; ++i) {
    for (int j = 0; j < 128; ++j) out.descriptors(i, j) = descriptors.at<float>(i, j);
  }
  return out;
}

ImageFeatures extractOrb(const std::string& image_path, int max_features) {
  const cv::Mat image = readGray(image_path);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  cv::ORB::create(max_features > 0 ? max_features : 1000)
      ->detectAndCompute(image, cv::noArray(), keypoints, descriptors);
  ImageFeatures out = withKeypoints(image, keypoints);
  out.kind = DescriptorKind::Binary;
  if (descriptors.empty()) {
    out.descriptors.resize(0, 256);
    return out;
  }
  const cv::Mat packed = descriptors.isContinuous() ? descriptors : descriptors.clone();
  out.descriptors = unpackBits(packed.ptr<std::uint8_t>(0), packed.rows, packed.cols);
  return out;
}

ImageFeatures extractFeatures(const std::string& image_path, DescriptorKind kind, int max_features) {
  return kind == DescriptorKind::Binary ? extractOrb(image_path, max_features) : extractSift(image_path, max_features);
}

}  // namespace strata
