#include "strata/graph/robust_pose_graph.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <type_traits>

#include "pose_graph_detail.h"
#include "strata/core/enum_names.h"
#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/chordal_between_factor.h"

namespace strata {
namespace {

constexpr NameTable<RobustMethod, 5> kRobustNames{{{RobustMethod::None, "none"},
                                                   {RobustMethod::Huber, "huber"},
                                                   {RobustMethod::Cauchy, "cauchy"},
                                                   {RobustMethod::Dcs, "dcs"},
                                                   {RobustMethod::Gnc, "gnc"}}};

// A rejected edge keeps a vanishing weight rather than none: the factors stay in place (the SE-Sync weights must be
// positive) and contribute nothing measurable.
constexpr double kRejectedScale = 1e-12;

// The outlier fence's width in scaled median absolute deviations: four, not Hampel's usual three, since a loop
// that GNC rejects loses the fit that kept its residual small (on intel's outlier-free optimum no loop is beyond
// four, one beyond three).
constexpr double kFenceMads = 4;

// Re-admission after GNC (readmitInBatches, readmitGraduated): candidates are rejected edges whose chi2 is below at
// most this many thresholds;
// each batch settles in at most kSettleSteps local solves.
constexpr double kReadmitFactor = 1e4;
constexpr int kSettleSteps = 10;
// The graduated re-admission's mu grows faster than GNC's: it starts from a good solution, not the relaxation's.
// After kReadmitSteps doublings from its start (at least 1 / (2 kReadmitFactor)), the band of chi2 values that keep
// a fractional weight, (mu / (mu + 1), (mu + 1) / mu) thresholds, is narrower than double precision.
constexpr double kReadmitMuFactor = 2;
constexpr int kReadmitSteps = 64;

// GNC runs again when the kept loops' fence is below this share of the threshold it ran at, at most
// kMaxRecalibrations times.
constexpr double kRecalibrate = 0.5;
constexpr int kMaxRecalibrations = 3;

// Ceres' default convergence tolerances, for the solves between GNC steps.
constexpr double kStepFunctionTolerance = 1e-6, kStepGradientTolerance = 1e-10, kStepParameterTolerance = 1e-8;

// The chi-square distribution's 99% quantile for k degrees of freedom (Wilson-Hilferty; within 0.3% for k >= 3).
double chiSquare99(int k) {
  constexpr double kZ99 = 2.3263478740408408;
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1 - a + kZ99 * std::sqrt(a), 3);
}

double median(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
  return x[x.size() / 2];
}

// exp(m + kFenceMads * 1.4826 * MAD) over the logs of the values (m their median); infinite for fewer than 3 values.
double hampelFence(const std::vector<double>& values) {
  if (values.size() < 3) return std::numeric_limits<double>::infinity();
  std::vector<double> logs;
  for (double v : values) logs.push_back(std::log(std::max(v, 1e-300)));
  const double m = median(logs);
  for (double& l : logs) l = std::abs(l - m);
  return std::exp(m + kFenceMads * 1.4826 * median(logs));
}

// The edge's factor in the objective, its weight scaled by `scale`.
template <class PoseT>
std::shared_ptr<const Factor> weightedFactor(const typename PoseGraph<PoseT>::Edge& e, Objective objective,
                                             const SeSyncWeights& w, double scale) {
  return detail::edgeFactor<PoseT>(e, objective == Objective::SeSync, w, scale);
}

// GNC's state over one pose graph: the factor graph with the suspect edges' current weights (an edge of weight 0
// leaves the problem, so that the rejected edges' random links do not fill in the sparse factorization), and each
// suspect edge's chi2 measured with its unweighted g2o factor.
template <class PoseT>
class GncSolver {
 public:
  GncSolver(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options, const GncOptions& gnc)
      : graph_(graph), options_(options), weights_(edgeWeights(graph, options.objective)) {
    for (std::size_t k = 0; k < graph.edges.size(); ++k) {
      const auto& e = graph.edges[k];
      if (!isSuspect<PoseT>(e, gnc)) continue;
      suspect_.push_back(k);
      chi2_factors_.push_back(weightedFactor<PoseT>(e, Objective::Chi2, weights_[k], 1.0));
    }
    scale_.assign(suspect_.size(), 1.0);
    g_ = buildFactorGraph(graph, options.objective, relaxedPoses());
    for (const auto& [id, factor] : g_.factors()) ids_.push_back(id);
  }

