#include "strata/graph/pose_graph_optimizer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

#include "pose_graph_detail.h"
#include "pose_graph_gauss_newton.h"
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
constexpr NameTable<PoseGraphSolver, 2> kSolverNames{
    {{PoseGraphSolver::GaussNewton, "gn"}, {PoseGraphSolver::LevenbergMarquardt, "lm"}}};

}  // namespace

const char* toString(Objective objective) { return nameOf(kObjectiveNames, objective); }

const char* toString(Initialization initialization) { return nameOf(kInitializationNames, initialization); }

const char* toString(PoseGraphSolver solver) { return nameOf(kSolverNames, solver); }

PoseGraphSolver parsePoseGraphSolver(const std::string& name) {
  if (const auto solver = valueNamed(kSolverNames, name)) return *solver;
  throw InvalidArgument("unknown solver '" + name + "' (expected " + namesOf(kSolverNames) + ")");
}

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

namespace {

// The graph's factors in the objective, with loop_loss on the loop closures; factors[k] is edges[k]'s.
template <class PoseT>
std::vector<std::shared_ptr<const Factor>> edgeFactors(const PoseGraph<PoseT>& graph, Objective objective,
                                                       const RobustLoss& loop_loss) {
  const auto weights = edgeWeights(graph, objective);
  std::vector<std::shared_ptr<const Factor>> factors;
  factors.reserve(graph.edges.size());
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    const RobustLoss loss = PoseGraph<PoseT>::isLoopClosure(e) ? loop_loss : RobustLoss::none();
    factors.push_back(detail::edgeFactor<PoseT>(e, objective == Objective::SeSync, weights[k], 1.0, loss));
  }
  return factors;
}

// The poses held constant for the gauge.
template <class PoseT>
std::set<std::uint64_t> gaugePoses(const PoseGraph<PoseT>& graph) {
  return graph.fixed.empty() ? std::set<std::uint64_t>{anchorPose(graph)} : graph.fixed;
}

}  // namespace

template <class PoseT>
FactorGraph buildFactorGraph(const PoseGraph<PoseT>& graph, Objective objective, const PoseEstimates<PoseT>& poses,
                             const RobustLoss& loop_loss) {
  FactorGraph g;
  for (const auto& [id, pose] : poses) addPose(g, X(id), pose);
  for (auto& factor : edgeFactors(graph, objective, loop_loss)) g.add(std::move(factor));
  for (std::uint64_t id : gaugePoses(graph)) g.setConstant(X(id));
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

namespace {

// Levenberg-Marquardt from `poses` (overwritten with its solution).
template <class PoseT>
OptimizationSummary levenbergMarquardt(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                       PoseEstimates<PoseT>& poses) {
  FactorGraph g = buildFactorGraph(graph, options.objective, poses, options.loop_loss);
  Optimizer optimizer(g, options.optimizer);
  const OptimizationSummary summary = optimizer.optimize();
  for (auto& [id, pose] : poses) pose = readPose<PoseT>(g, X(id));
  return summary;
}

// Gauss-Newton, then Levenberg-Marquardt from its best poses when it did not converge.
template <class PoseT>
OptimizationSummary gaussNewtonThenLm(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                      PoseEstimates<PoseT>& poses) {
  detail::GaussNewtonOptions gn;
  gn.max_iterations = options.optimizer.max_iterations;
  gn.function_tolerance = options.optimizer.function_tolerance;
  gn.progress = options.optimizer.progress;
  OptimizationSummary summary = detail::gaussNewtonPoseGraph(
      graph, edgeFactors(graph, options.objective, RobustLoss::none()), gaugePoses(graph), poses, gn);
  if (summary.converged) return summary;
  PoseGraphOptions rest = options;
  rest.optimizer.max_iterations = std::max(1, options.optimizer.max_iterations - summary.iterations);
  const OptimizationSummary lm = levenbergMarquardt(graph, rest, poses);
  summary.iterations += lm.iterations;
  summary.final_cost = lm.final_cost;
  summary.seconds += lm.seconds;
  summary.termination = lm.termination;
  summary.converged = lm.converged;
  summary.message += "; then Levenberg-Marquardt: " + lm.message;
  return summary;
}

}  // namespace

template <class PoseT>
PoseGraphResult<PoseT> optimizePoseGraph(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options) {
  PoseGraphResult<PoseT> result;
  auto start = std::chrono::steady_clock::now();
  result.poses = initialPoses(graph, options.initialization, options.objective);
  result.init_seconds = secondsSince(start);

  start = std::chrono::steady_clock::now();
  const bool plain = options.loop_loss.kind == RobustLoss::Kind::None;
  result.summary = plain && options.solver == PoseGraphSolver::GaussNewton
                       ? gaussNewtonThenLm(graph, options, result.poses)
                       : levenbergMarquardt(graph, options, result.poses);
  result.solve_seconds = secondsSince(start);

  // The solve's own cost is one of the two unless a robust loss changed it.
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
