// A simulated dataset mapped keyframe by keyframe, as the evaluation's dataset adapter gives it to the mapper (the
// dataset's own sensor models), without the global optimization: for tests that look at the map as it grows.
#pragma once

#include <algorithm>
#include <limits>
#include <memory>

#include "strata/eval/dataset_adapter.h"
#include "strata/mapping/mapper.h"

namespace strata::testing {

inline std::unique_ptr<Mapper> mapDataset(const sim::Dataset& d, const MapperOptions& options,
                                          std::size_t count = std::numeric_limits<std::size_t>::max()) {
  const eval::DatasetAdapter adapter(d, options);
  auto mapper = std::make_unique<Mapper>(adapter.mapperOptions(), adapter.firstPose());
  for (std::size_t k = 0; k < std::min(count, adapter.keyframes()); ++k) mapper->addKeyframe(adapter.keyframe(k));
  return mapper;
}

}  // namespace strata::testing