  const std::vector<std::size_t>& suspect() const { return suspect_; }
  FactorGraph& graph() { return g_; }
  const FactorGraph& graph() const { return g_; }

  std::vector<double> chi2() const {
    std::vector<double> out;
    for (const auto& f : chi2_factors_) out.push_back(factorSquaredError(g_, *f));
    return out;
  }

  // Gives suspect edge i the weight w[i], changing only the factors whose weight changed.
  void setWeights(const std::vector<double>& w) {
    for (std::size_t i = 0; i < suspect_.size(); ++i) {
      if (w[i] == scale_[i]) continue;
      const std::size_t k = suspect_[i];
      if (scale_[i] > 0) g_.remove(ids_[k]);
      scale_[i] = w[i];
      if (w[i] > 0) ids_[k] = g_.add(weightedFactor<PoseT>(graph_.edges[k], options_.objective, weights_[k], w[i]));
    }
  }

  // Every suspect edge back at weight 1 and the values at the unweighted relaxation's solution: GNC's start.
  void reset() {
    setWeights(std::vector<double>(suspect_.size(), 1.0));
    relaxedSolve();
  }

  // The graph's values set to the solution of the chordal relaxation (pose_graph_initialization.h) under the
  // current weights: a global solve, so that the graduation does not depend on where it starts.
  void relaxedSolve() { setPoses(relaxedPoses()); }

  PoseEstimates<PoseT> poses() const {
    PoseEstimates<PoseT> out;
    for (std::uint64_t id : graph_.poseIds()) out[id] = detail::readPose<PoseT>(g_, X(id));
    return out;
  }
  void setPoses(const PoseEstimates<PoseT>& poses) {
    for (const auto& [id, pose] : poses) {
      if constexpr (std::is_same_v<PoseT, SE3>) g_.setPose3(X(id), pose);
      else g_.setPose2(X(id), pose);
    }
  }

 private:
  PoseEstimates<PoseT> relaxedPoses() const {
    std::vector<SeSyncWeights> w = weights_;
    for (std::size_t i = 0; i < suspect_.size(); ++i) {
      w[suspect_[i]].kappa *= std::max(scale_[i], kRejectedScale);
      w[suspect_[i]].tau *= std::max(scale_[i], kRejectedScale);
    }
    const std::uint64_t anchor = anchorPose(graph_);
    const auto found = graph_.poses.find(anchor);
    const PoseT anchor_pose = found != graph_.poses.end() ? found->second : PoseT();
    // Without the rejected edges when the rest still reaches every pose (a sparser system), else with them at a
    // vanishing weight.
    PoseGraph<PoseT> kept = graph_;
    kept.edges.clear();
    std::vector<SeSyncWeights> kept_w;
    for (std::size_t k = 0, i = 0; k < graph_.edges.size(); ++k) {
      const bool suspect = i < suspect_.size() && suspect_[i] == k;
      if (!suspect || scale_[i] > 0) {
        kept.edges.push_back(graph_.edges[k]);
        kept_w.push_back(w[k]);
      }
      if (suspect) ++i;
    }
    try {
      if (kept.poseIds() == graph_.poseIds()) return chordalInitialization(kept, kept_w, anchor, anchor_pose);
    } catch (const InvalidArgument&) {
      // not connected without the rejected edges
    }
    return chordalInitialization(graph_, w, anchor, anchor_pose);
  }

