// Binary descriptors (ORB: 32 bytes, 256 bits) in the float pipeline, one 0/1 float per bit. Between bit vectors
// the squared Euclidean distance is exactly the Hamming distance (each differing bit adds 1, the sums are small
// integers, exact in float), so the batched matrix products, the GNNS graphs, the ratio tests and k-means all
// compute Hamming distances without a second code path. The price is memory: 1 KB per ORB descriptor instead of
// 32 bytes, so vocabulary files keep binary words packed (vocabulary_io.h).
#pragma once

#include <cstdint>
#include <vector>

#include "strata/place/descriptors.h"

namespace strata {

enum class DescriptorKind : std::uint32_t { Float = 0, Binary = 1 };

// rows x (8 bytes_per_row) 0/1 floats; bit j of byte i (least significant first) is column 8 i + j.
Descriptors unpackBits(const std::uint8_t* bytes, Eigen::Index rows, int bytes_per_row);

// The inverse, row after row. Throws InvalidArgument unless the columns are a multiple of 8 and every value is 0 or 1.
std::vector<std::uint8_t> packBits(const Descriptors& bits);

// Every value 0 or 1 (an empty set is).
bool isBitVectorSet(const Descriptors& values);

}  // namespace strata
