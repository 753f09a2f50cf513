// The kinds of variables a FactorGraph holds, and how each is stored and updated.
//
// A variable is stored as its ambient parameters (what Ceres sees) and updated by a tangent increment:
//   Pose2: ambient [x, y, theta], tangent [dx, dy, dtheta], x + delta (theta is left unwrapped while solving).
//   Pose3: ambient [qx, qy, qz, qw, tx, ty, tz], tangent xi = [rho; phi], T <- T * Exp(xi) (SE3::exp), so to first
//          order R <- R Exp(phi) and t <- t + R rho. The SE(3) retraction, rather than separate updates of R and t,
//          roughly halves Levenberg-Marquardt's iterations on the standard 3-D pose graphs (docs/factors.md).
//   Plane3: ambient [nx, ny, nz, d] (unit n), tangent [dn1, dn2, dd], Plane3::retract (the normal moves on S2 in
//          Plane3::tangentBasis(), d adds).
//   Scalar: ambient and tangent [v], v + delta (for example a floor's height).
//   Point3: ambient and tangent [x, y, z], p + delta (a room's centre, an object's position, a landmark).
// Factors give Jacobians with respect to the tangent increment.
#pragma once

#include <array>
#include <string>

#include "strata/core/plane3.h"
#include "strata/core/pose2.h"
#include "strata/core/se3.h"

namespace strata {

enum class VariableType { Pose2, Pose3, Plane3, Scalar, Point3 };

constexpr int kMaxAmbientSize = 8;
constexpr int kMaxTangentSize = 6;

int ambientSize(VariableType type);
int tangentSize(VariableType type);
const char* toString(VariableType type);

// x_plus = retract(x, delta); x and x_plus may alias.
void retract(VariableType type, const double* x, const double* delta, double* x_plus);
// The inverse of retract near x: delta with retract(x, delta) == y.
void localCoordinates(VariableType type, const double* x, const double* y, double* delta);

// Ambient parameters <-> value types.
void toParameters(const Pose2& pose, double* x);
void toParameters(const SE3& pose, double* x);
void toParameters(const Plane3& plane, double* x);
Pose2 pose2FromParameters(const double* x);
SE3 pose3FromParameters(const double* x);
Plane3 plane3FromParameters(const double* x);

}  // namespace strata
