// Running the Mapper over a dataset and scoring it against the dataset's ground truth; shared by `strata run` and
// bench/mapper (internal to the tools: the library's mapper never depends on sim/).
#pragma once

#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "strata/mapping/mapper.h"
#include "strata/sim/dataset.h"

namespace strata::cli {

struct MapperRun {
  std::vector<SE3> poses;
  std::vector<MapPlane> planes;
  std::vector<MapFloor> floors;
  SceneGraph scene;  // the map as the mapper left it
  std::vector<double> keyframe_ms;
  OptimizationSummary global;
  double global_seconds = 0;
  double total_seconds = 0;
};

// progress(done, total) after each keyframe.
MapperRun runMapperOnDataset(const sim::Dataset& dataset, const MapperOptions& options,
                             const std::function<void(std::size_t, std::size_t)>& progress = {});

// The odometry information between two keyframes from the dataset's noise model (g2o's error: the rotation part is
// about half the angle, hence 4 / sigma^2).
Matrix6 odometryInformation(const sim::DatasetInfo& info, const SE3& delta);

// keyframes, map_planes, rooms_found, floors_found, keyframe_ms_median / _p99, global_seconds, total_seconds, and
// with ground truth: ate_rmse, ate_rmse_odometry, rpe_trans, planes_* (walls), horizontal_* (floors and ceilings),
// rooms_* (rooms and corridors), floors_true, floors_precision / _recall / _f1 (by elevation).
nlohmann::json summarize(const MapperRun& run, const sim::Dataset& dataset);

double percentile(std::vector<double> values, double q);

}  // namespace strata::cli
