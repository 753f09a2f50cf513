#include "strata/graph/pose_graph_initialization.h"

#include <cmath>
#include <deque>
#include <string>
#include <unordered_map>

#include <Eigen/SparseCore>

#include "sparse_cholesky.h"
#include "strata/core/errors.h"

namespace strata {
namespace {

// Rotation matrices and translations of either pose type, so that one solver serves 2-D and 3-D.
template <class PoseT>
struct Euclidean;

template <>
struct Euclidean<Pose2> {
  static constexpr int D = 2;
  using Rotation = Matrix2;
  using Translation = Vector2;
  static Rotation rotation(const Pose2& p) { return p.rotationMatrix(); }
  static Translation translation(const Pose2& p) { return p.translation(); }
  // For 2 x 2 matrices the nearest rotation has the angle of the matrix's rotational part.
  static Pose2 make(const Rotation& M, const Translation& t) {
    return Pose2(t, std::atan2(M(1, 0) - M(0, 1), M(0, 0) + M(1, 1)));
  }
};

template <>
struct Euclidean<SE3> {
  static constexpr int D = 3;
  using Rotation = Matrix3;
  using Translation = Vector3;
  static Rotation rotation(const SE3& p) { return p.rotation().matrix(); }
  static Translation translation(const SE3& p) { return p.translation(); }
  static SE3 make(const Rotation& M, const Translation& t) { return SE3(SO3::fromMatrix(M), t); }
};

// Position of each pose id in the unknown vector; the anchor gets -1.
template <class PoseT>
std::unordered_map<std::uint64_t, int> unknownIndex(const PoseGraph<PoseT>& graph, std::uint64_t anchor) {
  std::unordered_map<std::uint64_t, int> index;
  int next = 0;
  for (std::uint64_t id : graph.poseIds()) index[id] = id == anchor ? -1 : next++;
  return index;
}

// Throws when some pose has no path of edges to the anchor.
template <class PoseT>
void requireConnected(const PoseGraph<PoseT>& graph, std::uint64_t anchor) {
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> adjacent;
  for (const auto& e : graph.edges) {
    adjacent[e.from].push_back(e.to);
    adjacent[e.to].push_back(e.from);
  }
  std::unordered_map<std::uint64_t, bool> seen{{anchor, true}};
  std::deque<std::uint64_t> queue{anchor};
  while (!queue.empty()) {
    const std::uint64_t id = queue.front();
    queue.pop_front();
    for (std::uint64_t next : adjacent[id]) {
      if (seen.emplace(next, true).second) queue.push_back(next);
    }
  }
  for (std::uint64_t id : graph.poseIds()) {
    if (!seen.count(id)) {
      throw InvalidArgument("pose graph is not connected: pose " + std::to_string(id) +
                            " cannot be reached from the anchor pose " + std::to_string(anchor));
    }
  }
}

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

MatrixX solveSparse(const SparseMatrix& H, const MatrixX& b) {
  return detail::SparseCholesky(H, "chordal initialization").solve(b);
}

// Rotations: the rows of each R_i are independent and share one system. For row vector x of R, the edge
// residual is x_j - x_i R~, i.e. z_j - R~^T z_i with z = x^T; the anchor's rows go to the right-hand side.
template <class PoseT>
std::vector<typename Euclidean<PoseT>::Rotation> relaxedRotations(
    const PoseGraph<PoseT>& graph, const std::vector<SeSyncWeights>& weights,
    const std::unordered_map<std::uint64_t, int>& index, const typename Euclidean<PoseT>::Rotation& anchor_rotation) {
  using E = Euclidean<PoseT>;
  constexpr int D = E::D;
  const int n = static_cast<int>(index.size()) - 1;
  Triplets triplets;
  triplets.reserve(graph.edges.size() * 4 * D * D);
  MatrixX b = MatrixX::Zero(D * n, D);
  const MatrixX anchor_z = anchor_rotation.transpose();  // column r = row r of R_anchor
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    const double w = weights[k].kappa;
    const typename E::Rotation M = E::rotation(e.measurement);
    const int i = index.at(e.from), j = index.at(e.to);
    // Normal equations of w |z_j - M^T z_i|^2: H_ii += w I, H_jj += w I, H_ij -= w M, H_ji -= w M^T.
    for (int r = 0; r < D; ++r) {
      if (i >= 0) triplets.emplace_back(D * i + r, D * i + r, w);
      if (j >= 0) triplets.emplace_back(D * j + r, D * j + r, w);
      for (int c = 0; c < D; ++c) {
        if (i >= 0 && j >= 0) {
          triplets.emplace_back(D * i + r, D * j + c, -w * M(r, c));
          triplets.emplace_back(D * j + r, D * i + c, -w * M(c, r));
        }
      }
    }
    if (i < 0 && j >= 0) b.middleRows(D * j, D) += w * M.transpose() * anchor_z;
    if (j < 0 && i >= 0) b.middleRows(D * i, D) += w * M * anchor_z;
  }
  SparseMatrix H(D * n, D * n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  const MatrixX z = solveSparse(H, b);
  std::vector<typename E::Rotation> out(n);
  for (int i = 0; i < n; ++i) out[i] = z.middleRows(D * i, D).transpose();
  return out;
}

// Translations with the rotations known: a weighted graph Laplacian, one right-hand side per coordinate.
template <class PoseT>
MatrixX linearTranslations(const PoseGraph<PoseT>& graph, const std::vector<SeSyncWeights>& weights,
                           const std::unordered_map<std::uint64_t, int>& index,
                           const std::vector<typename Euclidean<PoseT>::Rotation>& rotations,
                           const typename Euclidean<PoseT>::Rotation& anchor_rotation,
                           const typename Euclidean<PoseT>::Translation& anchor_translation) {
  using E = Euclidean<PoseT>;
  constexpr int D = E::D;
  const int n = static_cast<int>(index.size()) - 1;
  Triplets triplets;
  triplets.reserve(graph.edges.size() * 4);
  MatrixX b = MatrixX::Zero(n, D);
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    const double w = weights[k].tau;
    const int i = index.at(e.from), j = index.at(e.to);
    const auto& Ri = i < 0 ? anchor_rotation : rotations[i];
    // Residual t_j - t_i - c with c = R_i t~.
    const typename E::Translation c = Ri * E::translation(e.measurement);
    if (i >= 0) {
      triplets.emplace_back(i, i, w);
      b.row(i) -= w * c.transpose();
    }
    if (j >= 0) {
      triplets.emplace_back(j, j, w);
      b.row(j) += w * c.transpose();
    }
    if (i >= 0 && j >= 0) {
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
    } else if (i < 0 && j >= 0) {
      b.row(j) += w * anchor_translation.transpose();
    } else if (j < 0 && i >= 0) {
      b.row(i) += w * anchor_translation.transpose();
    }
  }
  SparseMatrix L(n, n);
  L.setFromTriplets(triplets.begin(), triplets.end());
  return solveSparse(L, b);
}

}  // namespace

