// Where the benchmarks find ../shared/data, and what they do without it: in CI (CI=true) a failure, elsewhere
// exit status 77, which ctest reports as a skipped smoke test.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace strata::bench {

// STRATA_DATA_DIR when set, else the folder configured at build time.
inline std::string dataDirectory() {
  const char* env = std::getenv("STRATA_DATA_DIR");
  return env ? env : STRATA_DEFAULT_DATA_DIR;
}

// Says what is missing and returns the exit status to end with.
inline int missingData(const char* program, const std::string& path) {
  std::fprintf(stderr, "%s: %s not found; set --data or STRATA_DATA_DIR to the shared data folder\n", program,
               path.c_str());
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true" ? 1 : 77;
}

}  // namespace strata::bench
