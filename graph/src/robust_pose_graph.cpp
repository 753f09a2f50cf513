#include "strata/graph/robust_pose_graph.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <type_traits>

#include "pose_graph_detail.h"
#include "strata/core/enum_names.h"
#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/chordal_between_factor.h"

namespace strata {
namespace {

constexpr NameTable<RobustMethod, 2> kRobustNames{{{RobustMethod::None, "none"}, {RobustMethod::Gnc, "gnc"}}};

// A rejected edge keeps a vanishing weight rather than none: the factors stay in place (the SE-Sync weights must be
// positive) and contribute nothing measurable.
constexpr double kRejectedScale = 1e-12;

// Ceres' default convergence tolerances, for the solves between GNC steps.
constexpr double kStepFunctionTolerance = 1e-6, kStepGradientTolerance = 1e-10, kStepParameterTolerance = 1e-8;

// The chi-square distribution's 99% quantile for k degrees of freedom (Wilson-Hilferty; within 0.3% for k >= 3).
double chiSquare99(int k) {
  constexpr double kZ99 = 2.3263478740408408;
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1 - a + kZ99 * std::sqrt(a), 3);
}

// The edge's factor in the objective, its weight scaled by `scale`.
template <class PoseT>
std::shared_ptr<const Factor> weightedFactor(const typename PoseGraph<PoseT>::Edge& e, Objective objective,
                                             const SeSyncWeights& w, double scale) {
  const Key a = X(e.from), b = X(e.to);
  if constexpr (std::is_same_v<PoseT, SE3>) {
    if (objective == Objective::SeSync)
      return std::make_shared<ChordalBetweenFactorSE3>(a, b, e.measurement, scale * w.kappa, scale * w.tau);
    return std::make_shared<BetweenFactorSE3>(a, b, e.measurement, Matrix6(scale * detail::repairedInformation<PoseT>(e)));
  } else {
    if (objective == Objective::SeSync)
      return std::make_shared<ChordalBetweenFactorSE2>(a, b, e.measurement, scale * w.kappa, scale * w.tau);
    return std::make_shared<BetweenFactorSE2>(a, b, e.measurement, Matrix3(scale * detail::repairedInformation<PoseT>(e)));
  }
}

// GNC's state over one pose graph: the factor graph with the suspect edges' current weights, and each suspect
// edge's chi2 measured with its unweighted g2o factor.
template <class PoseT>
class GncSolver {
 public:
  GncSolver(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options, const GncOptions& gnc,
            const PoseEstimates<PoseT>& initial)
      : graph_(graph),
        options_(options),
        weights_(edgeWeights(graph, options.objective)),
        g_(buildFactorGraph(graph, options.objective, initial)) {
    for (const auto& [id, factor] : g_.factors()) ids_.push_back(id);
    for (std::size_t k = 0; k < graph.edges.size(); ++k) {
      const auto& e = graph.edges[k];
      if (!isSuspect<PoseT>(e, gnc)) continue;
      suspect_.push_back(k);
      chi2_factors_.push_back(weightedFactor<PoseT>(e, Objective::Chi2, weights_[k], 1.0));
    }
    scale_.assign(suspect_.size(), 1.0);
  }

  const std::vector<std::size_t>& suspect() const { return suspect_; }
  FactorGraph& graph() { return g_; }

  std::vector<double> chi2() const {
    std::vector<double> out;
    for (const auto& f : chi2_factors_) out.push_back(factorSquaredError(g_, *f));
    return out;
  }

  // Gives suspect edge i the weight w (changing only the factors whose weight changed).
  void setWeights(const std::vector<double>& w) {
    for (std::size_t i = 0; i < suspect_.size(); ++i) {
      const double scale = std::max(w[i], kRejectedScale);
      if (scale == scale_[i]) continue;
      scale_[i] = scale;
      const std::size_t k = suspect_[i];
      g_.replace(ids_[k], weightedFactor<PoseT>(graph_.edges[k], options_.objective, weights_[k], scale));
    }
  }

