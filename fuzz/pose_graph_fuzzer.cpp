// libFuzzer target: g2o and TORO pose-graph text (io/g2o.h), with and without skipping unknown tags.
#include <sstream>
#include <string>

#include "strata/core/errors.h"
#include "strata/io/g2o.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool skip : {false, true}) {
    std::istringstream in(text);
    try {
      strata::parsePoseGraph(in, "fuzz.g2o", strata::G2oReadOptions{skip});
    } catch (const strata::Error&) {
      // A located refusal is the right answer to most inputs; anything else escaping is a finding.
    }
  }
  return 0;
}
