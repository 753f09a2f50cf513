// Local features of an image through OpenCV (SIFT: 128 floats per keypoint; ORB: 32 bytes, kept as 256 0/1 floats
// would waste space, so ORB arrives with the binary vocabulary). OpenCV stays inside the .cpp file.
#pragma once

#include <string>
#include <vector>

#include "strata/core/types.h"
#include "strata/place/descriptors.h"

namespace strata {

struct ImageFeatures {
  std::vector<Vector2> keypoints;  // pixel coordinates, one per descriptor row
  Descriptors descriptors;
  int width = 0, height = 0;
};

// SIFT on the image's gray levels; at most max_features (0: all) of the strongest. Throws IoError when the image
// cannot be read or decoded.
ImageFeatures extractSift(const std::string& image_path, int max_features = 0);

}  // namespace strata
