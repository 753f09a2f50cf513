// Local features of an image through OpenCV: SIFT (128 floats per keypoint) or ORB (32 bytes, as 256 0/1 floats:
// binary_descriptors.h). OpenCV stays inside the .cpp file.
#pragma once

#include <string>
#include <vector>

#include "strata/core/types.h"
#include "strata/place/binary_descriptors.h"
#include "strata/place/descriptors.h"

namespace strata {

struct ImageFeatures {
  std::vector<Vector2> keypoints;  // pixel coordinates, one per descriptor row
  Descriptors descriptors;
  int width = 0, height = 0;
  DescriptorKind kind = DescriptorKind::Float;  // Binary: the rows are bit vectors (ORB)
};

// SIFT on the image's gray levels; at most max_features (0: all) of the strongest. Throws IoError when the image
// cannot be read or decoded.
ImageFeatures extractSift(const std::string& image_path, int max_features = 0);

// ORB (oriented FAST, rotated BRIEF) on the gray levels, at most max_features (0: 1000) of the strongest; the
// descriptors are bit vectors. Throws IoError as extractSift does.
ImageFeatures extractOrb(const std::string& image_path, int max_features = 0);

// SIFT for Float, ORB for Binary: the features a vocabulary of that kind quantizes.
ImageFeatures extractFeatures(const std::string& image_path, DescriptorKind kind, int max_features = 0);

}  // namespace strata
