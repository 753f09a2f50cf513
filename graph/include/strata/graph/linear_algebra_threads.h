// The thread count of the dense kernels under the sparse Cholesky factorizations (BLAS and OpenMP in CHOLMOD).
#pragma once

namespace strata {

// Sets the number of threads OpenBLAS and OpenMP use in this process, for the libraries that are loaded (a
// no-op for those that are not). Why: Ceres already parallelizes the Jacobian evaluation over its own threads,
// and on a machine with few cores the BLAS and OpenMP workers that CHOLMOD's supernodal factorization wakes spin
// (sched_yield) against them; on 2 cores, one BLAS thread made parking-garage 35% faster end to end. The
// `strata` tool calls it with 1 at start-up. Returns true if at least one library took the setting.
bool setLinearAlgebraThreads(int threads);

}  // namespace strata
