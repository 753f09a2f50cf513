#include "loop_refinement.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "strata/graph/between_factor.h"
#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/graph/reprojection_factor.h"

namespace strata::detail {
namespace {

// Views and shared planes count linearly beyond this many sigmas (a wrong match or association).
constexpr double kLossScale = 2.0;
// Each solve of the small loop problem; it starts from PnP, near its optimum.
constexpr int kIterations = 15;

// A reprojection factor's error in pixels at the graph's values (infinite behind the camera).
double pixelError(const FactorGraph& graph, const ReprojectionFactor& f) {
  return f.pixels(factorSquaredError(graph, f));
}

// The free variables of a bundle-adjustment graph: poses (6 dof) and points (any 3-dof variable: landmarks,
// planes), each indexed in the order the factors first name it.
struct FreeVariables {
  std::map<Key, int> poses, points;
};

FreeVariables freeVariables(const FactorGraph& graph) {
  FreeVariables v;
  for (const auto& [id, factor] : graph.factors()) {
    for (Key k : factor->keys()) {
      if (graph.isConstant(k)) continue;
      auto& index = graph.type(k) == VariableType::Pose3 ? v.poses : v.points;
      if (!index.count(k)) {
        const int next = static_cast<int>(index.size());
        index[k] = next;
      }
    }
  }
  return v;
}

// The Gauss-Newton Hessian over the free variables, in blocks: poses with poses, points with poses (point l's
// column block is H_pl.middleCols(3 l, 3): one allocation for all points), each point with itself.
struct BundleHessian {
  explicit BundleHessian(FreeVariables v)
      : pose_index(std::move(v.poses)),
        point_index(std::move(v.points)),
        H_pp(MatrixX::Zero(6 * static_cast<int>(pose_index.size()), 6 * static_cast<int>(pose_index.size()))),
        H_ll(point_index.size(), Matrix3::Zero()),
        H_pl(MatrixX::Zero(6 * static_cast<int>(pose_index.size()), 3 * static_cast<int>(point_index.size()))) {}

  std::map<Key, int> pose_index, point_index;
  MatrixX H_pp;
  std::vector<Matrix3> H_ll;
  MatrixX H_pl;
};

// One factor's weight * J^T J into the Hessian's blocks (robust losses as iteratively reweighted least squares).
void addFactor(const FactorGraph& graph, const Factor& factor, BundleHessian* h) {
  const int d = factor.residualDimension();
  const std::vector<Key>& keys = factor.keys();
  std::vector<const double*> values;
  std::vector<std::vector<double>> jacobians(keys.size());
  std::vector<double*> jacobian_pointers;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    values.push_back(graph.parameters(keys[i]));
    jacobians[i].resize(static_cast<std::size_t>(d * tangentSize(graph.type(keys[i]))));
    jacobian_pointers.push_back(jacobians[i].data());
  }
  Eigen::VectorXd r(d);
  if (!factor.evaluate(values.data(), r.data(), jacobian_pointers.data())) return;
  const double weight = factor.loss().weight(r.squaredNorm());
  std::vector<MatrixX> J(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const int n = tangentSize(graph.type(keys[i]));
    J[i] = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[i].data(),
                                                                                                    d, n);
  }
  for (std::size_t a = 0; a < keys.size(); ++a) {
    const bool a_pose = h->pose_index.count(keys[a]) > 0, a_point = h->point_index.count(keys[a]) > 0;
    for (std::size_t b = 0; b < keys.size(); ++b) {
      const bool b_pose = h->pose_index.count(keys[b]) > 0;
      const MatrixX block = weight * J[a].transpose() * J[b];
      if (a_pose && b_pose) h->H_pp.block(6 * h->pose_index[keys[a]], 6 * h->pose_index[keys[b]], 6, 6) += block;
      if (a_point && b_pose)
        h->H_pl.block(6 * h->pose_index[keys[b]], 3 * h->point_index[keys[a]], 6, 3) += block.transpose();
      if (a_point && keys[b] == keys[a]) h->H_ll[h->point_index[keys[a]]] += block;
    }
  }
}

// The marginal covariance of one pose of a bundle-adjustment graph: the points eliminated from the Hessian by
// their Schur complement, constant poses left out. Computed here rather than by Ceres' covariance so that it is
// bit-for-bit deterministic (SuiteSparse's QR is multithreaded) and cheap for a few poses.
std::optional<Matrix6> queryCovariance(const FactorGraph& graph, Key query) {
  FreeVariables free = freeVariables(graph);
  if (!free.poses.count(query)) return std::nullopt;
  BundleHessian h(std::move(free));
  for (const auto& [id, factor] : graph.factors()) addFactor(graph, *factor, &h);
  MatrixX S = h.H_pp;
  for (std::size_t l = 0; l < h.H_ll.size(); ++l) {
    const Eigen::LDLT<Matrix3> ldlt(h.H_ll[l]);
    if (ldlt.info() != Eigen::Success || !(h.H_ll[l].determinant() > 0)) continue;  // an unobserved landmark
    const auto B = h.H_pl.middleCols(3 * static_cast<Eigen::Index>(l), 3);
    S.noalias() -= B * ldlt.solve(B.transpose());  // straight into S: no 6P x 6P temporary per point
  }
  const Eigen::LDLT<MatrixX> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::nullopt;
  const auto P = static_cast<int>(S.rows());
  const MatrixX covariance = ldlt.solve(MatrixX::Identity(P, P));
  const int q = 6 * h.pose_index[query];
  return Matrix6(covariance.block(q, q, 6, 6));
}

