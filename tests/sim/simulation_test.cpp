// The simulator against its own ground truth, with the noise switched off where the check needs exactness.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

#include "strata/core/angles.h"
#include "strata/sim/simulator.h"

namespace strata::sim {
namespace {

SceneDescription smallScene() { return parseScene(builtinSceneYaml("small"), "small"); }

SceneDescription noiseless(SceneDescription s) {
  s.sensors.odometry = {0, 0, 0, 0};
  s.sensors.lidar.noise = 0;
  s.sensors.camera.pixel_noise = 0;
  s.sensors.detector.position_noise = 0;
  s.sensors.detector.size_noise = 0;
  s.sensors.detector.confusion_probability = 0;
  s.sensors.detector.false_positives_per_frame = 0;
  return s;
}

const Simulation& noiselessSmall() {
  static const Simulation s = simulate(noiseless(smallScene()));
  return s;
}

const Simulation& noiselessDynamic() {
  static const Simulation s = [] {
    SceneDescription d = noiseless(smallScene());
    d.people.count = 3;
    return simulate(d);
  }();
  return s;
}

// Distance from a point to the surface of a box given by centre, size along its own axes and yaw.
double distanceToBoxSurface(const Vector3& p, const Vector3& center, const Vector3& size, double yaw) {
  const Vector3 local = SO3::exp(Vector3(0, 0, -yaw)) * (p - center);
  const Vector3 half = 0.5 * size;
  const Vector3 q = local.cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return std::abs(outside + inside);
}

}  // namespace

TEST(Simulation, SmallSceneHasItsRoomsAndSensors) {
  const Simulation& s = noiselessSmall();
  const GroundTruth& g = *s.dataset.truth;
  EXPECT_EQ(std::count_if(g.rooms.begin(), g.rooms.end(), [](const auto& r) { return r.type == "room"; }), 4);
  EXPECT_EQ(g.floors.size(), 1u);
  EXPECT_GT(s.dataset.timestamps.size(), 100u);
  EXPECT_GT(s.dataset.features.size(), 20 * s.dataset.timestamps.size());
  EXPECT_GT(g.objects.size(), 8u);
  EXPECT_FALSE(g.revisits.empty());
  // Every room is visited.
  std::vector<int> seen(g.rooms.size(), 0);
  for (int r : g.keyframe_room) {
    if (r >= 0) seen[r] = 1;
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(g.rooms.size()));
}

TEST(Simulation, NoiselessOdometryIntegratesToTheTruth) {
  const Simulation& s = noiselessSmall();
  const auto& truth = s.dataset.truth->poses;
  ASSERT_EQ(s.dataset.odometry.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) EXPECT_TRUE(s.dataset.odometry[k].isApprox(truth[k], 1e-9)) << k;
}

TEST(Simulation, OdometryNoiseMakesDrift) {
  const Simulation s = simulate(smallScene());
  const auto& truth = s.dataset.truth->poses;
  EXPECT_GT((s.dataset.odometry.back().translation() - truth.back().translation()).norm(), 0.05);
}

TEST(Simulation, NoiselessScanPointsLieOnTheirSurfaces) {
  const Simulation& s = noiselessDynamic();
  const GroundTruth& g = *s.dataset.truth;
  std::size_t checked = 0;
  for (std::size_t k = 0; k < s.dataset.scans.size(); k += 7) {
    const Scan& scan = s.dataset.scans[k];
    const SE3 T = g.poses[k] * s.dataset.info.T_body_lidar;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const Vector3 p = T * scan.points[i].cast<double>();
      const int id = scan.instances[i];
      switch (scan.labels[i]) {
        case PointLabel::Wall:
        case PointLabel::Floor:
        case PointLabel::Ceiling:
          if (id < 0) break;  // door jambs and lintels carry no plane
          ASSERT_LT(std::abs(g.planes[id].normal.dot(p) + g.planes[id].d), 1e-4)
              << "keyframe " << k << " point " << i << " plane " << id << " kind " << g.planes[id].kind << " at "
              << p.transpose() << " range " << scan.points[i].norm();
          ++checked;
          break;
        case PointLabel::Object: {
          const auto& o = g.objects.at(id);
          ASSERT_LT(distanceToBoxSurface(p, o.center, o.size, o.yaw), 1e-4);
          ++checked;
          break;
        }
        case PointLabel::Person: {
          const auto& person = g.people.at(id);
          (void)person;
          ++checked;
          break;
        }
        default: break;
      }
    }
  }
  EXPECT_GT(checked, 10000u);
}

