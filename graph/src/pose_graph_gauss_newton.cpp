#include "pose_graph_gauss_newton.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/SparseCore>

#include "sparse_cholesky.h"
#include "strata/core/errors.h"
#include "strata/graph/variable.h"

namespace strata::detail {
namespace {

template <class PoseT>
constexpr VariableType kPoseType = std::is_same_v<PoseT, SE3> ? VariableType::Pose3 : VariableType::Pose2;

// The normal equations J^T J dx = -J^T r of a pose graph, assembled block by block into a fixed CHOLMOD pattern
// (lower triangle). Each edge knows where its three blocks live in the matrix's value array, so an iteration's
// assembly is a pass over the edges with no searching and no allocation.
template <int D>
class NormalEquations {
 public:
  using Block = Eigen::Matrix<double, D, D, Eigen::RowMajor>;

  // ends[k]: the variable indices of edge k's two poses (-1: held constant).
  NormalEquations(int variables, const std::vector<std::array<int, 2>>& ends) : gradient_(variables * D) {
    std::vector<std::pair<int, int>> blocks;  // (row block, column block), row >= column
    for (int v = 0; v < variables; ++v) blocks.emplace_back(v, v);
    for (const auto& [a, b] : ends) {
      if (a >= 0 && b >= 0 && a != b) blocks.emplace_back(std::max(a, b), std::min(a, b));
    }
    std::sort(blocks.begin(), blocks.end());
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
    buildPattern(variables, blocks);
    std::map<std::pair<int, int>, std::array<int, D>> where;
    for (const auto& block : blocks) where[block] = columnStarts(block);
    diagonal_.resize(variables);
    for (int v = 0; v < variables; ++v) diagonal_[v] = where.at({v, v});
    off_diagonal_.resize(ends.size());
    for (std::size_t k = 0; k < ends.size(); ++k) {
      const auto& [a, b] = ends[k];
      if (a >= 0 && b >= 0 && a != b) off_diagonal_[k] = where.at({std::max(a, b), std::min(a, b)});
    }
  }

  const Eigen::SparseMatrix<double>& matrix() const { return H_; }
  const Eigen::VectorXd& gradient() const { return gradient_; }

  void clear() {
    std::fill(H_.valuePtr(), H_.valuePtr() + H_.nonZeros(), 0.0);
    gradient_.setZero();
  }

  // Adds edge k's terms: Ja, Jb are the whitened residual's Jacobians for its two ends (ignored where constant).
  void add(std::size_t k, const std::array<int, 2>& ends, const Block& Ja, const Block& Jb,
           const Eigen::Matrix<double, D, 1>& r) {
    const auto [a, b] = ends;
    if (a >= 0 && a == b) {
      const Block J = Ja + Jb;
      addDiagonal(a, J, r);
      return;
    }
    if (a >= 0) addDiagonal(a, Ja, r);
    if (b >= 0) addDiagonal(b, Jb, r);
    if (a < 0 || b < 0) return;
    // The lower block (row max(a, b), column min(a, b)) is J_row^T J_column.
    const Block cross = a > b ? Block(Ja.transpose() * Jb) : Block(Jb.transpose() * Ja);
    double* values = H_.valuePtr();
    const auto& starts = off_diagonal_[k];
    for (int c = 0; c < D; ++c) {
      for (int row = 0; row < D; ++row) values[starts[c] + row] += cross(row, c);
    }
  }

 private:
  void addDiagonal(int v, const Block& J, const Eigen::Matrix<double, D, 1>& r) {
    const Block JtJ = J.transpose() * J;
    double* values = H_.valuePtr();
    const auto& starts = diagonal_[v];
    for (int c = 0; c < D; ++c) {
      for (int row = c; row < D; ++row) values[starts[c] + row - c] += JtJ(row, c);
    }
    gradient_.template segment<D>(v * D) += J.transpose() * r;
  }

  void buildPattern(int variables, const std::vector<std::pair<int, int>>& blocks) {
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(blocks.size() * D * D);
    for (const auto& [I, J] : blocks) {
      for (int c = 0; c < D; ++c) {
        for (int row = I == J ? c : 0; row < D; ++row) entries.emplace_back(I * D + row, J * D + c, 0.0);
      }
    }
    H_.resize(variables * D, variables * D);
    H_.setFromTriplets(entries.begin(), entries.end());
    H_.makeCompressed();
  }