 private:
  const PoseGraph<PoseT>& graph_;
  const PoseGraphOptions& options_;
  std::vector<SeSyncWeights> weights_;
  FactorGraph g_;
  std::vector<FactorId> ids_;  // per edge
  std::vector<std::size_t> suspect_;
  std::vector<std::shared_ptr<const Factor>> chi2_factors_;  // per suspect edge
  std::vector<double> scale_;                                // per suspect edge
};

// The initial poses from the trusted edges alone (the odometry: a chordal initialization over every edge would
// carry the wrong loops' error into the start), or from every edge when the trusted ones do not reach every pose.
template <class PoseT>
PoseEstimates<PoseT> trustedInitialPoses(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                         const GncOptions& gnc) {
  if (options.initialization == Initialization::File) {
    return initialPoses(graph, options.initialization, options.objective);
  }
  PoseGraph<PoseT> trusted = graph;
  trusted.edges.clear();
  for (const auto& e : graph.edges) {
    if (!isSuspect<PoseT>(e, gnc)) trusted.edges.push_back(e);
  }
  try {
    if (!trusted.edges.empty() && trusted.poseIds() == graph.poseIds()) {
      const PoseEstimates<PoseT> poses = initialPoses(trusted, options.initialization, options.objective);
      if (poses.size() == graph.poseIds().size()) return poses;
    }
  } catch (const InvalidArgument&) {
    // not connected by the trusted edges: start from all of them
  }
  return initialPoses(graph, options.initialization, options.objective);
}

bool binary(const std::vector<double>& w) {
  return std::all_of(w.begin(), w.end(), [](double x) { return x == 0.0 || x == 1.0; });
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

const char* toString(RobustMethod method) { return nameOf(kRobustNames, method); }

RobustMethod parseRobustMethod(const std::string& name) {
  if (const auto method = valueNamed(kRobustNames, name)) return *method;
  throw InvalidArgument("unknown robust method '" + name + "' (expected " + namesOf(kRobustNames) + ")");
}

double gncTlsWeight(double chi2, double mu, double inlier_chi2) {
  if (chi2 >= (mu + 1) / mu * inlier_chi2) return 0.0;
  if (chi2 <= mu / (mu + 1) * inlier_chi2) return 1.0;
  return std::clamp(std::sqrt(inlier_chi2 * mu * (mu + 1) / chi2) - mu, 0.0, 1.0);
}

template <class PoseT>
bool isSuspect(const typename PoseGraph<PoseT>::Edge& edge, const GncOptions& options) {
  return options.all_edges_suspect || (edge.to != edge.from + 1 && edge.from != edge.to + 1);
}

template <class PoseT>
RobustPoseGraphResult<PoseT> optimizePoseGraphGnc(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                                  const GncOptions& gnc) {
  if (!(gnc.mu_factor > 1) || gnc.max_steps < 1 || !(gnc.inlier_chi2 >= 0))
    throw InvalidArgument("GNC needs mu_factor > 1, max_steps >= 1 and inlier_chi2 >= 0");
  RobustPoseGraphResult<PoseT> out;
  auto start = std::chrono::steady_clock::now();
  const PoseEstimates<PoseT> initial = trustedInitialPoses(graph, options, gnc);
  out.result.init_seconds = secondsSince(start);

  start = std::chrono::steady_clock::now();
  GncSolver<PoseT> solver(graph, options, gnc, initial);
  Optimizer optimizer(solver.graph(), options.optimizer);
  const double initial_cost = solver.graph().objective();
  const double c2 = gnc.inlier_chi2 > 0 ? gnc.inlier_chi2 : chiSquare99(PoseTraits<PoseT>::kDof);
  // The weights start from the residuals at the initial poses (as GTSAM's GncOptimizer does): there the wrong
  // loops stand out against the trusted odometry, where a first unweighted solve would have spread their error.
  std::vector<double> r2 = solver.chi2(), w(r2.size(), 1.0);
  const double max_r2 = r2.empty() ? 0.0 : *std::max_element(r2.begin(), r2.end());
  OptimizationSummary last;
  int iterations = 0;
  if (max_r2 <= c2) {
    last = optimizer.optimize();
    iterations = last.iterations;
  } else {
    // The steps between need only a solution good enough for the next weights (Ceres' default tolerances); the
    // last solve, with the final weights, runs to the caller's tolerances.
    OptimizerOptions step_options = options.optimizer;
    step_options.function_tolerance = std::max(step_options.function_tolerance, kStepFunctionTolerance);
    step_options.gradient_tolerance = std::max(step_options.gradient_tolerance, kStepGradientTolerance);
    step_options.parameter_tolerance = std::max(step_options.parameter_tolerance, kStepParameterTolerance);
    optimizer.setOptions(step_options);
    double mu = c2 / (2 * max_r2 - c2);
    for (; out.steps < gnc.max_steps; ++out.steps) {
      std::vector<double> next(r2.size());
      for (std::size_t i = 0; i < r2.size(); ++i) next[i] = gncTlsWeight(r2[i], mu, c2);
      if (out.steps > 0 && binary(next) && next == w) break;
      w = std::move(next);
      solver.setWeights(w);
      last = optimizer.optimize();
      iterations += last.iterations;
      r2 = solver.chi2();
      mu *= gnc.mu_factor;
    }
    if (!binary(w)) {  // out of steps: round
      for (double& x : w) x = x >= 0.5 ? 1.0 : 0.0;
      solver.setWeights(w);
    }
    optimizer.setOptions(options.optimizer);
    last = optimizer.optimize();
    iterations += last.iterations;
  }
  out.result.solve_seconds = secondsSince(start);
  out.suspect = solver.suspect();
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] < 0.5) out.rejected.push_back(out.suspect[i]);
  }
  for (const auto& [id, pose] : initial) out.result.poses[id] = detail::readPose<PoseT>(solver.graph(), X(id));
  PoseGraph<PoseT> kept = graph;
  kept.edges.clear();
  for (std::size_t k = 0, r = 0; k < graph.edges.size(); ++k) {
    if (r < out.rejected.size() && out.rejected[r] == k) {
      ++r;
      continue;
    }
    kept.edges.push_back(graph.edges[k]);
  }
  out.result.summary = last;
  out.result.summary.initial_cost = initial_cost;
  out.result.summary.iterations = iterations;  // over every solve
  out.result.chi2 = evaluateObjective(kept, Objective::Chi2, out.result.poses);
  out.result.sesync_cost = evaluateObjective(kept, Objective::SeSync, out.result.poses);
  out.result.summary.final_cost = options.objective == Objective::Chi2 ? out.result.chi2 : out.result.sesync_cost;
  return out;
}

#define STRATA_INSTANTIATE(PoseT)                                                             \
  template bool isSuspect<PoseT>(const PoseGraph<PoseT>::Edge&, const GncOptions&);          \
  template RobustPoseGraphResult<PoseT> optimizePoseGraphGnc(const PoseGraph<PoseT>&, const PoseGraphOptions&, \
                                                             const GncOptions&);
STRATA_INSTANTIATE(Pose2)
STRATA_INSTANTIATE(SE3)
#undef STRATA_INSTANTIATE

}  // namespace strata
