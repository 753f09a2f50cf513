// Locating ../shared/data for tests: STRATA_DATA_DIR overrides the configured default. A test that needs a
// file that is missing fails under CI (CI=true) and is skipped with a message elsewhere.
#pragma once

#include <sys/stat.h>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace strata::testing {

inline std::string dataDirectory() {
  const char* env = std::getenv("STRATA_DATA_DIR");
  return env && *env ? std::string(env) : std::string(STRATA_DEFAULT_DATA_DIR);
}

// A file of the repository's own test fixtures (tests/fixtures), small files kept with the tests.
inline std::string fixturePath(const std::string& name) { return std::string(STRATA_FIXTURE_DIR) + "/" + name; }

inline bool fileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

inline bool runningInCi() {
  const char* ci = std::getenv("CI");
  return ci && (std::string(ci) == "true" || std::string(ci) == "1");
}

}  // namespace strata::testing

// Sets `var` to the path of data file `relative`, or fails (CI) / skips (elsewhere) the test.
#define STRATA_REQUIRE_DATA_FILE(var, relative)                                                         \
  const std::string var = ::strata::testing::dataDirectory() + "/" + (relative);                        \
  if (!::strata::testing::fileExists(var)) {                                                            \
    if (::strata::testing::runningInCi()) FAIL() << "missing data file " << var << " (CI=true)";        \
    GTEST_SKIP() << "data file " << var << " not found; set STRATA_DATA_DIR to the shared data folder"; \
  }