template <class PoseT>
PoseEstimates<PoseT> chordalInitialization(const PoseGraph<PoseT>& graph, const std::vector<SeSyncWeights>& weights,
                                           std::uint64_t anchor, const PoseT& anchor_pose) {
  using E = Euclidean<PoseT>;
  if (weights.size() != graph.edges.size()) throw InvalidArgument("chordal initialization: one weight per edge");
  for (std::size_t k = 0; k < weights.size(); ++k) {
    if (!(weights[k].kappa > 0) || !(weights[k].tau > 0)) {
      throw InvalidArgument("chordal initialization: edge " + std::to_string(k) + " has non-positive weights");
    }
  }
  requireConnected(graph, anchor);
  const auto index = unknownIndex(graph, anchor);
  PoseEstimates<PoseT> out;
  out[anchor] = anchor_pose;
  if (index.size() == 1) return out;
  const auto anchor_rotation = E::rotation(anchor_pose);
  auto relaxed = relaxedRotations(graph, weights, index, anchor_rotation);
  std::vector<typename E::Rotation> rotations(relaxed.size());
  for (std::size_t i = 0; i < relaxed.size(); ++i)
    rotations[i] = E::rotation(E::make(relaxed[i], E::Translation::Zero()));
  const MatrixX t = linearTranslations(graph, weights, index, rotations, anchor_rotation, E::translation(anchor_pose));
  for (const auto& [id, i] : index) {
    if (i >= 0) out[id] = E::make(rotations[i], t.row(i).transpose());
  }
  return out;
}

template <class PoseT>
PoseEstimates<PoseT> odometryInitialization(const PoseGraph<PoseT>& graph, std::uint64_t anchor,
                                            const PoseT& anchor_pose) {
  requireConnected(graph, anchor);
  // Edges incident to each pose, in file order, so that the tree prefers earlier (usually odometry) edges.
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> incident;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    incident[graph.edges[k].from].push_back(k);
    incident[graph.edges[k].to].push_back(k);
  }
  PoseEstimates<PoseT> out{{anchor, anchor_pose}};
  std::deque<std::uint64_t> queue{anchor};
  while (!queue.empty()) {
    const std::uint64_t id = queue.front();
    queue.pop_front();
    const PoseT& here = out.at(id);
    for (std::size_t k : incident[id]) {
      const auto& e = graph.edges[k];
      const bool forward = e.from == id;
      const std::uint64_t other = forward ? e.to : e.from;
      if (out.count(other)) continue;
      out[other] = forward ? here * e.measurement : here * e.measurement.inverse();
      queue.push_back(other);
    }
  }
  return out;
}

template PoseEstimates<Pose2> chordalInitialization(const PoseGraph2D&, const std::vector<SeSyncWeights>&,
                                                    std::uint64_t, const Pose2&);
template PoseEstimates<SE3> chordalInitialization(const PoseGraph3D&, const std::vector<SeSyncWeights>&, std::uint64_t,
                                                  const SE3&);
template PoseEstimates<Pose2> odometryInitialization(const PoseGraph2D&, std::uint64_t, const Pose2&);
template PoseEstimates<SE3> odometryInitialization(const PoseGraph3D&, std::uint64_t, const SE3&);

}  // namespace strata
