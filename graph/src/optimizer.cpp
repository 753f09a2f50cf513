#include "strata/graph/optimizer.h"

#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "ceres_adapter.h"

namespace strata {

struct Optimizer::Impl {
  Impl(FactorGraph& g, OptimizerOptions o) : graph(g), options(o), problem(detail::problemOptions()) {}

  // Replays the graph's changes since the last call, in order. Factors with ids from next_factor on have not been
  // added yet: their removals and replacements need nothing here.
  void applyChanges() {
    const auto& changes = graph.changes();
    for (; changes_applied < changes.size(); ++changes_applied) {
      const FactorGraph::Change& c = changes[changes_applied];
      switch (c.kind) {
        case FactorGraph::Change::Kind::RemoveVariable:
          if (in_problem.erase(c.key) > 0) problem.RemoveParameterBlock(c.parameters);
          break;
        case FactorGraph::Change::Kind::RemoveFactor: {
          const auto it = residual_of.find(c.factor);
          if (it == residual_of.end()) break;  // never added
          problem.RemoveResidualBlock(it->second.residual);
          residual_of.erase(it);
          break;
        }
        case FactorGraph::Change::Kind::ReplaceFactor: {
          const auto it = residual_of.find(c.factor);
          // Not added yet, or removed by a later change: nothing to follow.
          if (it == residual_of.end() || !graph.contains(c.factor)) break;
          it->second.cost->setFactor(graph.factors().at(c.factor));
          break;
        }
      }
    }
  }

  void addNewFactors() {
    const auto& factors = graph.factors();
    for (auto it = factors.lower_bound(next_factor); it != factors.end(); ++it) {
      const auto& [id, factor] = *it;
      detail::FactorCostFunction* cost = nullptr;
      residual_of[id] = {detail::addFactor(problem, graph, factor, in_problem, &cost), cost};
      next_factor = static_cast<FactorId>(static_cast<std::uint64_t>(id) + 1);
    }
  }

  void syncConstantFlags() {
    for (Key key : in_problem) {
      double* x = graph.mutableParameters(key);
      const bool constant = graph.isConstant(key);
      if (constant != problem.IsParameterBlockConstant(x)) {
        if (constant) problem.SetParameterBlockConstant(x);
        else problem.SetParameterBlockVariable(x);
      }
    }
  }

  FactorGraph& graph;
  OptimizerOptions options;
  ceres::Problem problem;
  FactorId next_factor{};  // the factors before it have been added
  std::size_t changes_applied = 0;
  std::unordered_set<Key> in_problem;
  struct Residual {
    ceres::ResidualBlockId residual;
    detail::FactorCostFunction* cost;  // owned by the problem
  };
  std::unordered_map<FactorId, Residual> residual_of;
};

Optimizer::Optimizer(FactorGraph& graph, OptimizerOptions options) : impl_(std::make_unique<Impl>(graph, options)) {}

Optimizer::~Optimizer() = default;

const OptimizerOptions& Optimizer::options() const { return impl_->options; }

void Optimizer::setOptions(const OptimizerOptions& options) { impl_->options = options; }

void Optimizer::update() {
  impl_->applyChanges();
  impl_->addNewFactors();
}

OptimizationSummary Optimizer::optimize() {
  update();
  impl_->syncConstantFlags();
  OptimizationSummary out;
  if (impl_->problem.NumResidualBlocks() == 0) {
    out.termination = "CONVERGENCE";
    out.message = "no factors";
    out.converged = true;
    return out;
  }
  return detail::solve(impl_->problem, impl_->options);
}

std::optional<MatrixX> Optimizer::marginalCovariance(Key key) {
  if (!impl_->in_problem.count(key) || impl_->graph.isConstant(key)) return std::nullopt;
  impl_->syncConstantFlags();
  double* x = impl_->graph.mutableParameters(key);
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  const std::vector<std::pair<const double*, const double*>> blocks{{x, x}};
  if (!covariance.Compute(blocks, &impl_->problem)) return std::nullopt;
  const int n = tangentSize(impl_->graph.type(key));
  MatrixX out(n, n);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> block(n, n);
  if (!covariance.GetCovarianceBlockInTangentSpace(x, x, block.data())) return std::nullopt;
  out = block;
  return out;
}

std::string OptimizationSummary::toString() const {
  std::ostringstream os;
  os.precision(10);
  os << "iterations " << iterations << ", cost " << initial_cost << " -> " << final_cost << ", " << seconds << " s, "
     << termination << " (" << message << ")";
  return os.str();
}

}  // namespace strata
