#include "strata/graph/pose_graph_optimizer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

#include "pose_graph_detail.h"
#include "strata/core/enum_names.h"
#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/chordal_between_factor.h"
#include "strata/graph/information.h"
#include "strata/graph/variable.h"

namespace strata {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void addPose(FactorGraph& g, Key key, const Pose2& p) { g.addPose2(key, p); }
void addPose(FactorGraph& g, Key key, const SE3& p) { g.addPose3(key, p); }

using detail::readPose;
using detail::repairedInformation;

bool positive(const SeSyncWeights& w) { return w.kappa > 0 && w.tau > 0 && std::isfinite(w.kappa + w.tau); }

}  // namespace

namespace {

constexpr NameTable<Objective, 2> kObjectiveNames{{{Objective::Chi2, "chi2"}, {Objective::SeSync, "sesync"}}};
constexpr NameTable<Initialization, 3> kInitializationNames{
    {{Initialization::Chordal, "chordal"}, {Initialization::Odometry, "odometry"}, {Initialization::File, "file"}}};

}  // namespace

const char* toString(Objective objective) { return nameOf(kObjectiveNames, objective); }

const char* toString(Initialization initialization) { return nameOf(kInitializationNames, initialization); }

Objective parseObjective(const std::string& name) {
  if (const auto objective = valueNamed(kObjectiveNames, name)) return *objective;
  throw InvalidArgument("unknown objective '" + name + "' (expected " + namesOf(kObjectiveNames) + ")");
}

Initialization parseInitialization(const std::string& name) {
  if (const auto initialization = valueNamed(kInitializationNames, name)) return *initialization;
  throw InvalidArgument("unknown initialization '" + name + "' (expected " + namesOf(kInitializationNames) + ")");
}

OptimizerOptions poseGraphOptimizerOptions() {
  OptimizerOptions o;
  o.initial_trust_region_radius = 1e8;
  o.function_tolerance = 1e-10;
  o.gradient_tolerance = 1e-12;
  o.parameter_tolerance = 1e-12;
  return o;
}

template <class PoseT>
std::uint64_t anchorPose(const PoseGraph<PoseT>& graph) {
  if (!graph.fixed.empty()) return *graph.fixed.begin();
  const auto ids = graph.poseIds();
  if (ids.empty()) throw InvalidArgument("pose graph has no poses");
  return ids.front();
}

template <class PoseT>
std::vector<SeSyncWeights> edgeWeights(const PoseGraph<PoseT>& graph, Objective objective) {
  std::vector<SeSyncWeights> weights;
  weights.reserve(graph.edges.size());
  for (const auto& e : graph.edges) {
    SeSyncWeights w = seSyncWeights(e.information);
    if (!positive(w) && objective == Objective::SeSync) {
      throw InvalidArgument("edge " + std::to_string(e.from) + "-" + std::to_string(e.to) +
                            (e.line ? " (line " + std::to_string(e.line) + ")" : std::string()) +
                            ": SE-Sync weights must be positive, got kappa=" + std::to_string(w.kappa) +
                            " tau=" + std::to_string(w.tau));
    }
    if (!positive(w)) w = seSyncWeights(typename PoseGraph<PoseT>::Information(repairedInformation<PoseT>(e)));
    weights.push_back(w);
  }
  return weights;
}

template <class PoseT>
PoseEstimates<PoseT> initialPoses(const PoseGraph<PoseT>& graph, Initialization initialization, Objective objective) {
  const std::uint64_t anchor = anchorPose(graph);
  const auto found = graph.poses.find(anchor);
  const PoseT anchor_pose = found != graph.poses.end() ? found->second : PoseT();
  PoseEstimates<PoseT> poses;
  switch (initialization) {
    case Initialization::Chordal:
      poses = chordalInitialization(graph, edgeWeights(graph, objective), anchor, anchor_pose);
      break;
    case Initialization::Odometry: poses = odometryInitialization(graph, anchor, anchor_pose); break;
    case Initialization::File:
      for (std::uint64_t id : graph.poseIds()) {
        if (!graph.poses.count(id)) {
          throw InvalidArgument("initialization from the file needs an estimate of every pose; pose " +
                                std::to_string(id) + " has none");
        }
      }
      return graph.poses;
  }
  // Fixed poses other than the anchor keep the values the file gives them.
  for (std::uint64_t id : graph.fixed) {
    const auto it = graph.poses.find(id);
    if (it != graph.poses.end()) poses[id] = it->second;
  }
  return poses;
}

