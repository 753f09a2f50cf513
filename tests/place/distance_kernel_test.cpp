// Every SIMD kernel returns squaredDistance's bits (the same order of sums, nothing fused), at every dimension.
#include "strata/place/distance_kernel.h"

#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "strata/core/random.h"
#include "strata/place/descriptors.h"

namespace strata {
namespace {

std::uint32_t bits(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(DistanceKernel, EveryLevelGivesTheScalarBits) {
  Rng rng(5);
  for (const SimdLevel level : {SimdLevel::Scalar, SimdLevel::Avx2, SimdLevel::Avx512}) {
    const SquaredDistanceKernel kernel = squaredDistanceKernel(level);
    for (int dimension = 1; dimension <= 300; ++dimension) {
      // Values of SIFT's range with fractions, so that the order of the sums shows in the last bits.
      std::vector<float> a(dimension + 1), b(dimension + 1);
      for (int i = 0; i <= dimension; ++i) {
        a[i] = static_cast<float>(rng.uniform(0, 180)) / 3.0f;
        b[i] = static_cast<float>(rng.uniform(0, 180)) / 7.0f;
      }
      // Unaligned too: from the second element.
      for (int offset : {0, 1}) {
        const float want = squaredDistance(a.data() + offset, b.data() + offset, dimension);
        const float got = kernel(a.data() + offset, b.data() + offset, dimension);
        ASSERT_EQ(bits(got), bits(want)) << simdLevelName(level) << " at dimension " << dimension;
      }
    }
  }
}

TEST(DistanceKernel, KnowsADistance) {
  const float a[3] = {1, 2, 3}, b[3] = {4, 6, 3};
  EXPECT_EQ(fastestSquaredDistance()(a, b, 3), 25.0f);
  EXPECT_NE(simdLevelName(supportedSimdLevel()), nullptr);
}

}  // namespace
}  // namespace strata
