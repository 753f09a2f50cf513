#include "ceres_adapter.h"

#include <algorithm>
#include <array>
#include <functional>
#include <iostream>
#include <thread>
#include <vector>

#include "strata/core/errors.h"

namespace strata::detail {

FactorCostFunction::FactorCostFunction(std::shared_ptr<const Factor> factor) : factor_(std::move(factor)) {
  if (factor_->keys().size() > static_cast<std::size_t>(kMaxVariables)) {
    throw InvalidArgument("a factor may connect at most 16 variables");
  }
  set_num_residuals(factor_->residualDimension());
  for (VariableType type : factor_->variableTypes()) {
    mutable_parameter_block_sizes()->push_back(ambientSize(type));
    lifted_ = lifted_ || ambientSize(type) != tangentSize(type);
  }
}

bool FactorCostFunction::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (!jacobians || !lifted_) return factor_->evaluate(parameters, residuals, jacobians);
  const auto& types = factor_->variableTypes();
  const int rows = num_residuals();
  const std::size_t n = types.size();
  // One scratch buffer per call; Ceres may evaluate from several threads at once.
  thread_local std::vector<double> scratch;
  scratch.resize(static_cast<std::size_t>(rows) * kMaxTangentSize * n);
  double* tangent[kMaxVariables] = {};
  for (std::size_t i = 0; i < n; ++i) {
    if (!jacobians[i]) continue;
    tangent[i] =
        ambientSize(types[i]) == tangentSize(types[i]) ? jacobians[i] : scratch.data() + i * rows * kMaxTangentSize;
  }
  if (!factor_->evaluate(parameters, residuals, tangent)) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const int a = ambientSize(types[i]), t = tangentSize(types[i]);
    if (!jacobians[i] || a == t) continue;
    for (int r = 0; r < rows; ++r) {
      std::copy(tangent[i] + r * t, tangent[i] + (r + 1) * t, jacobians[i] + r * a);
      std::fill(jacobians[i] + r * a + t, jacobians[i] + (r + 1) * a, 0.0);
    }
  }
  return true;
}

bool LiftedManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  retract(type_, x, delta, x_plus_delta);
  return true;
}

bool LiftedManifold::PlusJacobian(const double*, double* jacobian) const {
  const int a = AmbientSize(), t = TangentSize();
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobian, a, t);
  J.setZero();
  J.topRows(t).setIdentity();
  return true;
}

bool LiftedManifold::RightMultiplyByPlusJacobian(const double*, int num_rows, const double* ambient_matrix,
                                                 double* tangent_matrix) const {
  const int a = AmbientSize(), t = TangentSize();
  for (int r = 0; r < num_rows; ++r)
    std::copy(ambient_matrix + a * r, ambient_matrix + a * r + t, tangent_matrix + t * r);
  return true;
}

bool LiftedManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  localCoordinates(type_, x, y, y_minus_x);
  return true;
}

bool LiftedManifold::MinusJacobian(const double*, double* jacobian) const {
  const int a = AmbientSize(), t = TangentSize();
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobian, t, a);
  J.setZero();
  J.leftCols(t).setIdentity();
  return true;
}

ceres::Manifold* manifoldFor(VariableType type) {
  static LiftedManifold pose3(VariableType::Pose3), plane3(VariableType::Plane3);
  switch (type) {
    case VariableType::Pose3: return &pose3;
    case VariableType::Plane3: return &plane3;
    case VariableType::Pose2:
    case VariableType::Scalar:
    case VariableType::Point3: break;
  }
  return nullptr;
}

// Dynamic covariance scaling as an M-estimator (factor.h): rho' is DCS's weight, so that Ceres' reweighting is
// DCS's scaling of the information.
class DcsLoss : public ceres::LossFunction {
 public:
  explicit DcsLoss(double scale) : phi_(scale * scale) {}
  void Evaluate(double s, double rho[3]) const override {
    if (s <= phi_) {
      rho[0] = s;
      rho[1] = 1;
      rho[2] = 0;
      return;
    }
    const double d = phi_ + s;
    rho[0] = 3 * phi_ - 4 * phi_ * phi_ / d;
    rho[1] = 4 * phi_ * phi_ / (d * d);
    rho[2] = -8 * phi_ * phi_ / (d * d * d);
  }

 private:
  double phi_;
};

ceres::LossFunction* makeLoss(const RobustLoss& loss) {
  switch (loss.kind) {
    case RobustLoss::Kind::Huber: return new ceres::HuberLoss(loss.scale);
    case RobustLoss::Kind::Cauchy: return new ceres::CauchyLoss(loss.scale);
    case RobustLoss::Kind::Dcs: return new DcsLoss(loss.scale);
    case RobustLoss::Kind::None: break;
  }
  return nullptr;
}

