// libFuzzer target: .fvecs and .ivecs descriptor files (place/descriptors.h), the input of `strata vocab train`.
#include <string>

#include "fuzz_support.h"
#include "strata/core/errors.h"
#include "strata/place/descriptors.h"

namespace {
std::string path;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  path = strata::fuzz::scratchDirectory("descriptors") + "/descriptors.vecs";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::writeBytes(path, data, size);
  try {
    strata::readFvecs(path);
  } catch (const strata::Error&) {
  }
  try {
    strata::readIvecs(path);
  } catch (const strata::Error&) {
  }
  return 0;
}
