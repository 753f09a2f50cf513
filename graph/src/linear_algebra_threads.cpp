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