namespace {

// OptimizerOptions::progress after every Ceres iteration.
class ProgressCallback final : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(const std::function<void(const IterationProgress&)>& f) : f_(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    f_({s.iteration, 2.0 * s.cost, s.cumulative_time_in_seconds});
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(const IterationProgress&)>& f_;
};

// OptimizerOptions::objective_tolerance: Ceres' cost is half the objective.
class ObjectiveTolerance final : public ceres::IterationCallback {
 public:
  explicit ObjectiveTolerance(double tolerance) : tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const bool negligible = s.iteration > 0 && s.step_is_successful && 2.0 * s.cost_change < tolerance_;
    return negligible ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  double tolerance_;
};

ceres::Solver::Options solverOptions(const OptimizerOptions& options) {
  ceres::Solver::Options s;
  s.minimizer_type = ceres::TRUST_REGION;
  s.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  switch (options.linear_solver) {
    case OptimizerOptions::LinearSolver::SparseNormalCholesky:
      s.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      break;
    case OptimizerOptions::LinearSolver::DenseSchur:
      s.linear_solver_type = ceres::DENSE_SCHUR;
      break;
    case OptimizerOptions::LinearSolver::SparseSchur:
      s.linear_solver_type = ceres::SPARSE_SCHUR;
      break;
  }
  s.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  s.max_num_iterations = options.max_iterations;
  s.initial_trust_region_radius = options.initial_trust_region_radius;
  s.function_tolerance = options.function_tolerance;
  s.gradient_tolerance = options.gradient_tolerance;
  s.parameter_tolerance = options.parameter_tolerance;
  const unsigned hw = std::thread::hardware_concurrency();
  s.num_threads = options.num_threads > 0 ? options.num_threads : static_cast<int>(hw > 0 ? hw : 1);
  // Ceres' Schur eliminator adds into the reduced system's blocks in whatever order its threads reach them: the
  // same problem would give results that differ in the last bits from run to run. One thread keeps it exact.
  if (s.linear_solver_type != ceres::SPARSE_NORMAL_CHOLESKY) s.num_threads = 1;
  s.minimizer_progress_to_stdout = options.verbose;
  s.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  return s;
}

OptimizationSummary summaryOf(const ceres::Solver::Summary& summary) {
  OptimizationSummary out;
  out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  out.initial_cost = 2.0 * summary.initial_cost;
  out.final_cost = 2.0 * summary.final_cost;
  out.seconds = summary.total_time_in_seconds;
  out.termination = ceres::TerminationTypeToString(summary.termination_type);
  out.message = summary.message;
  // USER_SUCCESS: OptimizerOptions::objective_tolerance was met.
  out.converged = summary.termination_type == ceres::CONVERGENCE || summary.termination_type == ceres::USER_SUCCESS;
  return out;
}

}  // namespace

ceres::Problem::Options problemOptions() {
  ceres::Problem::Options p;
  p.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  p.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  p.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // shared static instances
  p.enable_fast_removal = true;
  return p;
}

ceres::ResidualBlockId addFactor(ceres::Problem& problem, FactorGraph& graph,
                                 const std::shared_ptr<const Factor>& factor, std::unordered_set<Key>& in_problem,
                                 FactorCostFunction** cost) {
  auto f = std::make_unique<FactorCostFunction>(factor);  // first: it refuses more than kMaxVariables keys
  if (cost) *cost = f.get();
  std::array<double*, FactorCostFunction::kMaxVariables> blocks{};
  const std::size_t n = factor->keys().size();
  for (std::size_t i = 0; i < n; ++i) {
    const Key key = factor->keys()[i];
    blocks[i] = graph.mutableParameters(key);
    if (in_problem.insert(key).second) {
      const VariableType type = factor->variableTypes()[i];
      problem.AddParameterBlock(blocks[i], ambientSize(type), manifoldFor(type));
    }
  }
  return problem.AddResidualBlock(f.release(), makeLoss(factor->loss()), blocks.data(), static_cast<int>(n));
}

OptimizationSummary solve(ceres::Problem& problem, const OptimizerOptions& options) {
  ceres::Solver::Options solver_options = solverOptions(options);
  ProgressCallback progress(options.progress);
  if (options.progress) solver_options.callbacks.push_back(&progress);
  ObjectiveTolerance objective_tolerance(options.objective_tolerance);
  if (options.objective_tolerance > 0) solver_options.callbacks.push_back(&objective_tolerance);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (options.verbose) std::cout << summary.FullReport() << '\n';
  return summaryOf(summary);
}

}  // namespace strata::detail