  const PoseGraph<PoseT>& graph_;
  const PoseGraphOptions& options_;
  std::vector<SeSyncWeights> weights_;
  FactorGraph g_;
  std::vector<FactorId> ids_;  // per edge
  std::vector<std::size_t> suspect_;
  std::vector<std::shared_ptr<const Factor>> chi2_factors_;  // per suspect edge
  std::vector<double> scale_;                                // per suspect edge
};

bool binary(const std::vector<double>& w) {
  return std::all_of(w.begin(), w.end(), [](double x) { return x == 0.0 || x == 1.0; });
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct GncRun {
  std::vector<double> weights;  // per suspect edge, each 0 or 1
  OptimizationSummary last;     // the final solve
  // keptLoopsFence after the graduation, before the re-admission
  double fence = std::numeric_limits<double>::infinity();
  int steps = 0, iterations = 0;
};

// The truncated least-squares cost of the current poses (chi2 objective): the trusted edges' chi2 plus, per suspect
// edge, min(chi2, c2). w says which suspect edges are in the problem.
template <class PoseT>
double tlsCost(const GncSolver<PoseT>& solver, double c2, const std::vector<double>& w, const std::vector<double>& r2) {
  double cost = solver.graph().objective();
  for (std::size_t i = 0; i < w.size(); ++i) cost += std::min(r2[i], c2) - (w[i] == 1.0 ? r2[i] : 0.0);
  return cost;
}

// GNC's state before a trial.
template <class PoseT>
struct SavedGnc {
  PoseEstimates<PoseT> poses;
  std::vector<double> w, r2;
};

// Restores the state saved before a trial.
template <class PoseT>
void restore(GncSolver<PoseT>& solver, const SavedGnc<PoseT>& saved, std::vector<double>& w, std::vector<double>& r2) {
  w = saved.w;
  r2 = saved.r2;
  solver.setWeights(w);
  solver.setPoses(saved.poses);
}

// Settles a trial that is in the solver (weights w, after a solve): the weights the threshold alone gives the
// residuals, a local solve after each change, at most kSettleSteps; true if every solve lowered the truncated
// least-squares cost below `before` (the trial is abandoned at the first that does not) and the weights are binary.
template <class PoseT>
bool settleBelow(GncSolver<PoseT>& solver, Optimizer& optimizer, double c2, double before, std::vector<double>& w,
                 std::vector<double>& r2, int& iterations) {
  for (int k = 0; k < kSettleSteps; ++k) {
    if (!(tlsCost(solver, c2, w, r2) < before)) return false;
    std::vector<double> next(r2.size());
    for (std::size_t i = 0; i < r2.size(); ++i) next[i] = r2[i] < c2 ? 1.0 : 0.0;
    if (next == w) return true;
    w = std::move(next);
    solver.setWeights(w);
    iterations += optimizer.optimize().iterations;
    r2 = solver.chi2();
  }
  return binary(w) && tlsCost(solver, c2, w, r2) < before;
}

// A local search on the truncated least-squares cost after GNC (chi2 objective). An inlier rejected on the
// relaxation's residuals cannot come back by itself: out of the problem, its chi2 is its prediction error, not a
// fitted residual. So the rejected edges whose chi2 is within a factor (10, 100, ... kReadmitFactor) of the
// threshold come back together; the weights then settle by the threshold alone, and the new set stands only if the
// cost fell at every solve; the first batch that does not lower it is dropped and ends the batches.
template <class PoseT>
void readmitInBatches(GncSolver<PoseT>& solver, Optimizer& optimizer, double c2, std::vector<double>& w,
                      std::vector<double>& r2, int& iterations) {
  for (double factor = 10; factor <= kReadmitFactor; factor *= 10) {
    std::vector<double> trial = w;
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (w[i] == 0.0 && r2[i] < factor * c2) trial[i] = 1.0;
    }
    if (trial == w) continue;
    const double before = tlsCost(solver, c2, w, r2);
    const SavedGnc<PoseT> saved{solver.poses(), w, r2};
    w = std::move(trial);
    solver.setWeights(w);
    iterations += optimizer.optimize().iterations;
    r2 = solver.chi2();
    if (!settleBelow(solver, optimizer, c2, before, w, r2, iterations)) {
      restore(solver, saved, w, r2);
      return;  // larger batches would fare no better
    }
  }
}

// What the batches leave out: a batch that mixes a few wrong loops with the inliers of a region that GNC bent
// (true loops tens or thousands of thresholds off) fails as a whole. Those rejected edges (chi2 below
// kReadmitFactor thresholds) then go through a graduation of their own from the current poses: GNC's weights, mu
// starting where the largest of them has a small positive weight and growing by kReadmitMuFactor, a local solve per
// step, the other edges as they are. Inliers pull their region back while their weights are fractional, and
// their chi2 falls; wrong loops, tens of thresholds off after that, lose their weight. Then the weights settle by
// the threshold, and the result stands only if the truncated least-squares cost fell at every solve.
template <class PoseT>
void readmitGraduated(GncSolver<PoseT>& solver, Optimizer& optimizer, double c2, std::vector<double>& w,
                      std::vector<double>& r2, int& iterations) {
  std::vector<std::size_t> candidates;
  double largest = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == 0.0 && r2[i] < kReadmitFactor * c2) {
      candidates.push_back(i);
      largest = std::max(largest, r2[i]);
    }
  }
  if (candidates.empty()) return;
  const double before = tlsCost(solver, c2, w, r2);
  const SavedGnc<PoseT> saved{solver.poses(), w, r2};
  double mu = c2 / (2 * largest - c2);
  for (int step = 0; step < kReadmitSteps; ++step, mu *= kReadmitMuFactor) {
    bool fractional = false;
    for (std::size_t i : candidates) {
      w[i] = gncTlsWeight(r2[i], mu, c2);
      fractional = fractional || (w[i] > 0.0 && w[i] < 1.0);
    }
    solver.setWeights(w);
    iterations += optimizer.optimize().iterations;
    r2 = solver.chi2();
    if (!fractional) break;
  }
  for (std::size_t i : candidates) w[i] = w[i] >= 0.5 ? 1.0 : 0.0;  // a chi2 at the threshold itself stays fractional
  solver.setWeights(w);
  if (!settleBelow(solver, optimizer, c2, before, w, r2, iterations)) restore(solver, saved, w, r2);
}

