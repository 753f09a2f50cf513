// How well a point's views fix it, as Civera, Davison and Montiel's linearity index of a Euclidean point (IEEE T-RO
// 2008): L = 4 sigma_d / d, with d the point's distance from the first view's camera and sigma_d its standard
// deviation along that ray given the views (their whitened Jacobians at the current values, the poses held). Below
// about 0.1 the projection is close to linear over the point's uncertainty, so a Gauss-Newton model of its views (a
// marginal summary, say) holds; a point seen over a short baseline, far away, has a large index.
#pragma once

#include <vector>

#include "strata/graph/factor_graph.h"

namespace strata {

// views: ReprojectionFactors on the Point3 `point` (others are InvalidArgument). Infinite when the views leave the
// point free along some direction or cannot be evaluated.
double pointLinearityIndex(const FactorGraph& graph, Key point, const std::vector<FactorId>& views);

}  // namespace strata