  // Where each column of a block starts in the value array (its first stored row).
  std::array<int, D> columnStarts(const std::pair<int, int>& block) const {
    const auto [I, J] = block;
    std::array<int, D> starts{};
    for (int c = 0; c < D; ++c) {
      const int column = J * D + c;
      const int first_row = I == J ? I * D + c : I * D;
      const int* begin = H_.innerIndexPtr() + H_.outerIndexPtr()[column];
      const int* end = H_.innerIndexPtr() + H_.outerIndexPtr()[column + 1];
      starts[c] = static_cast<int>(std::lower_bound(begin, end, first_row) - H_.innerIndexPtr());
    }
    return starts;
  }

  Eigen::SparseMatrix<double> H_;
  Eigen::VectorXd gradient_;
  std::vector<std::array<int, D>> diagonal_;
  std::vector<std::array<int, D>> off_diagonal_;
};

// The pose graph's unknowns: ambient parameters of every pose, and the variable index (or -1) of each.
template <class PoseT>
struct PoseState {
  static constexpr int kAmbient = std::is_same_v<PoseT, SE3> ? 7 : 3;
  std::vector<std::uint64_t> ids;
  std::vector<double> parameters;  // kAmbient per pose, in ids' order
  std::vector<int> variable;       // per pose
  std::vector<int> pose_of;        // per variable
  std::vector<std::array<int, 2>> edge_poses, edge_variables;

  const double* at(int pose) const { return parameters.data() + pose * kAmbient; }
};

template <class PoseT>
PoseState<PoseT> poseState(const PoseGraph<PoseT>& graph, const std::set<std::uint64_t>& constant,
                           const PoseEstimates<PoseT>& poses) {
  PoseState<PoseT> s;
  std::map<std::uint64_t, int> index;
  for (const auto& [id, pose] : poses) {
    index[id] = static_cast<int>(s.ids.size());
    s.ids.push_back(id);
    s.parameters.resize(s.parameters.size() + PoseState<PoseT>::kAmbient);
    toParameters(pose, s.parameters.data() + s.parameters.size() - PoseState<PoseT>::kAmbient);
  }
  std::vector<bool> touched(s.ids.size(), false);
  for (const auto& e : graph.edges) {
    const auto from = index.find(e.from), to = index.find(e.to);
    if (from == index.end() || to == index.end()) throw InvalidArgument("an edge refers to a pose with no estimate");
    s.edge_poses.push_back({from->second, to->second});
    touched[from->second] = touched[to->second] = true;
  }
  s.variable.assign(s.ids.size(), -1);
  for (std::size_t p = 0; p < s.ids.size(); ++p) {
    if (!touched[p] || constant.count(s.ids[p])) continue;
    s.variable[p] = static_cast<int>(s.pose_of.size());
    s.pose_of.push_back(static_cast<int>(p));
  }
  for (const auto& [a, b] : s.edge_poses) s.edge_variables.push_back({s.variable[a], s.variable[b]});
  return s;
}

// Evaluates every factor at the state, assembling the normal equations; the objective sum |r|^2, or NaN when a
// factor cannot be evaluated or a value is not finite.
template <class PoseT, int D>
double linearize(const PoseState<PoseT>& s, const std::vector<std::shared_ptr<const Factor>>& factors,
                 NormalEquations<D>& normal) {
  using Block = typename NormalEquations<D>::Block;
  normal.clear();
  double cost = 0;
  Block Ja, Jb;
  Eigen::Matrix<double, D, 1> r;
  for (std::size_t k = 0; k < factors.size(); ++k) {
    const auto& [a, b] = s.edge_poses[k];
    const double* values[2] = {s.at(a), s.at(b)};
    double* jacobians[2] = {Ja.data(), Jb.data()};
    if (!factors[k]->evaluate(values, r.data(), jacobians)) return std::nan("");
    cost += r.squaredNorm();
    normal.add(k, s.edge_variables[k], Ja, Jb, r);
  }
  if (!std::isfinite(cost) || !normal.gradient().allFinite()) return std::nan("");
  return cost;
}

template <class PoseT>
void retractAll(PoseState<PoseT>& s, const Eigen::VectorXd& step) {
  constexpr int kDof = PoseTraits<PoseT>::kDof;
  for (std::size_t v = 0; v < s.pose_of.size(); ++v) {
    double* x = s.parameters.data() + s.pose_of[v] * PoseState<PoseT>::kAmbient;
    retract(kPoseType<PoseT>, x, step.data() + v * kDof, x);
  }
}

template <class PoseT>
PoseEstimates<PoseT> posesOf(const PoseState<PoseT>& s, const std::vector<double>& parameters) {
  PoseEstimates<PoseT> out;
  for (std::size_t p = 0; p < s.ids.size(); ++p) {
    const double* x = parameters.data() + p * PoseState<PoseT>::kAmbient;
    if constexpr (std::is_same_v<PoseT, SE3>) {
      out.emplace_hint(out.end(), s.ids[p], pose3FromParameters(x));
    } else {
      out.emplace_hint(out.end(), s.ids[p], pose2FromParameters(x));
    }
  }
  return out;
}

std::string scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6e", value);
  return text;
}

}  // namespace

