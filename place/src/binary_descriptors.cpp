#include "strata/place/binary_descriptors.h"

#include <string>

#include "strata/core/errors.h"

namespace strata {

Descriptors unpackBits(const std::uint8_t* bytes, Eigen::Index rows, int bytes_per_row) {
  Descriptors bits(rows, 8 * bytes_per_row);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::uint8_t* row = bytes + r * bytes_per_row;
    for (int i = 0; i < bytes_per_row; ++i) {
      for (int j = 0; j < 8; ++j) bits(r, 8 * i + j) = static_cast<float>((row[i] >> j) & 1u);
    }
  }
  return bits;
}

bool isBitVectorSet(const Descriptors& values) { return (values.array() == 0.0f || values.array() == 1.0f).all(); }

std::vector<std::uint8_t> packBits(const Descriptors& bits) {
  if (bits.cols() % 8 != 0) {
    throw InvalidArgument("packBits: " + std::to_string(bits.cols()) + " columns are not whole bytes");
  }
  if (!isBitVectorSet(bits)) throw InvalidArgument("packBits: a value is neither 0 nor 1");
  const Eigen::Index bytes_per_row = bits.cols() / 8;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(bits.rows() * bytes_per_row), 0);
  for (Eigen::Index r = 0; r < bits.rows(); ++r) {
    for (Eigen::Index c = 0; c < bits.cols(); ++c) {
      if (bits(r, c) != 0.0f)
        out[static_cast<std::size_t>(r * bytes_per_row + c / 8)] |= static_cast<std::uint8_t>(1u << (c % 8));
    }
  }
  return out;
}

}  // namespace strata
