// Compiled with -ffp-contract=off (place/CMakeLists.txt): with AVX-512 enabled the compiler could fuse a multiply
// and an add into one FMA, which rounds once and so would no longer give squaredDistance's bits.
#include "strata/place/distance_kernel.h"

#include <cstdlib>

#include <immintrin.h>

// GCC 12 warns that the AVX-512 intrinsics' deliberately undefined pass-through operand "may be used
// uninitialized" (it is masked out); the warning is about its own header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "strata/core/enum_names.h"
#include "strata/place/descriptors.h"

namespace strata {
namespace {

float scalarKernel(const float* a, const float* b, int dimension) { return squaredDistance(a, b, dimension); }

// The partial sums' final reduction, ((s0 + s4) + (s1 + s5)) + ((s2 + s6) + (s3 + s7)), as squaredDistance does it.
__attribute__((target("avx2"))) inline float reduceEight(__m256 s) {
  const __m128 pairs = _mm_add_ps(_mm256_castps256_ps128(s), _mm256_extractf128_ps(s, 1));  // s_k + s_{k+4}
  const __m128 quads = _mm_hadd_ps(pairs, pairs);                                           // (p0 + p1), (p2 + p3)
  return _mm_cvtss_f32(_mm_hadd_ps(quads, quads));
}

__attribute__((target("avx2"))) float tail(float total, const float* a, const float* b, int i, int dimension) {
  for (; i < dimension; ++i) {
    const float d = a[i] - b[i];
    total += d * d;
  }
  return total;
}

__attribute__((target("avx2"))) float avx2Kernel(const float* a, const float* b, int dimension) {
  __m256 s = _mm256_setzero_ps();
  int i = 0;
  for (; i + 8 <= dimension; i += 8) {
    const __m256 d = _mm256_sub_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i));
    s = _mm256_add_ps(s, _mm256_mul_ps(d, d));
  }
  return tail(reduceEight(s), a, b, i, dimension);
}

// Sixteen differences and squares at once; their two halves are added to the eight sums one after the other, as
// the scalar order requires.
__attribute__((target("avx512f,avx2"))) float avx512Kernel(const float* a, const float* b, int dimension) {
  __m256 s = _mm256_setzero_ps();
  int i = 0;
  for (; i + 16 <= dimension; i += 16) {
    const __m512 d = _mm512_sub_ps(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i));
    const __m512 squares = _mm512_mul_ps(d, d);
    s = _mm256_add_ps(s, _mm512_castps512_ps256(squares));
    s = _mm256_add_ps(s, _mm512_castps512_ps256(_mm512_shuffle_f32x4(squares, squares, 0xEE)));  // upper half
  }
  if (i + 8 <= dimension) {
    const __m256 d = _mm256_sub_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i));
    s = _mm256_add_ps(s, _mm256_mul_ps(d, d));
    i += 8;
  }
  return tail(reduceEight(s), a, b, i, dimension);
}

SimdLevel cpuLevel() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2")) return SimdLevel::Avx512;
  if (__builtin_cpu_supports("avx2")) return SimdLevel::Avx2;
  return SimdLevel::Scalar;
}

// The levels' names, as STRATA_SIMD takes them and simdLevelName gives them.
constexpr NameTable<SimdLevel, 3> kLevelNames{
    {{SimdLevel::Scalar, "scalar"}, {SimdLevel::Avx2, "avx2"}, {SimdLevel::Avx512, "avx512"}}};

// No STRATA_SIMD, or a value it does not name: the widest.
SimdLevel requestedLevel() {
  const char* value = std::getenv("STRATA_SIMD");
  return value == nullptr ? SimdLevel::Avx512 : valueNamed(kLevelNames, value).value_or(SimdLevel::Avx512);
}

}  // namespace

SimdLevel supportedSimdLevel() {
  static const SimdLevel level = [] {
    const SimdLevel cpu = cpuLevel(), requested = requestedLevel();
    return static_cast<int>(requested) < static_cast<int>(cpu) ? requested : cpu;
  }();
  return level;
}

const char* simdLevelName(SimdLevel level) { return nameOf(kLevelNames, level); }

SquaredDistanceKernel squaredDistanceKernel(SimdLevel level) {
  const SimdLevel cpu = cpuLevel();
  if (static_cast<int>(level) > static_cast<int>(cpu)) level = cpu;
  switch (level) {
    case SimdLevel::Avx512: return avx512Kernel;
    case SimdLevel::Avx2: return avx2Kernel;
    case SimdLevel::Scalar: break;
  }
  return scalarKernel;
}

SquaredDistanceKernel fastestSquaredDistance() {
  static const SquaredDistanceKernel kernel = squaredDistanceKernel(supportedSimdLevel());
  return kernel;
}

}  // namespace strata
