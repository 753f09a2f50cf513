// Mapper: builds the factor graph keyframe by keyframe — odometry, then planes extracted from the lidar scan and
// associated to the map — with a local optimization after each keyframe and a global one on demand.
// (Rooms and floors join the mapper with the scene-graph layers.)
#pragma once

#include <memory>
#include <vector>

#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"
#include "strata/semantics/plane_extractor.h"

namespace strata {

enum class MapperLayers { Odometry, Planes };
const char* toString(MapperLayers layers);
MapperLayers parseMapperLayers(const std::string& name);  // "odometry", "planes"; throws InvalidArgument

struct MapperOptions {
  MapperLayers layers = MapperLayers::Planes;
  int local_window = 15;          // keyframes optimized after each new one
  int local_iterations = 4;
  int global_iterations = 50;
  // Association gates between an observed plane and the map plane predicted in the sensor frame.
  double plane_angle_gate_deg = 8;
  double plane_distance_gate = 0.25;    // [m]
  double plane_extent_margin = 1.0;     // [m] the observed patch must lie this close to the map plane's extent
  double min_plane_extent = 0.8;        // [m] smaller patches are not used
  PlaneExtractorOptions extraction;
};

struct KeyframeInput {
  double time = 0;
  SE3 odometry;                               // T_{k-1}^-1 T_k as measured (ignored for the first keyframe)
  Matrix6 odometry_information = Matrix6::Identity();  // order [translation, rotation], for g2o's error
  std::vector<Eigen::Vector3f> scan;          // lidar frame
  SE3 T_body_lidar;
};

// A plane of the map, in the world frame.
struct MapPlane {
  Key key = P(0);
  Plane3 plane{Vector3::UnitZ(), 0};
  Vector3 extent_min = Vector3::Zero(), extent_max = Vector3::Zero();  // of its observed patches, world frame
  int observations = 0;
};

struct KeyframeReport {
  double milliseconds = 0;
  int planes_observed = 0, planes_new = 0, planes_associated = 0;
};

class Mapper {
 public:
  explicit Mapper(MapperOptions options = {}, SE3 first_pose = SE3());
  ~Mapper();

  KeyframeReport addKeyframe(const KeyframeInput& input);
  OptimizationSummary optimizeGlobal();

  std::size_t keyframes() const { return keyframes_; }
  SE3 pose(std::size_t keyframe) const { return graph_.pose3(X(keyframe)); }
  std::vector<SE3> poses() const;
  std::vector<MapPlane> planes() const;
  const FactorGraph& graph() const { return graph_; }
  const MapperOptions& options() const { return options_; }

 private:
  void addPlanes(const KeyframeInput& input, KeyframeReport* report);
  void optimizeLocal();

  MapperOptions options_;
  SE3 first_pose_;
  FactorGraph graph_;
  std::unique_ptr<Optimizer> optimizer_;
  std::size_t keyframes_ = 0;
  std::vector<MapPlane> planes_;  // extents and counts; the planes' values live in graph_
  std::vector<std::vector<int>> planes_seen_;  // per keyframe, map planes observed
};

}  // namespace strata