// The solves between GNC steps: Ceres' default tolerances, or the caller's where those are looser.
OptimizerOptions stepOptions(const OptimizerOptions& final_options) {
  OptimizerOptions o = final_options;
  o.function_tolerance = std::max(o.function_tolerance, kStepFunctionTolerance);
  o.gradient_tolerance = std::max(o.gradient_tolerance, kStepGradientTolerance);
  o.parameter_tolerance = std::max(o.parameter_tolerance, kStepParameterTolerance);
  return o;
}

// The outlier fence (hampelFence) of the chi2 values of the suspect edges that the weights keep.
template <class PoseT>
double keptLoopsFence(const GncSolver<PoseT>& solver, const std::vector<double>& weights) {
  const std::vector<double> r2 = solver.chi2();
  std::vector<double> kept;
  for (std::size_t i = 0; i < r2.size(); ++i) {
    if (weights[i] == 1.0) kept.push_back(r2[i]);
  }
  return hampelFence(kept);
}

// GNC from the solver's current state with inlier threshold c2, then the re-admission in batches (chi2 objective);
// the poses are left at the step solves' tolerances.
template <class PoseT>
GncRun runGnc(GncSolver<PoseT>& solver, Optimizer& optimizer, double c2, const GncOptions& gnc, Objective objective) {
  GncRun run;
  const OptimizerOptions final_options = optimizer.options();
  // The first weights come from the residuals of the unweighted relaxation (every edge at weight 1).
  std::vector<double> r2 = solver.chi2(), &w = run.weights;
  w.assign(r2.size(), 1.0);
  const double max_r2 = r2.empty() ? 0.0 : *std::max_element(r2.begin(), r2.end());
  if (max_r2 <= c2) {
    run.fence = keptLoopsFence(solver, w);
    return run;
  }
  // While some weight is strictly between 0 and 1, each step solves the weighted chordal relaxation (global, so
  // a poor start cannot lead the graduation astray); once all are 0 or 1, each step refines locally
  // (Levenberg-Marquardt from the last solution, to Ceres' default tolerances), so that an inlier judged on the
  // relaxation's slightly larger residuals can come back, until the weights no longer change.
  optimizer.setOptions(stepOptions(final_options));
  double mu = c2 / (2 * max_r2 - c2);
  bool local = false;
  for (; run.steps < gnc.max_steps; ++run.steps, mu *= gnc.mu_factor) {
    std::vector<double> next(r2.size());
    for (std::size_t i = 0; i < r2.size(); ++i) next[i] = gncTlsWeight(r2[i], mu, c2);
    if (local && next == w) break;
    w = std::move(next);
    local = local || binary(w);
    solver.setWeights(w);
    if (local) {
      run.iterations += optimizer.optimize().iterations;
    } else {
      solver.relaxedSolve();
    }
    r2 = solver.chi2();
  }
  if (!binary(w)) {  // out of steps: round
    for (double& x : w) x = x >= 0.5 ? 1.0 : 0.0;
    solver.setWeights(w);
  }
  run.fence = keptLoopsFence(solver, w);
  if (objective == Objective::Chi2) readmitInBatches(solver, optimizer, c2, w, r2, run.iterations);
  optimizer.setOptions(final_options);
  return run;
}

