// A folder of images read as a camera sequence: its image files in natural name order (runs of digits compare as
// numbers, so frame2 comes before frame10, and frame002 equals frame2 in rank).
#pragma once

#include <string>
#include <vector>

namespace strata {

bool naturalLess(const std::string& a, const std::string& b);

// Files ending in png, jpg, jpeg, pgm, ppm or bmp (any case), in natural order of their names. Throws IoError when
// the folder cannot be read.
std::vector<std::string> imagesInNaturalOrder(const std::string& folder);

}  // namespace strata
