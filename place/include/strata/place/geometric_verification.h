// Geometric verification of a loop candidate between two images: ratio-test matches, then an essential matrix by
// RANSAC (OpenCV) and the relative pose it holds. Without calibration the focal length is guessed as the image's
// larger side (a 53-degree field of view); the inlier count, not the pose, is what accepts a loop then.
#pragma once

#include "strata/core/types.h"
#include "strata/place/image_features.h"

namespace strata {

struct VerificationOptions {
  float ratio = 0.8f;    // Lowe's ratio test
  int min_matches = 20;  // before RANSAC
  int min_inliers = 25;  // of the essential matrix
  double pixel_threshold = 1.5;
  double focal = 0;  // [px]; 0: the image's larger side
};

struct Verification {
  bool accepted = false;
  int matches = 0, inliers = 0;
  Matrix3 R_ab = Matrix3::Identity();  // rotation of b's camera in a's frame
  Vector3 t_ab = Vector3::Zero();      // unit direction (scale is not observable from two views)
};

Verification verifyPair(const ImageFeatures& a, const ImageFeatures& b, const VerificationOptions& options = {});

}  // namespace strata
