// A room of any shape tied to the walls that bound it: its centre c (Point3) keeps, from each wall i, the signed
// distance it had when the room was found, s_i(c) = n_i . c + d_i = offset_i (the wall's normal faces into the
// room). Residual (one per wall):  (s_i(c) - offset_i) / sigma.
// Jacobians (Plane3 tangent [dn1, dn2, dd], dn/d(dn1, dn2) = B(n)):  d/dc = n_i^T / sigma,
// d/d plane_i = [c^T B(n_i), 1] / sigma. With two walls that are not parallel the centre's x-y follows them; its
// height is left to FloorRoomFactor (vertical walls say nothing of it). A rectangle's pairs of facing walls are
// RoomPlanesFactor's; this factor is for the L, U and open-plan rooms the free space finds.
#pragma once

#include <vector>

#include "strata/graph/factor.h"

namespace strata {

class RoomWallsFactor final : public Factor {
 public:
  // Keys are [room, walls...]; offsets one per wall. Throws InvalidArgument for no walls, a wall used twice, offsets
  // of another count or not finite, or a sigma that is not positive and finite.
  RoomWallsFactor(Key room, const std::vector<Key>& walls, const std::vector<double>& offsets, double sigma);
  int residualDimension() const override { return static_cast<int>(offsets_.size()); }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;

  std::vector<Key> walls() const { return {keys().begin() + 1, keys().end()}; }
  const std::vector<double>& offsets() const { return offsets_; }
  double sigma() const { return sigma_; }

 private:
  std::vector<double> offsets_;
  double sigma_;
};

}  // namespace strata
