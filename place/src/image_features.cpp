#include "strata/place/image_features.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "strata/core/errors.h"

namespace strata {

ImageFeatures extractSift(const std::string& image_path, int max_features) {
  const cv::Mat image = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw IoError("cannot read image " + image_path);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  cv::SIFT::create(max_features)->detectAndCompute(image, cv::noArray(), keypoints, descriptors);
  ImageFeatures out;
  out.width = image.cols;
  out.height = image.rows;
  out.descriptors.resize(descriptors.rows, 128);
  for (int i = 0; i < descriptors.rows; ++i) {
    for (int j = 0; j < 128; ++j) out.descriptors(i, j) = descriptors.at<float>(i, j);
  }
  for (const cv::KeyPoint& k : keypoints) out.keypoints.emplace_back(k.pt.x, k.pt.y);
  return out;
}

}  // namespace strata
