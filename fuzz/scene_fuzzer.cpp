// libFuzzer target: scene YAML (sim/scene.h), read and checked but not simulated.
#include <string>

#include "strata/core/errors.h"
#include "strata/sim/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    strata::sim::parseScene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const strata::Error&) {
  }
  return 0;
}
