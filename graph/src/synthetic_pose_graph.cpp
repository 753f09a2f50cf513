#include "strata/graph/synthetic_pose_graph.h"

#include <cmath>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata {
namespace {

// Pose on ring `ring` at step `step`: on the sphere, x axis along the direction of travel, z outward.
SE3 spherePose(const SphereOptions& o, int ring, int step) {
  const double azimuth = 2.0 * M_PI * step / o.poses_per_ring;
  const double elevation = -0.5 * M_PI + M_PI * (ring + 1) / (o.rings + 1);
  const Vector3 outward(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                        std::sin(elevation));
  const Vector3 forward(-std::sin(azimuth), std::cos(azimuth), 0.0);
  Matrix3 R;
  R << forward, outward.cross(forward), outward;
  return SE3(SO3::fromMatrix(R), o.radius * outward);
}

}  // namespace

SyntheticPoseGraph makeSpherePoseGraph(const SphereOptions& o) {
  if (o.rings < 2 || o.poses_per_ring < 3 || !(o.radius > 0) || !(o.translation_sigma > 0) || !(o.rotation_sigma > 0)) {
    throw InvalidArgument("sphere needs >= 2 rings, >= 3 poses per ring and positive radius and noise");
  }
  Rng rng(o.seed);
  SyntheticPoseGraph out;
  const int n = o.rings * o.poses_per_ring;
  for (int k = 0; k < n; ++k) out.ground_truth[k] = spherePose(o, k / o.poses_per_ring, k % o.poses_per_ring);

  Matrix6 information = Matrix6::Zero();
  information.topLeftCorner<3, 3>().diagonal().setConstant(1.0 / (o.translation_sigma * o.translation_sigma));
  // g2o's rotation error vec(q) is about half the rotation angle, so its information is 4 / sigma^2.
  information.bottomRightCorner<3, 3>().diagonal().setConstant(4.0 / (o.rotation_sigma * o.rotation_sigma));
  auto measure = [&](int i, int j) {
    const SE3 truth = out.ground_truth[i].between(out.ground_truth[j]);
    Vector6 noise;
    noise << rng.normal3(o.translation_sigma), rng.normal3(o.rotation_sigma);
    PoseGraph3D::Edge e;
    e.from = static_cast<std::uint64_t>(i);
    e.to = static_cast<std::uint64_t>(j);
    e.measurement = SE3(truth.rotation() * SO3::exp(noise.tail<3>()), truth.translation() + noise.head<3>());
    e.information = information;
    out.graph.edges.push_back(e);
  };
  for (int k = 0; k + 1 < n; ++k) measure(k, k + 1);
  // Loop closures: each pose to the pose at the same azimuth on the previous ring.
  for (int k = o.poses_per_ring; k < n; ++k) measure(k - o.poses_per_ring, k);

  out.graph.poses[0] = out.ground_truth[0];
  for (int k = 0; k + 1 < n; ++k) out.graph.poses[k + 1] = out.graph.poses[k] * out.graph.edges[k].measurement;
  out.graph.fixed.insert(0);
  return out;
}

}  // namespace strata
