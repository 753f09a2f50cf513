#include "loop_refinement.h"

#include <cmath>
#include <limits>

#include "strata/graph/between_factor.h"
#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/reprojection_factor.h"

namespace strata::detail {
namespace {

// A reprojection factor's error in pixels at the graph's values (infinite behind the camera).
double pixelError(const FactorGraph& graph, const ReprojectionFactor& f, double sigma) {
  const double* values[] = {graph.parameters(f.keys()[0]), graph.parameters(f.keys()[1])};
  Vector2 r;
  if (!f.evaluate(values, r.data(), nullptr)) return std::numeric_limits<double>::infinity();
  return r.norm() * sigma / std::sqrt(f.weight());
}

}  // namespace

std::optional<RefinedLoop> refineLoop(const LoopProblem& p) {
  FactorGraph graph;
  const std::size_t n = p.neighbourhood.size(), m = p.query_side.size();
  if (m == 0) return std::nullopt;
  const Key query_key = X(n + m - 1);
  const double st = p.neighbour_translation_sigma, sr = p.neighbour_rotation_sigma;
  Matrix6 prior = Matrix6::Zero();
  prior.diagonal() << Vector3::Constant(1 / (st * st)), Vector3::Constant(4 / (sr * sr));  // g2o's half-angle error
  // Poses 0 .. n-1: the candidate side; n .. n+m-1: the query side, placed by PnP and the mapper's relative poses.
  auto chain = [&](const std::vector<SE3>& poses, std::size_t offset) {
    for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
      graph.emplace<BetweenFactorSE3>(X(offset + i), X(offset + i + 1), poses[i].between(poses[i + 1]), prior);
    }
  };
  for (std::size_t i = 0; i < n; ++i) graph.addPose3(X(i), p.neighbourhood[i]);
  graph.setConstant(X(p.anchor));
  const SE3 query_mapper = p.query_side.back();
  for (std::size_t i = 0; i < m; ++i) graph.addPose3(X(n + i), p.query * query_mapper.between(p.query_side[i]));
  chain(p.neighbourhood, 0);
  chain(p.query_side, n);
  const RobustLoss loss = RobustLoss::huber(2.0);
  for (std::size_t l = 0; l < p.landmarks.size(); ++l) {
    graph.addPoint3(L(l), p.landmarks[l].position);
    for (const auto& [v, pixel] : p.landmarks[l].views) {
      auto f = std::make_shared<ReprojectionFactor>(X(v), L(l), pixel, p.camera, p.T_body_camera, p.pixel_sigma);
      f->setLoss(loss);
      graph.add(f);
    }
  }
  std::vector<const ReprojectionFactor*> query_factors;
  for (const LoopProblem::QueryView& v : p.query_views) {
    auto f = std::make_shared<ReprojectionFactor>(X(n + v.pose), L(v.landmark), v.pixel, p.camera, p.T_body_camera, p.pixel_sigma);
    f->setLoss(loss);
    graph.add(f);
    query_factors.push_back(f.get());
  }
  OptimizerOptions o;
  o.max_iterations = 15;
  o.num_threads = 1;
  Optimizer optimizer(graph, o);
  optimizer.optimize();
  // Views the solution does not explain (a track that joined two points, a wrong match) are dropped, and the
  // problem solved again without them.
  std::vector<const Factor*> outliers;
  for (const auto& factor : graph.factors()) {
    const auto* f = dynamic_cast<const ReprojectionFactor*>(factor.get());
    if (f && pixelError(graph, *f, p.pixel_sigma) > p.max_reprojection) outliers.push_back(f);
  }
  for (const Factor* f : outliers) graph.remove(f);
  if (!outliers.empty()) optimizer.optimize();

  const auto covariance = optimizer.marginalCovariance(query_key);
  if (!covariance || !covariance->allFinite()) return std::nullopt;
  // The query's own views that remain: enough of them, and how well they fit.
  double sum = 0;
  int count = 0;
  for (const auto& factor : graph.factors()) {
    const auto* f = dynamic_cast<const ReprojectionFactor*>(factor.get());
    if (!f || f->keys()[0] != query_key) continue;
    sum += std::pow(pixelError(graph, *f, p.pixel_sigma), 2);
    ++count;
  }
  if (count < p.min_query_views) return std::nullopt;
  RefinedLoop out;
  out.rms_reprojection = std::sqrt(sum / count);
  out.covariance = *covariance;
  out.T_anchor_query = graph.pose3(X(p.anchor)).between(graph.pose3(query_key));
  return out;
}

}  // namespace strata::detail