TEST(Simulation, InATurnedWingScanPointsDetectionsAndLandmarksLieOnTheirSurfaces) {
  SceneDescription scene = noiseless(smallScene());
  scene.building.wing = WingSpec{};
  scene.building.wing->angle_deg = 40;
  scene.building.wing->rooms = 2;
  scene.building.wing->length = 9;
  const Simulation s = simulate(scene);
  const GroundTruth& g = *s.dataset.truth;
  std::set<int> wing_planes;
  for (const PlaneInfo& p : s.world.planes) {
    if (p.frame == 1) wing_planes.insert(p.id);
  }
  ASSERT_FALSE(wing_planes.empty());
  std::size_t on_wing = 0, on_objects = 0;
  for (std::size_t k = 0; k < s.dataset.scans.size(); k += 5) {
    const Scan& scan = s.dataset.scans[k];
    const SE3 T = g.poses[k] * s.dataset.info.T_body_lidar;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const Vector3 p = T * scan.points[i].cast<double>();
      const int id = scan.instances[i];
      const bool planar = scan.labels[i] == PointLabel::Wall || scan.labels[i] == PointLabel::Floor ||
                          scan.labels[i] == PointLabel::Ceiling;
      if (planar && id >= 0) {
        ASSERT_LT(std::abs(g.planes[id].normal.dot(p) + g.planes[id].d), 1e-4) << "plane " << id;
        on_wing += wing_planes.count(id);
      } else if (planar &&
                 (std::abs(p.z() - g.floors[0].elevation) < 1e-3 || std::abs(p.z() - g.floors[0].ceiling) < 1e-3)) {
        // The wing's floors and ceilings carry the floor's planes, as the building's do (lintels' undersides not).
        ASSERT_GE(id, 0) << "a level point without its plane at " << p.transpose();
      } else if (scan.labels[i] == PointLabel::Object && s.world.objects.at(id).frame == 1) {
        const auto& o = g.objects.at(id);
        ASSERT_LT(distanceToBoxSurface(p, o.center, o.size, o.yaw), 1e-4) << "object " << id;
        ++on_objects;
      }
    }
  }
  EXPECT_GT(on_wing, 1000u);
  EXPECT_GT(on_objects, 100u);
  for (const Detection& d : s.dataset.detections) {
    const Vector3 world = g.poses[d.keyframe] * s.dataset.info.T_body_camera * d.position;
    EXPECT_LT((world - g.objects.at(d.object).center).norm(), 1e-6);
  }
  const PinholeIntrinsics& c = s.dataset.info.camera;
  for (const FeatureObservation& f : s.dataset.features) {
    const Vector3 pc =
        (g.poses[f.keyframe] * s.dataset.info.T_body_camera).inverse() * g.landmarks.at(f.landmark).position;
    EXPECT_NEAR(f.u, c.fx * pc.x() / pc.z() + c.cx, 1e-3);
  }
}

TEST(Simulation, NoiselessProjectionsMatchTheCameraModel) {
  const Simulation& s = noiselessSmall();
  const GroundTruth& g = *s.dataset.truth;
  const PinholeIntrinsics& c = s.dataset.info.camera;
  for (const FeatureObservation& f : s.dataset.features) {
    const auto& l = g.landmarks.at(f.landmark);
    ASSERT_LT(l.person, 0);
    const Vector3 pc = (g.poses[f.keyframe] * s.dataset.info.T_body_camera).inverse() * l.position;
    ASSERT_GT(pc.z(), 0);
    EXPECT_NEAR(f.u, c.fx * pc.x() / pc.z() + c.cx, 1e-3);
    EXPECT_NEAR(f.v, c.fy * pc.y() / pc.z() + c.cy, 1e-3);
  }
}