// The anchor plane each query plane is, under the relative pose T_query_anchor: the only one within the gates, for
// which that query plane is the only one too. Pairs (anchor, query).
std::vector<std::pair<int, int>> associatePlanes(const LoopProblem& p, const SE3& T_query_anchor) {
  const auto near = [&](const Plane3& predicted, const Plane3& measured) {
    const double cos_angle = predicted.normal().dot(measured.normal());
    return cos_angle > std::cos(p.plane_angle_gate) &&
           std::abs(predicted.distance() - measured.distance()) < p.plane_distance_gate;
  };
  const std::size_t na = p.anchor_planes.size(), nq = p.query_planes.size();
  std::vector<int> anchor_hits(na, 0), query_hits(nq, 0), partner(nq, -1);
  for (std::size_t a = 0; a < na; ++a) {
    const Plane3 predicted = p.anchor_planes[a].plane.transformedBy(T_query_anchor);
    for (std::size_t q = 0; q < nq; ++q) {
      if (!near(predicted, p.query_planes[q].plane)) continue;
      ++anchor_hits[a];
      ++query_hits[q];
      partner[q] = static_cast<int>(a);
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t q = 0; q < nq; ++q) {
    if (query_hits[q] == 1 && anchor_hits[static_cast<std::size_t>(partner[q])] == 1) pairs.emplace_back(partner[q], q);
  }
  return pairs;
}

// A plane both keyframes saw: one plane variable, measured from the anchor and from the query.
struct SharedPlane {
  Key key;
  FactorId from_anchor, from_query;
  std::shared_ptr<const Factor> anchor_factor, query_factor;
};

// The planes both keyframes saw (associated at the graph's relative pose of the two), into the graph.
std::vector<SharedPlane> addSharedPlanes(const LoopProblem& p, Key query_key, FactorGraph* graph) {
  const Key anchor_key = X(static_cast<std::uint64_t>(p.anchor));
  const SE3 T_world_anchor = graph->pose3(anchor_key);
  const auto pairs = associatePlanes(p, graph->pose3(query_key).inverse() * T_world_anchor);
  const RobustLoss loss = RobustLoss::huber(kLossScale);
  std::vector<SharedPlane> planes;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const PlaneMeasurement& a = p.anchor_planes[static_cast<std::size_t>(pairs[i].first)];
    const PlaneMeasurement& q = p.query_planes[static_cast<std::size_t>(pairs[i].second)];
    graph->addPlane3(P(i), a.plane.transformedBy(T_world_anchor));
    auto from_anchor = std::make_shared<PosePlaneFactor>(anchor_key, P(i), a.plane, a.information);
    auto from_query = std::make_shared<PosePlaneFactor>(query_key, P(i), q.plane, q.information);
    from_anchor->setLoss(loss);
    from_query->setLoss(loss);
    const FactorId anchor_id = graph->add(from_anchor), query_id = graph->add(from_query);
    planes.push_back({P(i), anchor_id, query_id, from_anchor, from_query});
  }
  return planes;
}

// The shared plane the solution explains worst, out of the graph and the list, when its chi2 is above the
// outlier gate: one wrong association pulls the others off too, so they go one at a time.
bool dropWorstPlane(const LoopProblem& p, FactorGraph* graph, std::vector<SharedPlane>* planes) {
  double worst = p.plane_outlier_chi2;
  auto drop = planes->end();
  for (auto it = planes->begin(); it != planes->end(); ++it) {
    const double c = factorSquaredError(*graph, *it->anchor_factor) + factorSquaredError(*graph, *it->query_factor);
    if (c > worst) {
      worst = c;
      drop = it;
    }
  }
  if (drop == planes->end()) return false;
  graph->remove(drop->from_anchor);
  graph->remove(drop->from_query);
  graph->removeVariable(drop->key);
  planes->erase(drop);
  return true;
}

// The loop's bundle-adjustment graph, and every view in it with its factor (views are what gets dropped and
// counted).
struct Bundle {
  FactorGraph graph;
  std::vector<std::pair<FactorId, std::shared_ptr<const ReprojectionFactor>>> views;

