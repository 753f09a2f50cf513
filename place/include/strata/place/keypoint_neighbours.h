// A frame's features against the previous frame's by where their keypoints are, through a grid over the image: the
// starts an SGNNS quantizer takes (QuantizeHint). At video rate a point moves a few pixels between frames, so its
// view in the previous frame is near it: the nearest keypoint there is often that view, found without comparing
// descriptors, and a ratio test among the features within a few pixels finds the matches for a few descriptor
// distances each, where matchByRatio compares every pair of the two frames (a GEMM that costs more than the
// quantization itself).
#pragma once

#include <vector>

#include "strata/core/types.h"
#include "strata/place/batched_search.h"
#include "strata/place/image_features.h"

namespace strata {

// Per query point, the index of the nearest of `previous` (Euclidean; the lowest index among equals), or -1 when
// `previous` is empty. A uniform grid of about one previous point per cell, searched ring by ring: about constant
// time per query for points spread over an image. InvalidArgument for a coordinate that is not finite.
std::vector<int> nearestKeypoints(const std::vector<Vector2>& queries, const std::vector<Vector2>& previous);

// Lowe's ratio test within a window: per feature of `query`, the previous frame's feature nearest by descriptor
// among those whose keypoint lies within `radius` pixels of its own (`nearest`; -1 when none is), and it again as
// `match` when nearer than `ratio` times the second nearest there (-1 with fewer than two in the window): as
// ratioMatches (batched_search.h) with the window's features for the whole frame's. For video, where a point moves
// a few pixels between frames, that costs a few descriptor distances a feature instead of a GEMM against the whole
// previous frame; with a radius that covers the image it is ratioMatches. InvalidArgument for a radius that is not
// positive, descriptors of two dimensions, a frame whose keypoints and descriptor rows differ in number, or
// keypoints that are not finite.
RatioMatches ratioMatchesWithin(const ImageFeatures& query, const ImageFeatures& previous, double radius,
                                float ratio = 0.8f);

}  // namespace strata