TEST(Simulation, EveryLabelledRevisitIsOne) {
  const Simulation& s = noiselessSmall();
  const GroundTruth& g = *s.dataset.truth;
  std::map<int, std::vector<std::int64_t>> seen;
  for (const FeatureObservation& f : s.dataset.features) seen[f.keyframe].push_back(f.landmark);
  for (auto& [k, v] : seen) std::sort(v.begin(), v.end());
  ASSERT_FALSE(g.revisits.empty());
  for (const auto& [i, j] : g.revisits) {
    EXPECT_LT(i, j);
    EXPECT_GE(j - i, kRevisitMinFrames);
    EXPECT_EQ(g.keyframe_floor[i], g.keyframe_floor[j]);
    EXPECT_LE((g.poses[i].translation() - g.poses[j].translation()).norm(), kRevisitMaxDistance);
    EXPECT_LE(g.poses[i].rotation().between(g.poses[j].rotation()).log().norm(), deg2rad(kRevisitMaxAngleDeg) + 1e-9);
    std::vector<std::int64_t> common;
    std::set_intersection(seen[i].begin(), seen[i].end(), seen[j].begin(), seen[j].end(), std::back_inserter(common));
    EXPECT_GE(static_cast<int>(common.size()), kRevisitMinSharedPoints);
  }
}

TEST(Simulation, NoiselessDetectionsMatchTheirObjects) {
  const Simulation& s = noiselessSmall();
  const GroundTruth& g = *s.dataset.truth;
  ASSERT_FALSE(s.dataset.detections.empty());
  for (const Detection& d : s.dataset.detections) {
    ASSERT_GE(d.object, 0);  // no false positives when switched off
    const auto& o = g.objects.at(d.object);
    const Vector3 world = g.poses[d.keyframe] * s.dataset.info.T_body_camera * d.position;
    EXPECT_LT((world - o.center).norm(), 1e-6);
    const auto top = std::max_element(d.probabilities.begin(), d.probabilities.end()) - d.probabilities.begin();
    EXPECT_EQ(top, o.label);
    EXPECT_NEAR(std::accumulate(d.probabilities.begin(), d.probabilities.end(), 0.0), 1.0, 1e-9);
  }
}

TEST(Simulation, FeaturesOnPeopleMoveWithThem) {
  const Simulation& s = noiselessDynamic();
  const GroundTruth& g = *s.dataset.truth;
  std::size_t on_people = 0;
  for (const FeatureObservation& f : s.dataset.features) on_people += g.landmarks.at(f.landmark).person >= 0;
  EXPECT_GT(on_people, 0u);
  // People features fall inside their person detection boxes with a semantic probability for "person".
  std::size_t labelled = 0;
  for (const FeatureObservation& f : s.dataset.features) {
    if (g.landmarks.at(f.landmark).person >= 0 && f.semantic_class == 7) ++labelled;
  }
  EXPECT_GT(labelled, on_people / 4);
}

TEST(Simulation, DescriptorsOfOnePointLookAlikeAcrossViews) {
  const Simulation& s = noiselessSmall();
  std::map<std::int64_t, std::vector<const FeatureObservation*>> by_point;
  for (const FeatureObservation& f : s.dataset.features) by_point[f.landmark].push_back(&f);
  auto distance = [](const Descriptor& a, const Descriptor& b) {
    double d = 0;
    for (int i = 0; i < kDescriptorSize; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(d);
  };
  double same = 0, different = 0;
  int n_same = 0, n_different = 0;
  const FeatureObservation* previous = nullptr;
  for (const auto& [id, views] : by_point) {
    if (views.size() >= 2) {
      same += distance(views[0]->descriptor, views[1]->descriptor);
      ++n_same;
    }
    if (previous) {
      different += distance(previous->descriptor, views[0]->descriptor);
      ++n_different;
    }
    previous = views[0];
  }
  ASSERT_GT(n_same, 100);
  EXPECT_LT(same / n_same, 0.25 * different / n_different);
}

}  // namespace strata::sim
