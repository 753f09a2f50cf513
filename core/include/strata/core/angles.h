// Degrees and radians. Options are given in degrees (people read them); the maths takes radians.
#pragma once

#include <cmath>

namespace strata {

constexpr double deg2rad(double degrees) { return degrees * M_PI / 180; }
constexpr double rad2deg(double radians) { return radians * 180 / M_PI; }

}  // namespace strata
