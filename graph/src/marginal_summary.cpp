#include "strata/graph/marginal_summary.h"

#include <algorithm>
#include <map>

#include <Eigen/Eigenvalues>

#include "gaussian_square_root.h"
#include "strata/core/errors.h"

namespace strata {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The Gauss-Newton model of the factors: pose blocks (6 each, in the order of `poses`) and, per eliminated variable,
// its own block, its coupling to the poses and its gradient.
struct Model {
  explicit Model(std::size_t poses) : H(MatrixX::Zero(6 * poses, 6 * poses)), g(VectorX::Zero(6 * poses)) {}
  struct Eliminated {
    MatrixX H_vv, H_vp;
    VectorX g_v;
  };
  MatrixX H;
  VectorX g;
  std::map<Key, Eliminated> eliminated;
};

int poseIndex(const std::vector<Key>& poses, Key key) {
  const auto it = std::find(poses.begin(), poses.end(), key);
  return it == poses.end() ? -1 : static_cast<int>(it - poses.begin());
}

// One factor's evaluation, kept from factor to factor so that it allocates once.
struct Scratch {
  std::vector<const double*> values;
  std::vector<RowMajor> J;
  std::vector<double*> jacobians;
  VectorX r;
};

// Adds one factor's weighted J^T J and J^T r; false when it cannot be evaluated here.
bool accumulate(const FactorGraph& graph, const Factor& factor, const std::vector<Key>& poses, Scratch* scratch,
                Model* model) {
  const std::vector<Key>& keys = factor.keys();
  const int m = factor.residualDimension();
  scratch->values.clear();
  scratch->jacobians.clear();
  scratch->J.resize(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    scratch->values.push_back(graph.parameters(keys[i]));
    scratch->J[i].resize(m, tangentSize(factor.variableTypes()[i]));
    scratch->jacobians.push_back(scratch->J[i].data());
  }
  const std::vector<RowMajor>& J = scratch->J;
  VectorX& r = scratch->r;
  r.resize(m);
  if (!factor.evaluate(scratch->values.data(), r.data(), scratch->jacobians.data()) || !r.allFinite()) return false;
  const double w = factor.loss().weight(r.squaredNorm());
  Model::Eliminated* v = nullptr;
  int v_index = -1;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (poseIndex(poses, keys[i]) >= 0) continue;
    if (v) throw InvalidArgument("summarizeOnPoses: a factor touches two variables to eliminate");
    const int t = tangentSize(factor.variableTypes()[i]);
    auto [it, fresh] = model->eliminated.try_emplace(keys[i]);
    if (fresh) it->second = {MatrixX::Zero(t, t), MatrixX::Zero(t, model->g.size()), VectorX::Zero(t)};
    v = &it->second;
    v_index = static_cast<int>(i);
  }
  for (std::size_t a = 0; a < keys.size(); ++a) {
    const int pa = poseIndex(poses, keys[a]);
    if (pa < 0) continue;
    model->g.segment<6>(6 * pa).noalias() += w * J[a].transpose() * r;
    for (std::size_t b = 0; b < keys.size(); ++b) {
      const int pb = poseIndex(poses, keys[b]);
      if (pb >= 0) model->H.block<6, 6>(6 * pa, 6 * pb).noalias() += w * J[a].transpose() * J[b];
    }
    if (v) v->H_vp.middleCols<6>(6 * pa).noalias() += w * J[v_index].transpose() * J[a];
  }
  if (v) {
    v->H_vv.noalias() += w * J[v_index].transpose() * J[v_index];
    v->g_v.noalias() += w * J[v_index].transpose() * r;
  }
  return true;
}

// H^+ by eigen-decomposition: a variable the factors fix in no direction (a point seen along one ray) drops out.
MatrixX pseudoInverse(const MatrixX& H) {
  if (H.rows() == 3) {  // a landmark: the closed-form 3 x 3 eigen-decomposition
    Eigen::SelfAdjointEigenSolver<Matrix3> eig;
    eig.computeDirect(Matrix3(H));
    return eig.eigenvectors() * detail::constrainedInverse(eig.eigenvalues()).asDiagonal() *
           eig.eigenvectors().transpose();
  }
  const Eigen::SelfAdjointEigenSolver<MatrixX> eig(H);
  return eig.eigenvectors() * detail::constrainedInverse(eig.eigenvalues()).asDiagonal() *
         eig.eigenvectors().transpose();
}

void checkEliminable(const FactorGraph& graph, const std::vector<FactorId>& factors, const Model& model) {
  for (const auto& [key, block] : model.eliminated) {
    for (FactorId id : graph.factorsOf(key)) {
      if (!std::binary_search(factors.begin(), factors.end(), id))
        throw InvalidArgument("summarizeOnPoses: a variable to eliminate has a factor outside the summarized ones");
    }
  }
}

}  // namespace

std::shared_ptr<RelativePosesFactor> summarizeOnPoses(const FactorGraph& graph, const std::vector<FactorId>& factors,
                                                      const std::vector<Key>& poses) {
  if (poses.size() < 2) throw InvalidArgument("summarizeOnPoses: an anchor and at least one more pose");
  for (Key key : poses)
    if (graph.type(key) != VariableType::Pose3) throw InvalidArgument("summarizeOnPoses: the poses must be Pose3");
  std::vector<FactorId> sorted = factors;
  std::sort(sorted.begin(), sorted.end());
  Model model(poses.size());
  Scratch scratch;
  for (FactorId id : sorted) accumulate(graph, graph.factor(id), poses, &scratch, &model);
  checkEliminable(graph, sorted, model);
  for (const auto& [key, v] : model.eliminated) {
    const MatrixX K = v.H_vp.transpose() * pseudoInverse(v.H_vv);
    model.H.noalias() -= K * v.H_vp;
    model.g.noalias() -= K * v.g_v;
  }
  // The anchor held (the factors fix nothing of where the group is as a whole), the others in the relative
  // error's coordinates: e_i ~= M_i eps_i for a tangent step eps_i of pose i.
  const std::size_t m = poses.size() - 1;
  const Eigen::Index n = static_cast<Eigen::Index>(6 * m);
  const SE3 anchor = graph.pose3(poses[0]);
  std::vector<SE3> relative;
  MatrixX M_inverse = MatrixX::Zero(n, n);
  for (std::size_t i = 0; i < m; ++i) {
    relative.push_back(anchor.inverse() * graph.pose3(poses[i + 1]));
    const BetweenFactorSE3 error(poses[0], poses[i + 1], relative.back(), Matrix6::Identity());
    const double* values[2] = {graph.parameters(poses[0]), graph.parameters(poses[i + 1])};
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> of_anchor, of_pose;
    double* jacobians[2] = {of_anchor.data(), of_pose.data()};
    Vector6 e;
    error.evaluate(values, e.data(), jacobians);
    M_inverse.block<6, 6>(6 * i, 6 * i) = of_pose.inverse();
  }
  const MatrixX H = M_inverse.transpose() * model.H.bottomRightCorner(n, n) * M_inverse;
  const VectorX g = M_inverse.transpose() * model.g.tail(n);
  MatrixX W;
  VectorX r0;
  if (!detail::gaussianSquareRoot(0.5 * (H + H.transpose()), g, &W, &r0)) return nullptr;
  return std::make_shared<RelativePosesFactor>(poses, relative, std::move(W), std::move(r0));
}

}  // namespace strata
