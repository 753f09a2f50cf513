// libFuzzer target: one file of a dataset (STRATA_FUZZ_FILE, relative to the dataset's directory), the rest of the
// dataset valid (fuzz_support.h's tiny dataset), read with readDataset as `strata run DIR` reads it.
#include <string>

#include "fuzz_support.h"
#include "strata/core/errors.h"
#include "strata/sim/dataset.h"

namespace {
std::string directory;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  directory = strata::fuzz::scratchDirectory("dataset");
  strata::sim::writeDataset(directory, strata::fuzz::tinyDataset());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::writeBytes(directory + "/" STRATA_FUZZ_FILE, data, size);
  try {
    strata::sim::readDataset(directory);
  } catch (const strata::Error&) {
  }
  return 0;
}