  // Drops the views `wrong` picks; returns whether there was one.
  bool drop(const std::function<bool(const ReprojectionFactor&)>& wrong) {
    const std::size_t before = views.size();
    views.erase(std::remove_if(views.begin(), views.end(),
                               [&](const auto& view) {
                                 if (!wrong(*view.second)) return false;
                                 graph.remove(view.first);
                                 return true;
                               }),
                views.end());
    return views.size() < before;
  }
};

// Poses 0 .. n-1: the candidate's neighbourhood, tied by their relative poses (which fix the scale), the anchor
// held; n: the query, placed by PnP; the landmarks with their views.
void buildBundle(const LoopProblem& p, Key query_key, Bundle* b) {
  const std::size_t n = p.neighbourhood.size();
  const double st = p.neighbour_translation_sigma, sr = p.neighbour_rotation_sigma;
  Matrix6 prior = Matrix6::Zero();
  prior.diagonal() << Vector3::Constant(1 / (st * st)), Vector3::Constant(4 / (sr * sr));  // g2o's half-angle error
  for (std::size_t i = 0; i < n; ++i) b->graph.addPose3(X(i), p.neighbourhood[i]);
  b->graph.setConstant(X(p.anchor));
  b->graph.addPose3(query_key, p.query);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    b->graph.emplace<BetweenFactorSE3>(X(i), X(i + 1), p.neighbourhood[i].between(p.neighbourhood[i + 1]), prior);
  }
  const RobustLoss loss = RobustLoss::huber(kLossScale);
  const auto addView = [&](Key pose, std::size_t l, const Vector2& pixel) {
    auto f = std::make_shared<ReprojectionFactor>(pose, L(l), pixel, p.camera, p.T_body_camera, p.pixel_sigma,
                                                  p.landmarks[l].weight);
    f->setLoss(loss);
    b->views.emplace_back(b->graph.add(f), f);
  };
  for (std::size_t l = 0; l < p.landmarks.size(); ++l) {
    b->graph.addPoint3(L(l), p.landmarks[l].position);
    for (const auto& [v, pixel] : p.landmarks[l].views) addView(X(v), l, pixel);
  }
  for (const auto& [l, pixel] : p.query_views) addView(query_key, static_cast<std::size_t>(l), pixel);
}

// The RMS pixel error of the query's own views that remain, when there are at least min_views of them.
std::optional<double> queryRms(const Bundle& b, Key query_key, int min_views) {
  double sum = 0;
  int count = 0;
  for (const auto& [id, f] : b.views) {
    if (f->keys()[0] != query_key) continue;
    sum += std::pow(pixelError(b.graph, *f), 2);
    ++count;
  }
  if (count < min_views) return std::nullopt;
  return std::sqrt(sum / count);
}

}  // namespace

std::optional<RefinedLoop> refineLoop(const LoopProblem& p) {
  const Key query_key = X(p.neighbourhood.size());
  Bundle b;
  buildBundle(p, query_key, &b);
  OptimizerOptions o;
  o.max_iterations = kIterations;
  o.num_threads = 1;
  o.linear_solver = OptimizerOptions::LinearSolver::DenseSchur;  // a few poses, hundreds of points
  // A view behind its camera at the start (a triangulation that another view contradicts) cannot be evaluated.
  b.drop([&](const ReprojectionFactor& f) { return !std::isfinite(pixelError(b.graph, f)); });
  // The shared planes are associated at PnP's pose, which is within the gates' reach (degrees, decimetres) of the
  // solution, so that they are solved with the views from the first solve on.
  std::vector<SharedPlane> planes = addSharedPlanes(p, query_key, &b.graph);
  Optimizer optimizer(b.graph, o);
  if (optimizer.optimize().termination == "FAILURE") return std::nullopt;
  // Views the solution does not explain (a track that joined two points, a wrong match) are dropped, and with them
  // the worst shared plane it does not explain (a wrong association); the problem is solved again without them,
  // then without each next worst plane, until every plane fits.
  bool dropped =
      b.drop([&](const ReprojectionFactor& f) { return pixelError(b.graph, f) > p.max_reprojection; });
  for (;;) {
    dropped = dropWorstPlane(p, &b.graph, &planes) || dropped;
    if (!dropped) break;
    if (optimizer.optimize().termination == "FAILURE") return std::nullopt;
    dropped = false;
  }
  const auto covariance = queryCovariance(b.graph, query_key);
  if (!covariance || !covariance->allFinite()) return std::nullopt;
  const std::optional<double> rms = queryRms(b, query_key, p.min_query_views);
  if (!rms) return std::nullopt;
  RefinedLoop out;
  out.rms_reprojection = *rms;
  out.covariance = *covariance;
  out.shared_planes = static_cast<int>(planes.size());
  out.T_anchor_query = b.graph.pose3(X(p.anchor)).between(b.graph.pose3(query_key));
  return out;
}

}  // namespace strata::detail
