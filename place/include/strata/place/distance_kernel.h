// squaredDistance (descriptors.h) with the widest SIMD instructions the CPU has, chosen at run time. The library is
// built for baseline x86-64, where the compiler alone uses SSE2; AVX2 and AVX-512 kernels are compiled beside it and
// one is picked on first use. Every kernel sums in squaredDistance's fixed order (eight partial sums, multiplies and
// adds rounded separately), so each returns the same bits as the scalar code: the same words, hence the same map,
// on every x86-64 machine.
#pragma once

namespace strata {

enum class SimdLevel { Scalar, Avx2, Avx512 };

using SquaredDistanceKernel = float (*)(const float* a, const float* b, int dimension);

// The widest level this CPU supports (the environment variable STRATA_SIMD=scalar|avx2|avx512 lowers it, to
// compare kernels; a level the CPU lacks is never chosen).
SimdLevel supportedSimdLevel();
// "scalar", "avx2" or "avx512", as STRATA_SIMD takes them.
const char* simdLevelName(SimdLevel level);

// The kernel of a level (whatever STRATA_SIMD says); a level the CPU lacks gives the CPU's widest one.
SquaredDistanceKernel squaredDistanceKernel(SimdLevel level);

// The kernel of supportedSimdLevel(), looked up once.
SquaredDistanceKernel fastestSquaredDistance();

}  // namespace strata
