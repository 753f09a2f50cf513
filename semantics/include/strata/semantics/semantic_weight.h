// The weight of a camera observation from the probability that it lies on something that moves (a person):
// w = max(min_weight, (1 - p)^2). Its reprojection factor's information is scaled by w (ReprojectionFactor's
// weight), so a feature surely on a person counts as little as min_weight of a static one, and one the detector
// half believes is on a person a quarter: squaring makes doubt cost more than a linear weight would, because a
// moving point's error is not noise about the truth but a bias that many such points share.
#pragma once

#include <algorithm>

namespace strata {

inline double semanticWeight(double dynamic_probability, double min_weight = 0.01) {
  const double p = std::clamp(dynamic_probability, 0.0, 1.0);
  return std::max(min_weight, (1 - p) * (1 - p));
}

}  // namespace strata
