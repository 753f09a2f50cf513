// libFuzzer target: binary vocabularies, versions 1 and 2 (place/vocabulary_io.h). Each input is sealed with the
// checksum its last 8 bytes should hold, so that mutations reach the checks behind it; a wrong checksum is a unit
// test (tests/place/vocabulary_test.cpp).
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "strata/core/errors.h"
#include "strata/place/vocabulary_io.h"

namespace {
std::string path;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  path = strata::fuzz::scratchDirectory("vocabulary") + "/vocabulary.bin";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> sealed(data, data + size);
  if (sealed.size() >= 8) {
    const std::uint64_t sum = strata::vocabularyChecksum(reinterpret_cast<const char*>(sealed.data()), size - 8);
    std::memcpy(sealed.data() + size - 8, &sum, 8);
  }
  strata::fuzz::writeBytes(path, sealed.data(), sealed.size());
  try {
    strata::loadVocabulary(path);
  } catch (const strata::Error&) {
  }
  return 0;
}