// GNC's last stage at the final threshold c2: the graduated re-admission when `graduated`, then a solve at the
// caller's tolerances.
//
// The graduated re-admission is a local search on the truncated cost, which weighs the odometry's chi2 against the
// threshold; it runs (chi2 objective) only when that comparison means something: at the file's own chi-square
// quantile, or at a threshold the caller gave. After a recalibration the file's information is known to be wrong
// for the loops, and nothing says by how much it is for the odometry: on parking-garage (30% wrong loops, seed 2)
// the search took in two wrong loops, bending the map by a tenth of its radius, at a lower truncated cost.
template <class PoseT>
void finishGnc(GncSolver<PoseT>& solver, Optimizer& optimizer, double c2, Objective objective, bool graduated,
               GncRun& run) {
  if (graduated && objective == Objective::Chi2 && binary(run.weights)) {
    const OptimizerOptions final_options = optimizer.options();
    optimizer.setOptions(stepOptions(final_options));
    std::vector<double> r2 = solver.chi2();
    readmitGraduated(solver, optimizer, c2, run.weights, r2, run.iterations);
    optimizer.setOptions(final_options);
  }
  run.last = optimizer.optimize();
  run.iterations += run.last.iterations;
}

// One edge's term of the objective at the given poses (of its two ends at least).
template <class PoseT>
double edgeObjective(const typename PoseGraph<PoseT>::Edge& e, Objective objective, const PoseEstimates<PoseT>& poses) {
  PoseGraph<PoseT> one;
  one.edges = {e};
  return evaluateObjective(one, objective, PoseEstimates<PoseT>{{e.from, poses.at(e.from)}, {e.to, poses.at(e.to)}});
}

// The least-squares solution from the graph's poses as GNC's result when every suspect edge is an inlier there at
// the threshold GNC would settle on (GncOptions::least_squares_first); nothing otherwise.
template <class PoseT>
std::optional<RobustPoseGraphResult<PoseT>> allInliers(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                                       const GncOptions& gnc) {
  PoseGraphOptions o = options;
  o.initialization = Initialization::File;
  RobustPoseGraphResult<PoseT> out;
  out.result = optimizePoseGraph(graph, o);
  std::vector<double> chi2;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    if (!isSuspect<PoseT>(e, gnc)) continue;
    out.suspect.push_back(k);
    chi2.push_back(edgeObjective<PoseT>(e, Objective::Chi2, out.result.poses));
  }
  out.threshold = gnc.inlier_chi2 > 0 ? gnc.inlier_chi2 : chiSquare99(PoseTraits<PoseT>::kDof);
  if (gnc.inlier_chi2 == 0) {
    const double fence = hampelFence(chi2);
    if (fence < kRecalibrate * out.threshold) out.threshold = fence;
  }
  if (!chi2.empty() && *std::max_element(chi2.begin(), chi2.end()) > out.threshold) return std::nullopt;
  return out;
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
  return options.all_edges_suspect || PoseGraph<PoseT>::isLoopClosure(edge);
}

template <class PoseT>
RobustPoseGraphResult<PoseT> optimizePoseGraphGnc(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                                  const GncOptions& gnc) {
  if (!(gnc.mu_factor > 1) || gnc.max_steps < 1 || !(gnc.inlier_chi2 >= 0))
    throw InvalidArgument("GNC needs mu_factor > 1, max_steps >= 1 and inlier_chi2 >= 0");
  if (gnc.least_squares_first) {
    if (graph.poses.size() != graph.poseIds().size())
      throw InvalidArgument("GNC: least_squares_first needs an estimate of every pose");
    if (auto inliers = allInliers(graph, options, gnc)) return *std::move(inliers);
  }
  RobustPoseGraphResult<PoseT> out;
  auto start = std::chrono::steady_clock::now();
  GncSolver<PoseT> solver(graph, options, gnc);
  out.result.init_seconds = secondsSince(start);
  start = std::chrono::steady_clock::now();
  Optimizer optimizer(solver.graph(), options.optimizer);
  const double initial_cost = solver.graph().objective();
  const int dof = PoseTraits<PoseT>::kDof;
  const double c2 = gnc.inlier_chi2 > 0 ? gnc.inlier_chi2 : chiSquare99(dof);
  GncRun run = runGnc(solver, optimizer, c2, gnc, options.objective);
  out.threshold = c2;
  if (gnc.inlier_chi2 == 0) {
    // The files' information matrices are often far more pessimistic than their measurements (the optimum's
    // chi2 per degree of freedom is 0.02 on intel, 4.5e-5 on parking-garage), and then a wrong loop a few of the
    // file's sigmas off is taken in. The kept loops' residuals show the real noise: their chi2 values get an
    // outlier fence in log space (Hampel's: the median plus a few scaled median absolute deviations; scale-free,
    // and wide enough for the heavy tails real loop closures have), and when that is well below the threshold,
    // GNC runs again from the start with the fence as the threshold.
    //
    // The fence comes from the loops the graduation kept, before the re-admission: at a threshold that is too
    // wide, the batches take in wrong loops that fit within it (parking-garage with 70% wrong loops, seed 1: the
    // graduation kept one wrong loop and had a fence of 0.018; the batches took in 38 more, and raised it to 9.6).
    // A fence can still hold wrong loops, so GNC runs again while the fence keeps falling below kRecalibrate of
    // the threshold it ran at, at most kMaxRecalibrations times.
    for (int pass = 0; pass < kMaxRecalibrations; ++pass) {
      const double fence = run.fence;
      if (!(fence < kRecalibrate * out.threshold)) break;
      out.threshold = fence;
      const int steps = run.steps, iterations = run.iterations;
      solver.reset();
      run = runGnc(solver, optimizer, out.threshold, gnc, options.objective);
      run.steps += steps;
      run.iterations += iterations;
    }
  }
  finishGnc(solver, optimizer, out.threshold, options.objective, out.threshold == c2, run);
  out.steps = run.steps;
  const std::vector<double>& w = run.weights;
  OptimizationSummary last = run.last;
  const int iterations = run.iterations;
  out.result.solve_seconds = secondsSince(start);
  out.suspect = solver.suspect();
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] < 0.5) out.rejected.push_back(out.suspect[i]);
  }
  for (std::uint64_t id : graph.poseIds()) out.result.poses[id] = detail::readPose<PoseT>(solver.graph(), X(id));
  const PoseGraph<PoseT> kept = withoutEdges(graph, out.rejected);
  out.result.summary = last;
  out.result.summary.initial_cost = initial_cost;
  out.result.summary.iterations = iterations;  // over every solve
  out.result.chi2 = evaluateObjective(kept, Objective::Chi2, out.result.poses);
  out.result.sesync_cost = evaluateObjective(kept, Objective::SeSync, out.result.poses);
  out.result.summary.final_cost = options.objective == Objective::Chi2 ? out.result.chi2 : out.result.sesync_cost;
  return out;
}

