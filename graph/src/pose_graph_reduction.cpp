#include "strata/graph/pose_graph_reduction.h"

#include <algorithm>
#include <set>
#include <string>

#include "strata/core/errors.h"
#include "strata/graph/information.h"

namespace strata {

namespace {

// The odometry edges by their first pose: chain[k] from k to k + 1; the other edges' indices in `loops`.
std::vector<PoseGraph3D::Edge> splitChain(const PoseGraph3D& graph, std::vector<std::size_t>& loops) {
  const std::vector<std::uint64_t> ids = graph.poseIds();
  const std::size_t n = ids.size();
  if (n == 0) return {};
  if (ids.back() != n - 1) throw InvalidArgument("reduceOdometryChains: the pose ids must be 0 .. n");
  std::vector<PoseGraph3D::Edge> chain(n - 1);
  std::vector<bool> seen(n - 1, false);
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    const PoseGraph3D::Edge& edge = graph.edges[e];
    if (edge.to != edge.from + 1) {
      loops.push_back(e);
      continue;
    }
    if (seen[edge.from]) {
      throw InvalidArgument("reduceOdometryChains: two odometry edges from pose " + std::to_string(edge.from));
    }
    seen[edge.from] = true;
    chain[edge.from] = edge;
  }
  const auto missing = std::find(seen.begin(), seen.end(), false);
  if (missing != seen.end()) {
    throw InvalidArgument("reduceOdometryChains: no odometry edge from pose " +
                          std::to_string(missing - seen.begin()));
  }
  return chain;
}

// The poses the reduction keeps, ascending.
std::vector<std::uint64_t> keptPoses(const PoseGraph3D& graph, const std::vector<std::size_t>& loops, std::size_t n) {
  std::set<std::uint64_t> kept{0, n - 1};
  kept.insert(graph.fixed.begin(), graph.fixed.end());
  for (std::size_t e : loops) {
    kept.insert(graph.edges[e].from);
    kept.insert(graph.edges[e].to);
  }
  for (std::size_t e : loops) {
    const std::uint64_t lo = std::min(graph.edges[e].from, graph.edges[e].to);
    const std::uint64_t hi = std::max(graph.edges[e].from, graph.edges[e].to);
    if (hi > lo + 1 && *kept.upper_bound(lo) == hi) kept.insert(lo + (hi - lo) / 2);
  }
  return {kept.begin(), kept.end()};
}

}  // namespace

ComposedOdometry composeOdometry(const std::vector<PoseGraph3D::Edge>& chain, std::size_t from, std::size_t to) {
  if (!(from < to && to <= chain.size())) {
    throw InvalidArgument("composeOdometry: the run " + std::to_string(from) + " -> " + std::to_string(to) +
                          " is not within a chain of " + std::to_string(chain.size()) + " edges");
  }
  // Backwards from `to`: edge k - 1 -> k perturbed on the right at k moves X_from^-1 X_to by Ad(X_k^-1 X_to)^-1.
  ComposedOdometry run;
  SE3 T_k_to;
  for (std::size_t k = to; k > from; --k) {
    const PoseGraph3D::Edge& edge = chain[k - 1];
    const Matrix6 A = T_k_to.inverse().adjoint();
    run.covariance += A * tangentCovarianceFromBetween(edge.information) * A.transpose();
    T_k_to = edge.measurement * T_k_to;
  }
  run.measurement = T_k_to;
  return run;
}

ReducedPoseGraph reduceOdometryChains(const PoseGraph3D& graph) {
  std::vector<std::size_t> loops;
  const std::vector<PoseGraph3D::Edge> chain = splitChain(graph, loops);
  ReducedPoseGraph out;
  if (chain.empty() && loops.empty()) {
    out.graph = graph;
    if (!graph.poses.empty() || !graph.edges.empty()) out.original_id = {0};
    return out;
  }
  out.original_id = keptPoses(graph, loops, chain.size() + 1);
  std::vector<std::uint64_t> reduced(chain.size() + 1, 0);
  for (std::size_t i = 0; i < out.original_id.size(); ++i) {
    const std::uint64_t id = out.original_id[i];
    reduced[id] = i;
    const auto pose = graph.poses.find(id);
    if (pose != graph.poses.end()) out.graph.poses[i] = pose->second;
    if (graph.fixed.count(id)) out.graph.fixed.insert(i);
  }
  for (std::size_t i = 0; i + 1 < out.original_id.size(); ++i) {
    const ComposedOdometry run = composeOdometry(chain, out.original_id[i], out.original_id[i + 1]);
    Matrix6 information = betweenInformationFromTangent(run.covariance.inverse());
    information = (0.5 * (information + information.transpose())).eval();
    out.graph.edges.push_back({i, i + 1, run.measurement, information, 0});
  }
  for (std::size_t e : loops) {
    PoseGraph3D::Edge edge = graph.edges[e];
    edge.from = reduced[edge.from];
    edge.to = reduced[edge.to];
    out.graph.edges.push_back(edge);
    out.original_edge.push_back(e);
  }
  return out;
}

}  // namespace strata
