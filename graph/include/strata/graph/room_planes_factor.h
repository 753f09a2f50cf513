// A room (after S-Graphs) tied to its walls: a corridor has one pair of opposite walls, a room two.
//
// The room's centre c (Point3) sits midway between each pair's walls a, b, whose normals both face into the room
// (the face the sensor saw), so the signed distances s_a(c) = n_a . c + d_a and s_b(c) are equal there; and the two
// walls of a pair are parallel, n_a = -n_b. Residual (4 per pair):
//   [ (s_a(c) - s_b(c)) / (2 sigma_centre) ;  (n_a + n_b) / sigma_parallel ]
// The second part has three entries with rank two near the solution (its component along n_a is second order).
// Jacobians (Plane3 tangent [dn1, dn2, dd], dn/d(dn1, dn2) = B(n) at the origin of the retraction):
//   d s_a / d c = n_a^T,  d s_a / d plane_a = [c^T B(n_a), 1],  d (n_a + n_b) / d plane_a = [B(n_a), 0].
// The centre's height is left to FloorRoomFactor (its z gradient here is (n_a - n_b)_z ~ 0 for vertical walls).
// A corridor (one pair) leaves the centre free along it; one more residual holds it near where it was detected:
//   (u_a . c - along) / sigma_along with u_a = (-n_a,y, n_a,x, 0), d/dc = u_a^T, d/d plane_a = [c^T M B(n_a), 0],
// where M is the quarter turn about z with u_a = M n_a.
#pragma once

#include <utility>
#include <vector>

#include "strata/graph/factor.h"

namespace strata {

class RoomPlanesFactor final : public Factor {
 public:
  // Keys are [room, a_0, b_0, a_1, b_1, ...]. Throws InvalidArgument for no pairs, more than two, a plane used
  // twice, or sigmas that are not positive and finite.
  RoomPlanesFactor(Key room, const std::vector<std::pair<Key, Key>>& wall_pairs, double centre_sigma,
                   double parallel_sigma);
  // A corridor whose centre is held at `along` (u_a . c) within along_sigma.
  RoomPlanesFactor(Key room, const std::pair<Key, Key>& walls, double centre_sigma, double parallel_sigma, double along,
                   double along_sigma);
  int residualDimension() const override { return 4 * pairs() + (along_sigma_ > 0 ? 1 : 0); }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;

  int pairs() const { return static_cast<int>(keys().size() - 1) / 2; }
  std::vector<std::pair<Key, Key>> wallPairs() const;
  double centreSigma() const { return centre_sigma_; }
  double parallelSigma() const { return parallel_sigma_; }
  double along() const { return along_; }
  double alongSigma() const { return along_sigma_; }  // 0 when the centre is not held along the walls

 private:
  double centre_sigma_, parallel_sigma_;
  double along_ = 0, along_sigma_ = 0;
};

}  // namespace strata