template <class PoseT>
RobustPoseGraphResult<PoseT> optimizeRobustPoseGraph(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                                     RobustMethod method, const GncOptions& gnc) {
  if (method == RobustMethod::Gnc) return optimizePoseGraphGnc(graph, options, gnc);
  RobustPoseGraphResult<PoseT> out;
  PoseGraphOptions o = options;
  const double root = std::sqrt(chiSquare99(PoseTraits<PoseT>::kDof));
  switch (method) {
    case RobustMethod::Huber: o.loop_loss = RobustLoss::huber(root); break;
    case RobustMethod::Cauchy: o.loop_loss = RobustLoss::cauchy(root); break;
    case RobustMethod::Dcs: o.loop_loss = RobustLoss::dcs(1.0); break;
    case RobustMethod::None:
    case RobustMethod::Gnc: break;
  }
  out.result = optimizePoseGraph(graph, o);
  if (method == RobustMethod::None) return out;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    if (!PoseGraph<PoseT>::isLoopClosure(e)) continue;
    out.suspect.push_back(k);
    if (o.loop_loss.weight(edgeObjective<PoseT>(e, options.objective, out.result.poses)) < 0.5)
      out.rejected.push_back(k);
  }
  return out;
}

template <class PoseT>
PoseGraph<PoseT> withoutEdges(const PoseGraph<PoseT>& graph, const std::vector<std::size_t>& removed) {
  PoseGraph<PoseT> kept = graph;
  kept.edges.clear();
  for (std::size_t k = 0, r = 0; k < graph.edges.size(); ++k) {
    if (r < removed.size() && removed[r] == k) ++r;
    else kept.edges.push_back(graph.edges[k]);
  }
  return kept;
}

#define STRATA_INSTANTIATE(PoseT)                                                                                 \
  template PoseGraph<PoseT> withoutEdges(const PoseGraph<PoseT>&, const std::vector<std::size_t>&);               \
  template bool isSuspect<PoseT>(const PoseGraph<PoseT>::Edge&, const GncOptions&);                               \
  template RobustPoseGraphResult<PoseT> optimizePoseGraphGnc(const PoseGraph<PoseT>&, const PoseGraphOptions&,    \
                                                             const GncOptions&);                                  \
  template RobustPoseGraphResult<PoseT> optimizeRobustPoseGraph(const PoseGraph<PoseT>&, const PoseGraphOptions&, \
                                                                RobustMethod, const GncOptions&);
STRATA_INSTANTIATE(Pose2)
STRATA_INSTANTIATE(SE3)
#undef STRATA_INSTANTIATE

}  // namespace strata