template <class PoseT>
FactorGraph buildFactorGraph(const PoseGraph<PoseT>& graph, Objective objective, const PoseEstimates<PoseT>& poses,
                             const RobustLoss& loop_loss) {
  FactorGraph g;
  for (const auto& [id, pose] : poses) addPose(g, X(id), pose);
  const auto weights = edgeWeights(graph, objective);
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    const RobustLoss loss = PoseGraph<PoseT>::isLoopClosure(e) ? loop_loss : RobustLoss::none();
    g.add(detail::edgeFactor<PoseT>(e, objective == Objective::SeSync, weights[k], 1.0, loss));
  }
  if (graph.fixed.empty()) {
    g.setConstant(X(anchorPose(graph)));
  } else {
    for (std::uint64_t id : graph.fixed) g.setConstant(X(id));
  }
  return g;
}

// Each edge's factor evaluated on its two poses, without a factor graph: reporting the objective the solve did
// not use costs a pass over the edges, not a second problem.
template <class PoseT>
double evaluateObjective(const PoseGraph<PoseT>& graph, Objective objective, const PoseEstimates<PoseT>& poses) {
  std::vector<SeSyncWeights> weights;
  try {
    weights = edgeWeights(graph, objective);
  } catch (const InvalidArgument&) {
    if (objective == Objective::SeSync) return std::numeric_limits<double>::quiet_NaN();
    throw;
  }
  constexpr int kSize = PoseTraits<PoseT>::kDimension == 2 ? 3 : 7;
  double total = 0;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    const auto from = poses.find(e.from), to = poses.find(e.to);
    if (from == poses.end() || to == poses.end()) throw InvalidArgument("an edge refers to a pose with no estimate");
    double xi[kSize], xj[kSize];
    toParameters(from->second, xi);
    toParameters(to->second, xj);
    const double* values[2] = {xi, xj};
    const auto factor = detail::edgeFactor<PoseT>(e, objective == Objective::SeSync, weights[k]);
    Eigen::VectorXd r(factor->residualDimension());
    factor->evaluate(values, r.data(), nullptr);
    total += r.squaredNorm();
  }
  return total;
}

template <class PoseT>
PoseGraphResult<PoseT> optimizePoseGraph(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options) {
  PoseGraphResult<PoseT> result;
  auto start = std::chrono::steady_clock::now();
  const PoseEstimates<PoseT> initial = initialPoses(graph, options.initialization, options.objective);
  result.init_seconds = secondsSince(start);

  start = std::chrono::steady_clock::now();
  FactorGraph g = buildFactorGraph(graph, options.objective, initial, options.loop_loss);
  Optimizer optimizer(g, options.optimizer);
  result.summary = optimizer.optimize();
  result.solve_seconds = secondsSince(start);

  for (const auto& [id, pose] : initial) result.poses[id] = readPose<PoseT>(g, X(id));
  // The solve's own cost is one of the two unless a robust loss changed it.
  const bool plain = options.loop_loss.kind == RobustLoss::Kind::None;
  auto cost = [&](Objective objective) {
    return plain && objective == options.objective ? result.summary.final_cost
                                                   : evaluateObjective(graph, objective, result.poses);
  };
  result.chi2 = cost(Objective::Chi2);
  result.sesync_cost = cost(Objective::SeSync);
  return result;
}

#define STRATA_INSTANTIATE(PoseT)                                                                         \
  template std::uint64_t anchorPose(const PoseGraph<PoseT>&);                                             \
  template std::vector<SeSyncWeights> edgeWeights(const PoseGraph<PoseT>&, Objective);                    \
  template PoseEstimates<PoseT> initialPoses(const PoseGraph<PoseT>&, Initialization, Objective);         \
  template FactorGraph buildFactorGraph(const PoseGraph<PoseT>&, Objective, const PoseEstimates<PoseT>&, \
                                         const RobustLoss&);                                           \
  template double evaluateObjective(const PoseGraph<PoseT>&, Objective, const PoseEstimates<PoseT>&);     \
  template PoseGraphResult<PoseT> optimizePoseGraph(const PoseGraph<PoseT>&, const PoseGraphOptions&);
STRATA_INSTANTIATE(Pose2)
STRATA_INSTANTIATE(SE3)
#undef STRATA_INSTANTIATE

}  // namespace strata
