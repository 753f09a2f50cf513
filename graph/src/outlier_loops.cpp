#include "strata/graph/outlier_loops.h"

#include <cmath>
#include <type_traits>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata {
namespace {

bool consecutive(std::uint64_t a, std::uint64_t b) { return a + 1 == b || b + 1 == a; }

// A small random offset: up to `meters` in each axis and `radians` about each axis.
template <class PoseT>
PoseT smallOffset(Rng& rng, double meters, double radians) {
  if constexpr (std::is_same_v<PoseT, SE3>) {
    Vector6 xi;
    for (int k = 0; k < 6; ++k) xi[k] = rng.uniform(-1, 1) * (k < 3 ? meters : radians);
    return SE3::exp(xi);
  } else {
    // Drawn in this order (core/random.h's normal3 says why).
    const double theta = rng.uniform(-radians, radians), y = rng.uniform(-meters, meters),
                 x = rng.uniform(-meters, meters);
    return Pose2(x, y, theta);
  }
}

template <class PoseT>
double trajectoryRadius(const PoseEstimates<PoseT>& poses) {
  using T = std::decay_t<decltype(poses.begin()->second.translation())>;
  T centroid = T::Zero();
  for (const auto& [id, p] : poses) centroid += p.translation();
  centroid /= static_cast<double>(poses.size());
  double sum = 0;
  for (const auto& [id, p] : poses) sum += (p.translation() - centroid).squaredNorm();
  return std::sqrt(sum / static_cast<double>(poses.size()));
}

}  // namespace

template <class PoseT>
std::size_t countLoopClosures(const PoseGraph<PoseT>& graph) {
  std::size_t n = 0;
  for (const auto& e : graph.edges) n += PoseGraph<PoseT>::isLoopClosure(e) ? 1 : 0;
  return n;
}

template <class PoseT>
CorruptedPoseGraph<PoseT> addOutlierLoops(const PoseGraph<PoseT>& graph, const PoseEstimates<PoseT>& reference,
                                          const OutlierLoopOptions& options) {
  if (!(options.fraction >= 0 && options.fraction < 1)) throw InvalidArgument("outlier fraction must be in [0, 1)");
  if (options.group_size < 1) throw InvalidArgument("outlier group size must be at least 1");
  const std::vector<std::uint64_t> ids = graph.poseIds();
  const std::size_t g = static_cast<std::size_t>(options.group_size);
  if (ids.size() < g + 3) throw InvalidArgument("too few poses for outlier loops");
  for (std::uint64_t id : ids) {
    if (!reference.count(id)) throw InvalidArgument("outlier loops: no reference pose for " + std::to_string(id));
  }
  std::vector<const typename PoseGraph<PoseT>::Edge*> loops, all;
  for (const auto& e : graph.edges) {
    all.push_back(&e);
    if (PoseGraph<PoseT>::isLoopClosure(e)) loops.push_back(&e);
  }
  if (loops.empty()) loops = all;  // no true loop closure: borrow the odometry's information
  const std::size_t n_loops = countLoopClosures(graph);
  const auto n_out =
      static_cast<std::size_t>(std::llround(options.fraction / (1 - options.fraction) * static_cast<double>(n_loops)));

  Rng rng(options.seed);
  const double radius = std::max(trajectoryRadius(reference), 1.0);
  CorruptedPoseGraph<PoseT> out{graph, {}};
  auto add = [&](std::uint64_t a, std::uint64_t b, const PoseT& z) {
    typename PoseGraph<PoseT>::Edge e;
    e.from = a;
    e.to = b;
    e.measurement = z;
    e.information = loops[rng.index(loops.size())]->information;
    out.outliers.push_back(out.graph.edges.size());
    out.graph.edges.push_back(e);
  };
  while (out.outliers.size() < n_out) {
    const std::size_t count = std::min(g, n_out - out.outliers.size());
    // Stretches start anywhere the whole stretch fits; they must not overlap or touch.
    const std::size_t ia = rng.index(ids.size() - count + 1), ib = rng.index(ids.size() - count + 1);
    if ((ia > ib ? ia - ib : ib - ia) < count + 1) continue;
    if (count == 1) {
      if (consecutive(ids[ia], ids[ib])) continue;
      add(ids[ia], ids[ib], randomPose<PoseT>(rng, radius));
      continue;
    }
    // Stretch a moved by D onto stretch b: the loop a+i -> b+i measures (D x_{a+i})^-1 x_{b+i}.
    const PoseT D = reference.at(ids[ib]) * smallOffset<PoseT>(rng, 1.0, 0.3) * reference.at(ids[ia]).inverse();
    for (std::size_t i = 0; i < count; ++i) {
      add(ids[ia + i], ids[ib + i], (D * reference.at(ids[ia + i])).inverse() * reference.at(ids[ib + i]));
    }
  }
  return out;
}

// The rotation: in 3-D a normalized 4-D Gaussian quaternion (Shoemake).
template <class PoseT>
PoseT randomPose(Rng& rng, double radius) {
  // Uniform in the ball: a Gaussian direction, a radius with density ~ r^(d-1).
  if constexpr (std::is_same_v<PoseT, SE3>) {
    Vector3 t = rng.normal3(1.0);
    t *= radius * std::cbrt(rng.uniform()) / std::max(t.norm(), 1e-12);
    const double z = rng.normal(), y = rng.normal(), x = rng.normal(), w = rng.normal();  // in this order
    Quaternion q(w, x, y, z);
    return SE3(SO3::fromQuaternion(q.normalized()), t);
  } else {
    const double ty = rng.normal(), tx = rng.normal();  // in this order
    Vector2 t(tx, ty);
    t *= radius * std::sqrt(rng.uniform()) / std::max(t.norm(), 1e-12);
    return Pose2(t, rng.uniform(-M_PI, M_PI));
  }
}

#define STRATA_INSTANTIATE(PoseT)                                                                          \
  template PoseT randomPose(Rng&, double);                                                                 \
  template std::size_t countLoopClosures(const PoseGraph<PoseT>&);                                         \
  template CorruptedPoseGraph<PoseT> addOutlierLoops(const PoseGraph<PoseT>&, const PoseEstimates<PoseT>&, \
                                                     const OutlierLoopOptions&);
STRATA_INSTANTIATE(Pose2)
STRATA_INSTANTIATE(SE3)
#undef STRATA_INSTANTIATE

}  // namespace strata
