// PoseGraph: a pose-graph dataset as read from a file: pose estimates, relative measurements with their
// information matrices, and the poses held fixed. The measurement-level twin of a FactorGraph of poses.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "strata/core/pose2.h"
#include "strata/core/se3.h"

namespace strata {

template <class PoseT>
struct PoseTraits;

template <>
struct PoseTraits<Pose2> {
  static constexpr int kDimension = 2;
  static constexpr int kDof = 3;
  using Information = Matrix3;  // order [x, y, theta]
};

template <>
struct PoseTraits<SE3> {
  static constexpr int kDimension = 3;
  static constexpr int kDof = 6;
  using Information = Matrix6;  // order [translation, rotation]
};

template <class PoseT>
struct PoseGraph {
  using Pose = PoseT;
  using Information = typename PoseTraits<PoseT>::Information;

  struct Edge {
    std::uint64_t from = 0;
    std::uint64_t to = 0;
    PoseT measurement;  // X_from^-1 X_to
    Information information = Information::Identity();
    std::size_t line = 0;  // source line in the file it came from (0 if none)
  };

  // A loop closure: an edge whose ends are not consecutive ids (the rest is the odometry chain).
  static bool isLoopClosure(const Edge& e) { return e.to != e.from + 1 && e.from != e.to + 1; }

  std::map<std::uint64_t, PoseT> poses;  // initial estimates; empty when the file had no vertices
  std::vector<Edge> edges;
  std::set<std::uint64_t> fixed;

  // Every pose id: those with an estimate and both ends of every edge, ascending.
  std::vector<std::uint64_t> poseIds() const {
    std::set<std::uint64_t> ids;
    for (const auto& [id, pose] : poses) ids.insert(id);
    for (const Edge& e : edges) {
      ids.insert(e.from);
      ids.insert(e.to);
    }
    return {ids.begin(), ids.end()};
  }
};

using PoseGraph2D = PoseGraph<Pose2>;
using PoseGraph3D = PoseGraph<SE3>;

}  // namespace strata
