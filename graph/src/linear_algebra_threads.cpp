#include "strata/graph/linear_algebra_threads.h"

#include <dlfcn.h>

namespace strata {

namespace {

// Looks the setter up in the libraries already loaded, so that Strata does not link a BLAS or an OpenMP runtime
// of its own: CHOLMOD brings whichever the system provides.
bool callSetter(const char* name, int threads) {
  using Setter = void (*)(int);
  void* symbol = dlsym(RTLD_DEFAULT, name);
  if (!symbol) return false;
  reinterpret_cast<Setter>(symbol)(threads);
  return true;
}

// OpenBLAS starts its worker threads when it is loaded, and each spins (sched_yield) for about 2^28 cycles
// before it sleeps: a tenth of a second of a core taken from Ceres at every start. Stopping them is what
// OpenBLAS itself does before a fork; with one thread set, no BLAS call starts them again.
void stopOpenBlasWorkers() {
  using Shutdown = int (*)();
  if (void* symbol = dlsym(RTLD_DEFAULT, "blas_thread_shutdown_")) reinterpret_cast<Shutdown>(symbol)();
}

}  // namespace

bool setLinearAlgebraThreads(int threads) {
  if (threads < 1) threads = 1;
  const bool blas = callSetter("openblas_set_num_threads", threads);
  if (blas && threads == 1) stopOpenBlasWorkers();
  // CHOLMOD asks for its own thread count in its parallel regions (a num_threads clause), which overrides
  // omp_set_num_threads; with no active nesting level allowed every region runs on the calling thread.
  const bool openmp = threads == 1 ? callSetter("omp_set_max_active_levels", 0)
                                   : callSetter("omp_set_max_active_levels", 1) &&
                                         callSetter("omp_set_num_threads", threads);
  return blas || openmp;
}

}  // namespace strata

// CHOLMOD's supernodal factorization opens an OpenMP parallel region for every supernode, whatever its size (the
// region's `if` clause only picks one thread). libgomp runs even a one-thread region as a team, and ends it with a
// barrier that makes a futex system call: on this project's 2-core virtual machine 5.7 us each, 53,000 of them in
// tower's global optimization, 45% of its sparse Cholesky time. Where no level of parallelism is allowed
// (setLinearAlgebraThreads(1) sets that), libgomp would run the region on the calling thread anyway: this runs it
// there without the team. Anything else goes to libgomp's own entry point. It takes effect where the definition
// comes before libgomp in the symbol lookup (an executable linking Strata's libraries; not a module loaded with
// RTLD_LOCAL, which just keeps libgomp's behaviour).
extern "C" __attribute__((visibility("default"))) void GOMP_parallel(void (*fn)(void*), void* data,
                                                                    unsigned num_threads, unsigned flags) {
  using MaxActiveLevels = int (*)();
  using Parallel = void (*)(void (*)(void*), void*, unsigned, unsigned);
  static const auto max_active_levels =
      reinterpret_cast<MaxActiveLevels>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
  static const auto next = reinterpret_cast<Parallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  if (next && (!max_active_levels || max_active_levels() > 0)) {
    next(fn, data, num_threads, flags);
  } else {
    fn(data);  // an inactive region: the thread is the whole team (omp_get_thread_num() 0, one thread)
  }
}
