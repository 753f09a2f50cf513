#include "strata/core/peak_memory.h"

#include <sys/resource.h>

namespace strata {

double peakResidentMegabytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<double>(usage.ru_maxrss) * 1024.0 / 1e6;  // Linux reports kilobytes (1024 bytes)
}

}  // namespace strata