template <class PoseT>
OptimizationSummary gaussNewtonPoseGraph(const PoseGraph<PoseT>& graph,
                                         const std::vector<std::shared_ptr<const Factor>>& factors,
                                         const std::set<std::uint64_t>& constant, PoseEstimates<PoseT>& poses,
                                         const GaussNewtonOptions& options) {
  constexpr int D = PoseTraits<PoseT>::kDof;
  const auto start = std::chrono::steady_clock::now();
  PoseState<PoseT> s = poseState(graph, constant, poses);
  NormalEquations<D> normal(static_cast<int>(s.pose_of.size()), s.edge_variables);

  OptimizationSummary summary;
  summary.termination = "NO_CONVERGENCE";
  auto finish = [&](const std::vector<double>& best, double best_cost, std::string message) {
    summary.final_cost = best_cost;
    summary.message = "Gauss-Newton: " + std::move(message);
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    poses = posesOf(s, best);
    return summary;
  };

  double cost = linearize(s, factors, normal);
  summary.initial_cost = cost;
  if (!std::isfinite(cost)) return finish(s.parameters, cost, "the initial cost is not finite");
  if (s.pose_of.empty()) {
    summary.converged = true;
    summary.termination = "CONVERGENCE";
    return finish(s.parameters, cost, "no pose to optimize");
  }
  std::vector<double> best = s.parameters;
  double best_cost = cost;
  const std::unique_ptr<SparseCholesky> cholesky = SparseCholesky::forPattern(normal.matrix());
  int increases = 0;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    if (!cholesky->refactor(normal.matrix())) {
      return finish(best, best_cost, "the normal equations are not positive definite");
    }
    const Eigen::VectorXd step = cholesky->solve(-normal.gradient());
    retractAll(s, step);
    const double next = linearize(s, factors, normal);
    summary.iterations = iteration;
    if (!std::isfinite(next)) return finish(best, best_cost, "the cost is not finite after a step");
    if (options.progress) {
      options.progress({iteration, next,
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    }
    const double change = std::abs(cost - next) / std::max(next, std::numeric_limits<double>::min());
    if (next < best_cost) {
      best = s.parameters;
      best_cost = next;
    }
    if (change <= options.function_tolerance) {
      // Stationary, but after a rise: an earlier iterate was lower, so this is not the minimum near the start.
      if (next > best_cost * (1 + options.function_tolerance)) {
        return finish(best, best_cost, "it settled above an earlier iterate's cost");
      }
      summary.converged = true;
      summary.termination = "CONVERGENCE";
      return finish(best, best_cost,
                    "|cost_change|/cost " + scientific(change) + " <= " + scientific(options.function_tolerance));
    }
    if (next > cost && ++increases > options.max_cost_increases) {
      return finish(best, best_cost, "the cost rose on " + std::to_string(increases) + " iterations");
    }
    cost = next;
  }
  return finish(best, best_cost, "no convergence in " + std::to_string(options.max_iterations) + " iterations");
}

template OptimizationSummary gaussNewtonPoseGraph(const PoseGraph<Pose2>&,
                                                  const std::vector<std::shared_ptr<const Factor>>&,
                                                  const std::set<std::uint64_t>&, PoseEstimates<Pose2>&,
                                                  const GaussNewtonOptions&);
template OptimizationSummary gaussNewtonPoseGraph(const PoseGraph<SE3>&,
                                                  const std::vector<std::shared_ptr<const Factor>>&,
                                                  const std::set<std::uint64_t>&, PoseEstimates<SE3>&,
                                                  const GaussNewtonOptions&);

}  // namespace strata::detail
